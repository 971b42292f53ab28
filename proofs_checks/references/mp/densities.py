"""Gain densities evaluated in mpmath, from exact parameters (sec. 6 Setup; SM5).

An :class:`MpDensity` stores its family and parameters *exactly* (decimal strings,
``Fraction``, ints or floats at their binary value) and evaluates rho and rho' at the
precision in force, so a float64 :class:`numerics.Density` and an :class:`MpDensity` built
from the same floats describe the same channel bit for bit.  Families (the same spec as
:attr:`numerics.Density.family` / ``.params``):

* ``uniform`` ``()``: rho = 1/L on [lo, hi], L = hi - lo;
* ``beta`` ``(a, b)``: rho = t^(a-1) (1-t)^(b-1) / (L B(a, b)), t = (b - lo)/L, a, b >= 1;
* ``truncnorm`` ``(mu, sigma)``: rho = exp(-(b-mu)^2/(2 sigma^2)) / (sigma Z sqrt(2 pi)),
  Z = Phi((hi-mu)/sigma) - Phi((lo-mu)/sigma);
* ``triangular`` ``(apex,)``: height 2/L at the apex, a kink of rho there if interior.

>>> import mpmath
>>> d2 = mp_density("D2")
>>> with mpmath.workdps(20):
...     print(d2.pdf(mpmath.mpf(1)), d2.dpdf(mpmath.mpf(1)))     # 6 (b - 1/2)(3/2 - b) at its top
1.5 0.0
>>> len(mp_density_from_spec("triangular", ("0.7",), "0.5", "2").kinks)   # the interior apex
1
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Optional

import mpmath
from mpmath import mpf
from mpmath.libmp import fzero, mpf_div, mpf_exp, mpf_gt, mpf_lt, mpf_mul, mpf_neg, mpf_pow, mpf_pow_int, mpf_sub

from proofs_checks.references.mp.lowlevel import ONE, TWO, make_mpf
from proofs_checks.references.mp.precision import Exact, exact_key, to_mpf

__all__ = [
    "MpDensity",
    "uniform",
    "beta",
    "truncated_normal",
    "triangular",
    "mp_density",
    "mp_density_from_spec",
]


@dataclass(frozen=True)
class MpDensity:
    """A gain density on ``[lo, hi]`` whose pdf is evaluated in mpmath.

    ``family`` is one of ``"uniform"``, ``"beta"`` (params ``(a, b)``),
    ``"truncnorm"`` (params ``(mu, sigma)``), ``"triangular"`` (params ``(apex,)``).
    Parameters are stored exactly (strings, Fractions, ints or floats), and
    converted at the precision in force when :meth:`pdf` is called.
    """

    name: str
    family: str
    params: tuple
    lo_: Exact
    hi_: Exact

    # -- support & breakpoints (at the current precision) ---------------
    @cached_property
    def _by_prec(self) -> dict:
        """(lo, hi, normalizing constant, params) as mpf, per precision (bits): the pdf is
        evaluated ~10^5 times per integral, the conversions are done once (mpf is immutable)."""
        return {}

    def _at_prec(self) -> tuple:
        pr = mpmath.mp.prec
        v = self._by_prec.get(pr)
        if v is None:
            lo, hi, P = to_mpf(self.lo_), to_mpf(self.hi_), tuple(to_mpf(p) for p in self.params)
            v = (lo, hi, self._const(), P, _derived(self.family, lo, hi, P))
            self._by_prec[pr] = v
        return v

    @cached_property
    def _raw_by_prec(self) -> dict:
        """:meth:`_at_prec`'s constants as mpmath's raw (sign, man, exp, bc) tuples, per precision (:meth:`pdf_raw`)."""
        return {}

    def _raw_at_prec(self) -> tuple:
        pr = mpmath.mp.prec
        v = self._raw_by_prec.get(pr)
        if v is None:
            lo, hi, c, P, B = self._at_prec()
            if self.family == "beta":
                B = (B[0]._mpf_,) + tuple((e[0]._mpf_, e[1], e[2]) for e in B[1:])
            elif B is not None:
                B = tuple(x._mpf_ for x in B)
            v = (lo._mpf_, hi._mpf_, c._mpf_, tuple(p._mpf_ for p in P), B)
            self._raw_by_prec[pr] = v
        return v

    @property
    def lo(self) -> mpf:
        return self._at_prec()[0]

    @property
    def hi(self) -> mpf:
        return self._at_prec()[1]

    @property
    def kinks(self) -> tuple[mpf, ...]:
        """Interior points where rho' jumps (the apex of a triangular density)."""
        if self.family == "triangular":
            apex = to_mpf(self.params[0])
            if self.lo < apex < self.hi:
                return (apex,)
        return ()

    @property
    def breakpoints(self) -> tuple[mpf, ...]:
        return (self.lo, *self.kinks, self.hi)

    @property
    def endpoint_singular(self) -> bool:
        """rho' has an (integrable) algebraic singularity at an endpoint: Beta with a or b non-integer."""
        if self.family != "beta":
            return False
        with mpmath.workdps(30):
            return any(to_mpf(p) != mpmath.floor(to_mpf(p)) for p in self.params)

    def cache_key(self) -> tuple:
        return (self.family, tuple(exact_key(p) for p in self.params), exact_key(self.lo_), exact_key(self.hi_))

    # -- pdf and its derivative ------------------------------------------
    def _const(self) -> mpf:
        """Normalizing constant, cached per precision."""
        return _norm_const(self.cache_key(), mpmath.mp.prec)

    def pdf(self, b: mpf) -> mpf:
        """rho(b) (zero outside ``[lo, hi]``): :meth:`pdf_raw` for an mpf ``b`` (the same digits), else the formula."""
        if type(b) is mpf:
            prec, rnd = mpmath.mp._prec_rounding
            return make_mpf(self.pdf_raw(b._mpf_, prec, rnd))
        return self._pdf_formula(b)

    def pdf_raw(self, b: tuple, prec: int, rnd: str) -> tuple:
        """rho(b) for the raw value ``b`` (an mpf's ``_mpf_``) at ``(prec, rnd)``, which must be
        ``mpmath.mp._prec_rounding``: the operations of :meth:`_pdf_formula`, in its order, in mpmath's
        low-level arithmetic (:mod:`~proofs_checks.references.mp.lowlevel`), so the same digits.
        A raw tuple in and out: the quadrature integrands call it ~10^6 times per audit."""
        lo, hi, c, P, B = self._raw_at_prec()
        if mpf_lt(b, lo) or mpf_gt(b, hi):
            return fzero
        f = self.family
        if f == "uniform":
            return c
        if f == "beta":
            t = mpf_div(mpf_sub(b, lo, prec, rnd), B[0], prec, rnd)
            return mpf_mul(mpf_mul(c, _pow_raw(t, B[1], prec, rnd), prec, rnd), _pow_raw(mpf_sub(ONE, t, prec, rnd), B[2], prec, rnd), prec, rnd)
        if f == "truncnorm":
            mu, sg = P
            z = mpf_div(mpf_sub(b, mu, prec, rnd), sg, prec, rnd)
            return mpf_mul(c, mpf_exp(mpf_div(mpf_neg(mpf_mul(z, z, prec, rnd), prec, rnd), TWO, prec, rnd), prec, rnd), prec, rnd)
        if f == "triangular":
            (apex,) = P
            if mpf_lt(b, apex):
                return mpf_div(mpf_mul(c, mpf_sub(b, lo, prec, rnd), prec, rnd), B[0], prec, rnd)
            if mpf_gt(b, apex) or apex == hi:
                return mpf_div(mpf_mul(c, mpf_sub(hi, b, prec, rnd), prec, rnd), B[1], prec, rnd) if mpf_lt(apex, hi) else c
            return c
        raise ValueError(f"unknown family {f!r}")  # pragma: no cover

    def _pdf_formula(self, b: mpf) -> mpf:
        """rho(b) by mpf arithmetic (any numeric ``b``): the formulas of the module docstring."""
        lo, hi, c, P, B = self._at_prec()
        if b < lo or b > hi:
            return mpf(0)
        f = self.family
        if f == "uniform":
            return c
        if f == "beta":
            L, e1, e2 = B[0], B[1], B[2]
            t = (b - lo) / L
            return c * _pow_term(t, e1) * _pow_term(1 - t, e2)
        if f == "truncnorm":
            mu, sg = P
            z = (b - mu) / sg
            return c * mpmath.exp(-(z * z) / 2)  # z * z: the digits of z ** 2 (one rounding of the exact square)
        if f == "triangular":
            (apex,) = P
            if b < apex:
                return c * (b - lo) / B[0]
            if b > apex or apex == hi:
                return c * (hi - b) / B[1] if apex < hi else c
            return c
        raise ValueError(f"unknown family {f!r}")  # pragma: no cover

    def dpdf(self, b: mpf) -> mpf:
        """rho'(b); the right derivative at a kink (the left one at ``hi``)."""
        lo, hi, c, P, B = self._at_prec()
        if b < lo or b > hi:
            return mpf(0)
        f = self.family
        if f == "uniform":
            return mpf(0)
        if f == "beta":
            L, e1, e2, e3, e4 = B
            t = (b - lo) / L
            left = 0 if e1[2] else e1[0] * _pow_term(t, e3) * _pow_term(1 - t, e2)
            right = 0 if e2[2] else e2[0] * _pow_term(t, e1) * _pow_term(1 - t, e4)
            return c * (left - right) / L
        if f == "truncnorm":
            mu, sg = P
            return -(b - mu) / B[0] * self.pdf(b)
        if f == "triangular":
            (apex,) = P
            if b < apex or (b == apex and apex == hi):
                return c / B[0]
            return -c / B[1]
        raise ValueError(f"unknown family {f!r}")  # pragma: no cover


