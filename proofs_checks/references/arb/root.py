r"""Certified root K* of the PV gradient G: bracket by certified signs, Newton on midpoints.

The argument (steps 1-3):

1. Bisection from :data:`INITIAL_BRACKET` while both endpoint signs of :math:`G` are
   certified (balls excluding 0), down to width :data:`COARSE_WIDTH`.
2. Newton on exact midpoints, :math:`K \leftarrow \mathrm{mid}(K - G(K)/H(K))`.
3. Certification: with :math:`r` = :data:`KSTAR_HALF_WIDTH` (enlarged by :math:`10^5` if
   needed, never beyond :data:`TARGET_RADIUS`), :math:`G(m-r) < 0 < G(m+r)` certified and
   the ball :math:`H([m-r, m+r]) > 0` (all Arb operations are inclusion-monotone, so this
   encloses :math:`H(K)` for every :math:`K` in the interval). Existence of a root in
   :math:`[m-r, m+r]` needs only the certified sign change and continuity of :math:`G`
   (the pole stays interior and off the kink); uniqueness there follows from
   :math:`H = G'` (the Hadamard finite part is the derivative of the PV,
   thm:hessian-decomposition; checked against finite differences in the tests) being
   positive. :math:`K^*` is the Arb union of the two bracket points; :math:`H^*` and
   :math:`J^*` are evaluated on that ball, so they enclose the values at the true root.

This module does steps 1-2 (:func:`certified_bracket`, :func:`newton`); step 3 is in
:mod:`~proofs_checks.references.arb.enclosure`.  Without a bracket, :func:`certified_bracket`
scans :data:`SCAN_POLES` interior poles for the first certified sign change - -> + of G.

>>> import flint
>>> from proofs_checks.references.arb.families import arb_density
>>> d1 = arb_density("D1")
>>> with flint.ctx.workprec(PREC):
...     a, b = certified_bracket(d1, INITIAL_BRACKET)
...     k = newton(d1, a, b)
>>> bool(a <= k and k <= b), float(b - a) <= COARSE_WIDTH
(True, True)
"""

from __future__ import annotations

from typing import Optional

from flint import arb, fmpq

from proofs_checks.references.arb.balls import PREC, sign, to_arb
from proofs_checks.references.arb.densities import ArbDensity, PiecewisePolynomialDensity

__all__ = [
    "KSTAR_HALF_WIDTH",
    "COARSE_WIDTH",
    "INITIAL_BRACKET",
    "NEWTON_MAX_ITER",
    "SCAN_POLES",
    "on_kink",
    "certified_bracket",
    "newton",
]

KSTAR_HALF_WIDTH = 1e-40
"""First half-width tried for the certified K* bracket: well above the 2^-200 noise of G."""

COARSE_WIDTH = 1e-2
"""Width at which certified bisection hands over to Newton."""

INITIAL_BRACKET = ("-1.9", "-0.7")
"""Starting bracket inside (-1/b_min, -1/b_max) = (-2, -2/3); G -> -inf / +inf at the ends."""

NEWTON_MAX_ITER = 60
"""Newton converges quadratically from the coarse bracket; 60 is a generous cap."""

SCAN_POLES = 64
"""Interior poles (equally spaced, exact rationals) scanned for the first certified sign change of G
when :func:`certified_bracket` is given no bracket."""


def _kinks(dens: ArbDensity) -> tuple[arb, ...]:
    if isinstance(dens, PiecewisePolynomialDensity):
        return tuple(arb(p[0]) for p in dens.pieces[1:])
    return ()


def on_kink(dens: ArbDensity, K: arb) -> bool:
    """The pole -1/K touches a kink of a piecewise-polynomial density (G, H undefined there)."""
    s = -1 / K
    return any(s.overlaps(k) for k in _kinks(dens))


