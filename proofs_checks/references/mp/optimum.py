"""The optimum K* (root of the PV gradient, eq. pv_foc) and K_eps* (root of dJ_eps/dK) in mpmath.

* :func:`k_star`: a 24-point scan of b_sing over the support for sign changes of the PV
  gradient, then Anderson-Bjorck (``mpmath.findroot(solver="anderson")``) on each bracket;
  with several roots, the one of least J.  Also J* = J(K*), H* = B_0 + I_0 at K*.
* :func:`k_eps_star`: from K*, one chord step with H(K*) (K_eps* - K* = O(eps)), then the
  secant method on dJ_eps/dK; J_eps* = J_eps(K_eps*).

>>> from proofs_checks.references.mp.densities import mp_density
>>> d1 = mp_density("D1")
>>> ks = k_star(d1, dps=20)
>>> bool(-1 / d1.lo < ks.k_star < -1 / d1.hi)       # its pole -1/K* lies inside the support
True
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

import mpmath
from mpmath import mpf

from proofs_checks.references.mp.cost import cost_at, cost_eps_at
from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.gradient import grad_at, grad_eps_at
from proofs_checks.references.mp.hessian import hessian_at
from proofs_checks.references.mp.precision import DEFAULT_DPS, GUARD_DPS, Exact, exact_key, round_to
from proofs_checks.references.mp.quadrature import eps_guard, eps_value, require_positive_eps, working_dps

__all__ = ["MpKStar", "MpKEpsStar", "k_star", "k_eps_star"]


@dataclass(frozen=True)
class MpKStar:
    """K* (root of the PV gradient in (-1/b_min, -1/b_max)), b* = -1/K*, J* = J(K*), H* = hessian(K*)."""

    k_star: mpf
    b_sing: mpf
    j_star: mpf
    hessian: mpf
    residual: mpf
    roots: tuple
    dps: int


def _bracket_roots(rho: MpDensity, n: int = 24) -> list[tuple[mpf, mpf]]:
    lo, hi = rho.lo, rho.hi
    bs = [lo + (hi - lo) * mpf(j) / n for j in range(1, n)]
    ks = [-1 / b for b in bs]  # increasing in b: ks ascending
    vals = [grad_at(rho, k) for k in ks]
    out = []
    for (k0, v0), (k1, v1) in zip(zip(ks, vals), zip(ks[1:], vals[1:])):
        if v0 == 0:
            out.append((k0, k0))
        elif v0 * v1 < 0:
            out.append((k0, k1))
    return out


def _roots_in(rho: MpDensity, brackets: list[tuple[mpf, mpf]]) -> list[mpf]:
    """Anderson-Bjorck on each bracket (a bracket (a, a) is an exact root)."""
    roots = []
    for a, b in brackets:
        if a == b:
            roots.append(mpf(a))
            continue
        r = mpmath.findroot(lambda k: grad_at(rho, k), (mpf(a), mpf(b)), solver="anderson", verify=False)
        roots.append(r)
    return roots


@lru_cache(maxsize=64)
def _k_star_cached(key: tuple, rho: MpDensity, dps: int) -> MpKStar:
    with mpmath.workdps(20):
        brackets = _bracket_roots(rho)
    if not brackets:
        raise ValueError(f"no sign change of the PV gradient in (-1/b_min, -1/b_max) for {rho.name}")
    with mpmath.workdps(working_dps(rho, dps)):
        roots = _roots_in(rho, brackets)
        js = [cost_at(rho, r) for r in roots]
        i = min(range(len(roots)), key=lambda j: js[j])
        ks, jst = roots[i], js[i]
        res = grad_at(rho, ks)
        hs = hessian_at(rho, ks)
        bstar = -1 / ks
    if abs(res) > mpf(10) ** (-(dps + GUARD_DPS // 2)):
        raise RuntimeError(f"K* root finding did not converge for {rho.name}: residual {mpmath.nstr(res, 5)}")
    return MpKStar(
        round_to(ks, dps), round_to(bstar, dps), round_to(jst, dps), round_to(hs, dps), round_to(res, dps),
        tuple(round_to(r, dps) for r in roots), dps,
    )


def k_star(rho: MpDensity, dps: int = DEFAULT_DPS) -> MpKStar:
    """K*: the root of the PV gradient (eq. pv_foc) in (-1/b_min, -1/b_max) by bracketing
    (a 24-point scan of b_sing for sign changes, then Anderson-Bjorck), to ``dps`` digits.
    With several roots, the one of least J is returned (all are in ``roots``)."""
    return _k_star_cached(rho.cache_key(), rho, dps)


@dataclass(frozen=True)
class MpKEpsStar:
    """K_eps* (root of dJ_eps/dK near K*), J_eps* = J_eps(K_eps*)."""

    eps: mpf
    k_eps_star: mpf
    j_eps_star: mpf
    residual: mpf


def _secant(g_of: Callable[[mpf], mpf], k_prev: mpf, g_prev: mpf, k: mpf, tol: mpf, what: str) -> tuple[mpf, mpf]:
    """Secant iteration from (k_prev, g_prev) and k until |step| < tol (1 + |k|) or g stalls.

    Returns (k, the residual g one secant step before the (superlinearly smaller) last one).
    """
    for _ in range(60):
        g = g_of(k)
        if g == g_prev:
            break
        step = g * (k - k_prev) / (g - g_prev)
        k_prev, g_prev = k, g
        k = k - step
        if abs(step) < tol * (1 + abs(k)):
            break
    else:  # pragma: no cover
        raise RuntimeError(f"secant for K_eps* did not converge ({what})")
    return k, g


@lru_cache(maxsize=256)
def _k_eps_cached(key: tuple, rho: MpDensity, eps_key, dps: int) -> MpKEpsStar:
    ks = k_star(rho, dps)
    with mpmath.workdps(working_dps(rho, dps)):
        e = eps_value(eps_key)  # only to size the guard digits
    with mpmath.workdps(working_dps(rho, dps) + eps_guard(e)):
        e = eps_value(eps_key)  # eps again, at the working precision
        # one chord step with the finite-part Hessian H(K*) (K_eps* - K* = O(eps)), then the
        # secant method on dJ_eps/dK (by direct quadrature) to dps + GUARD/2 digits
        tol = mpf(10) ** (-(dps + GUARD_DPS // 2))
        k_prev, g_prev = ks.k_star, grad_eps_at(rho, ks.k_star, e)
        k = k_prev - g_prev / ks.hessian
        k, res = _secant(lambda x: grad_eps_at(rho, x, e), k_prev, g_prev, k, tol, f"{rho.name}, eps={eps_key}")
        j = cost_eps_at(rho, k, e)
    return MpKEpsStar(round_to(e, dps), round_to(k, dps), round_to(j, dps), round_to(res, dps))


def k_eps_star(rho: MpDensity, eps: Exact, dps: int = DEFAULT_DPS) -> MpKEpsStar:
    """K_eps*: root of dJ_eps/dK (Prop 3.2(a)) by the secant method from K*; J_eps* = J_eps(K_eps*)."""
    require_positive_eps(eps)
    return _k_eps_cached(rho.cache_key(), rho, exact_key(eps), dps)