def _derived(family: str, lo: mpf, hi: mpf, P: tuple) -> Optional[tuple]:
    """The per-precision constants of the pdf and rho' formulas: Beta's :func:`_beta_terms`, the truncated normal's
    (sigma^2,), the triangle's (apex - lo, hi - apex); the same mpf values as computed at each call."""
    if family == "beta":
        return _beta_terms(lo, hi, P)
    if family == "truncnorm":
        return (P[1] ** 2,)
    if family == "triangular":
        return (P[0] - lo, hi - P[0])
    return None


def _beta_terms(lo: mpf, hi: mpf, P: tuple) -> tuple:
    """(L, a - 1, b - 1, a - 2, b - 2) of Beta(a, b) on [lo, hi] at the precision in force, each exponent as
    (mpf, its int when integral else None, whether it is 0): the pdf is evaluated ~10^5 times per integral,
    and these are the same mpf values (the same digits) as computed at each call."""
    a, b = P

    def term(e: mpf) -> tuple:
        return (e, int(e) if e == int(e) else None, e == 0)

    return (hi - lo, term(a - 1), term(b - 1), term(a - 2), term(b - 2))


def _pow_term(x: mpf, e: tuple) -> mpf:
    """x^e for an exponent term e of :func:`_beta_terms`, with x^0 = 1 and 0^e = 0: x^1 is x itself and an
    integral exponent goes to mpmath's integer power directly (what ``x ** mpf`` does for an integral mpf).

    0^e with e < 0 occurs only in rho' of a Beta with a or b in (1, 2): an integrable endpoint singularity.
    The endpoint itself is never a quadrature node except by rounding (a tanh-sinh node closer than one
    ulp), where its weight is negligible."""
    if e[2]:
        return mpf(1)
    if not x:
        return mpf(0)
    n = e[1]
    if n == 1:
        return x
    return x**n if n is not None else x ** e[0]


