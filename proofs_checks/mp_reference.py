"""Independent high-precision (mpmath) reference for the population objects of sections 2-3.

Everything here is computed from the paper's *definitions* with mpmath's
tanh-sinh quadrature at a stated precision, by methods chosen to differ from
the float64 code under test (:mod:`numerics`, which this module never
imports):

* ``J(K)``  = integral of rho(b) log|1+bK| db (eq. cost_param), split at the
  pole b_sing = -1/K (tanh-sinh absorbs the integrable log singularity at an
  endpoint of a piece) and at the kinks of rho.
* ``J_eps(K)`` (eq. reg_cost) and its K-derivatives (Prop 3.2(a), eq. hess_raw),
  split at b_sing +- 10^j eps/|K| so that the O(eps) peak is resolved.
* the principal-value gradient (eq. pv_foc) by **subtraction of the pole**::

      PV int f(b)/(1+bK) db = (1/K) [ int (f(b)-f(b_s))/(b-b_s) db
                                      + f(b_s) log((hi-b_s)/(b_s-lo)) ],   f = b rho,

  b_s = -1/K -- a different method from a parity shell or a symmetric cutoff;
* the Hadamard finite-part Hessian by eq. (hess_Kstar): ``B_0 + I_0``,
  ``I_0 = -(1/K) PV int g/(1+bK)``, ``g = 2 b rho + b^2 rho'`` (PV again by
  subtraction), and a second, independent route: ``mpmath.diff`` of the PV
  gradient (:func:`hessian_by_diff`);
* ``K*`` by a bracketing root finder (Anderson-Bjorck) on the PV gradient.

Densities are built from exact parameters (decimal strings, ``Fraction``,
ints, or floats taken at their exact binary value), so a float64
:class:`numerics.Density` and an :class:`MpDensity` built from the same floats
describe the same channel bit for bit.

Precision is local: every public function takes ``dps`` (default 40), works
inside ``mpmath.workdps(dps + guard)`` and returns an ``mpf`` rounded to
``dps`` digits.

Example
-------
>>> from proofs_checks import mp_reference as mpr
>>> d1 = mpr.mp_density("D1")
>>> ks = mpr.k_star(d1, dps=20)
>>> bool(-1 / d1.lo < ks.k_star < -1 / d1.hi)       # its pole -1/K* lies inside the support
True
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Callable, Optional, Union

import mpmath
from mpmath import mpf

__all__ = [
    "MpDensity",
    "MpHessianParts",
    "MpKStar",
    "MpKEpsStar",
    "Exact",
    "DEFAULT_DPS",
    "uniform",
    "beta",
    "truncated_normal",
    "triangular",
    "mp_density",
    "mp_density_from_spec",
    "b_sing",
    "cost",
    "cost_eps",
    "pv_integral",
    "grad",
    "grad_eps",
    "hessian",
    "hessian_parts",
    "hessian_eps_raw",
    "boundary_term",
    "integral_term",
    "hessian_by_diff",
    "k_star",
    "k_eps_star",
    "psi_moments",
    "variance_psi",
    "abs_gradient_truncated",
    "richardson",
]

#: default working precision (decimal digits) of every public function.
DEFAULT_DPS = 40
#: guard digits added internally: quadrature and the cancellation in PV
#: subtraction / the eps-peak lose a few digits, and the result is rounded back.
GUARD_DPS = 10
#: the eps-peak splitting uses b_s +- eps/|K| * SPLIT_RATIO**j (ratio 10 keeps every
#: piece a mild, well-resolved tanh-sinh problem).
SPLIT_RATIO = 10

Exact = Union[str, int, Fraction, float, mpf]


def _num(x: Exact) -> mpf:
    """An exact parameter as an mpf at the current precision (floats at their binary value)."""
    if isinstance(x, Fraction):
        return mpf(x.numerator) / x.denominator
    if isinstance(x, bool):
        raise ValueError(f"a numeric parameter is required, got {x!r}")
    if isinstance(x, (int, float, str, mpf)):
        v = mpf(x)
        if not mpmath.isfinite(v):
            raise ValueError(f"parameter must be finite, got {x!r}")
        return v
    try:  # numpy scalars
        return mpf(float(x))
    except Exception as exc:  # pragma: no cover - defensive
        raise ValueError(f"cannot read {x!r} as an exact number") from exc


def _key(x: Exact) -> Union[str, Fraction, float, int]:
    """A hashable, exact key for a parameter (mpf as its exact repr)."""
    if isinstance(x, mpf):
        return repr(x)
    if isinstance(x, (str, int, Fraction)):
        return x
    return float(x)


# ============================================================== densities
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
    @property
    def lo(self) -> mpf:
        return _num(self.lo_)

    @property
    def hi(self) -> mpf:
        return _num(self.hi_)

    @property
    def kinks(self) -> tuple[mpf, ...]:
        """Interior points where rho' jumps (the apex of a triangular density)."""
        if self.family == "triangular":
            apex = _num(self.params[0])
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
            return any(_num(p) != mpmath.floor(_num(p)) for p in self.params)

    def cache_key(self) -> tuple:
        return (self.family, tuple(_key(p) for p in self.params), _key(self.lo_), _key(self.hi_))

    # -- pdf and its derivative ------------------------------------------
    def _const(self) -> mpf:
        """Normalizing constant, cached per precision."""
        return _norm_const(self.cache_key(), mpmath.mp.prec)

    def pdf(self, b: mpf) -> mpf:
        """rho(b) (zero outside ``[lo, hi]``)."""
        lo, hi = self.lo, self.hi
        if b < lo or b > hi:
            return mpf(0)
        f = self.family
        c = self._const()
        if f == "uniform":
            return c
        if f == "beta":
            a, bb = _num(self.params[0]), _num(self.params[1])
            t = (b - lo) / (hi - lo)
            return c * _pow(t, a - 1) * _pow(1 - t, bb - 1)
        if f == "truncnorm":
            mu, sg = _num(self.params[0]), _num(self.params[1])
            return c * mpmath.exp(-((b - mu) / sg) ** 2 / 2)
        if f == "triangular":
            apex = _num(self.params[0])
            if b < apex:
                return c * (b - lo) / (apex - lo)
            if b > apex or apex == hi:
                return c * (hi - b) / (hi - apex) if apex < hi else c
            return c
        raise ValueError(f"unknown family {f!r}")  # pragma: no cover

    def dpdf(self, b: mpf) -> mpf:
        """rho'(b); the right derivative at a kink (the left one at ``hi``)."""
        lo, hi = self.lo, self.hi
        if b < lo or b > hi:
            return mpf(0)
        f = self.family
        c = self._const()
        if f == "uniform":
            return mpf(0)
        if f == "beta":
            a, bb = _num(self.params[0]), _num(self.params[1])
            L = hi - lo
            t = (b - lo) / L
            left = 0 if a == 1 else (a - 1) * _pow(t, a - 2) * _pow(1 - t, bb - 1)
            right = 0 if bb == 1 else (bb - 1) * _pow(t, a - 1) * _pow(1 - t, bb - 2)
            return c * (left - right) / L
        if f == "truncnorm":
            mu, sg = _num(self.params[0]), _num(self.params[1])
            return -(b - mu) / sg**2 * self.pdf(b)
        if f == "triangular":
            apex = _num(self.params[0])
            if b < apex or (b == apex and apex == hi):
                return c / (apex - lo)
            return -c / (hi - apex)
        raise ValueError(f"unknown family {f!r}")  # pragma: no cover


