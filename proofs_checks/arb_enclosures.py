r"""Certified Arb enclosures of :math:`K^*`, the Hadamard Hessian at :math:`K^*` and :math:`J^*`.

For the four test densities of section 6 ("Setup") -- D1 uniform, D2 Beta(2, 2), D3
:math:`\mathcal N(1, 0.3^2)` truncated, D4 triangular with apex 1, all on
:math:`[b_{\min}, b_{\max}] = [1/2, 3/2]` -- this module computes python-flint Arb balls
(radius :math:`\le 10^{-20}`, working precision :data:`PREC` bits) of

* :math:`K^*`, the root of the principal-value first-order condition (eq. ``pv_foc``,
  sec. 2.2, lem:strict-cusp-optimum)

  .. math:: G(K) = \mathrm{PV}\!\int_{b_{\min}}^{b_{\max}} \frac{b\rho(b)}{1+bK}\,db = 0,

* the Hadamard finite-part Hessian (eq. ``hess_Kstar``, thm:hessian-decomposition)

  .. math:: H(K) = \frac1K\Big[\frac{\rho(b)b^2}{1+bK}\Big]_{b_{\min}}^{b_{\max}}
            - \frac1K\,\mathrm{PV}\!\int \frac{g(b)}{1+bK}\,db, \qquad g = (b^2\rho)' = 2b\rho + b^2\rho',

* :math:`J^* = J(K^*) = \int \rho(b)\log|1+bK^*|\,db` (eq. ``cost_param``).

Any channel: :func:`enclosures_for` certifies the same three balls for any :class:`ArbDensity`
(first certified sign change of G over :data:`SCAN_POLES` interior poles, or a given bracket);
:func:`uniform_arb`, :func:`beta_arb` (integer shapes: an exact polynomial), :func:`triangular_arb`
and :func:`truncnorm_arb` build them from exact rational parameters (:func:`rational`);
``enclosures(name)`` is ``enclosures_for(arb_density(name), bracket=INITIAL_BRACKET)``.

Independence: nothing here imports :mod:`numerics`; the densities are re-encoded from the
paper's text (exact rationals, or :math:`\sigma = 3/10` for D3). Only :func:`check_numerics`
imports :mod:`numerics`, to compare its float64 output with the balls.

How the pole is handled (:math:`1 + bK = K(b - s)`, :math:`s = b_{\rm sing}(K) = -1/K`)
-------------------------------------------------------------------------------------------
*Piecewise polynomial* :math:`\rho` (D1, D2, D4; D4 split at its kink :math:`b = 1`, and
:math:`s \ne 1` is checked): on each piece :math:`[a, c]` divide exactly,
:math:`p(b) = q(b)(b-s) + p(s)`, so

.. math:: \mathrm{PV}\!\int_a^c \frac{p(b)}{b-s}\,db = \int_a^c q(b)\,db + p(s)\log\Big|\frac{c-s}{a-s}\Big|,

valid whether or not :math:`s \in (a, c)`; and with the Taylor shift
:math:`p(b) = \sum_j d_j (b-s)^j`,

.. math:: \int_a^c p(b)\log|b-s|\,db = \sum_j d_j\big[F_j(c-s) - F_j(a-s)\big],\qquad
          F_j(t) = \frac{t^{j+1}}{j+1}\Big(\log|t| - \frac{1}{j+1}\Big)

(:math:`F_j` is continuous at :math:`t = 0`, so the formula holds across the pole).

*Truncated normal* (D3, :math:`\rho` entire): with :math:`F = b\rho` or :math:`F = g`,

.. math:: \mathrm{PV}\!\int \frac{F(b)}{b-s}\,db = \int_\gamma \frac{F(b)-F(s)}{b-s}\,db
          + F(s)\log\frac{b_{\max}-s}{s-b_{\min}},

where the subtracted integrand is *entire* in :math:`b` (removable singularity), so by
Cauchy's theorem its real-axis integral equals the integral along the polygon
:math:`\gamma: b_{\min} \to s_0 - i d \to b_{\max}` (:math:`s_0` = midpoint of the ball
:math:`s`, :math:`d` = :data:`CONTOUR_DEPTH`), which stays a distance :math:`\ge 0.18`
from the pole. ``acb.integral`` then gives a rigorous enclosure (the integrand is
meromorphic, so any box touching the pole yields a non-finite ball and is bisected).
Cross-check (:func:`pv_contour_residue`): for a path passing *below* the pole, the small
semicircle is traversed counter-clockwise through angle :math:`\pi`, so
:math:`\int_\gamma F/(b-s)\,db = \mathrm{PV} + i\pi F(s)`
(e.g. :math:`F = 1`: :math:`\int_\gamma db/(b-s) = \log\frac{b_{\max}-s}{s-b_{\min}} + i\pi`).
For :math:`J`: :math:`\ell(b) = \log(i(b-s)) - i\pi/2` is analytic off the upward ray
:math:`s + i[0, \infty)`, equals :math:`\log|b-s|` for real :math:`b > s` and
:math:`\log|b-s| - i\pi` for real :math:`b < s`; the singularity at :math:`s` is integrable,
so :math:`\int_{b_{\min}}^{b_{\max}}\rho\log|b-s|\,db = \mathrm{Re}\int_\gamma \rho\,\ell\,db`
(and :math:`\mathrm{Im} = -\pi\int_{b_{\min}}^{s}\rho`, checked in the tests). The log is
called with ``analytic=`` forwarded, as ``acb.integral`` requires for branch cuts.

Certified root
--------------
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

Example
-------
>>> from proofs_checks.arb_enclosures import enclosures
>>> e = enclosures("D1")
>>> e.k_star_rad <= 1e-20, bool(e.grad_lo < 0), bool(e.grad_hi > 0), bool(e.hessian > 0)
(True, True, True, True)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import flint
from flint import acb, arb, fmpq

from proofs_checks.result import CheckResult

__all__ = [
    "ALL_CHECKS",
    "CONTOUR_DEPTH",
    "DENSITY_NAMES",
    "Enclosure",
    "KSTAR_HALF_WIDTH",
    "PREC",
    "TARGET_RADIUS",
    "ULP_TOLERANCE",
    "arb_density",
    "ball_distance_ulp",
    "beta_arb",
    "check_numerics",
    "check_radii",
    "enclosures",
    "enclosures_for",
    "pv_contour_residue",
    "rational",
    "triangular_arb",
    "truncnorm_arb",
    "uniform_arb",
    "run_all",
]

PREC = 200
"""Working precision in bits (about 60 digits): far above the 1e-20 target."""

TARGET_RADIUS = 1e-20
"""Largest admissible ball radius for every certified quantity (the brief's requirement)."""

KSTAR_HALF_WIDTH = 1e-40
"""First half-width tried for the certified K* bracket: well above the 2^-200 noise of G."""

COARSE_WIDTH = 1e-2
"""Width at which certified bisection hands over to Newton."""

INITIAL_BRACKET = ("-1.9", "-0.7")
"""Starting bracket inside (-1/b_min, -1/b_max) = (-2, -2/3); G -> -inf / +inf at the ends."""

CONTOUR_DEPTH = fmpq(1, 4)
"""Depth d of the vertex s0 - i d of the D3 contour: keeps the path >= 0.18 from the pole."""

ULP_TOLERANCE = 4.0
"""numerics' float64 values must lie within 4 ulp of the ball: a few roundings in float64."""

NEWTON_MAX_ITER = 60
"""Newton converges quadratically from the coarse bracket; 60 is a generous cap."""

SCAN_POLES = 64
"""Interior poles (equally spaced, exact rationals) scanned for the first certified sign change of G
when :func:`enclosures_for` is given no bracket."""

MAX_INTEGER_SHAPE = 40
"""Largest Beta shape accepted by :func:`beta_arb` (degree a + b - 2 <= 78 keeps the exact
expansion and its Arb evaluation cheap and well conditioned at 200 bits)."""

DENSITY_NAMES = ("D1", "D2", "D3", "D4")

_LO, _HI = fmpq(1, 2), fmpq(3, 2)
_REF_KSTAR = "sec. 6 Setup; sec. 2.2 eq. (pv_foc)"
_REF_HESS = "sec. 6 Setup; thm:hessian-decomposition eq. (hess_Kstar)"
_REF_JSTAR = "sec. 6 Setup; sec. 2.1 eq. (cost_param) at K*"


# --------------------------------------------------------------------------------------
# exact polynomial helpers (coefficients in increasing powers, fmpq)
# --------------------------------------------------------------------------------------
Poly = tuple  # tuple[fmpq, ...]


def _poly_mul_x(p: Poly) -> Poly:
    return (fmpq(0),) + tuple(p)


def _poly_deriv(p: Poly) -> Poly:
    return tuple(k * p[k] for k in range(1, len(p))) or (fmpq(0),)


def _poly_eval(p: Sequence, x):
    acc = arb(0)
    for coef in reversed(p):
        acc = acc * x + arb(coef)
    return acc


def _synthetic_division(p: Sequence, s: arb) -> tuple[list, arb]:
    """p(b) = q(b)(b - s) + r with r = p(s); returns (q coefficients, r)."""
    n = len(p) - 1
    if n == 0:
        return [], arb(p[0])
    q = [arb(0)] * n
    q[n - 1] = arb(p[n])
    for k in range(n - 1, 0, -1):
        q[k - 1] = arb(p[k]) + s * q[k]
    return q, arb(p[0]) + s * q[0]


def _taylor_shift(p: Sequence, s: arb) -> list:
    """Coefficients d_j with p(b) = sum_j d_j (b - s)^j (repeated synthetic division)."""
    coeffs = [arb(c) for c in p]
    out = []
    while coeffs:
        q, r = _synthetic_division(coeffs, s)
        out.append(r)
        coeffs = q
    return out


def _pv_cauchy_poly(p: Poly, a: fmpq, c: fmpq, s: arb) -> arb:
    """PV int_a^c p(b)/(b - s) db = int_a^c q + p(s) log|(c - s)/(a - s)| (exact division)."""
    q, r = _synthetic_division(p, s)
    aa, cc = arb(a), arb(c)
    integral_q = arb(0)
    for k, qk in enumerate(q):
        integral_q += qk * (cc ** (k + 1) - aa ** (k + 1)) / (k + 1)
    return integral_q + r * (abs(cc - s) / abs(aa - s)).log()


def _log_moment_poly(p: Poly, a: fmpq, c: fmpq, s: arb) -> arb:
    """int_a^c p(b) log|b - s| db via the Taylor shift and F_j(t) = t^{j+1}/(j+1)(log|t| - 1/(j+1))."""
    d = _taylor_shift(p, s)

    def antiderivative(t: arb, j: int) -> arb:
        return t ** (j + 1) / (j + 1) * (abs(t).log() - arb(1) / (j + 1))

    ta, tc = arb(a) - s, arb(c) - s
    return sum((dj * (antiderivative(tc, j) - antiderivative(ta, j)) for j, dj in enumerate(d)), arb(0))


def _poly_integral(p: Poly, a: fmpq, c: fmpq) -> arb:
    return sum((arb(pk) * (arb(c) ** (k + 1) - arb(a) ** (k + 1)) / (k + 1) for k, pk in enumerate(p)), arb(0))


# --------------------------------------------------------------------------------------
# densities re-encoded from the paper (sec. 6 Setup), independent of numerics
# --------------------------------------------------------------------------------------
class ArbDensity:
    """A density on [b_min, b_max] = [1/2, 3/2] with rigorous PV / log-moment primitives.

    Subclasses provide ``pv_cauchy(which, s)`` = PV int F(b)/(b - s) db for
    ``which`` in {"f", "g"} (F = b rho or g = (b^2 rho)'), ``log_moment(s)`` =
    int rho log|b - s| db, ``mass()`` = int rho, and ``rho_at(b)``. The objects of the paper
    then follow from 1 + bK = K (b - s):

    * G(K) = (1/K) PV int f/(b - s)                     (eq. pv_foc)
    * H(K) = B_0(K) - (1/K^2) PV int g/(b - s)          (eq. hess_Kstar)
    * J(K) = log|K| * mass + int rho log|b - s|         (eq. cost_param)
    """

    name: str = ""
    lo: fmpq = _LO
    hi: fmpq = _HI

    def pv_cauchy(self, which: str, s: arb) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def log_moment(self, s: arb) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def mass(self) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def rho_at(self, b: arb) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def rho_end(self, which: str) -> arb:
        """rho at b_min (``"lo"``) or b_max (``"hi"``), the one-sided value inside the support."""
        return self.rho_at(arb(self.lo if which == "lo" else self.hi))

    # ---- the paper's objects -----------------------------------------------------
    def _pole(self, K: arb) -> arb:
        s = -1 / K
        if not (s > arb(self.lo) and s < arb(self.hi)):
            raise ValueError(f"K must satisfy b_sing(K) = -1/K in ({self.lo}, {self.hi}), got K = {K}")
        return s

    def grad(self, K: arb) -> arb:
        """G(K) = PV int b rho(b)/(1 + bK) db (eq. pv_foc, prop:non-lebesgue-gradient(b))."""
        s = self._pole(K)
        return self.pv_cauchy("f", s) / K

    def hessian(self, K: arb) -> arb:
        """H(K) = B_0(K) + I_0(K) of eq. (hess_Kstar) (thm:hessian-decomposition)."""
        s = self._pole(K)
        lo, hi = arb(self.lo), arb(self.hi)
        boundary = (self.rho_end("hi") * hi**2 / (1 + hi * K) - self.rho_end("lo") * lo**2 / (1 + lo * K)) / K
        integral = -self.pv_cauchy("g", s) / (K * K)
        return boundary + integral

    def cost(self, K: arb) -> arb:
        """J(K) = int rho log|1 + bK| db (eq. cost_param) = log|K| mass + int rho log|b - s|."""
        s = self._pole(K)
        return abs(K).log() * self.mass() + self.log_moment(s)


class PiecewisePolynomialDensity(ArbDensity):
    """rho = p_i(b) on pieces [a_i, c_i] (exact fmpq coefficients); closed forms in log."""

    def __init__(self, name: str, pieces: Sequence[tuple[fmpq, fmpq, Poly]]):
        self.name = name
        self.pieces = tuple(pieces)
        self.lo, self.hi = self.pieces[0][0], self.pieces[-1][1]
        self._f = tuple(_poly_mul_x(p) for _, _, p in self.pieces)
        self._g = tuple(_poly_deriv(_poly_mul_x(_poly_mul_x(p))) for _, _, p in self.pieces)

    def _check_not_at_kink(self, s: arb) -> None:
        for a, _, _ in self.pieces[1:]:
            if s.overlaps(arb(a)):
                raise ValueError(f"pole s = {s} touches the kink b = {a} of {self.name}")

    def pv_cauchy(self, which: str, s: arb) -> arb:
        self._check_not_at_kink(s)
        polys = self._f if which == "f" else self._g
        return sum((_pv_cauchy_poly(p, a, c, s) for (a, c, _), p in zip(self.pieces, polys)), arb(0))

    def log_moment(self, s: arb) -> arb:
        self._check_not_at_kink(s)
        return sum((_log_moment_poly(p, a, c, s) for a, c, p in self.pieces), arb(0))

    def mass(self) -> arb:
        return sum((_poly_integral(p, a, c) for a, c, p in self.pieces), arb(0))

    def rho_end(self, which: str) -> arb:
        # the support ends need not be dyadic (arb(9/5) is a ball): use the end pieces directly
        if which == "lo":
            a, _, p = self.pieces[0]
        else:
            _, a, p = self.pieces[-1]
        return _poly_eval(p, arb(a))

    def rho_at(self, b: arb) -> arb:
        # the endpoints are exact, so pick the piece by exact comparison
        for a, c, p in self.pieces:
            if arb(a) <= b and b <= arb(c):
                return _poly_eval(p, b)
        raise ValueError(f"b = {b} is not inside a single piece of {self.name}")


class TruncatedNormalDensity(ArbDensity):
    """rho = exp(-(b - mu)^2/(2 sigma^2))/Z on [lo, hi]; Z by arb erf; PV and log by contours."""

    def __init__(self, name: str, mu: fmpq, sigma: fmpq, lo: fmpq, hi: fmpq, depth: fmpq = CONTOUR_DEPTH):
        self.name, self.mu, self.sigma, self.lo, self.hi = name, mu, sigma, lo, hi
        self.depth = depth

    def _consts(self) -> tuple[arb, arb, arb]:
        mu, sig = arb(self.mu), arb(self.sigma)
        root2s = sig * arb(2).sqrt()
        z = sig * (arb.pi() / 2).sqrt() * (((arb(self.hi) - mu) / root2s).erf() - ((arb(self.lo) - mu) / root2s).erf())
        return mu, sig, z

    def _rho(self, b):
        mu, sig, z = self._consts()
        return (-((b - mu) ** 2) / (2 * sig * sig)).exp() / z

    def _F(self, which: str) -> Callable:
        mu, sig, z = self._consts()
        two_sig2 = 2 * sig * sig

        def rho(b):
            return (-((b - mu) ** 2) / two_sig2).exp() / z

        if which == "f":
            return lambda b: b * rho(b)
        # g = 2 b rho + b^2 rho',  rho' = -(b - mu)/sigma^2 rho
        return lambda b: rho(b) * (2 * b - b * b * (b - mu) / (sig * sig))

    def _contour_vertex(self, s: arb) -> acb:
        return acb(s.mid(), -arb(self.depth))

    def _path_integral(self, integrand: Callable, s: arb) -> acb:
        v = self._contour_vertex(s)
        lo, hi = acb(arb(self.lo)), acb(arb(self.hi))
        return acb.integral(integrand, lo, v) + acb.integral(integrand, v, hi)

    def pv_cauchy(self, which: str, s: arb) -> arb:
        F = self._F(which)
        s_c = acb(s)
        Fs = F(s_c)
        total = self._path_integral(lambda b, analytic: (F(b) - Fs) / (b - s_c), s)
        if not total.imag.contains(0):
            raise ArithmeticError(f"imaginary part of an entire real integrand is {total.imag}, not 0")
        lo, hi = arb(self.lo), arb(self.hi)
        return total.real + Fs.real * ((hi - s) / (s - lo)).log()

    def pv_contour_residue(self, which: str, s: arb) -> arb:
        """Cross-check: PV int F/(b - s) = int_gamma F/(b - s) db - i pi F(s), path below the pole."""
        F = self._F(which)
        s_c = acb(s)
        total = self._path_integral(lambda b, analytic: F(b) / (b - s_c), s) - acb(0, 1) * arb.pi() * F(s_c)
        if not total.imag.contains(0):
            raise ArithmeticError(f"residue-corrected contour integral has imaginary part {total.imag}")
        return total.real

    def log_moment_complex(self, s: arb) -> acb:
        """int_gamma rho(b) [log(i(b - s)) - i pi/2] db; Re = int rho log|b - s|, Im = -pi P(B < s)."""
        s_c = acb(s)
        shift = acb(0, 1) * arb.pi() / 2
        i = acb(0, 1)
        return self._path_integral(lambda b, analytic: self._rho(b) * ((i * (b - s_c)).log(analytic=analytic) - shift), s)

    def log_moment(self, s: arb) -> arb:
        return self.log_moment_complex(s).real

    def mass(self) -> arb:
        return arb(1)  # Z is the exact normalizer (erf formula), so int rho = 1 identically

    def rho_at(self, b: arb) -> arb:
        return self._rho(b)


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
        return PiecewisePolynomialDensity("D1", [(_LO, _HI, (fmpq(1),))])
    if key == "D2":  # 6 (b - 1/2)(3/2 - b) = -9/2 + 12 b - 6 b^2
        return PiecewisePolynomialDensity("D2", [(_LO, _HI, (fmpq(-9, 2), fmpq(12), fmpq(-6)))])
    if key == "D3":
        return TruncatedNormalDensity("D3", fmpq(1), fmpq(3, 10), _LO, _HI)
    if key == "D4":
        one = fmpq(1)
        return PiecewisePolynomialDensity(
            "D4", [(_LO, one, (fmpq(-2), fmpq(4))), (one, _HI, (fmpq(6), fmpq(-4)))]
        )
    raise ValueError(f"name must be one of {DENSITY_NAMES}, got {name!r}")


# --------------------------------------------------------------------------------------
# Arb densities from a family specification (exact rational parameters)
# --------------------------------------------------------------------------------------
def rational(x: object, name: str = "parameter") -> fmpq:
    """An exact fmpq from an int, a Fraction, an fmpq or a decimal / fraction string ('0.3', '3/10').

    Floats are refused (a binary float is not the decimal the user typed): pass the text.

    >>> rational("0.3") == fmpq(3, 10), rational("7/4") == fmpq(7, 4)
    (True, True)
    """
    from fractions import Fraction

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


def _poly_mul(p: Poly, q: Poly) -> Poly:
    out = [fmpq(0)] * (len(p) + len(q) - 1)
    for i, pi in enumerate(p):
        for j, qj in enumerate(q):
            out[i + j] += pi * qj
    return tuple(out)


def _poly_pow(p: Poly, k: int) -> Poly:
    out: Poly = (fmpq(1),)
    for _ in range(k):
        out = _poly_mul(out, p)
    return out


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
    p = _poly_mul(_poly_pow(t, ia - 1), _poly_pow(one_minus_t, ib - 1))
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


# --------------------------------------------------------------------------------------
# certified root
# --------------------------------------------------------------------------------------
def _sign(x: arb) -> int:
    if x > 0:
        return 1
    if x < 0:
        return -1
    return 0


def _kinks(dens: ArbDensity) -> tuple[arb, ...]:
    if isinstance(dens, PiecewisePolynomialDensity):
        return tuple(arb(p[0]) for p in dens.pieces[1:])
    return ()


def _on_kink(dens: ArbDensity, K: arb) -> bool:
    s = -1 / K
    return any(s.overlaps(k) for k in _kinks(dens))


def _to_arb(x: object) -> arb:
    if isinstance(x, arb):
        return x
    if isinstance(x, float):
        return arb(repr(x))  # a bracket end need not be exact; the certificate re-checks the signs
    return arb(x)


def _scan_bracket(dens: ArbDensity) -> tuple[arb, arb]:
    """First certified sign change - -> + of G over poles lo + j L/(SCAN_POLES + 1) (K increasing),
    extended by poles lo + L 2^-k and hi - L 2^-k (k = 7..40) when the grid shows none."""
    lo, hi = fmpq(dens.lo), fmpq(dens.hi)
    L = hi - lo
    grid = [lo + L * fmpq(j, SCAN_POLES + 1) for j in range(1, SCAN_POLES + 1)]

    def changes(poles: list) -> list:
        ks = [(-1 / arb(p)).mid() for p in sorted(set(poles))]
        ks = [k for k in ks if not _on_kink(dens, k)]
        sg = [_sign(dens.grad(k)) for k in ks]
        if 0 in sg:
            k0 = ks[sg.index(0)]
            raise ArithmeticError(f"{dens.name}: sign of G({k0}) not certified at {PREC} bits")
        return [(ks[i], ks[i + 1]) for i in range(len(ks) - 1) if sg[i] == -1 and sg[i + 1] == 1]

    found = changes(grid)
    if not found:
        edges = [lo + L * fmpq(1, 2**k) for k in range(7, 41)] + [hi - L * fmpq(1, 2**k) for k in range(7, 41)]
        found = changes(grid + edges)
    if not found:
        raise ArithmeticError(f"{dens.name}: no certified sign change - -> + of G for poles inside ({lo}, {hi})")
    if len(found) > 1:
        raise ArithmeticError(
            f"{dens.name}: {len(found)} certified sign changes - -> + of G (several local minima); pass bracket= to pick one: "
            + ", ".join(f"[{x.str(8)}, {y.str(8)}]" for x, y in found)
        )
    return found[0]


def _certified_bracket(dens: ArbDensity, bracket: Optional[tuple] = None, width: float = COARSE_WIDTH) -> tuple[arb, arb]:
    if bracket is None:
        a, b = _scan_bracket(dens)
        label = "the scan"
    else:
        a, b = (_to_arb(x).mid() for x in bracket)
        label = str(bracket)
    sa, sb = _sign(dens.grad(a)), _sign(dens.grad(b))
    if not (sa == -1 and sb == 1):
        raise ArithmeticError(f"{dens.name}: no certified sign change of G on {label} (signs {sa}, {sb})")
    while b - a > width:
        m = ((a + b) / 2).mid()
        if _on_kink(dens, m):
            m = ((2 * a + b) / 3).mid()  # never evaluate with the pole exactly on a kink
        sm = _sign(dens.grad(m))
        if sm == 0:
            raise ArithmeticError(f"{dens.name}: sign of G({m}) not certified at {PREC} bits")
        a, b = (m, b) if sm < 0 else (a, m)
    return a, b


def _newton(dens: ArbDensity, a: arb, b: arb) -> arb:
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


def _mid_str(x: arb, digits: int = 30) -> str:
    return x.mid().str(digits, radius=False)


def _rad_up(x: arb) -> float:
    r = float(x.rad())
    return math.nextafter(r, math.inf) if r > 0 else r


@functools.lru_cache(maxsize=None)
def enclosures(name: str) -> Enclosure:
    """Certified balls of K*, H(K*) (eq. hess_Kstar) and J* for D1-D4 (cached per process).

    Raises ArithmeticError if a sign or the Hessian positivity cannot be certified with a
    radius <= TARGET_RADIUS, ValueError for an unknown name.

    >>> e = enclosures("D2"); e.hessian > 0
    True
    """
    return enclosures_for(arb_density(name), bracket=INITIAL_BRACKET)


def enclosures_for(dens: ArbDensity, bracket: Optional[tuple] = None) -> Enclosure:
    """Certified balls of K*, H(K*) (eq. hess_Kstar) and J* for any :class:`ArbDensity`.

    ``bracket`` = (K_lo, K_hi) (strings, fmpq or arb; certified G(K_lo) < 0 < G(K_hi) required);
    by default the first certified sign change - -> + of G over SCAN_POLES interior poles (an
    ArithmeticError names every bracket if there are several: several local minima).  Then
    certified bisection, Newton on midpoints and the certificate of the module docstring.

    >>> e = enclosures_for(beta_arb(2, 5, "0.3", "1.8")); e.k_star_rad <= TARGET_RADIUS
    True
    """
    if not isinstance(dens, ArbDensity):
        raise ValueError(f"dens must be an ArbDensity, got {type(dens).__name__}")
    with flint.ctx.workprec(PREC):
        a, b = _certified_bracket(dens, bracket)
        try:
            m = _newton(dens, a, b)
        except ArithmeticError:  # Newton left a wide bracket: shrink it and retry once
            a, b = _certified_bracket(dens, (a, b), width=COARSE_WIDTH * 1e-6)
            m = _newton(dens, a, b)
        r = arb(KSTAR_HALF_WIDTH)
        while True:
            k_lo, k_hi = (m - r).mid(), (m + r).mid()
            g_lo, g_hi = dens.grad(k_lo), dens.grad(k_hi)
            k_ball = k_lo.union(k_hi)  # exact: contains [k_lo, k_hi] whatever the rounding of m -+ r
            h_box = dens.hessian(k_ball)
            if g_lo < 0 and g_hi > 0 and h_box > 0:
                break
            r = r * 100000
            if r > TARGET_RADIUS:
                raise ArithmeticError(
                    f"{dens.name}: cannot certify K* with radius <= {TARGET_RADIUS}: G(lo)={g_lo}, G(hi)={g_hi}, H={h_box}"
                )
        j_ball = dens.cost(k_ball)
        method = (
            "python-flint Arb: closed-form PV/log integrals of piecewise polynomials"
            if isinstance(dens, PiecewisePolynomialDensity)
            else "python-flint Arb: acb.integral on a contour below the pole (subtracted PV, log branch)"
        ) + f"; certified sign change of G and H > 0 on the bracket; {PREC} bits"
        return Enclosure(
            name=dens.name,
            k_star=k_ball,
            hessian=h_box,
            j_star=j_ball,
            b_sing=-1 / k_ball,
            k_star_mid=_mid_str(k_ball),
            k_star_rad=_rad_up(k_ball),
            hessian_mid=_mid_str(h_box),
            hessian_rad=_rad_up(h_box),
            j_star_mid=_mid_str(j_ball),
            j_star_rad=_rad_up(j_ball),
            bracket=(_mid_str(k_lo, 50), _mid_str(k_hi, 50)),
            grad_lo=g_lo,
            grad_hi=g_hi,
            hessian_on_bracket=h_box,
            prec=PREC,
            method=method,
        )


# --------------------------------------------------------------------------------------
# checks
# --------------------------------------------------------------------------------------
def ball_distance_ulp(value: float, ball: arb) -> float:
    """Distance from the float ``value`` to the ball, in units of ulp(value) (0 if inside).

    >>> from flint import arb
    >>> ball_distance_ulp(1.0, arb(1))
    0.0
    """
    if not math.isfinite(value):
        return math.inf
    with flint.ctx.workprec(PREC):
        gap = (abs(arb(value) - ball.mid()) - ball.rad()).upper()
        gap_f = float(gap)
    return max(0.0, gap_f) / math.ulp(value)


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


def check_numerics(name: str, numerics_result: Optional[object] = None) -> list[CheckResult]:
    """Compare numerics.k_star(rho) (float64) with the balls: distance <= ULP_TOLERANCE ulp.

    ``numerics_result`` (an object with .k_star, .hessian, .j_star) may be passed to test the
    check itself; by default numerics is imported here (the only place it is).
    """
    e = enclosures(name)
    if numerics_result is None:
        import numerics  # comparison step only: the enclosures never use numerics

        numerics_result = numerics.k_star(numerics.paper_density(e.name))
    dens = arb_density(e.name)
    k_float = float(getattr(numerics_result, "k_star"))
    with flint.ctx.workprec(PREC):
        # the same objects at numerics' own float K*: separates evaluation error from root error
        try:
            at_own_k = {"hessian": dens.hessian(arb(k_float)), "j_star": dens.cost(arb(k_float))}
        except ValueError:
            at_own_k = {}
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
    def run() -> list[CheckResult]:
        return check_radii(name) + check_numerics(name)

    run.__name__ = f"arb_{name}"
    return run


ALL_CHECKS: tuple[Callable[[], list[CheckResult]], ...] = tuple(_checks_for(n) for n in DENSITY_NAMES)
"""One zero-argument callable per density, each returning its CheckResult records."""


def run_all() -> list[CheckResult]:
    """Every Arb check (radii, root certificates, numerics within 4 ulp) for D1-D4."""
    return [r for check in ALL_CHECKS for r in check()]
