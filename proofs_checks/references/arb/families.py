"""Arb densities from exact rational parameters: the paper's D1-D4 and the four families.

:func:`arb_density` re-encodes the paper's test densities (sec. 6 Setup) exactly, from the
paper's text and independently of :mod:`numerics`; :func:`uniform_arb`, :func:`beta_arb`
(integer shapes: an exact polynomial), :func:`triangular_arb` and :func:`truncnorm_arb` build
any channel of those families from exact rationals (:func:`rational`; floats are refused).

>>> d4 = arb_density("D4")
>>> [(str(a), str(c)) for a, c, _ in d4.pieces]       # split at the kink b = 1
[('1/2', '1'), ('1', '3/2')]
"""

from __future__ import annotations

import functools
import math
from fractions import Fraction
from typing import Optional

import flint
from flint import arb, fmpq

from proofs_checks.references.arb.balls import PREC
from proofs_checks.references.arb.contour import CONTOUR_DEPTH, TruncatedNormalDensity
from proofs_checks.references.arb.densities import PAPER_HI, PAPER_LO, ArbDensity, PiecewisePolynomialDensity
from proofs_checks.references.arb.polynomials import poly_mul, poly_pow

__all__ = [
    "DENSITY_NAMES",
    "MAX_INTEGER_SHAPE",
    "arb_density",
    "rational",
    "uniform_arb",
    "beta_arb",
    "triangular_arb",
    "truncnorm_arb",
    "pv_contour_residue",
]

DENSITY_NAMES = ("D1", "D2", "D3", "D4")

MAX_INTEGER_SHAPE = 40
"""Largest Beta shape accepted by :func:`beta_arb` (degree a + b - 2 <= 78 keeps the exact
expansion and its Arb evaluation cheap and well conditioned at 200 bits)."""


@functools.lru_cache(maxsize=None)
def arb_density(name: str) -> ArbDensity:
    """The paper's densities D1-D4 (sec. 6 Setup) re-encoded exactly for Arb.

    D1 rho = 1; D2 rho = 6 (b - 1/2)(3/2 - b); D3 N(1, (3/10)^2) truncated to [1/2, 3/2];
    D4 rho = 4(b - 1/2) on [1/2, 1], 4(3/2 - b) on [1, 3/2]. All on [1/2, 3/2].

    >>> float(arb_density("D2").mass().mid())
    1.0
    """
    key = str(name).upper()
    if key == "D1":
        return PiecewisePolynomialDensity("D1", [(PAPER_LO, PAPER_HI, (fmpq(1),))])
    if key == "D2":  # 6 (b - 1/2)(3/2 - b) = -9/2 + 12 b - 6 b^2
        return PiecewisePolynomialDensity("D2", [(PAPER_LO, PAPER_HI, (fmpq(-9, 2), fmpq(12), fmpq(-6)))])
    if key == "D3":
        return TruncatedNormalDensity("D3", fmpq(1), fmpq(3, 10), PAPER_LO, PAPER_HI)
    if key == "D4":
        one = fmpq(1)
        return PiecewisePolynomialDensity(
            "D4", [(PAPER_LO, one, (fmpq(-2), fmpq(4))), (one, PAPER_HI, (fmpq(6), fmpq(-4)))]
        )
    raise ValueError(f"name must be one of {DENSITY_NAMES}, got {name!r}")


def rational(x: object, name: str = "parameter") -> fmpq:
    """An exact fmpq from an int, a Fraction, an fmpq or a decimal / fraction string ('0.3', '3/10').

    Floats are refused (a binary float is not the decimal the user typed): pass the text.

    >>> rational("0.3") == fmpq(3, 10), rational("7/4") == fmpq(7, 4)
    (True, True)
    """
    if isinstance(x, fmpq):
        return x
    if isinstance(x, bool) or isinstance(x, float):
        raise ValueError(f"{name} must be given exactly (int, Fraction or decimal string), got the float {x!r}")
    try:
        f = Fraction(x) if isinstance(x, (int, Fraction)) else Fraction(str(x).strip())
    except (ValueError, ZeroDivisionError, TypeError) as exc:
        raise ValueError(f"{name} must be a rational number such as '0.3' or '3/10', got {x!r}") from exc
    return fmpq(f.numerator, f.denominator)


def _support_q(lo: object, hi: object) -> tuple[fmpq, fmpq]:
    a, b = rational(lo, "lo (b_min)"), rational(hi, "hi (b_max)")
    if not (a > 0 and b > a):
        raise ValueError(f"support must satisfy 0 < b_min < b_max (Assumption 1), got [{a}, {b}]")
    return a, b