def _sign_changes(dens: ArbDensity, poles: list) -> list:
    """Consecutive gains (K_i, K_i+1), K = mid(-1/pole), with certified G(K_i) < 0 < G(K_i+1)."""
    ks = [(-1 / arb(p)).mid() for p in sorted(set(poles))]
    ks = [k for k in ks if not on_kink(dens, k)]
    sg = [sign(dens.grad(k)) for k in ks]
    if 0 in sg:
        k0 = ks[sg.index(0)]
        raise ArithmeticError(f"{dens.name}: sign of G({k0}) not certified at {PREC} bits")
    return [(ks[i], ks[i + 1]) for i in range(len(ks) - 1) if sg[i] == -1 and sg[i + 1] == 1]


def _scan_bracket(dens: ArbDensity) -> tuple[arb, arb]:
    """First certified sign change - -> + of G over poles lo + j L/(SCAN_POLES + 1) (K increasing),
    extended by poles lo + L 2^-k and hi - L 2^-k (k = 7..40) when the grid shows none."""
    lo, hi = fmpq(dens.lo), fmpq(dens.hi)
    L = hi - lo
    grid = [lo + L * fmpq(j, SCAN_POLES + 1) for j in range(1, SCAN_POLES + 1)]
    found = _sign_changes(dens, grid)
    if not found:
        edges = [lo + L * fmpq(1, 2**k) for k in range(7, 41)] + [hi - L * fmpq(1, 2**k) for k in range(7, 41)]
        found = _sign_changes(dens, grid + edges)
    if not found:
        raise ArithmeticError(f"{dens.name}: no certified sign change - -> + of G for poles inside ({lo}, {hi})")
    if len(found) > 1:
        raise ArithmeticError(
            f"{dens.name}: {len(found)} certified sign changes - -> + of G (several local minima); pass bracket= to pick one: "
            + ", ".join(f"[{x.str(8)}, {y.str(8)}]" for x, y in found)
        )
    return found[0]


def certified_bracket(dens: ArbDensity, bracket: Optional[tuple] = None, width: float = COARSE_WIDTH) -> tuple[arb, arb]:
    """(a, b) of width <= ``width`` with certified G(a) < 0 < G(b), by bisection from ``bracket``
    (default: the first sign change of the SCAN_POLES scan); ArithmeticError if a sign is uncertain."""
    if bracket is None:
        a, b = _scan_bracket(dens)
        label = "the scan"
    else:
        a, b = (to_arb(x).mid() for x in bracket)
        label = str(bracket)
    sa, sb = sign(dens.grad(a)), sign(dens.grad(b))
    if not (sa == -1 and sb == 1):
        raise ArithmeticError(f"{dens.name}: no certified sign change of G on {label} (signs {sa}, {sb})")
    while b - a > width:
        m = ((a + b) / 2).mid()
        if on_kink(dens, m):
            m = ((2 * a + b) / 3).mid()  # never evaluate with the pole exactly on a kink
        sm = sign(dens.grad(m))
        if sm == 0:
            raise ArithmeticError(f"{dens.name}: sign of G({m}) not certified at {PREC} bits")
        a, b = (m, b) if sm < 0 else (a, m)
    return a, b


def newton(dens: ArbDensity, a: arb, b: arb) -> arb:
    """Newton on exact midpoints, K <- mid(K - G(K)/H(K)), from mid(a, b); ArithmeticError if it leaves [a, b]."""
    k = ((a + b) / 2).mid()
    tol = arb(KSTAR_HALF_WIDTH) / 1e6
    for _ in range(NEWTON_MAX_ITER):
        k_new = (k - dens.grad(k) / dens.hessian(k)).mid()
        if not (a <= k_new and k_new <= b):
            raise ArithmeticError(f"{dens.name}: Newton left the certified bracket [{a}, {b}] at {k_new}")
        done = abs(k_new - k) < tol
        k = k_new
        if done:
            return k
    raise ArithmeticError(f"{dens.name}: Newton did not converge in {NEWTON_MAX_ITER} iterations")
