r"""Density-unknown algorithms: Algorithm 2 (KDE plug-in PG), the parametric MLE plug-in, plug-and-solve.

* :func:`algorithm2` -- alg:density-unknown-pg with the exact parameter rules of
  thm:total-sample-complexity-pl-basin (and section 6):
  R = min(c_R eta^{1/(2s)}, tau/2), eps = eta/(4 C_b_bar), n1 = ceil(c_1 eta^{-(2s+1)/(2s)}),
  h = c_h sd(B_1..B_n1) (log n1/n1)^{1/(2s+1)}, N = ceil(2 C_sigma/(mu0 R eta)),
  n* = ceil((L0/mu0) log(4 Delta_bar/eta)) (Delta_bar = L0 delta^2/2 by default), step 1/L0;
* :func:`mle_plugin` -- cor:parametric-special-case: a Beta family fitted by maximum likelihood on
  the known support replaces the KDE; R = c_R, n1 = ceil(c_1/eta), N = ceil(c_N/(R eta)),
  n* = ceil(c_iter log(1/eta));
* :func:`plug_and_solve` -- prop:plug-and-solve-rate (section 5.5): the root of
  PV int b rho_hat(b)/(1 + bK) db in N_delta closest to a warm start;
* :func:`guarantee_ratios` -- the measurement E[J(K_hat) - J*]/eta of Algorithms 1 and 2 on D2
  with the section-6 constants (for the verify registry).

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
>>> from numerics.plugin import algorithm2_parameters
>>> c = numerics.local_constants(numerics.paper_density("D2"), 0.14)
>>> p = algorithm2_parameters(1e-2, s=2, c_R=0.6, c_1=0.5, C_sigma=1.0, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_kstar,
...                           tau=c.tau_kstar, delta=0.14)
>>> p.n1 == math.ceil(0.5 * 1e-2 ** (-5 / 4)), p.n_star > 0
(True, True)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable, Optional, Sequence

import numpy as np
import scipy.optimize
import scipy.stats

from numerics.algorithms import (
    Algorithm1Result,
    _check_eta,
    _check_k0,
    _check_L0,
    _n_runs,
    _PairedKernel,
    _stream_density,
    _support_pair,
    _validated_block,
    algorithm1,
    nbhd,
    projected_pg,
)
from numerics.channel import Density
from numerics.kde import KDE, algorithm2_bandwidth, kde
from numerics.pole_quadrature import pole_integral
from numerics.validation import check_finite_array, check_int_at_least, check_positive

__all__ = [
    "Algorithm2Parameters",
    "algorithm2_parameters",
    "Algorithm2Result",
    "algorithm2",
    "MLEPluginResult",
    "mle_plugin",
    "PlugAndSolveResult",
    "plug_and_solve",
    "plugin_pv_gradient",
    "plugin_pv_hessian",
    "GuaranteeRow",
    "GuaranteeRatios",
    "guarantee_ratios",
    "SECTION6_ALG2_CONSTANTS",
]

#: (c_R, c_1, c_h, C_sigma) of section 6 "Density-unknown rates" (what the paper states; used by guarantee_ratios)
SECTION6_ALG2_CONSTANTS = (0.6, 0.5, 1.0, 1.0)


class _PerRun:
    """est(B, K) for a batch of runs, each with its own plug-in estimator (loop over runs)."""

    def __init__(self, kernels: Sequence[Callable[[np.ndarray, np.ndarray], np.ndarray]]):
        self.kernels = list(kernels)

    def __call__(self, B: np.ndarray, K: np.ndarray) -> np.ndarray:
        out = np.empty(np.broadcast_shapes(B.shape, K.shape))
        for i, k in enumerate(self.kernels):
            out[i] = k(B[i : i + 1], K[i : i + 1])[0]
        return out


def _nonneg(f: Callable[[np.ndarray], Any]) -> Callable[[np.ndarray], np.ndarray]:
    return lambda b: np.maximum(np.asarray(f(b), dtype=float), 0.0)


# =============================================================================
# Algorithm 2
# =============================================================================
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
    eta = _check_eta(eta)
    s = check_int_at_least("s (smoothness exponent)", s, 2)
    c_R = check_positive("c_R", c_R)
    c_1 = check_positive("c_1", c_1)
    C_sigma = check_positive("C_sigma", C_sigma)
    mu0 = check_positive("mu0", mu0)
    L0 = _check_L0(L0)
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


def _draw_phase(stream: Any, n: int, m: int, batched: bool, support: tuple[float, float]) -> np.ndarray:
    return _validated_block(stream.draw(n), m, 1, n, batched, support)[:, 0, :]


def algorithm2(
    eta: float,
    stream: Any,
    *,
    s: int,
    support: Any,
    delta: float,
    k_center: float,
    k0: Any,
    c_R: float,
    c_1: float,
    c_h: float,
    C_sigma: float,
    mu0: float,
    L0: float,
    cb_bar: float,
    tau: float,
    Delta_bar: Optional[float] = None,
    kde_kwargs: Optional[dict] = None,
    max_samples: int = 10**8,
    record: bool = True,
    block: Optional[int] = None,
) -> Algorithm2Result:
    r"""Algorithm 2 (alg:density-unknown-pg): density-unknown PG with KDE plug-in pairing.

    Exactly as written: parameters by :func:`algorithm2_parameters`; KDE phase on the first n1
    samples of the stream (an independent batch), h = c_h stdev (log n1/n1)^{1/(2s+1)}
    (numerics.kde.algorithm2_bandwidth), order-s kernel (order s + 1 for odd s: the symmetric
    family has even orders only); iteration phase K^{(n+1)} = Pi_{N_delta}[K^{(n)} - (1/L0) mean
    psi~_{rho_hat, R}(B_{n,i}; K^{(n)}, eps)] on fresh mini-batches, N_delta = [k_center - delta,
    k_center + delta] (``k_center`` = K*: the paper's N_delta is centred at K*).
    Returns K^{(n*)} and the tail average of the last half.
    """
    p = algorithm2_parameters(eta, s=s, c_R=c_R, c_1=c_1, C_sigma=C_sigma, mu0=mu0, L0=L0, cb_bar=cb_bar, tau=tau,
                              delta=delta, Delta_bar=Delta_bar, k_center=k_center)
    c_h = check_positive("c_h", c_h)
    cap = check_int_at_least("max_samples", max_samples, 1)
    if p.total_samples > cap:
        raise ValueError(f"Algorithm 2 at eta = {eta!r} needs n1 + n* N = {p.n1} + {p.n_star} x {p.N} = "
                         f"{p.total_samples:.3e} samples per run, above max_samples = {cap:.3e}")
    sup = _support_pair(support)
    interval = nbhd(k_center, delta)
    m, batched = _n_runs(stream)
    k = _check_k0(k0, m, interval, _stream_density(stream))
    order = s if s % 2 == 0 else s + 1
    kw = dict(kde_kwargs or {})
    used0 = int(stream.samples_used)
    X = _draw_phase(stream, p.n1, m, batched, sup)
    kdes, hs, kernels = [], [], []
    for i in range(m):
        h = algorithm2_bandwidth(X[i], s, c_h)
        est = kde(X[i], h, order, support=sup, **kw)
        kdes.append(est)
        hs.append(h)
        kernels.append(_PairedKernel(p.eps, _nonneg(est.pdf), sup[0], sup[1], p.R))
    if p.n_star == 0:
        it = k[:, None].copy() if record else None
        return Algorithm2Result(k.copy(), k.copy(), it, int(stream.samples_used) - used0, p, np.array(hs), tuple(kdes),
                                float(k_center), interval, k, all(e.meets_rtol for e in kdes))
    run = projected_pg(stream, _PerRun(kernels), k, p.step, delta, k_center, p.n_star, p.N, record=record, block=block,
                       support=sup)
    return Algorithm2Result(run.k_final, run.k_tail_average, run.iterates, int(stream.samples_used) - used0, p,
                            np.array(hs), tuple(kdes), float(k_center), interval, k, all(e.meets_rtol for e in kdes))


# =============================================================================
# parametric MLE plug-in (cor:parametric-special-case)
# =============================================================================
@dataclass(frozen=True, eq=False)
class MLEPluginResult:
    """cor:parametric-special-case with a Beta family on the known support: fitted shapes per run
    (``a_hat``, ``b_hat``), the PG run (K^{(n*)} and the tail average), samples n1 + n* N per run."""

    k_hat: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    a_hat: np.ndarray
    b_hat: np.ndarray
    eta: float
    R: float
    eps: float
    n1: int
    N: int
    n_star: int
    step: float
    k_center: float
    interval: tuple[float, float]


def _beta_pdf(a: float, b: float, lo: float, hi: float) -> Callable[[np.ndarray], np.ndarray]:
    dist = scipy.stats.beta(a, b, loc=lo, scale=hi - lo)
    return lambda x: dist.pdf(x)


def mle_plugin(
    eta: float,
    stream: Any,
    *,
    support: Any,
    delta: float,
    k_center: float,
    k0: Any,
    c_R: float,
    c_1: float,
    c_N: float,
    c_iter: float,
    L0: float,
    cb_bar: float,
    tau: float,
    record: bool = True,
    block: Optional[int] = None,
) -> MLEPluginResult:
    r"""Parametric plug-in PG (cor:parametric-special-case) with a Beta family on the known support.

    n1 = ceil(c_1/eta) samples -> (a_hat, b_hat) = scipy.stats.beta.fit(data, floc=b_min,
    fscale=b_max - b_min) per run; then the Algorithm-2 iteration with rho_hat = Beta(a_hat, b_hat)
    on [b_min, b_max] in psi~_{rho_hat, R}: R = c_R (in (0, tau/2]), eps = eta/(4 C_b_bar),
    N = ceil(c_N/(R eta)), n* = ceil(c_iter log(1/eta)), step 1/L0.  The corollary leaves
    c_R, c_1, c_N, c_iter unspecified: they are required inputs.
    """
    eta = _check_eta(eta)
    R = check_positive("c_R (R)", c_R)
    tau = check_positive("tau", tau)
    if R > tau / 2.0:
        raise ValueError(f"R = c_R must lie in (0, tau/2] = (0, {tau / 2.0!r}], got {R!r}")
    n1 = int(math.ceil(check_positive("c_1", c_1) / eta))
    N = int(math.ceil(check_positive("c_N", c_N) / (R * eta)))
    n_star = max(1, int(math.ceil(check_positive("c_iter", c_iter) * math.log(1.0 / eta))))
    L0 = _check_L0(L0)
    eps = eta / (4.0 * check_positive("cb_bar", cb_bar))
    sup = _support_pair(support)
    interval = nbhd(k_center, delta)
    m, batched = _n_runs(stream)
    k = _check_k0(k0, m, interval, _stream_density(stream))
    check_int_at_least("n1", n1, 2)
    used0 = int(stream.samples_used)
    X = _draw_phase(stream, n1, m, batched, sup)
    a_hat, b_hat, kernels = [], [], []
    for i in range(m):
        a, b, _, _ = scipy.stats.beta.fit(X[i], floc=sup[0], fscale=sup[1] - sup[0])
        a_hat.append(a)
        b_hat.append(b)
        kernels.append(_PairedKernel(eps, _beta_pdf(a, b, *sup), sup[0], sup[1], R))
    run = projected_pg(stream, _PerRun(kernels), k, 1.0 / L0, delta, k_center, n_star, N, record=record, block=block,
                       support=sup)
    return MLEPluginResult(run.k_final, run.k_tail_average, run.iterates, int(stream.samples_used) - used0,
                           np.array(a_hat), np.array(b_hat), eta, R, eps, n1, N, n_star, 1.0 / L0, float(k_center), interval)


# =============================================================================
# plug-and-solve (prop:plug-and-solve-rate)
# =============================================================================
def _domain(est: KDE, support: tuple[float, float], domain: str) -> tuple[float, float]:
    if domain == "kde":
        return est.estimate_support
    if domain == "support":
        return support
    raise ValueError(f"domain must be 'kde' or 'support', got {domain!r}")


def plugin_pv_gradient(est: KDE, K: Any, domain: tuple[float, float]) -> np.ndarray:
    """F(K, rho_hat) = PV int_domain b rho_hat(b)/(1 + bK) db (binned KDE, parity-shell quadrature)."""
    k = np.atleast_1d(np.asarray(K, dtype=float))
    a, c = domain
    return pole_integral(lambda b: b * est.pdf(b), k, a, c, (), "pv", 0.0, scale=0.5 * est.h)


def plugin_pv_hessian(est: KDE, K: Any, domain: tuple[float, float]) -> np.ndarray:
    """d F/dK = B_0 + I_0 of eq. (hess_Kstar) with rho -> rho_hat (Hadamard finite part):
    (1/K)[rho_hat b^2/(1+bK)]_{a}^{c} - (1/K) PV int (2 b rho_hat + b^2 rho_hat')/(1 + bK) db."""
    k = np.atleast_1d(np.asarray(K, dtype=float))
    a, c = domain
    bnd = (est.pdf(np.array(c)) * c * c / (1.0 + c * k) - est.pdf(np.array(a)) * a * a / (1.0 + a * k)) / k
    g = lambda b: b * (2.0 * est.pdf(b) + b * est.dpdf(b))  # noqa: E731
    return bnd - pole_integral(g, k, a, c, (), "pv", 0.0, scale=0.5 * est.h) / k


@dataclass(frozen=True, eq=False)
class PlugAndSolveResult:
    """prop:plug-and-solve-rate per run: ``k_hat`` (the plug-in PV root in the search interval closest
    to ``k_warm``), ``found`` (a sign change was bracketed; else k_hat = the grid point of smallest
    |F|), ``residual`` = |F(k_hat)|, ``hessian`` = plug-in finite-part dF/dK at k_hat, ``h``, ``n1``,
    ``n_roots`` found in the interval, the KDEs."""

    k_hat: np.ndarray
    found: np.ndarray
    residual: np.ndarray
    hessian: np.ndarray
    n_roots: np.ndarray
    h: np.ndarray
    n1: int
    s: int
    domain: str
    search_interval: tuple[float, float]
    kdes: tuple[KDE, ...]


def plug_and_solve(
    sample: Any,
    s: int,
    support: Any,
    k_warm: Any,
    *,
    search_interval: tuple[float, float],
    c_h: float = 1.0,
    domain: str = "kde",
    n_scan: int = 33,
    kde_kwargs: Optional[dict] = None,
) -> PlugAndSolveResult:
    r"""Plug-and-solve (section 5.5): root of F(K) = PV int b rho_hat(b)/(1 + bK) db closest to k_warm.

    ``sample``: (n1,) or (n_runs, n1); one KDE per run with h = c_h stdev (log n1/n1)^{1/(2s+1)}
    (Algorithm 2's bandwidth) and the order-s kernel.  ``domain="kde"`` (default) integrates over
    the KDE's own support [min B - h, max B + h] -- the literal plug-in: rho_hat is a density on R
    that vanishes outside it (and its boundary term B_0 vanishes); ``"support"`` restricts to the
    known [b_min, b_max] (and keeps the boundary term).  Roots: F on ``n_scan`` gains of
    ``search_interval`` (N_delta), Brent (scipy.optimize.brentq, xtol 1e-14) on every sign change.
    """
    x = check_finite_array("sample", sample)
    if x.ndim == 1:
        x = x[None, :]
    if x.ndim != 2:
        raise ValueError(f"sample must have shape (n1,) or (n_runs, n1), got {x.shape}")
    sup = _support_pair(support)
    lo_b, hi_b = sup
    if np.any((x < lo_b) | (x > hi_b)):
        raise ValueError(f"sample must lie in the support [{lo_b!r}, {hi_b!r}], got {float(x[(x < lo_b) | (x > hi_b)][0])!r}")
    n1 = check_int_at_least("n1 (sample size)", x.shape[1], 2)
    s = check_int_at_least("s (smoothness exponent)", s, 2)
    c_h = check_positive("c_h", c_h)
    n_scan = check_int_at_least("n_scan", n_scan, 2)
    a, b = nbhd(0.5 * (search_interval[0] + search_interval[1]), 0.5 * (search_interval[1] - search_interval[0]))
    kw = np.broadcast_to(check_finite_array("k_warm", k_warm), (x.shape[0],))
    order = s if s % 2 == 0 else s + 1
    Kg = np.linspace(a, b, n_scan)
    out_k, found, res, hess, nroots, hs, kdes = [], [], [], [], [], [], []
    for i in range(x.shape[0]):
        h = algorithm2_bandwidth(x[i], s, c_h)
        est = kde(x[i], h, order, support=sup, **(kde_kwargs or {}))
        dom = _domain(est, sup, domain)
        F = plugin_pv_gradient(est, Kg, dom)
        roots = [float(Kg[j]) for j in np.flatnonzero(F == 0.0)]
        for j in np.flatnonzero(np.sign(F[:-1]) * np.sign(F[1:]) < 0):
            roots.append(scipy.optimize.brentq(lambda kk: float(plugin_pv_gradient(est, kk, dom)[0]), Kg[j], Kg[j + 1],
                                               xtol=1e-14, rtol=1e-15))
        if roots:
            kh = min(roots, key=lambda r: abs(r - kw[i]))
            ok = True
        else:
            kh = float(Kg[int(np.argmin(np.abs(F)))])
            ok = False
        out_k.append(kh)
        found.append(ok)
        nroots.append(len(roots))
        res.append(abs(float(plugin_pv_gradient(est, kh, dom)[0])))
        hess.append(float(plugin_pv_hessian(est, kh, dom)[0]))
        hs.append(h)
        kdes.append(est)
    return PlugAndSolveResult(np.array(out_k), np.array(found), np.array(res), np.array(hess), np.array(nroots),
                              np.array(hs), n1, s, domain, (a, b), tuple(kdes))


# =============================================================================
# guarantee ratios E[J(K_hat) - J*]/eta (issue requirement)
# =============================================================================
@dataclass(frozen=True)
class GuaranteeRow:
    """One (algorithm, eta) measurement over ``n_seeds`` runs.

    ``ratio_*``: mean over runs of (J(K) - J*)/eta with J from numerics.cost (exact quadrature),
    for K = K^{(n*)} (``final``, the algorithm's output) and the tail average (``tail``, what
    section 6 reports); ``*_ci``: 95% BCa bootstrap interval of the mean (scipy.stats.bootstrap,
    seeded); ``ratio_quad_*``: the same with the paper's (H/2)(K - K*)^2 approximation.
    ``params``: the parameter record; ``samples_per_run``; ``seconds``: wall time of the runs.
    """

    algorithm: str
    eta: float
    n_seeds: int
    seed: int
    ratio_final: float
    ratio_final_ci: tuple[float, float]
    ratio_tail: float
    ratio_tail_ci: tuple[float, float]
    ratio_quad_final: float
    ratio_quad_tail: float
    samples_per_run: int
    sigma_sq: Optional[float]
    sigma_sq_source: Optional[str]
    params: Any
    seconds: float


@dataclass(frozen=True)
class GuaranteeRatios:
    """E[J(K_hat) - J*]/eta for Algorithms 1 and 2 on D2 with the section-6 constants.

    ``alg1_literal``: (eta, N, n*, n* N) with the literal sigma_star^2(N_delta) (eq. sigma2_bound sup)
    -- feasible or not (``alg1_literal_feasible``); ``alg1`` rows use sigma^2 = sup over a grid of
    N_delta of Var[psi~] at the run's eps (estimator_moments; labelled in each row); ``alg2`` rows use
    (c_R, c_1, c_h, C_sigma) of section 6.  ``constants``: numerics.local_constants(D2, delta) used.
    k0 = K* + 0.05 (the paper's warm start of section 6).
    """

    density: str
    delta: float
    k_star: float
    j_star: float
    hessian_kstar: float
    k0: float
    constants: Any
    alg1_literal: tuple[tuple[float, int, int, int], ...]
    alg1_literal_feasible: bool
    alg1: tuple[GuaranteeRow, ...]
    alg2: tuple[GuaranteeRow, ...]
    alg2_constants: tuple[float, float, float, float]


def _ci(x: np.ndarray, seed: int) -> tuple[float, float]:
    r = scipy.stats.bootstrap((x,), np.mean, confidence_level=0.95, n_resamples=4000, method="BCa",
                              random_state=np.random.default_rng(seed))
    return float(r.confidence_interval.low), float(r.confidence_interval.high)


def _row(name: str, rho: Density, eta: float, kf: np.ndarray, kt: np.ndarray, ks: float, js: float, H: float, n_seeds: int,
         seed: int, samples: int, sig: Optional[float], src: Optional[str], params: Any, secs: float) -> GuaranteeRow:
    from numerics.objective import cost

    gf = (np.asarray(cost(rho, kf)) - js) / eta
    gt = (np.asarray(cost(rho, kt)) - js) / eta
    qf = 0.5 * H * (kf - ks) ** 2 / eta
    qt = 0.5 * H * (kt - ks) ** 2 / eta
    return GuaranteeRow(name, eta, n_seeds, seed, float(gf.mean()), _ci(gf, seed), float(gt.mean()), _ci(gt, seed + 1),
                        float(qf.mean()), float(qt.mean()), samples, sig, src, params, secs)


def guarantee_ratios(
    etas: Sequence[float] = (5e-2, 1e-2, 2e-3, 5e-4),
    *,
    n_seeds_alg1: int = 400,
    n_seeds_alg2: int = 200,
    seed: int = 2026,
    delta: float = 0.14,
    density: str = "D2",
    alg2_constants: tuple[float, float, float, float] = SECTION6_ALG2_CONSTANTS,
    s: int = 2,
    warm_offset: float = 0.05,
    max_samples: int = 10**8,
) -> GuaranteeRatios:
    """Measure E[J(K_hat) - J*]/eta for Algorithms 1 and 2 (issue requirement; see GuaranteeRatios).

    Constants mu0, L0, tau and C_b_bar come from numerics.local_constants(D2, 0.14) -- computed, not
    the printed values.  Algorithm 1 uses C_b_bar = sup over N_delta (``cb_bar_sup``, as section 5.2
    defines it); Algorithm 2 uses the section-6 values: C_b_bar = pi rho(b_sing(K*))/|K*|
    (``cb_bar_kstar``) and tau = the pole-to-edge margin at K* (``tau_kstar``), the quantities section 6 prints.  Seeds: run family r of eta index i uses SeedSequence([seed, i, r]).
    """
    from numerics.basin import local_constants
    from numerics.channel import paper_density
    from numerics.estimators import estimator_moments
    from numerics.optimum import k_star
    from numerics.streams import DirectStream
    from numerics.algorithms import algorithm1_parameters

    rho = paper_density(density)
    c = local_constants(rho, delta)
    kst = k_star(rho)
    ks, js, H = kst.k_star, kst.j_star, kst.hessian
    k0 = ks + warm_offset
    literal = []
    feasible = True
    for eta in etas:
        p = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=c.sigma_star_sq, delta=delta)
        literal.append((float(eta), p.N, p.n_star, p.total_samples))
        feasible = feasible and p.total_samples <= max_samples
    Kgrid = np.linspace(ks - delta, ks + delta, 57)
    rows1, rows2 = [], []
    for i, eta in enumerate(etas):
        eps1 = eta / (3.0 * c.cb_bar_sup)
        var = np.asarray(estimator_moments("paired", rho, Kgrid, eps1).variance)
        sig = float(np.max(var))
        src = f"sup over a 57-point grid of N_delta of Var[psi~] at eps = eta/(3 C_b) (estimator_moments), at K = {Kgrid[int(np.argmax(var))]:.4f}"
        t0 = time.perf_counter()
        st = DirectStream(rho, np.random.SeedSequence([seed, i, 1]), n_seeds=n_seeds_alg1)
        r1: Algorithm1Result = algorithm1(rho, eta, st, delta=delta, k0=k0, constants=c, sigma_sq=sig, sigma_sq_source=src,
                                          max_samples=max_samples, record=False)
        rows1.append(_row("algorithm1", rho, eta, r1.k_hat, r1.k_tail_average, ks, js, H, n_seeds_alg1, seed + 10 * i,
                          r1.samples_used, sig, src, r1.params, time.perf_counter() - t0))
        cR, c1, ch, Cs = alg2_constants
        t0 = time.perf_counter()
        st = DirectStream(rho, np.random.SeedSequence([seed, i, 2]), n_seeds=n_seeds_alg2)
        r2 = algorithm2(eta, st, s=s, support=rho.support, delta=delta, k_center=ks, k0=k0, c_R=cR, c_1=c1, c_h=ch,
                        C_sigma=Cs, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_kstar, tau=c.tau_kstar, max_samples=max_samples,
                        record=False)
        rows2.append(_row("algorithm2", rho, eta, r2.k_hat, r2.k_tail_average, ks, js, H, n_seeds_alg2, seed + 10 * i + 5,
                          r2.samples_used, None, None, r2.params, time.perf_counter() - t0))
    return GuaranteeRatios(density, delta, ks, js, H, k0, c, tuple(literal), feasible, tuple(rows1), tuple(rows2),
                           tuple(alg2_constants))
