r"""The alternative regularizations of section 5.6 "Why this regularization" (and section 1.2).

* Risk-sensitive family (section 1.2): beta^theta(K) = theta^{-1} log E|1+BK|^theta, with gradient
  E[|1+BK|^theta B/(1+BK)] / E[|1+BK|^theta] (as section 1.2 states) and the single-sample *ratio*
  estimator  sum_i |v_i|^theta B_i/v_i / sum_i |v_i|^theta  over a mini-batch.  As theta -> 0,
  beta^theta -> J.
* Moreau envelope: J^M_eps(K) = inf_{K'} { J(K') + (K - K')^2/(2 eps) }, gradient (K - prox(K))/eps,
  prox(K) the minimizer (found by safeguarded Newton on J'(K') + (K' - K)/eps = 0 with the
  finite-part Hessian; local, near K*, where J is convex).  Its stochastic gradient needs the prox
  of the *population* J: the estimator here runs an inner projected SGD on the prox subproblem
  with the paired estimator psi~ (the best first-order oracle available), so each outer gradient
  costs ``n_inner`` samples.

Example
-------
>>> import numerics
>>> from numerics.baselines.regularizations import risk_sensitive_cost
>>> d1 = numerics.paper_density("D1")
>>> abs(risk_sensitive_cost(d1, -1.0, 1e-6) - numerics.cost(d1, -1.0)) < 1e-5
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np

from numerics.channel import Density
from numerics.channel.density import check_density
from numerics.estimators import paired_psi
from numerics.objective import cost, grad, hessian
from numerics.pole_quadrature import pole_integral
from numerics.validation import check_eps, check_int_at_least, check_positive, flat_gains, reshape_gains

__all__ = [
    "risk_sensitive_cost",
    "risk_sensitive_grad",
    "risk_sensitive_ratio_estimator",
    "risk_sensitive_numerator_second_moment",
    "moreau_prox",
    "moreau_envelope",
    "moreau_grad",
    "moreau_stochastic_grad",
    "MoreauResult",
]

ArrayLike = Union[float, np.ndarray]


def _moment(rho: Density, f, k: np.ndarray, kernel: str, p: float) -> np.ndarray:
    return pole_integral(f, k, rho.lo, rho.hi, rho.kinks, kernel, p, rho.endpoint_singular, rho.scale)  # type: ignore[arg-type]


def risk_sensitive_cost(rho: Density, K: ArrayLike, theta: float) -> ArrayLike:
    """beta^theta(K) = theta^{-1} log ∫ rho |1+bK|^theta db (section 1.2), theta > 0."""
    rho = check_density(rho)
    th = check_positive("theta", theta)
    k, shape, scalar = flat_gains(K)
    m = _moment(rho, rho.pdf_inside, k, "abspow", th)
    return reshape_gains(np.log(m) / th, shape, scalar)


def risk_sensitive_grad(rho: Density, K: ArrayLike, theta: float) -> ArrayLike:
    """d beta^theta/dK = E[|v|^theta b/v] / E[|v|^theta] (section 1.2); the numerator's integrand
    sgn(v)|v|^(theta-1) b rho is integrable for every theta > 0 (a Lebesgue integral)."""
    rho = check_density(rho)
    th = check_positive("theta", theta)
    k, shape, scalar = flat_gains(K)
    num = _moment(rho, lambda b: b * rho.pdf_inside(b), k, "sgnpow", th - 1.0)
    den = _moment(rho, rho.pdf_inside, k, "abspow", th)
    return reshape_gains(num / den, shape, scalar)


def risk_sensitive_numerator_second_moment(rho: Density, K: ArrayLike, theta: float) -> ArrayLike:
    """E[(|v|^theta B/v)^2] = ∫ rho b^2 |v|^(2 theta - 2) db: finite iff theta > 1/2 when the pole is inside.

    For theta <= 1/2 with the pole inside the support this raises ValueError (the integral diverges:
    the single-sample numerator of the ratio estimator has infinite variance).
    """
    rho = check_density(rho)
    th = check_positive("theta", theta)
    k, shape, scalar = flat_gains(K)
    bs = -1.0 / k
    inside = (bs > rho.lo) & (bs < rho.hi)
    if th <= 0.5 and np.any(inside):
        raise ValueError(
            f"E[(|v|^theta B/v)^2] diverges for theta = {th} <= 1/2 with the pole inside the support "
            "(integrand ~ |b - b_sing|^(2 theta - 2)); valid range: theta > 1/2 or poles outside"
        )
    val = _moment(rho, lambda b: b * b * rho.pdf_inside(b), k, "abspow", 2.0 * th - 2.0)
    return reshape_gains(val, shape, scalar)


def risk_sensitive_ratio_estimator(B: np.ndarray, K: ArrayLike, theta: float) -> np.ndarray:
    """The mini-batch ratio estimator sum |v|^theta B/v / sum |v|^theta along the last axis (biased, consistent)."""
    th = check_positive("theta", theta)
    B = np.asarray(B, dtype=float)
    k = np.asarray(K, dtype=float)
    v = 1.0 + B * k
    w = np.abs(v) ** th
    return np.sum(w * B / v, axis=-1) / np.sum(w, axis=-1)


@dataclass(frozen=True)
class MoreauResult:
    """prox(K), J^M_eps(K) and its gradient (K - prox)/eps."""

    prox: np.ndarray
    envelope: np.ndarray
    gradient: np.ndarray
    newton_steps: int


def moreau_prox(rho: Density, K: ArrayLike, eps: float, *, max_iter: int = 60) -> MoreauResult:
    """prox_{eps J}(K) = argmin_{K'} J(K') + (K - K')^2/(2 eps), by Newton from K' = K.

    Newton on phi(K') = J'(K') + (K' - K)/eps with phi' = J''(K') + 1/eps (finite-part Hessian);
    steps are halved when they would increase |phi|.  Valid where J + (.)^2/(2 eps) is locally
    convex around K (e.g. on N_delta, where J'' >= mu0 > 0).
    """
    rho = check_density(rho)
    e = check_eps(eps, allow_zero=False)
    k, shape, scalar = flat_gains(K)
    x = k.copy()
    steps = 0
    for steps in range(1, max_iter + 1):
        phi = np.asarray(grad(rho, x)) + (x - k) / e
        dphi = np.asarray(hessian(rho, x)) + 1.0 / e
        step = phi / dphi
        new = x - step
        phin = np.asarray(grad(rho, new)) + (new - k) / e
        for _ in range(30):
            worse = np.abs(phin) > np.abs(phi)
            if not np.any(worse):
                break
            step = np.where(worse, 0.5 * step, step)
            new = x - step
            phin = np.asarray(grad(rho, new)) + (new - k) / e
        x = new
        if np.all(np.abs(phin) <= 1e-14 * (1.0 + np.abs(x) / e)):
            break
    env = np.asarray(cost(rho, x)) + (k - x) ** 2 / (2.0 * e)
    g = (k - x) / e
    return MoreauResult(x.reshape(shape) if not scalar else x, env.reshape(shape) if not scalar else env, g.reshape(shape) if not scalar else g, steps)


def moreau_envelope(rho: Density, K: ArrayLike, eps: float) -> ArrayLike:
    """J^M_eps(K) (section 5.6 "Why this regularization", (ii))."""
    r = moreau_prox(rho, K, eps)
    return float(r.envelope[0]) if np.ndim(K) == 0 else r.envelope


def moreau_grad(rho: Density, K: ArrayLike, eps: float) -> ArrayLike:
    """d J^M_eps/dK = (K - prox_{eps J}(K))/eps."""
    r = moreau_prox(rho, K, eps)
    return float(r.gradient[0]) if np.ndim(K) == 0 else r.gradient


def moreau_stochastic_grad(
    rho: Density,
    K: float,
    eps: float,
    B: np.ndarray,
    *,
    inner_eps: float = 1e-8,
    step_scale: float = 1.0,
) -> np.ndarray:
    """A stochastic gradient of J^M_eps at K from samples B of shape (n_seeds, n_inner).

    Inner loop: K'_{j+1} = K'_j - a_j [psi~(B_j; K'_j, inner_eps) + (K'_j - K)/eps], a_j = step_scale
    * eps/(j + 1) (strongly convex subproblem with modulus >= 1/eps), from K'_0 = K; the estimate is
    (K - K'_n)/eps.  Each row is one independent estimate using n_inner samples.
    """
    rho = check_density(rho)
    e = check_eps(eps, allow_zero=False)
    B = np.asarray(B, dtype=float)
    if B.ndim != 2:
        raise ValueError(f"B must have shape (n_seeds, n_inner), got {B.shape}")
    check_int_at_least("n_inner", B.shape[1], 1)
    x = np.full((B.shape[0], 1), float(K))
    for j in range(B.shape[1]):
        g = paired_psi(B[:, j : j + 1], x, inner_eps, rho) + (x - K) / e
        x = x - step_scale * e / (j + 1.0) * g
    return ((K - x) / e)[:, 0]
