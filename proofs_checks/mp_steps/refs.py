"""Cached mpmath references of J_eps, dJ_eps/dK, d2J_eps/dK2 and K* for the proof steps' second methods.

Thin caches over :mod:`proofs_checks.references.mp` (subtracted-PV / tanh-sinh quadrature from the
paper's definitions) at :data:`REF_DPS` digits, keyed by (density, K, eps) so the steps that share a
worst point share its evaluation.  :func:`is_root` certifies a float64 K_eps* (Brent on numerics.grad)
as a root of the mpmath gradient.

Example
-------
>>> abs(float(k_star("D2")) - (-0.9276935052366927)) < 1e-15
True
"""

from __future__ import annotations

from functools import lru_cache

import mpmath
from mpmath import mpf

from proofs_checks.references import mp as mpr

__all__ = ["REF_DPS", "density", "cost", "grad", "hessian", "k_star", "j_star", "is_root"]

#: digits of the references (the second methods compare ratios to 1e-6 or coarser; identities take their own digits)
REF_DPS = 10


@lru_cache(maxsize=None)
def density(name: str) -> mpr.MpDensity:
    return mpr.mp_density(name)


@lru_cache(maxsize=None)
def cost(name: str, K: float, eps: float) -> mpf:
    return mpr.cost(density(name), K, eps, dps=REF_DPS)


@lru_cache(maxsize=None)
def grad(name: str, K: float, eps: float) -> mpf:
    return mpr.grad(density(name), K, eps, dps=REF_DPS)


@lru_cache(maxsize=None)
def hessian(name: str, K: float, eps: float) -> mpf:
    return mpr.hessian(density(name), K, eps, dps=REF_DPS)


@lru_cache(maxsize=None)
def k_star(name: str) -> mpf:
    """K* of the mpmath PV gradient: one Newton step from numerics' float K* with the mpmath gradient (the float K* is
    within ~1e-16 of the root, so the step leaves an error ~1e-16 times the relative error of the Hessian used, far
    below REF_DPS); ValueError unless the float K* is a root to 1e-10."""
    from proofs_checks.basin import setup

    st = setup(name)
    g = mpr.grad(density(name), st.k_star, 0, dps=REF_DPS)
    if abs(g) > 1e-10:
        raise ValueError(f"numerics' K* of {name} is not a root of the mpmath PV gradient: J'(K*) = {mpmath.nstr(g, 5)}")
    with mpmath.workdps(REF_DPS + 10):
        return mpf(st.k_star) - g / hessian(name, st.k_star, 0.0)


@lru_cache(maxsize=None)
def j_star(name: str) -> mpf:
    return mpr.cost(density(name), k_star(name), 0, dps=REF_DPS)


def is_root(name: str, K: float, eps: float, tol: float = 1e-9) -> bool:
    """|dJ_eps/dK(K)| <= tol in mpmath (d2J/dK2 = O(1) on N_delta: K is a root to ~tol)."""
    return bool(abs(grad(name, K, eps)) <= tol)
