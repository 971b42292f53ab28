"""Cached mpmath references of J_eps, dJ_eps/dK, d2J_eps/dK2 and K* for the proof steps' second methods.

Thin caches over :mod:`proofs_checks.references.mp` (subtracted-PV / tanh-sinh quadrature from the
paper's definitions) at :data:`REF_DPS` digits, keyed by (density, K, eps) so the steps that share a
worst point share its evaluation.  :func:`is_root` certifies a float64 K_eps* (Brent on numerics.grad)
as a root of the mpmath gradient.

Example
-------
>>> float(grad("D2", float(k_star("D2")), 0.0)) == 0.0 or abs(float(grad("D2", float(k_star("D2")), 0.0))) < 1e-10
True
"""

from __future__ import annotations

from functools import lru_cache

from mpmath import mpf

from proofs_checks.references import mp as mpr

__all__ = ["REF_DPS", "density", "cost", "grad", "hessian", "k_star", "j_star", "is_root"]

#: digits of the references (far beyond the float64 side's 1e-12)
REF_DPS = 12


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


def k_star(name: str) -> mpf:
    """K* of the mpmath reference (bracketing + Anderson-Bjorck on the subtracted-PV gradient)."""
    return mpr.k_star(density(name), dps=REF_DPS).k_star


def j_star(name: str) -> mpf:
    return mpr.k_star(density(name), dps=REF_DPS).j_star


def is_root(name: str, K: float, eps: float, tol: float = 1e-9) -> bool:
    """|dJ_eps/dK(K)| <= tol in mpmath (d2J/dK2 = O(1) on N_delta: K is a root to ~tol)."""
    return bool(abs(grad(name, K, eps)) <= tol)