def _pow(x: mpf, e: mpf) -> mpf:
    if e == 0:
        return mpf(1)
    if x == 0:
        # e < 0 only for rho' of a Beta with a or b in (1, 2): an integrable endpoint
        # singularity.  The endpoint itself is never a quadrature node except by
        # rounding (a tanh-sinh node closer than one ulp), where its weight is negligible.
        return mpf(0)
    return x**e


@lru_cache(maxsize=512)
def _norm_const(key: tuple, prec: int) -> mpf:
    family, params, lo_, hi_ = key
    with mpmath.workprec(prec):
        lo, hi = _num(lo_), _num(hi_)
        L = hi - lo
        if family == "uniform":
            return 1 / L
        if family == "beta":
            a, b = _num(params[0]), _num(params[1])
            return 1 / (L * mpmath.beta(a, b))
        if family == "truncnorm":
            mu, sg = _num(params[0]), _num(params[1])
            z = mpmath.ncdf((hi - mu) / sg) - mpmath.ncdf((lo - mu) / sg)
            return 1 / (sg * z * mpmath.sqrt(2 * mpmath.pi))
        if family == "triangular":
            return 2 / L  # the apex height
        raise ValueError(f"unknown family {family!r}")


def _check_support(lo: Exact, hi: Exact) -> None:
    with mpmath.workdps(30):
        l, h = _num(lo), _num(hi)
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
        if not (_num(a) >= 1 and _num(b) >= 1):
            raise ValueError(f"Beta shapes must satisfy a >= 1 and b >= 1, got a = {a!r}, b = {b!r}")
    return MpDensity(name or f"beta({a},{b})@[{lo},{hi}]", "beta", (a, b), lo, hi)