def _pow_raw(x: tuple, e: tuple, prec: int, rnd: str) -> tuple:
    """:func:`_pow_term` on raw values (``e``'s exponent raw): x ** n is mpmath's integer power, x ** e its real power."""
    if e[2]:
        return ONE
    if x == fzero:
        return fzero
    n = e[1]
    if n == 1:
        return x
    return mpf_pow_int(x, n, prec, rnd) if n is not None else mpf_pow(x, e[0], prec, rnd)


@lru_cache(maxsize=512)
def _norm_const(key: tuple, prec: int) -> mpf:
    family, params, lo_, hi_ = key
    with mpmath.workprec(prec):
        lo, hi = to_mpf(lo_), to_mpf(hi_)
        L = hi - lo
        if family == "uniform":
            return 1 / L
        if family == "beta":
            a, b = to_mpf(params[0]), to_mpf(params[1])
            return 1 / (L * mpmath.beta(a, b))
        if family == "truncnorm":
            mu, sg = to_mpf(params[0]), to_mpf(params[1])
            z = mpmath.ncdf((hi - mu) / sg) - mpmath.ncdf((lo - mu) / sg)
            return 1 / (sg * z * mpmath.sqrt(2 * mpmath.pi))
        if family == "triangular":
            return 2 / L  # the apex height
        raise ValueError(f"unknown family {family!r}")


