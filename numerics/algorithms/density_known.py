r"""Density-known learning: Algorithm 1 (alg:density-known-pg), the naive-psi PG, Newton on the PV equation.

* :func:`algorithm1` -- alg:density-known-pg with every parameter set by the formulas of
  thm:sample-complexity-density-known (:func:`algorithm1_parameters`), run by
  :func:`numerics.algorithms.step_rules.projected_pg` with the oracle pairing estimator psi~;
* :func:`naive_pg` -- the same projected PG with the naive psi (the section-6 comparison);
* :func:`newton_density_known` -- Newton on the PV equation (section 5.6 "Rate parity vs. Newton"),
  zero samples.

Example
-------
>>> p = algorithm1_parameters(0.01, mu0=5.0, L0=30.0, cb_bar=5.0, sigma_sq=1.5, delta=0.14)
>>> p.N, p.n_star        # ceil(3 * 1.5 / (2 * 5 * 0.01)), ceil(6 log(3 * 30 * 0.14^2 / 0.02))
(45, 27)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from numerics.algorithms.checks import DEFAULT_MAX_SAMPLES, check_k0, check_L0, n_runs, nbhd
from numerics.algorithms.step_rules import ProjectedPGResult, projected_pg
from numerics.channel import Density
from numerics.estimators.naive import naive_estimator
from numerics.estimators.pairing import paired_estimator
from numerics.optimum import NewtonResult, newton_pv
from numerics.streams import GainStream
from numerics.validation import check_eta, check_gain, check_int_at_least, check_positive

__all__ = [
    "Algorithm1Parameters",
    "algorithm1_parameters",
    "Algorithm1Result",
    "algorithm1",
    "naive_pg",
    "newton_density_known",
]


# =============================================================================
# Algorithm 1 (alg:density-known-pg)
# =============================================================================
@dataclass(frozen=True)
class Algorithm1Parameters:
    """The parameter rules of alg:density-known-pg / thm:sample-complexity-density-known.

    eps = eta/(3 C_b_bar);  N = ceil(3 sigma^2/(2 mu0 eta));  n* = max(0, ceil((L0/mu0) log(3 L0 delta^2/(2 eta))))
    (n* = 0 when 3 L0 delta^2/2 <= eta: the initial gap bound already meets eta/3);  step = 1/L0;
    ``delta_bar`` = L0 delta^2/2 (the computable bound on Delta_init the algorithm uses);
    ``total_samples`` = n* N (per run).  ``sigma_sq_source`` says which sigma^2 was used.
    """

    eta: float
    eps: float
    N: int
    n_star: int
    step: float
    mu0: float
    L0: float
    cb_bar: float
    sigma_sq: float
    sigma_sq_source: str
    delta: float
    delta_bar: float
    total_samples: int


def algorithm1_parameters(
    eta: float, *, mu0: float, L0: float, cb_bar: float, sigma_sq: float, delta: float, sigma_sq_source: str = "given",
) -> Algorithm1Parameters:
    """eps, N, n*, step of alg:density-known-pg from the constants (no sampling).

    >>> p = algorithm1_parameters(0.01, mu0=5.0, L0=30.0, cb_bar=5.0, sigma_sq=1.5, delta=0.14)
    >>> p.N, round(p.eps, 6)      # ceil(3 * 1.5 / (2 * 5 * 0.01)), 0.01 / (3 * 5)
    (45, 0.000667)
    """
    eta = check_eta(eta)
    mu0 = check_positive("mu0", mu0)
    L0 = check_L0(L0)
    cb = check_positive("cb_bar (C_b bar)", cb_bar)
    sig = check_positive("sigma_sq", sigma_sq)
    delta = check_positive("delta", delta)
    eps = eta / (3.0 * cb)
    N = int(math.ceil(3.0 * sig / (2.0 * mu0 * eta)))
    arg = 3.0 * L0 * delta * delta / (2.0 * eta)
    n_star = max(0, int(math.ceil((L0 / mu0) * math.log(arg))))
    return Algorithm1Parameters(eta, eps, N, n_star, 1.0 / L0, mu0, L0, cb, sig, sigma_sq_source, delta,
                                L0 * delta * delta / 2.0, N * n_star)


@dataclass(frozen=True, eq=False)
class Algorithm1Result:
    """alg:density-known-pg: ``k_hat`` = K^{(n*)} (shape ``(n_seeds,)``), the run, and its parameters.

    ``k_tail_average`` (mean of the last half of the iterates) is reported beside the paper's output.
    ``iterates[:, n]`` = K^{(n)}; ``samples_used`` = n* N per run; ``k_center`` = K* (the centre of N_delta).
    """

    k_hat: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    params: Algorithm1Parameters
    k_center: float
    interval: tuple[float, float]
    k0: np.ndarray


def algorithm1(
    rho: Density,
    eta: float,
    stream: GainStream,
    *,
    delta: float,
    k0: Any,
    constants: Any = None,
    sigma_sq: Optional[float] = None,
    sigma_sq_source: Optional[str] = None,
    max_samples: int = DEFAULT_MAX_SAMPLES,
    record: bool = True,
    block: Optional[int] = None,
) -> Algorithm1Result:
    r"""Algorithm 1 (alg:density-known-pg): density-known projected PG with oracle pairing.

    eps = eta/(3 C_b_bar) with C_b_bar = ``constants.cb_bar_sup`` = sup_{N_delta} pi rho(b_sing(K))/|K|
    (section 5.2); N = ceil(3 sigma_star^2(N_delta)/(2 mu0 eta)) with sigma_star^2 =
    ``constants.sigma_star_sq`` (the sup over N_delta of eq. sigma2_bound) unless ``sigma_sq`` is
    given (recorded in ``params.sigma_sq_source``); n* = ceil((L0/mu0) log(3 L0 delta^2/(2 eta)));
    K^{(n+1)} = Pi_{N_delta}[K^{(n)} - (1/L0) mean psi~(B_{n,i}; K^{(n)}, eps)], N_delta = [K* - delta, K* + delta],
    returns K_hat = K^{(n*)}.  ``constants`` defaults to ``numerics.local_constants(rho, delta)``.
    Raises ValueError when L0 = inf (D4) and when n* N exceeds ``max_samples`` (with the numbers:
    the literal sigma_star^2 makes N astronomically large -- nothing is capped silently).
    """
    from numerics.basin import local_constants

    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    eta = check_eta(eta)
    delta = check_positive("delta", delta)
    c = local_constants(rho, delta) if constants is None else constants
    if abs(float(c.delta) - delta) > 1e-12 * delta:
        raise ValueError(f"constants were computed for delta = {c.delta!r}, but delta = {delta!r}")
    if sigma_sq is None:
        sig, src = float(c.sigma_star_sq), "sigma_star_sq (sup over N_delta of eq. sigma2_bound)"
    else:
        sig, src = check_positive("sigma_sq", sigma_sq), sigma_sq_source or "user-supplied sigma_sq"
    p = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=sig, delta=delta, sigma_sq_source=src)
    cap = check_int_at_least("max_samples", max_samples, 1)
    if p.total_samples > cap:
        raise ValueError(
            f"Algorithm 1 at eta = {eta!r} needs n* N = {p.n_star} x {p.N} = {p.total_samples:.3e} samples per run "
            f"(sigma^2 = {sig:.6g} from {src}), above max_samples = {cap:.3e}; raise max_samples to run it"
        )
    interval = nbhd(c.k_star, delta)
    m, batched = n_runs(stream)
    k = check_k0(k0, m, interval, rho)
    if p.n_star == 0:
        return Algorithm1Result(k.copy(), k.copy(), k[:, None].copy() if record else None, 0, p, float(c.k_star), interval, k)
    est = paired_estimator(rho, p.eps)
    run = projected_pg(stream, est, k, p.step, delta, c.k_star, p.n_star, p.N, record=record, block=block, support=rho)
    return Algorithm1Result(run.k_final, run.k_tail_average, run.iterates, run.samples_used, p, float(c.k_star), interval, k)


# =============================================================================
# naive-estimator PG (section 6 comparison)
# =============================================================================
def naive_pg(
    stream: GainStream,
    eps: float,
    k0: Any,
    step: float,
    delta: float,
    k_center: float,
    n_iter: int,
    batch: int,
    *,
    record: bool = True,
    block: Optional[int] = None,
    support: Any = None,
) -> ProjectedPGResult:
    """The projected PG of :func:`projected_pg` with the naive estimator psi(B; K, eps) (section 4.1).

    The section-6 comparison (fig:plugin "Naive psi"): Var[psi] = Theta(1/eps)
    (thm:variance-scaling-naive-estimator) swamps the step budget.
    """
    return projected_pg(stream, naive_estimator(eps), k0, step, delta, k_center, n_iter, batch,
                        record=record, block=block, support=support)


# =============================================================================
# Newton on the density-known PV equation (section 5.6)
# =============================================================================
def newton_density_known(rho: Density, k_warm: float, *, tol: float = 1e-13, max_iter: int = 50) -> NewtonResult:
    """Newton on PV int b rho(b)/(1 + bK) db = 0 with the closed-form finite-part Hessian (section 5.6
    "Rate parity vs. Newton"): quadratic convergence, O(log log(1/eta)) iterations, zero samples.

    A thin wrapper of :func:`numerics.newton_pv` (the step is halved if it would take the pole out of
    the support).  Default ``tol`` = 1e-13: the PV gradient's own rounding floor is ~1.5e-15 on D2, so
    newton_pv's default 1e-15 is never met and it runs to max_iter.

    >>> import numerics
    >>> d2 = numerics.paper_density("D2"); ks = numerics.k_star(d2).k_star
    >>> abs(newton_density_known(d2, ks + 0.05).k - ks) < 1e-12
    True
    """
    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    return newton_pv(rho, float(check_gain(k_warm, "k_warm")), tol=tol, max_iter=max_iter)