def truncated_normal(mu: Exact, sigma: Exact, lo: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """N(mu, sigma^2) restricted to ``[lo, hi]``; normalizer by ``mpmath.ncdf``."""
    _check_support(lo, hi)
    with mpmath.workdps(30):
        if not _num(sigma) > 0:
            raise ValueError(f"sigma must be positive, got {sigma!r}")
    return MpDensity(name or f"truncnorm({mu},{sigma})@[{lo},{hi}]", "truncnorm", (mu, sigma), lo, hi)


def triangular(lo: Exact, apex: Exact, hi: Exact, name: Optional[str] = None) -> MpDensity:
    """Triangular density on ``[lo, hi]`` with apex in ``[lo, hi]`` (a kink there if interior)."""
    _check_support(lo, hi)
    with mpmath.workdps(30):
        if not _num(lo) <= _num(apex) <= _num(hi):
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


# ============================================================== helpers
def b_sing(K: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """b_sing(K) = -1/K (eq. bsing)."""
    with mpmath.workdps(dps):
        k = _gain(K)
        return -1 / k


def _gain(K: Exact) -> mpf:
    k = _num(K)
    if k == 0:
        raise ValueError("K = 0 is not allowed (b_sing = -1/K and the 1/K of Theorem 3.3 need K != 0)")
    return k


def _eps(eps: Exact) -> mpf:
    e = _num(eps)
    if e < 0:
        raise ValueError(f"eps must lie in [0, inf), got {eps!r}")
    return e


def _points(rho: MpDensity, extra: tuple = ()) -> list:
    lo, hi = rho.lo, rho.hi
    pts = {lo, hi, *rho.kinks}
    for p in extra:
        if lo < p < hi:
            pts.add(p)
    return sorted(pts)


def _peak_points(rho: MpDensity, bs: mpf, width: mpf) -> tuple:
    """b_s and b_s +- width * SPLIT_RATIO**j inside the support."""
    lo, hi = rho.lo, rho.hi
    pts = [bs]
    if width > 0:
        span = hi - lo
        w = width
        while w < 2 * span:
            pts += [bs - w, bs + w]
            w *= SPLIT_RATIO
    return tuple(p for p in pts if lo < p < hi)


def _quad(f: Callable[[mpf], mpf], pts: list) -> mpf:
    return mpmath.quad(f, pts)


def _round(x: mpf, dps: int) -> mpf:
    with mpmath.workdps(dps):
        return +x


def _wd(rho: "MpDensity", dps: int) -> int:
    """Working digits for ``dps`` output digits: GUARD_DPS more, and doubled for a density with an
    algebraic endpoint singularity of rho' (Beta with a or b non-integer), where tanh-sinh nodes that
    round onto the endpoint cost about half the working digits."""
    return (2 * dps if rho.endpoint_singular else dps) + GUARD_DPS


def _extra_guard(eps: mpf) -> int:
    if eps == 0:
        return 0
    return max(0, int(-mpmath.log10(eps))) if eps < 1 else 0


# ============================================================== J and J_eps
def _cost0(rho: MpDensity, k: mpf) -> mpf:
    bs = -1 / k
    return _quad(lambda b: rho.pdf(b) * mpmath.log(abs(1 + b * k)), _points(rho, (bs,)))


def _cost_eps(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    bs = -1 / k
    pts = _points(rho, _peak_points(rho, bs, e / abs(k)))
    e2 = e * e
    return _quad(lambda b: rho.pdf(b) * mpmath.log((1 + b * k) ** 2 + e2) / 2, pts)


def cost(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """J(K) (eq. cost_param) at ``eps = 0``, J_eps(K) (eq. reg_cost) otherwise."""
    with mpmath.workdps(_wd(rho, dps)):
        k, e = _gain(K), _eps(eps)
        val = _cost0(rho, k) if e == 0 else _cost_eps(rho, k, e)
    return _round(val, dps)


def cost_eps(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """J_eps(K) = int rho(b) (1/2) log((1+bK)^2 + eps^2) db, eq. (reg_cost); ``eps > 0``."""
    with mpmath.workdps(30):
        if not _eps(eps) > 0:
            raise ValueError(f"eps must lie in (0, inf) for cost_eps, got {eps!r}")
    return cost(rho, K, eps, dps)


# ============================================================== PV by subtraction
def _pv_over_pole(rho: MpDensity, f: Callable[[mpf], mpf], c: mpf) -> mpf:
    """PV int_lo^hi f(b)/(b - c) db for c strictly inside (lo, hi), by subtraction of f(c).

    Requires f continuous at c (else the symmetric limit diverges).
    """
    lo, hi = rho.lo, rho.hi
    fc = f(c)

    def q(b: mpf) -> mpf:
        if b == c:  # a tanh-sinh node within one ulp of c: its weight is below the working precision
            return mpf(0)
        return (f(b) - fc) / (b - c)

    return _quad(q, _points(rho, (c,))) + fc * mpmath.log((hi - c) / (c - lo))


def pv_integral(rho: MpDensity, f: Callable[[mpf], mpf], K: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """PV int_lo^hi f(b)/(1+bK) db on the support of ``rho``, split at its kinks.

    Pole b_s = -1/K inside (lo, hi): subtraction,
    ``(1/K)[int (f(b)-f(b_s))/(b-b_s) db + f(b_s) log((hi-b_s)/(b_s-lo))]``;
    pole outside [lo, hi]: the ordinary integral; pole at an endpoint: ValueError
    (the integral diverges logarithmically).  ``f`` must accept mpf and be
    continuous at b_s.
    """
    with mpmath.workdps(_wd(rho, dps)):
        val = _pv_K(rho, f, _gain(K))
    return _round(val, dps)


def _pv_K(rho: MpDensity, f: Callable[[mpf], mpf], k: mpf) -> mpf:
    lo, hi = rho.lo, rho.hi
    bs = -1 / k
    if lo < bs < hi:
        return _pv_over_pole(rho, f, bs) / k
    if bs == lo or bs == hi:
        raise ValueError(
            f"the pole b_sing = -1/K = {mpmath.nstr(bs, 15)} sits at a support endpoint "
            f"[{mpmath.nstr(lo, 15)}, {mpmath.nstr(hi, 15)}]: the principal value diverges"
        )
    return _quad(lambda b: f(b) / (1 + b * k), _points(rho))


def _grad0(rho: MpDensity, k: mpf) -> mpf:
    return _pv_K(rho, lambda b: b * rho.pdf(b), k)


def _grad_eps(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    bs = -1 / k
    pts = _points(rho, _peak_points(rho, bs, e / abs(k)))
    e2 = e * e

    def f(b: mpf) -> mpf:
        v = 1 + b * k
        return rho.pdf(b) * b * v / (v * v + e2)

    return _quad(f, pts)


def grad(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """dJ/dK as the principal value (eq. pv_foc, by subtraction) at ``eps = 0``;
    dJ_eps/dK = int rho b (1+bK)/((1+bK)^2+eps^2) db (Prop 3.2(a)) for ``eps > 0``."""
    with mpmath.workdps(_wd(rho, dps)):
        k, e = _gain(K), _eps(eps)
    with mpmath.workdps(_wd(rho, dps) + _extra_guard(e)):
        val = _grad0(rho, k) if e == 0 else _grad_eps(rho, k, e)
    return _round(val, dps)


def grad_eps(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """dJ_eps/dK of Prop 3.2(a) for ``eps > 0``."""
    with mpmath.workdps(30):
        if not _eps(eps) > 0:
            raise ValueError(f"eps must lie in (0, inf) for grad_eps, got {eps!r}")
    return grad(rho, K, eps, dps)


# ============================================================== Hessian
def _g(rho: MpDensity, b: mpf) -> mpf:
    """g(b) = 2 b rho(b) + b^2 rho'(b) = d/db [b^2 rho(b)] (Theorem 3.3)."""
    return 2 * b * rho.pdf(b) + b * b * rho.dpdf(b)


def _boundary(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    lo, hi = rho.lo, rho.hi
    e2 = e * e

    def term(b: mpf, side: int) -> mpf:
        # one-sided value of rho at the endpoint (rho is zero outside)
        r = rho.pdf(b)
        v = 1 + b * k
        return r * b * b * v / (v * v + e2)

    return (term(hi, -1) - term(lo, +1)) / k


def _check_not_at_kink(rho: MpDensity, bs: mpf) -> None:
    for kk in rho.kinks:
        if bs == kk:
            raise ValueError(
                f"the pole b_sing = {mpmath.nstr(bs, 15)} sits at a kink of rho where g = 2b rho + b^2 rho' jumps: "
                "the finite-part Hessian I_0 has no symmetric limit there"
            )


def _integral0(rho: MpDensity, k: mpf) -> mpf:
    bs = -1 / k
    if rho.lo < bs < rho.hi:
        _check_not_at_kink(rho, bs)
        # g is piecewise: evaluate g(b_s) from the piece containing b_s
        return -_pv_K(rho, lambda b: _g(rho, b), k) / k
    return -_pv_K(rho, lambda b: _g(rho, b), k) / k


def _integral_eps(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    bs = -1 / k
    pts = _points(rho, _peak_points(rho, bs, e / abs(k)))
    e2 = e * e

    def f(b: mpf) -> mpf:
        v = 1 + b * k
        return _g(rho, b) * v / (v * v + e2)

    return -_quad(f, pts) / k


def _hess_raw(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    bs = -1 / k
    pts = _points(rho, _peak_points(rho, bs, e / abs(k)))
    e2 = e * e

    def f(b: mpf) -> mpf:
        v2 = (1 + b * k) ** 2
        return rho.pdf(b) * b * b * (e2 - v2) / (v2 + e2) ** 2

    return _quad(f, pts)


def _hess0(rho: MpDensity, k: mpf) -> mpf:
    return _boundary(rho, k, mpf(0)) + _integral0(rho, k)


def boundary_term(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """B_eps(K) = (1/K)[rho b^2 v/(v^2+eps^2)]_{b_min}^{b_max}, eq. (hess_B); ``eps = 0`` gives B_0."""
    with mpmath.workdps(_wd(rho, dps)):
        val = _boundary(rho, _gain(K), _eps(eps))
    return _round(val, dps)


def integral_term(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """I_eps(K) = -(1/K) int g v/(v^2+eps^2) db, eq. (hess_I); at ``eps = 0`` the PV I_0 (by subtraction)."""
    with mpmath.workdps(_wd(rho, dps)):
        k, e = _gain(K), _eps(eps)
    with mpmath.workdps(_wd(rho, dps) + _extra_guard(e)):
        val = _integral0(rho, k) if e == 0 else _integral_eps(rho, k, e)
    return _round(val, dps)


def hessian_eps_raw(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """d^2J_eps/dK^2 = int rho b^2 (eps^2 - v^2)/(v^2+eps^2)^2 db, eq. (hess_raw); ``eps > 0``."""
    with mpmath.workdps(_wd(rho, dps)):
        k, e = _gain(K), _eps(eps)
        if not e > 0:
            raise ValueError(f"eps must lie in (0, inf) for the raw Hessian, got {eps!r}")
    with mpmath.workdps(_wd(rho, dps) + 2 * _extra_guard(e)):
        val = _hess_raw(rho, k, e)
    return _round(val, dps)


def hessian(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """Hadamard finite-part d^2J/dK^2 = B_0 + I_0 (eq. hess_Kstar form) at ``eps = 0``;
    d^2J_eps/dK^2 by the raw integral eq. (hess_raw) for ``eps > 0``."""
    with mpmath.workdps(_wd(rho, dps)):
        k, e = _gain(K), _eps(eps)
    if e == 0:
        with mpmath.workdps(_wd(rho, dps)):
            val = _hess0(rho, k)
        return _round(val, dps)
    return hessian_eps_raw(rho, K, eps, dps)


@dataclass(frozen=True)
class MpHessianParts:
    """B_eps, I_eps (Theorem 3.3) and the raw integral eq. (hess_raw) (``None`` at eps = 0)."""

    boundary: mpf
    integral: mpf
    raw: Optional[mpf]
    total: mpf  # B_eps + I_eps, summed at the working precision


def hessian_parts(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> MpHessianParts:
    """(B_eps, I_eps, raw) of Theorem 3.3 at one (K, eps)."""
    with mpmath.workdps(30):
        e = _eps(eps)
    raw = hessian_eps_raw(rho, K, eps, dps) if e > 0 else None
    bnd = boundary_term(rho, K, eps, dps + 5)
    itg = integral_term(rho, K, eps, dps + 5)
    with mpmath.workdps(dps + 5):
        tot = bnd + itg
    return MpHessianParts(_round(bnd, dps), _round(itg, dps), raw, _round(tot, dps))


def hessian_by_diff(rho: MpDensity, K: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """d/dK of the PV gradient by ``mpmath.diff`` (central difference at doubled precision).

    An independent route to the Hadamard finite-part Hessian: no g, no boundary
    term, no integration by parts -- only the PV gradient (by subtraction) at K +- h.
    """
    with mpmath.workdps(_wd(rho, dps)):
        k = _gain(K)
        val = mpmath.diff(lambda x: _grad0(rho, x), k)
    return _round(val, dps)


# ============================================================== K*
@dataclass(frozen=True)
class MpKStar:
    """K* (root of the PV gradient in (-1/b_min, -1/b_max)), b* = -1/K*, J* = J(K*), H* = hessian(K*)."""

    k_star: mpf
    b_sing: mpf
    j_star: mpf
    hessian: mpf
    residual: mpf
    roots: tuple
    dps: int


def _bracket_roots(rho: MpDensity, n: int = 24) -> list[tuple[mpf, mpf]]:
    lo, hi = rho.lo, rho.hi
    bs = [lo + (hi - lo) * mpf(j) / n for j in range(1, n)]
    ks = [-1 / b for b in bs]  # increasing in b: ks ascending
    vals = [_grad0(rho, k) for k in ks]
    out = []
    for (k0, v0), (k1, v1) in zip(zip(ks, vals), zip(ks[1:], vals[1:])):
        if v0 == 0:
            out.append((k0, k0))
        elif v0 * v1 < 0:
            out.append((k0, k1))
    return out


@lru_cache(maxsize=64)
def _k_star_cached(key: tuple, rho: MpDensity, dps: int) -> MpKStar:
    with mpmath.workdps(20):
        brackets = _bracket_roots(rho)
    if not brackets:
        raise ValueError(f"no sign change of the PV gradient in (-1/b_min, -1/b_max) for {rho.name}")
    roots = []
    with mpmath.workdps(_wd(rho, dps)):
        for a, b in brackets:
            if a == b:
                roots.append(mpf(a))
                continue
            r = mpmath.findroot(lambda k: _grad0(rho, k), (mpf(a), mpf(b)), solver="anderson", verify=False)
            roots.append(r)
        js = [_cost0(rho, r) for r in roots]
        i = min(range(len(roots)), key=lambda j: js[j])
        ks, jst = roots[i], js[i]
        res = _grad0(rho, ks)
        hs = _hess0(rho, ks)
        bstar = -1 / ks
    if abs(res) > mpf(10) ** (-(dps + GUARD_DPS // 2)):
        raise RuntimeError(f"K* root finding did not converge for {rho.name}: residual {mpmath.nstr(res, 5)}")
    return MpKStar(
        _round(ks, dps), _round(bstar, dps), _round(jst, dps), _round(hs, dps), _round(res, dps),
        tuple(_round(r, dps) for r in roots), dps,
    )


def k_star(rho: MpDensity, dps: int = DEFAULT_DPS) -> MpKStar:
    """K*: the root of the PV gradient (eq. pv_foc) in (-1/b_min, -1/b_max) by bracketing
    (a 24-point scan of b_sing for sign changes, then Anderson-Bjorck), to ``dps`` digits.
    With several roots, the one of least J is returned (all are in ``roots``)."""
    return _k_star_cached(rho.cache_key(), rho, dps)


@dataclass(frozen=True)
class MpKEpsStar:
    """K_eps* (root of dJ_eps/dK near K*), J_eps* = J_eps(K_eps*)."""

    eps: mpf
    k_eps_star: mpf
    j_eps_star: mpf
    residual: mpf


@lru_cache(maxsize=256)
def _k_eps_cached(key: tuple, rho: MpDensity, eps_key, dps: int) -> MpKEpsStar:
    ks = k_star(rho, dps)
    with mpmath.workdps(_wd(rho, dps)):
        e = _eps(eps_key)
    with mpmath.workdps(_wd(rho, dps) + _extra_guard(e)):
        e = _eps(eps_key)
        # one chord step with the finite-part Hessian H(K*) (K_eps* - K* = O(eps)), then the
        # secant method on dJ_eps/dK (by direct quadrature) to dps + GUARD/2 digits
        tol = mpf(10) ** (-(dps + GUARD_DPS // 2))
        k_prev, g_prev = ks.k_star, _grad_eps(rho, ks.k_star, e)
        k = k_prev - g_prev / ks.hessian
        for _ in range(60):
            g = _grad_eps(rho, k, e)
            if g == g_prev:
                break
            step = g * (k - k_prev) / (g - g_prev)
            k_prev, g_prev = k, g
            k = k - step
            if abs(step) < tol * (1 + abs(k)):
                break
        else:  # pragma: no cover
            raise RuntimeError(f"secant for K_eps* did not converge ({rho.name}, eps={eps_key})")
        res = g  # the residual one secant step before the (superlinearly smaller) last one
        j = _cost_eps(rho, k, e)
    return MpKEpsStar(_round(e, dps), _round(k, dps), _round(j, dps), _round(res, dps))


def k_eps_star(rho: MpDensity, eps: Exact, dps: int = DEFAULT_DPS) -> MpKEpsStar:
    """K_eps*: root of dJ_eps/dK (Prop 3.2(a)) by the secant method from K*; J_eps* = J_eps(K_eps*)."""
    with mpmath.workdps(30):
        if not _eps(eps) > 0:
            raise ValueError(f"eps must lie in (0, inf), got {eps!r}")
    return _k_eps_cached(rho.cache_key(), rho, _key(eps), dps)


# ============================================================== psi moments (Theorem 4.1)
def psi_moments(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> tuple[mpf, mpf]:
    """(E[psi], E[psi^2]) for psi = B(1+BK)/((1+BK)^2+eps^2) (section 4.1), by quadrature."""
    with mpmath.workdps(_wd(rho, dps)):
        k, e = _gain(K), _eps(eps)
        if not e > 0:
            raise ValueError(f"eps must lie in (0, inf), got {eps!r}")
    with mpmath.workdps(_wd(rho, dps) + 2 * _extra_guard(e)):
        bs = -1 / k
        pts = _points(rho, _peak_points(rho, bs, e / abs(k)))
        e2 = e * e

        def sq(b: mpf) -> mpf:
            v = 1 + b * k
            return rho.pdf(b) * (b * v / (v * v + e2)) ** 2

        m1 = _grad_eps(rho, k, e)
        m2 = _quad(sq, pts)
    return _round(m1, dps), _round(m2, dps)


def variance_psi(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """Var[psi(B; K, eps)] = E[psi^2] - E[psi]^2 (Theorem 4.1), by quadrature."""
    m1, m2 = psi_moments(rho, K, eps, dps + 5)
    return _round(m2 - m1 * m1, dps)


# ============================================================== prop:non-lebesgue-gradient
def abs_gradient_truncated(rho: MpDensity, K: Exact, h: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """int_{|b - b_s| > h} |phi_K(b)| db, phi_K = rho b/(1+bK) (Prop 2.4(a)); b_s must be interior."""
    with mpmath.workdps(_wd(rho, dps)):
        k, hh = _gain(K), _num(h)
        bs = -1 / k
        lo, hi = rho.lo, rho.hi
        if not (lo < bs - hh and bs + hh < hi and hh > 0):
            raise ValueError(f"need b_min < b_s - h < b_s + h < b_max, got b_s = {mpmath.nstr(bs, 10)}, h = {h!r}")

        def f(b: mpf) -> mpf:
            return abs(rho.pdf(b) * b / (1 + b * k))

        left, right = [lo], [bs + hh]
        w = hh * SPLIT_RATIO
        while w < 2 * (hi - lo):
            if lo < bs - w:
                left.append(bs - w)
            if bs + w < hi:
                right.append(bs + w)
            w *= SPLIT_RATIO
        kinks = list(rho.kinks)
        lp = sorted({*left, bs - hh, *[q for q in kinks if lo < q < bs - hh]})
        rp = sorted({*right, hi, *[q for q in kinks if bs + hh < q < hi]})
        val = _quad(f, lp) + _quad(f, rp)
    return _round(val, dps)


# ============================================================== Richardson
def richardson(values: list, ratio: Exact = 2, powers: Optional[list[int]] = None, dps: int = DEFAULT_DPS) -> tuple[mpf, mpf, list]:
    """Richardson extrapolation of a(x_k) = L + sum_j c_j x_k^{p_j}, x_k = x_0 / ratio^k.

    ``values`` are a(x_0), a(x_1), ...; ``powers`` default 1, 2, 3, ....
    Returns (limit, error estimate = |last diagonal - previous diagonal|, the table's diagonal).
    """
    with mpmath.workdps(dps + GUARD_DPS):
        r = _num(ratio)
        n = len(values)
        ps = powers or list(range(1, n))
        table = [[mpf(v) for v in values]]
        for j in range(1, n):
            f = r ** ps[j - 1]
            prev = table[-1]
            table.append([(f * prev[i + 1] - prev[i]) / (f - 1) for i in range(len(prev) - 1)])
        diag = [row[-1] for row in table]
        err = abs(diag[-1] - diag[-2]) if n > 1 else mpmath.inf
        return _round(diag[-1], dps), _round(err, dps), [_round(d, dps) for d in diag]
