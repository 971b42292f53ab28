r"""The principal-value first-order point K* (lem:strict-cusp-optimum) and Newton on the PV equation.

K* solves  PV ∫ b rho(b)/(1 + bK) db = 0  (eq. pv_foc) with its pole b_sing(K*) = -1/K* inside
(b_min, b_max), i.e. K* in (-1/b_min, -1/b_max).  :func:`k_star` scans the gradient on a grid of
interior poles, brackets every sign change, solves each with Brent's method (scipy.optimize.brentq)
and polishes with Newton steps using the closed-form finite-part Hessian (eq. hess_Kstar).  Among
the roots with positive Hessian (local minima) it returns the one of smallest J.

:func:`newton_pv` is Newton's method on the PV equation, K <- K - J'(K)/J''(K) with the
closed-form Hessian (section 5.6, SM5), returning every iterate and residual; the gradient and
Hessian can be swapped for other quadratures (the SM5 ablation).

Example
-------
>>> import numerics
>>> ks = numerics.k_star(numerics.paper_density("D2"))
>>> rho = numerics.paper_density("D2")
>>> bool(rho.lo < ks.b_sing < rho.hi), ks.hessian > 0      # the pole sits inside (lem:strict-cusp-optimum)
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

from numerics.channel.density import Density, check_density
from numerics.objective import cost, grad, hessian
from numerics.validation import check_finite_array, check_int_at_least, check_positive

__all__ = ["k_star", "newton_pv", "KStarResult", "NewtonResult", "stationary_interval"]

#: number of interior poles scanned for sign changes of the PV gradient
SCAN_POINTS = 257


@dataclass(frozen=True)
class NewtonResult:
    """Iterates K_0, K_1, ... and residuals |dJ/dK(K_n)| of Newton on the PV equation."""

    iterates: tuple[float, ...]
    residuals: tuple[float, ...]
    converged: bool
    message: str = ""

    @property
    def k(self) -> float:
        return self.iterates[-1]


@dataclass(frozen=True)
class KStarResult:
    """The PV first-order point with its pole inside the support.

    k_star, b_sing = -1/k_star, j_star = J(K*), hessian = finite-part d²J/dK²(K*) (eq. hess_Kstar),
    roots: every PV root with pole inside found by the scan (sorted), newton: the Newton polish
    from the Brent root, residual: |dJ/dK(K*)|.
    """

    k_star: float
    b_sing: float
    j_star: float
    hessian: float
    roots: tuple[float, ...]
    residual: float
    newton: NewtonResult


def stationary_interval(rho: Density) -> tuple[float, float]:
    """Gains whose pole is strictly inside the support: (-1/b_min, -1/b_max)."""
    return (-1.0 / rho.lo, -1.0 / rho.hi)


def _damped_step(k: float, step: float, lo_k: float, hi_k: float) -> float:
    """k - step, the step halved (at most 60 times) until the new pole is inside the support."""
    k_new = k - step
    for _ in range(60):
        if lo_k < k_new < hi_k:
            break
        step *= 0.5
        k_new = k - step
    return k_new


def newton_pv(
    rho: Density,
    k0: float,
    *,
    tol: float = 1e-15,
    max_iter: int = 50,
    grad_fn: Optional[Callable[[float], float]] = None,
    hess_fn: Optional[Callable[[float], float]] = None,
    keep_inside: bool = True,
) -> NewtonResult:
    """Newton's method K_{n+1} = K_n - dJ/dK(K_n) / d²J/dK²(K_n) on the PV equation (eq. pv_foc).

    By default the gradient is the parity-shell PV (:func:`numerics.grad`) and the Hessian the
    closed-form finite part (:func:`numerics.hessian`).  With ``keep_inside`` a step that would
    take the pole out of the support is halved until it does not (the paper's Newton has no such
    guard; pass ``keep_inside=False`` to see the raw iteration).  Stops when the residual is
    below ``tol`` (absolute), or after ``max_iter`` steps.
    """
    rho = check_density(rho)
    k = float(check_finite_array("k0", k0))
    check_positive("tol", tol)
    check_int_at_least("max_iter", max_iter, 1)
    g = grad_fn or (lambda x: float(grad(rho, x)))
    H = hess_fn or (lambda x: float(hessian(rho, x)))
    lo_k, hi_k = stationary_interval(rho)
    its, res = [k], []
    msg = "max_iter reached"
    converged = False
    for _ in range(max_iter):
        gk = g(k)
        res.append(abs(gk))
        if not np.isfinite(gk):
            msg = "gradient not finite"
            break
        if abs(gk) <= tol:
            converged, msg = True, "residual below tol"
            break
        hk = H(k)
        if not np.isfinite(hk) or hk == 0.0:
            msg = "Hessian zero or not finite"
            break
        step = gk / hk
        if abs(step) <= 4.0 * np.spacing(abs(k)):
            # the residual is at its rounding floor (about 1e-15 for the parity shell): stop here
            converged, msg = True, "step at rounding level"
            break
        k_new = _damped_step(k, step, lo_k, hi_k) if keep_inside else k - step
        if k_new == k:
            converged = abs(gk) <= 1e3 * tol
            msg = "step below rounding"
            break
        k = k_new
        its.append(k)
    else:
        res.append(abs(g(k)))
    if len(res) < len(its):
        res.append(abs(g(its[-1])))
    return NewtonResult(tuple(its), tuple(res), converged, msg)


#: floats on each side of the polished root used to locate the root below the residual's noise
ROOT_NEIGHBOURS = 8


def _nearest_float_root(rho: Density, k: float) -> float:
    """The float nearest the root, from the gradient at k and its 2*ROOT_NEIGHBOURS float neighbours.

    Near the root dJ/dK(K_i) = H (K_i - K*) + noise, the noise being a few ulp of the O(1) partial
    integrals; the residual's minimum is then a coin toss between adjacent floats.  The least-squares
    root of the line through the 17 values averages the noise out.
    """
    steps = np.arange(-ROOT_NEIGHBOURS, ROOT_NEIGHBOURS + 1, dtype=float)
    Ks = k + steps * np.spacing(abs(k))
    G = np.asarray(grad(rho, Ks))
    slope, intercept = np.polyfit(Ks - k, G, 1)
    if not (np.isfinite(slope) and slope > 0):
        return k
    shift = -intercept / slope
    if abs(shift) > ROOT_NEIGHBOURS * np.spacing(abs(k)):
        return k
    return float(k + shift)


def _pv_roots(rho: Density) -> list[float]:
    """Every PV root with its pole inside: the gradient on SCAN_POINTS interior poles, each sign
    change solved by Brent's method (exact zeros of the scan kept as they are)."""
    L = rho.hi - rho.lo
    poles = np.linspace(rho.lo + 1e-7 * L, rho.hi - 1e-7 * L, SCAN_POINTS)
    poles = poles[~np.isin(poles, rho.kinks)]
    Ks = -1.0 / poles
    G = np.asarray(grad(rho, Ks))
    sgn = np.sign(G)
    idx = np.flatnonzero(sgn[:-1] * sgn[1:] < 0)
    exact = np.flatnonzero(G == 0.0)
    roots: list[float] = [float(Ks[i]) for i in exact]
    for i in idx:
        a, b = sorted((float(Ks[i]), float(Ks[i + 1])))
        r = scipy.optimize.brentq(lambda x: float(grad(rho, x)), a, b, xtol=1e-300, rtol=8.9e-16, maxiter=200)
        roots.append(float(r))
    return roots