def uniform_arb(lo: object, hi: object, name: Optional[str] = None) -> PiecewisePolynomialDensity:
    """rho = 1/(hi - lo) on [lo, hi], exactly.

    >>> float(uniform_arb("0.5", "1.5").mass().mid())
    1.0
    """
    a, b = _support_q(lo, hi)
    return PiecewisePolynomialDensity(name or f"uniform@[{a},{b}]", [(a, b, (1 / (b - a),))])


def beta_arb(a: object, b: object, lo: object, hi: object, name: Optional[str] = None) -> PiecewisePolynomialDensity:
    r"""Beta(a, b) on [lo, hi] for *integer* shapes 1 <= a, b <= MAX_INTEGER_SHAPE: a polynomial.

    .. math:: \rho(x) = \frac{t^{a-1}(1-t)^{b-1}}{L\,B(a,b)},\quad t = \frac{x - lo}{L},\quad
              L = hi - lo,\quad \frac{1}{B(a,b)} = \frac{(a+b-1)!}{(a-1)!\,(b-1)!},

    expanded in powers of x with fmpq coefficients (t = (x - lo)/L, 1 - t = (hi - x)/L).

    >>> beta_arb(2, 5, "0.3", "1.8").mass().contains(1)    # rigorous at any precision
    True
    """
    ia, ib = _integer_shape(a, "a"), _integer_shape(b, "b")
    lo_q, hi_q = _support_q(lo, hi)
    L = hi_q - lo_q
    inv_beta = fmpq(math.factorial(ia + ib - 1), math.factorial(ia - 1) * math.factorial(ib - 1))
    t = (-lo_q / L, 1 / L)
    one_minus_t = (hi_q / L, -1 / L)
    p = poly_mul(poly_pow(t, ia - 1), poly_pow(one_minus_t, ib - 1))
    c = inv_beta / L
    return PiecewisePolynomialDensity(name or f"beta({ia},{ib})@[{lo_q},{hi_q}]", [(lo_q, hi_q, tuple(c * q for q in p))])


def _integer_shape(x: object, name: str) -> int:
    q = rational(x, f"{name} (Beta shape)")
    if q.q != 1 or not (1 <= int(q.p) <= MAX_INTEGER_SHAPE):
        raise ValueError(
            f"{name} (Beta shape) must be an integer in [1, {MAX_INTEGER_SHAPE}] for an exact polynomial density, got {q}"
        )
    return int(q.p)


def triangular_arb(lo: object, apex: object, hi: object, name: Optional[str] = None) -> PiecewisePolynomialDensity:
    """Triangular on [lo, hi] with apex in [lo, hi]: 2(x - lo)/(L(apex - lo)), then 2(hi - x)/(L(hi - apex)).

    >>> d = triangular_arb("0.4", "0.7", "1.9"); len(d.pieces), d.mass().contains(1)
    (2, True)
    """
    a, b = _support_q(lo, hi)
    m = rational(apex, "apex")
    if not (a <= m <= b):
        raise ValueError(f"apex must lie in [lo, hi] = [{a}, {b}], got {m}")
    L = b - a
    pieces = []
    if m > a:
        up = 2 / (L * (m - a))
        pieces.append((a, m, (-up * a, up)))
    if m < b:
        down = 2 / (L * (b - m))
        pieces.append((m, b, (down * b, -down)))
    return PiecewisePolynomialDensity(name or f"triangular({a},{m},{b})", pieces)


def truncnorm_arb(mu: object, sigma: object, lo: object, hi: object, name: Optional[str] = None) -> TruncatedNormalDensity:
    """N(mu, sigma^2) truncated to [lo, hi] (exact rational mu, sigma); contour depth min(1/4, sigma).

    The depth keeps |exp(-(b - mu)^2/(2 sigma^2))| on the contour below exp(1/2) times its
    real-axis size, so narrow normals do not lose digits.

    >>> d = truncnorm_arb("1.2", "0.4", "0.5", "2"); round(float(d.rho_at(arb(1)).mid()), 6) > 0
    True
    """
    a, b = _support_q(lo, hi)
    m = rational(mu, "mu")
    sg = rational(sigma, "sigma")
    if not sg > 0:
        raise ValueError(f"sigma must be > 0, got {sg}")
    depth = sg if sg < CONTOUR_DEPTH else CONTOUR_DEPTH
    return TruncatedNormalDensity(name or f"truncnorm({m},{sg})@[{a},{b}]", m, sg, a, b, depth=depth)


def pv_contour_residue(name: str, which: str, K: str) -> arb:
    """Independent PV route for D3 (contour below the pole minus i pi F(s)), for the tests."""
    dens = arb_density(name)
    if not isinstance(dens, TruncatedNormalDensity):
        raise ValueError(f"name must be 'D3' (the contour route is for the analytic density), got {name!r}")
    with flint.ctx.workprec(PREC):
        return dens.pv_contour_residue(which, -1 / arb(K))
