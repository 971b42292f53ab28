r"""Density-unknown learning: Algorithm 2 (alg:density-unknown-pg), KDE plug-in projected PG.

Parameter rules of thm:total-sample-complexity-pl-basin (and section 6), :func:`algorithm2_parameters`:

    R = min(c_R eta^{1/(2s)}, tau/2),  eps = eta/(4 C_b_bar),  n1 = ceil(c_1 eta^{-(2s+1)/(2s)}),
    h = c_h sd(B_1..B_n1) (log n1/n1)^{1/(2s+1)},  N = ceil(2 C_sigma/(mu0 R eta)),
    n* = ceil((L0/mu0) log(4 Delta_bar/eta))  (Delta_bar = L0 delta^2/2 by default),  step 1/L0.

:func:`algorithm2` takes its constants as one :class:`Algorithm2Constants` (the problem's mu0, L0,
C_b_bar, tau, N_delta, s and the tuning c_R, c_1, c_h, C_sigma); section 6's tuning is
:data:`SECTION6_ALGORITHM2`.

Vectorization over seeds.  The stream is batched (n_seeds runs).  Each run builds its own density
estimate (a Python loop over runs, once); in the iteration phase the plug-in estimator of each run
is evaluated on that run's (N,) mini-batch (a loop over runs per iteration: n* ~ 15-45 iterations
of N ~ 10^2-10^5 samples, so n_seeds * n* calls of O(N) vectorized work).  Measured (cProfile,
D2, eta = 2e-3, 60 runs, 5.3 s in all): KDE builds 2.2 s, binned KDE evaluation 2.6 s, the Python
loop over runs ~0.2 s -- stacking the binned tables into one (n_seeds, G) array would save only
that ~4%, so it is not done.  The KDE pdf is the binned-FFT evaluation (numerics.kde, error <= 1e-6 max rho_hat)
and is clipped at 0 for the pairing weights (an order-s >= 4 kernel can go negative; for s = 2 the
biweight is nonnegative and the clip is a no-op).

Example
-------
>>> import math, numerics
>>> d2 = numerics.paper_density("D2")
>>> c = numerics.local_constants(d2, 0.14)
>>> ac = Algorithm2Constants.section6(c, support=d2.support)
>>> (ac.c_R, ac.c_1, ac.c_h, ac.C_sigma) == SECTION6_ALG2_CONSTANTS == (0.6, 0.5, 1.0, 1.0)
True
>>> p = ac.parameters(1e-2)
>>> p.n1 == math.ceil(0.5 * 1e-2 ** (-5 / 4)), p.n_star > 0
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass, fields
from typing import Any, Callable, Optional

import numpy as np

from numerics.algorithms.checks import DEFAULT_MAX_SAMPLES, check_k0, check_L0, draw_phase, n_runs, nbhd, stream_density
from numerics.algorithms.step_rules import projected_pg
from numerics.estimators.checks import support_pair
from numerics.estimators.pairing import PairedKernel, PerRunEstimator
from numerics.kde import KDE, algorithm2_bandwidth, kde
from numerics.validation import check_eta, check_int_at_least, check_positive

__all__ = [
    "Algorithm2Tuning",
    "SECTION6_ALGORITHM2",
    "SECTION6_ALG2_CONSTANTS",
    "Algorithm2Constants",
    "Algorithm2Parameters",
    "algorithm2_parameters",
    "Algorithm2Result",
    "algorithm2",
    "nonnegative",
]


@dataclass(frozen=True)
class Algorithm2Tuning:
    """The tuning constants of alg:density-unknown-pg: c_R (radius), c_1 (KDE phase size), c_h (bandwidth),
    C_sigma (the variance constant of prop:uniform-variance-bound in the mini-batch rule)."""

    c_R: float
    c_1: float
    c_h: float
    C_sigma: float


#: section 6 "Density-unknown rates": (c_R, c_1, c_h, C_sigma) = (0.6, 0.5, 1.0, 1.0), what the paper states
SECTION6_ALGORITHM2 = Algorithm2Tuning(c_R=0.6, c_1=0.5, c_h=1.0, C_sigma=1.0)
#: the same as a tuple (c_R, c_1, c_h, C_sigma), the form the experiments record in their settings
SECTION6_ALG2_CONSTANTS = astuple(SECTION6_ALGORITHM2)


@dataclass(frozen=True)
class Algorithm2Constants:
    """Everything :func:`algorithm2` needs besides eta, the stream and k0 (validated when it runs).

    ``s`` smoothness exponent (kernel order); ``support`` the known [b_min, b_max] (a Density or a
    pair); N_delta = [k_center - delta, k_center + delta]; ``mu0``, ``L0`` the PL and smoothness
    constants of N_delta; ``cb_bar`` = C_b_bar; ``tau`` the pole-to-edge margin; the tuning
    c_R, c_1, c_h, C_sigma (:class:`Algorithm2Tuning`); ``Delta_bar`` (default L0 delta^2/2).
    """

    s: int
    support: Any
    delta: float
    k_center: float
    c_R: float
    c_1: float
    c_h: float
    C_sigma: float
    mu0: float
    L0: float
    cb_bar: float
    tau: float
    Delta_bar: Optional[float] = None

    @classmethod
    def section6(cls, constants: Any, *, support: Any, s: int = 2, k_center: Optional[float] = None,
                 tuning: Algorithm2Tuning = SECTION6_ALGORITHM2) -> "Algorithm2Constants":
        """Section 6's instantiation from ``numerics.local_constants(rho, delta)``: C_b_bar and tau at K*
        (``cb_bar_kstar``, ``tau_kstar``), N_delta centred at ``k_center`` (default ``constants.k_star``)."""
        kc = float(constants.k_star) if k_center is None else k_center
        return cls(s=s, support=support, delta=float(constants.delta), k_center=kc, c_R=tuning.c_R, c_1=tuning.c_1,
                   c_h=tuning.c_h, C_sigma=tuning.C_sigma, mu0=constants.mu0, L0=constants.L0,
                   cb_bar=constants.cb_bar_kstar, tau=constants.tau_kstar)

    def parameters(self, eta: float) -> "Algorithm2Parameters":
        """:func:`algorithm2_parameters` at ``eta`` with these constants."""
        return algorithm2_parameters(eta, s=self.s, c_R=self.c_R, c_1=self.c_1, C_sigma=self.C_sigma, mu0=self.mu0,
                                     L0=self.L0, cb_bar=self.cb_bar, tau=self.tau, delta=self.delta,
                                     Delta_bar=self.Delta_bar, k_center=self.k_center)


def nonnegative(f: Callable[[np.ndarray], Any]) -> Callable[[np.ndarray], np.ndarray]:
    """b -> max(f(b), 0): a density estimate clipped at 0 for the pairing weights (order-s >= 4 kernels dip below 0)."""
    return lambda b: np.maximum(np.asarray(f(b), dtype=float), 0.0)


@dataclass(frozen=True)
class Algorithm2Parameters:
    """The parameter rules of alg:density-unknown-pg (see the module docstring); ``eps_le_KR`` checks
    the implicit constraint eps <= |K| R of prop:uniform-bias-bound at the smallest |K| of N_delta
    (None when N_delta was not given)."""

    eta: float
    s: int
    R: float
    eps: float
    n1: int
    N: int
    n_star: int
    step: float
    c_R: float
    c_1: float
    C_sigma: float
    mu0: float
    L0: float
    cb_bar: float
    tau: float
    delta: float
    Delta_bar: float
    total_samples: int
    eps_le_KR: Optional[bool]


def algorithm2_parameters(
    eta: float, *, s: int, c_R: float, c_1: float, C_sigma: float, mu0: float, L0: float, cb_bar: float, tau: float,
    delta: float, Delta_bar: Optional[float] = None, k_center: Optional[float] = None,
) -> Algorithm2Parameters:
    """R, eps, n1, N, n*, step of alg:density-unknown-pg (no sampling; h depends on the sample)."""
    eta = check_eta(eta)
    s = check_int_at_least("s (smoothness exponent)", s, 2)
    c_R = check_positive("c_R", c_R)
    c_1 = check_positive("c_1", c_1)
    C_sigma = check_positive("C_sigma", C_sigma)
    mu0 = check_positive("mu0", mu0)
    L0 = check_L0(L0)
    cb = check_positive("cb_bar (C_b bar)", cb_bar)
    tau = check_positive("tau", tau)
    delta = check_positive("delta", delta)
    Dbar = L0 * delta * delta / 2.0 if Delta_bar is None else check_positive("Delta_bar", Delta_bar)
    R = min(c_R * eta ** (1.0 / (2 * s)), tau / 2.0)
    eps = eta / (4.0 * cb)
    n1 = int(math.ceil(c_1 * eta ** (-(2 * s + 1) / (2 * s))))
    N = int(math.ceil(2.0 * C_sigma / (mu0 * R * eta)))
    n_star = max(0, int(math.ceil((L0 / mu0) * math.log(4.0 * Dbar / eta))))
    ok = None if k_center is None else bool(eps <= (abs(float(k_center)) - delta) * R)
    return Algorithm2Parameters(eta, s, R, eps, n1, N, n_star, 1.0 / L0, c_R, c_1, C_sigma, mu0, L0, cb, tau, delta, Dbar,
                                n1 + n_star * N, ok)


@dataclass(frozen=True, eq=False)
class Algorithm2Result:
    """alg:density-unknown-pg: ``k_hat`` = K^{(n*)} (the algorithm's output), ``k_tail_average`` (what
    section 6 reports: mean of the last half of the iterates), per-run bandwidths ``h``, the KDEs
    (``kdes``), the iteration-phase run, ``samples_used`` = n1 + n* N per run, all parameters."""

    k_hat: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    params: Algorithm2Parameters
    h: np.ndarray
    kdes: tuple[KDE, ...]
    k_center: float
    interval: tuple[float, float]
    k0: np.ndarray
    kde_meets_rtol: bool


_CONSTANT_NAMES = tuple(f.name for f in fields(Algorithm2Constants))


def _constants(constants: Optional[Algorithm2Constants], keywords: dict) -> Algorithm2Constants:
    if constants is not None:
        if keywords:
            raise TypeError(f"algorithm2: pass either constants or keywords, not both (got {sorted(keywords)})")
        return constants
    unknown = sorted(set(keywords) - set(_CONSTANT_NAMES))
    if unknown:
        raise TypeError(f"algorithm2() got unexpected keyword arguments {unknown}")
    return Algorithm2Constants(**keywords)


def algorithm2(
    eta: float,
    stream: Any,
    constants: Optional[Algorithm2Constants] = None,
    *,
    k0: Any,
    kde_kwargs: Optional[dict] = None,
    max_samples: int = DEFAULT_MAX_SAMPLES,
    record: bool = True,
    block: Optional[int] = None,
    **keywords: Any,
) -> Algorithm2Result:
    r"""Algorithm 2 (alg:density-unknown-pg): density-unknown PG with KDE plug-in pairing.

    Exactly as written: parameters by :func:`algorithm2_parameters`; KDE phase on the first n1
    samples of the stream (an independent batch), h = c_h stdev (log n1/n1)^{1/(2s+1)}
    (numerics.kde.algorithm2_bandwidth), order-s kernel (order s + 1 for odd s: the symmetric
    family has even orders only); iteration phase K^{(n+1)} = Pi_{N_delta}[K^{(n)} - (1/L0) mean
    psi~_{rho_hat, R}(B_{n,i}; K^{(n)}, eps)] on fresh mini-batches, N_delta = [k_center - delta,
    k_center + delta] (``k_center`` = K*: the paper's N_delta is centred at K*).
    Returns K^{(n*)} and the tail average of the last half.

    ``constants``: an :class:`Algorithm2Constants`; the fields may instead be given as keywords
    (``s=..., support=..., c_R=..., ...``, the earlier signature).
    """
    c = _constants(constants, keywords)
    p = c.parameters(eta)
    c_h = check_positive("c_h", c.c_h)
    cap = check_int_at_least("max_samples", max_samples, 1)
    if p.total_samples > cap:
        raise ValueError(f"Algorithm 2 at eta = {eta!r} needs n1 + n* N = {p.n1} + {p.n_star} x {p.N} = "
                         f"{p.total_samples:.3e} samples per run, above max_samples = {cap:.3e}")
    sup = support_pair(c.support)
    interval = nbhd(c.k_center, c.delta)
    m, batched = n_runs(stream)
    k = check_k0(k0, m, interval, stream_density(stream))
    s = c.s
    order = s if s % 2 == 0 else s + 1
    kw = dict(kde_kwargs or {})
    used0 = int(stream.samples_used)
    X = draw_phase(stream, p.n1, m, batched, sup)
    kdes, hs, kernels = [], [], []
    for i in range(m):
        h = algorithm2_bandwidth(X[i], s, c_h)
        est = kde(X[i], h, order, support=sup, **kw)
        kdes.append(est)
        hs.append(h)
        kernels.append(PairedKernel(p.eps, nonnegative(est.pdf), sup[0], sup[1], p.R))
    if p.n_star == 0:
        it = k[:, None].copy() if record else None
        return Algorithm2Result(k.copy(), k.copy(), it, int(stream.samples_used) - used0, p, np.array(hs), tuple(kdes),
                                float(c.k_center), interval, k, all(e.meets_rtol for e in kdes))
    run = projected_pg(stream, PerRunEstimator(kernels), k, p.step, c.delta, c.k_center, p.n_star, p.N, record=record,
                       block=block, support=sup)
    return Algorithm2Result(run.k_final, run.k_tail_average, run.iterates, int(stream.samples_used) - used0, p,
                            np.array(hs), tuple(kdes), float(c.k_center), interval, k, all(e.meets_rtol for e in kdes))
