"""Certified Arb enclosures of K*, the Hadamard Hessian at K* and J* (sec. 6 Setup; eqs. pv_foc, hess_Kstar, cost_param).

Step 3 of the certificate (:mod:`~proofs_checks.references.arb.root` has steps 1-2): with
r = KSTAR_HALF_WIDTH (enlarged by 10^5 if needed, never beyond TARGET_RADIUS), certify
G(m - r) < 0 < G(m + r) and H([m - r, m + r]) > 0; K* is the union of the two bracket points,
H* and J* are evaluated on that ball, so they enclose the values at the true root.

>>> e = enclosures("D1")
>>> e.k_star_rad <= 1e-20, bool(e.grad_lo < 0), bool(e.grad_hi > 0), bool(e.hessian > 0)
(True, True, True, True)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Optional

import flint
from flint import arb

from proofs_checks.references.arb.balls import PREC, TARGET_RADIUS, mid_str, rad_up
from proofs_checks.references.arb.densities import ArbDensity, PiecewisePolynomialDensity
from proofs_checks.references.arb.families import arb_density
from proofs_checks.references.arb.root import COARSE_WIDTH, INITIAL_BRACKET, KSTAR_HALF_WIDTH, certified_bracket, newton

__all__ = ["Enclosure", "enclosures", "enclosures_for"]


@dataclass(frozen=True)
class Enclosure:
    """Certified Arb balls for one density (see the module docstring for the argument).

    k_star, hessian, j_star: flint.arb balls; *_mid: midpoint to 30 significant digits;
    *_rad: radius rounded up to float. bracket: (K_lo, K_hi) strings with G(K_lo) < 0 <
    G(K_hi) certified; grad_lo/grad_hi: those G balls; hessian_on_bracket: H over the whole
    bracket (> 0 certifies uniqueness there); prec: bits; method: how it was obtained.
    """

    name: str
    k_star: arb
    hessian: arb
    j_star: arb
    b_sing: arb
    k_star_mid: str
    k_star_rad: float
    hessian_mid: str
    hessian_rad: float
    j_star_mid: str
    j_star_rad: float
    bracket: tuple[str, str]
    grad_lo: arb
    grad_hi: arb
    hessian_on_bracket: arb
    prec: int
    method: str


@functools.lru_cache(maxsize=None)
def enclosures(name: str) -> Enclosure:
    """Certified balls of K*, H(K*) (eq. hess_Kstar) and J* for D1-D4 (cached per process).

    Raises ArithmeticError if a sign or the Hessian positivity cannot be certified with a
    radius <= TARGET_RADIUS, ValueError for an unknown name.

    >>> e = enclosures("D2"); e.hessian > 0
    True
    """
    return enclosures_for(arb_density(name), bracket=INITIAL_BRACKET)


def _root_near(dens: ArbDensity, bracket: Optional[tuple]) -> arb:
    """Certified bracket, then Newton on midpoints; a Newton that leaves a wide bracket is retried
    once on a bracket 10^6 times narrower."""
    a, b = certified_bracket(dens, bracket)
    try:
        return newton(dens, a, b)
    except ArithmeticError:  # Newton left a wide bracket: shrink it and retry once
        a, b = certified_bracket(dens, (a, b), width=COARSE_WIDTH * 1e-6)
        return newton(dens, a, b)


def _certify(dens: ArbDensity, m: arb) -> tuple[arb, arb, arb, arb, arb, arb]:
    """(k_lo, k_hi, G(k_lo), G(k_hi), K ball, H(K ball)) with G(k_lo) < 0 < G(k_hi) and H > 0
    certified, for the smallest half-width KSTAR_HALF_WIDTH * 10^(5j) <= TARGET_RADIUS that works."""
    r = arb(KSTAR_HALF_WIDTH)
    while True:
        k_lo, k_hi = (m - r).mid(), (m + r).mid()
        g_lo, g_hi = dens.grad(k_lo), dens.grad(k_hi)
        k_ball = k_lo.union(k_hi)  # exact: contains [k_lo, k_hi] whatever the rounding of m -+ r
        h_box = dens.hessian(k_ball)
        if g_lo < 0 and g_hi > 0 and h_box > 0:
            return k_lo, k_hi, g_lo, g_hi, k_ball, h_box
        r = r * 100000
        if r > TARGET_RADIUS:
            raise ArithmeticError(
                f"{dens.name}: cannot certify K* with radius <= {TARGET_RADIUS}: G(lo)={g_lo}, G(hi)={g_hi}, H={h_box}"
            )


def _method(dens: ArbDensity) -> str:
    return (
        "python-flint Arb: closed-form PV/log integrals of piecewise polynomials"
        if isinstance(dens, PiecewisePolynomialDensity)
        else "python-flint Arb: acb.integral on a contour below the pole (subtracted PV, log branch)"
    ) + f"; certified sign change of G and H > 0 on the bracket; {PREC} bits"


def enclosures_for(dens: ArbDensity, bracket: Optional[tuple] = None) -> Enclosure:
    """Certified balls of K*, H(K*) (eq. hess_Kstar) and J* for any :class:`ArbDensity`.

    ``bracket`` = (K_lo, K_hi) (strings, fmpq or arb; certified G(K_lo) < 0 < G(K_hi) required);
    by default the first certified sign change - -> + of G over SCAN_POLES interior poles (an
    ArithmeticError names every bracket if there are several: several local minima).  Then
    certified bisection, Newton on midpoints and the certificate of the module docstring.

    >>> from proofs_checks.references.arb.families import beta_arb
    >>> e = enclosures_for(beta_arb(2, 5, "0.3", "1.8")); e.k_star_rad <= TARGET_RADIUS
    True
    """
    if not isinstance(dens, ArbDensity):
        raise ValueError(f"dens must be an ArbDensity, got {type(dens).__name__}")
    with flint.ctx.workprec(PREC):
        m = _root_near(dens, bracket)
        k_lo, k_hi, g_lo, g_hi, k_ball, h_box = _certify(dens, m)
        j_ball = dens.cost(k_ball)
        return Enclosure(
            name=dens.name,
            k_star=k_ball,
            hessian=h_box,
            j_star=j_ball,
            b_sing=-1 / k_ball,
            k_star_mid=mid_str(k_ball),
            k_star_rad=rad_up(k_ball),
            hessian_mid=mid_str(h_box),
            hessian_rad=rad_up(h_box),
            j_star_mid=mid_str(j_ball),
            j_star_rad=rad_up(j_ball),
            bracket=(mid_str(k_lo, 50), mid_str(k_hi, 50)),
            grad_lo=g_lo,
            grad_hi=g_hi,
            hessian_on_bracket=h_box,
            prec=PREC,
            method=_method(dens),
        )