def _polish(rho: Density, roots: list[float]) -> tuple[list[float], list[NewtonResult]]:
    """Each root after 4 Newton steps (kept only where they lower the residual), then located
    below the residual's noise by :func:`_nearest_float_root`; with the Newton runs."""
    polished = []
    newtons = []
    for r in roots:
        nr = newton_pv(rho, r, tol=1e-16, max_iter=4)
        # keep the Newton iterate only when it lowers the residual
        best = min(zip(nr.residuals, nr.iterates))[1]
        polished.append(_nearest_float_root(rho, best))
        newtons.append(nr)
    return polished, newtons


def k_star(rho: Density) -> KStarResult:
    """K*: the PV first-order point with b_sing(K*) inside (b_min, b_max) (lem:strict-cusp-optimum).

    Raises ValueError if the PV gradient has no sign change with the pole inside (which
    lem:strict-cusp-optimum rules out for positive densities).
    """
    rho = check_density(rho)
    roots = _pv_roots(rho)
    if not roots:
        raise ValueError(
            f"the PV gradient of {rho.name} has no sign change for poles inside ({rho.lo}, {rho.hi}): "
            "no principal-value first-order point K* (lem:strict-cusp-optimum)"
        )
    polished, newtons = _polish(rho, roots)
    H = np.asarray(hessian(rho, np.array(polished)))
    J = np.asarray(cost(rho, np.array(polished)))
    minima = [i for i in range(len(polished)) if H[i] > 0]
    pick = min(minima or range(len(polished)), key=lambda i: J[i])
    ks = polished[pick]
    return KStarResult(
        k_star=ks,
        b_sing=-1.0 / ks,
        j_star=float(J[pick]),
        hessian=float(H[pick]),
        roots=tuple(sorted(polished)),
        residual=abs(float(grad(rho, ks))),
        newton=newtons[pick],
    )
