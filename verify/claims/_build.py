"""Small constructors shared by the claim modules."""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

import numerics
from verify.model import AuditContext, Recomputed
from verify.claims import _sources as src

__all__ = ["kstar_value", "hessian_value", "numerics_kstar", "grid", "grid_hessians", "grad_central_difference"]

#: central-difference step on numerics.grad: grad is accurate to ~1e-13, so the difference error is ~1e-8 + O(step^2 J'''')
CD_STEP = 1e-5


def numerics_kstar(ctx: AuditContext, name: str) -> tuple[float, str]:
    """K* from the code under test (numerics.k_star: Brent on the parity-shell PV gradient) and its label."""
    return float(src.kstar(ctx, name).k_star), "numerics.k_star (parity-shell PV root)"


def kstar_value(name: str) -> Callable[[AuditContext], Recomputed]:
    def recompute(ctx: AuditContext) -> Recomputed:
        k, how = numerics_kstar(ctx, name)
        methods = {how: k,
                   "proofs_checks.references.mp.k_star (mpmath, subtracted PV)": src.fnum(src.mp_kstar(ctx, name).k_star),
                   "proofs_checks.references.arb (certified Arb ball)": float(src.arb(ctx, name).k_star_mid)}
        return Recomputed(value=k, methods=methods, settings={"mp_dps": ctx.mp_dps})

    return recompute


def hessian_value(name: str) -> Callable[[AuditContext], Recomputed]:
    """H(K*) by eq. hess_Kstar (numerics), mpmath, Arb, and a central difference of numerics.grad."""

    def recompute(ctx: AuditContext) -> Recomputed:
        k, how = numerics_kstar(ctx, name)
        rho = src.density(ctx, name)
        hess = numerics.hessian
        h = float(hess(rho, k))
        step = CD_STEP
        cd = float(grad_central_difference(rho, k, step))
        methods = {"numerics.hessian (eq. hess_Kstar)": h,
                   "central difference of numerics.grad (step 1e-5)": cd,
                   "proofs_checks.references.mp.k_star.hessian (mpmath)": src.fnum(src.mp_kstar(ctx, name).hessian),
                   "proofs_checks.references.arb (certified Arb ball)": float(src.arb(ctx, name).hessian_mid)}
        return Recomputed(value=h, methods=methods, settings={"K*": how, "central difference step": step})

    return recompute


def grid(k: float, delta: float, n: int = 401) -> np.ndarray:
    return np.linspace(k - delta, k + delta, n)


def grid_hessians(ctx: AuditContext, name: str, delta: float, n: int) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """(K*, Ks, H, Hc) on the n-point grid of [K* - delta, K* + delta]: H = numerics.hessian, Hc = the
    central difference (step CD_STEP) of numerics.grad."""
    k, _ = numerics_kstar(ctx, name)
    rho = src.density(ctx, name)
    Ks = grid(k, delta, n)
    H = np.asarray(numerics.hessian(rho, Ks), dtype=float)
    return k, Ks, H, grad_central_difference(rho, Ks, CD_STEP)


def grad_central_difference(rho: Any, K: Any, step: float) -> Any:
    """(numerics.grad(K + step) - numerics.grad(K - step)) / (2 step): d2J/dK2 without the Hessian code."""
    grad = numerics.grad
    return (np.asarray(grad(rho, K + step)) - np.asarray(grad(rho, K - step))) / (2 * step)
