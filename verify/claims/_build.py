"""Small constructors shared by the claim modules."""

from __future__ import annotations

import importlib
from fractions import Fraction
from typing import Any, Callable, Optional

import numpy as np
import sympy

from verify.registry import AuditContext, Claim, Recomputed
from verify.claims import _sources as src

__all__ = ["hook_claim", "hook", "kstar_value", "hessian_value", "exponent", "numerics_kstar"]


def hook(name: str, *args: Any) -> Callable[[AuditContext], Recomputed]:
    """A recompute that calls ``verify.experiments_hooks.<name>(ctx, *args)`` (resolved at call time)."""

    def recompute(ctx: AuditContext) -> Recomputed:
        mod = importlib.import_module("verify.experiments_hooks")
        return getattr(mod, name)(ctx, *args)

    recompute.hook_name = name  # type: ignore[attr-defined]
    recompute.hook_args = args  # type: ignore[attr-defined]
    return recompute


def hook_claim(id: str, ref: str, statement: str, section: str, kind: str, paper_value: Any,
               hook_name: str, *args: Any, printed: Optional[str] = None, relation: Optional[str] = None,
               rule: str = "") -> Claim:
    return Claim(id=id, ref=ref, statement=statement, kind=kind, section=section, paper_value=paper_value,
                 printed=printed, relation=relation, rule=rule, recompute=hook(hook_name, *args))


def numerics_kstar(ctx: AuditContext, name: str) -> tuple[float, str]:
    """K* from the code under test: numerics.k_star if present, else Brent on numerics.grad
    (the paper's own recipe: 'Brent's method on the parity-shell quadrature')."""
    try:
        return float(src.kstar(ctx, name).k_star), "numerics.k_star (parity-shell PV root)"
    except NotImplementedError:
        pass

    def brent() -> float:
        from scipy.optimize import brentq

        grad = src.need("numerics", "grad")
        rho = src.density(ctx, name)
        return float(brentq(lambda k: grad(rho, k), -1.0 / rho.lo + 1e-9, -1.0 / rho.hi - 1e-9, xtol=1e-15, rtol=4e-16))

    return ctx.cached(("brent_kstar", name), brent), "Brent on numerics.grad (parity-shell PV)"


def kstar_value(name: str) -> Callable[[AuditContext], Recomputed]:
    def recompute(ctx: AuditContext) -> Recomputed:
        k, how = numerics_kstar(ctx, name)
        methods = {how: k,
                   "proofs_checks.mp_reference.k_star (mpmath, subtracted PV)": src.fnum(src.mp_kstar(ctx, name).k_star),
                   "proofs_checks.arb_enclosures (certified Arb ball)": float(src.arb(ctx, name).k_star_mid)}
        return Recomputed(value=k, methods=methods, settings={"mp_dps": ctx.mp_dps})

    return recompute


def hessian_value(name: str) -> Callable[[AuditContext], Recomputed]:
    """H(K*) by eq. hess_Kstar (numerics), mpmath, Arb, and a central difference of numerics.grad."""

    def recompute(ctx: AuditContext) -> Recomputed:
        k, how = numerics_kstar(ctx, name)
        rho = src.density(ctx, name)
        hess = src.need("numerics", "hessian")
        grad = src.need("numerics", "grad")
        h = float(hess(rho, k))
        step = 1e-5  # grad is accurate to ~1e-13, so the difference error is ~1e-8 + O(step^2 J'''')
        cd = float((grad(rho, k + step) - grad(rho, k - step)) / (2 * step))
        methods = {"numerics.hessian (eq. hess_Kstar)": h,
                   "central difference of numerics.grad (step 1e-5)": cd,
                   "proofs_checks.mp_reference.k_star.hessian (mpmath)": src.fnum(src.mp_kstar(ctx, name).hessian),
                   "proofs_checks.arb_enclosures (certified Arb ball)": float(src.arb(ctx, name).hessian_mid)}
        return Recomputed(value=h, methods=methods, settings={"K*": how, "central difference step": step})

    return recompute


def exponent(expr_fn: Callable[[], Any], fraction_fn: Callable[[], Fraction], detail: str = "",
             settings: Optional[dict[str, Any]] = None) -> Callable[[AuditContext], Recomputed]:
    """A recompute for an exact exponent: sympy (``expr_fn``) and Fraction arithmetic (``fraction_fn``)."""

    def recompute(ctx: AuditContext) -> Recomputed:
        e = sympy.nsimplify(sympy.simplify(expr_fn()))
        f = fraction_fn()
        ok = sympy.Rational(f.numerator, f.denominator) == e
        return Recomputed(value=float(e), methods={"sympy": str(e), "fractions": str(f)}, passed=bool(ok),
                          detail=detail + ("" if ok else f" (sympy {e} and Fraction {f} disagree)"), settings=settings or {})

    return recompute


def grid(k: float, delta: float, n: int = 401) -> np.ndarray:
    return np.linspace(k - delta, k + delta, n)