def _check_support(lo: Exact, hi: Exact) -> None:
    with mpmath.workdps(30):
        l, h = to_mpf(lo), to_mpf(hi)
        if not l > 0:
            raise ValueError(f"support must satisfy 0 < lo (Assumption 1), got lo = {lo!r}")
        if not h > l:
            raise ValueError(f"support must satisfy lo < hi (Assumption 1), got [{lo!r}, {hi!r}]")


def uniform(lo: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """Uniform density on ``[lo, hi]``."""
    _check_support(lo, hi)
    return MpDensity(name or f"uniform@[{lo},{hi}]", "uniform", (), lo, hi)


def beta(a: Exact, b: Exact, lo: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """Beta(a, b) scaled to ``[lo, hi]``, ``a, b >= 1``."""
    _check_support(lo, hi)
    with mpmath.workdps(30):
        if not (to_mpf(a) >= 1 and to_mpf(b) >= 1):
            raise ValueError(f"Beta shapes must satisfy a >= 1 and b >= 1, got a = {a!r}, b = {b!r}")
    return MpDensity(name or f"beta({a},{b})@[{lo},{hi}]", "beta", (a, b), lo, hi)


def truncated_normal(mu: Exact, sigma: Exact, lo: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """N(mu, sigma^2) restricted to ``[lo, hi]``; normalizer by ``mpmath.ncdf``."""
    _check_support(lo, hi)
    with mpmath.workdps(30):
        if not to_mpf(sigma) > 0:
            raise ValueError(f"sigma must be positive, got {sigma!r}")
    return MpDensity(name or f"truncnorm({mu},{sigma})@[{lo},{hi}]", "truncnorm", (mu, sigma), lo, hi)


def triangular(lo: Exact, apex: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """Triangular density on ``[lo, hi]`` with apex in ``[lo, hi]`` (a kink there if interior)."""
    _check_support(lo, hi)
    with mpmath.workdps(30):
        if not to_mpf(lo) <= to_mpf(apex) <= to_mpf(hi):
            raise ValueError(f"apex must lie in [lo, hi] = [{lo}, {hi}], got {apex!r}")
    return MpDensity(name or f"triangular({lo},{apex},{hi})", "triangular", (apex,), lo, hi)


_PAPER = {
    # section 6 "Setup" and SM5 ("narrow-support uniform on [0.92, 1.08]").
    "D1": lambda: uniform("0.5", "1.5", name="D1"),
    "D2": lambda: beta(2, 2, "0.5", "1.5", name="D2"),
    "D3": lambda: truncated_normal(1, "0.3", "0.5", "1.5", name="D3"),
    "D4": lambda: triangular("0.5", 1, "1.5", name="D4"),
    "SM5": lambda: uniform("0.92", "1.08", name="SM5"),
}


def mp_density(name: str) -> MpDensity:
    """The paper's test densities (section 6 Setup; SM5), from exact decimal parameters."""
    key = str(name).upper()
    if key not in _PAPER:
        raise ValueError(f"name must be one of {tuple(_PAPER)}, got {name!r}")
    return _PAPER[key]()


def mp_density_from_spec(family: str, params: tuple, lo: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """Build a density from ``(family, params, lo, hi)``, the same spec :mod:`numerics` uses.

    ``family``/``params`` follow :attr:`numerics.Density.family` / ``.params``:
    ``"uniform"`` ``()``; ``"beta"`` ``(a, b)``; ``"truncnorm"`` ``(mu, sigma)``;
    ``"triangular"`` ``(apex,)``.  Floats are taken at their exact binary value.
    """
    params = tuple(params)
    if family == "uniform":
        return uniform(lo, hi, name)
    if family == "beta":
        return beta(params[0], params[1], lo, hi, name)
    if family == "truncnorm":
        return truncated_normal(params[0], params[1], lo, hi, name)
    if family == "triangular":
        return triangular(lo, params[0], hi, name)
    raise ValueError(f"family must be one of 'uniform', 'beta', 'truncnorm', 'triangular', got {family!r}")
