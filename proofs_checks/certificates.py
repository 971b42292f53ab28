"""The Arb certificates as checks: every ball tight, every root certified, numerics within 4 ulp.

For each of the paper's densities D1-D4 (sec. 6 Setup), :func:`check_radii` reports the radius
of the certified balls of K*, H(K*) and J* (:func:`proofs_checks.references.arb.enclosures`)
against TARGET_RADIUS and the root certificate G(K_lo) < 0 < G(K_hi), H > 0 on [K_lo, K_hi];
:func:`check_numerics` compares numerics' float64 ``k_star`` result with the balls
(:func:`~proofs_checks.references.arb.balls.ball_distance_ulp` <= ULP_TOLERANCE).  This is the
only place where :mod:`numerics` meets the Arb reference.

``ALL_CHECKS`` holds one zero-argument callable per density, named ``arb_<density>``, each
returning its CheckResult records; ``verify`` builds the claim ids
``checks.arb_enclosures.arb_<density>`` from those names.

>>> [c.__name__ for c in ALL_CHECKS]
['arb_D1', 'arb_D2', 'arb_D3', 'arb_D4']
>>> [r.name for r in check_radii("D1")][-1]
'arb.D1.k_star.certified_root'
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import flint
from flint import arb

from proofs_checks.references.arb import (
    DENSITY_NAMES,
    PREC,
    TARGET_RADIUS,
    ULP_TOLERANCE,
    arb_density,
    ball_distance_ulp,
    enclosures,
)
from proofs_checks.result import CheckResult

__all__ = ["ALL_CHECKS", "check_numerics", "check_radii", "run_all"]

_REF_KSTAR = "sec. 6 Setup; sec. 2.2 eq. (pv_foc)"
_REF_HESS = "sec. 6 Setup; thm:hessian-decomposition eq. (hess_Kstar)"
_REF_JSTAR = "sec. 6 Setup; sec. 2.1 eq. (cost_param) at K*"


_QUANTITIES = (("k_star", _REF_KSTAR), ("hessian", _REF_HESS), ("j_star", _REF_JSTAR))


def check_radii(name: str) -> list[CheckResult]:
    """The three balls of ``name`` have radius <= TARGET_RADIUS and the root is certified."""
    e = enclosures(name)
    out = []
    for q, ref in _QUANTITIES:
        rad = getattr(e, f"{q}_rad")
        out.append(
            CheckResult(
                name=f"arb.{e.name}.{q}.radius",
                ref=ref,
                reference=getattr(e, f"{q}_mid"),
                value=rad,
                error=rad,
                tolerance=TARGET_RADIUS,
                passed=rad <= TARGET_RADIUS,
                method=e.method,
                reason="certified enclosure must be tighter than 1e-20 (brief)",
                error_kind="radius",
                detail=f"bracket={e.bracket}; G(lo)={e.grad_lo.str(5)}; G(hi)={e.grad_hi.str(5)}; H(bracket)={e.hessian_on_bracket.str(5)}",
            )
        )
    certified = bool(e.grad_lo < 0 and e.grad_hi > 0 and e.hessian_on_bracket > 0)
    out.append(
        CheckResult(
            name=f"arb.{e.name}.k_star.certified_root",
            ref=_REF_KSTAR,
            reference=e.k_star_mid,
            value=e.hessian_on_bracket.str(10),
            error=None,
            tolerance=None,
            passed=certified,
            method=e.method,
            reason="G(K_lo) < 0 < G(K_hi) and H > 0 on [K_lo, K_hi] imply one simple root there",
            error_kind="certificate",
            detail=f"bracket={e.bracket}",
        )
    )
    return out


def _at_float_k(name: str, k_float: float) -> dict:
    """H and J at numerics' own float K* (empty if its pole leaves the support): separates
    evaluation error from root error."""
    dens = arb_density(name)
    with flint.ctx.workprec(PREC):
        try:
            return {"hessian": dens.hessian(arb(k_float)), "j_star": dens.cost(arb(k_float))}
        except ValueError:
            return {}


def check_numerics(name: str, numerics_result: Optional[object] = None) -> list[CheckResult]:
    """Compare numerics.k_star(rho) (float64) with the balls: distance <= ULP_TOLERANCE ulp.

    ``numerics_result`` (an object with .k_star, .hessian, .j_star) may be passed to test the
    check itself; by default numerics is imported here (the only place it is).
    """
    e = enclosures(name)
    if numerics_result is None:
        import numerics  # comparison step only: the enclosures never use numerics

        numerics_result = numerics.k_star(numerics.paper_density(e.name))
    at_own_k = _at_float_k(e.name, float(getattr(numerics_result, "k_star")))
    out = []
    for q, ref in _QUANTITIES:
        value = float(getattr(numerics_result, q))
        ball = getattr(e, q)
        dist = ball_distance_ulp(value, ball)
        extra = ""
        if q in at_own_k:
            extra = f"; {ball_distance_ulp(value, at_own_k[q]):.2f} ulp from the exact value at numerics' float K*"
        out.append(
            CheckResult(
                name=f"arb.{e.name}.{q}.numerics",
                ref=ref,
                reference=getattr(e, f"{q}_mid"),
                value=value,
                error=dist,
                tolerance=ULP_TOLERANCE,
                passed=dist <= ULP_TOLERANCE,
                method=e.method,
                reason="float64 result should be correct up to a few roundings (4 ulp)",
                error_kind="ulp",
                detail=f"ball radius {getattr(e, f'{q}_rad'):.3g}; ulp(value)={math.ulp(value):.3g}{extra}",
            )
        )
    return out


def _checks_for(name: str) -> Callable[[], list[CheckResult]]:
    # no docstring on run(): verify uses a check's docstring as its claim statement
    def run() -> list[CheckResult]:
        return check_radii(name) + check_numerics(name)

    run.__name__ = f"arb_{name}"
    return run


ALL_CHECKS: tuple[Callable[[], list[CheckResult]], ...] = tuple(_checks_for(n) for n in DENSITY_NAMES)
"""One zero-argument callable per density, each returning its CheckResult records."""


def run_all() -> list[CheckResult]:
    """Every Arb check (radii, root certificates, numerics within 4 ulp) for D1-D4."""
    return [r for check in ALL_CHECKS for r in check()]
