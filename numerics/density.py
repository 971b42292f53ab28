"""Channel densities: the gain density rho on [b_min, b_max] (section 2.1).

A :class:`Density` carries a vectorized pdf and its derivative, the support,
the kink locations (interior points where rho' jumps), a sampler that takes a
``numpy.random.Generator``, and its smoothness.  It *reports* whether the
paper's Assumptions 1 and 2 hold (:meth:`Density.assumptions`); nothing in the
suite assumes them.

The pdfs are closed-form numpy expressions (fast, vectorized); the samplers,
cdfs and normalizing constants come from ``scipy.stats`` / ``scipy.special``,
and the tests hold every pdf against ``scipy.stats``' own.

Example
-------
>>> from numerics.density import paper_density
>>> d2 = paper_density("D2")
>>> d2.support
(0.5, 1.5)
>>> float(d2.pdf(1.0))
1.5
>>> d2.assumptions().a2          # Beta(2,2) vanishes at both endpoints
False
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np
import scipy.integrate
import scipy.special
import scipy.stats

from numerics.validation import check_finite_array, check_positive

__all__ = [
    "Density",
    "AssumptionReport",
    "uniform",
    "beta",
    "truncated_normal",
    "triangular",
    "from_callable",
    "paper_density",
    "PAPER_DENSITY_NAMES",
    "SMOOTH",
]

#: smoothness value meaning "analytic on every closed piece" (C-infinity).
SMOOTH = math.inf

ArrayFn = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class AssumptionReport:
    """Which of the paper's standing assumptions a density satisfies.

    ``a1``: Assumption 1 (compact support ``[b_min, b_max]`` with ``0 < b_min < b_max``).
    ``a2``: Assumption 2 (rho in C^2 on the closed interval *and* rho > 0 on it);
    ``None`` when it cannot be decided (a user callable of undeclared smoothness).
    """

    a1: bool
    positive_on_closed_interval: bool
    c2: Optional[bool]
    a2: Optional[bool]
    min_pdf: float
    argmin_pdf: float
    smoothness: float
    detail: str


@dataclass(frozen=True, eq=False)
class Density:
    """A gain density on ``[lo, hi]``, ``0 < lo < hi``.

    Attributes
    ----------
    name: a label (``"D2"``, ``"beta(2,5)@[0.3,1.8]"``, ...).
    lo, hi: the support ``[b_min, b_max]``.
    kinks: interior points where rho' jumps (rho itself is continuous there).
    smoothness: the largest k with rho in C^k([lo, hi]) (``SMOOTH`` = infinity,
        ``nan`` = unknown, for user callables without a declaration).
    endpoint_singular: ``(at_lo, at_hi)``: rho is not analytic up to that
        endpoint (e.g. Beta with a non-integer exponent); quadrature grades
        its nodes toward such endpoints.
    """

    name: str
    lo: float
    hi: float
    _pdf: ArrayFn = field(repr=False)
    _dpdf: ArrayFn = field(repr=False)
    _sampler: Callable[[np.random.Generator, int], np.ndarray] = field(repr=False)
    _cdf: ArrayFn = field(repr=False)
    kinks: tuple[float, ...] = ()
    smoothness: float = SMOOTH
    endpoint_singular: tuple[bool, bool] = (False, False)
    family: str = "callable"
    params: tuple[float, ...] = ()
    #: the length on which rho varies; quadrature panels are no longer than this
    scale: float = math.inf
    #: rho is a polynomial of this degree between its kinks (None: not a polynomial)
    poly_degree: Optional[int] = None

    # ------------------------------------------------------------------ basic
    @property
    def support(self) -> tuple[float, float]:
        return (self.lo, self.hi)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """Support endpoints and kinks, sorted: where the pdf is not analytic."""
        return (self.lo, *self.kinks, self.hi)

    def _masked(self, fn: ArrayFn, b: np.ndarray | float) -> np.ndarray:
        b = np.asarray(b, dtype=float)
        inside = (b >= self.lo) & (b <= self.hi)
        out = np.zeros_like(b)
        if np.any(inside):
            out[inside] = fn(b[inside])
        return out

    def pdf(self, b: np.ndarray | float) -> np.ndarray:
        """rho(b), vectorized; zero outside ``[lo, hi]``."""
        return self._masked(self._pdf, b)

    def pdf_inside(self, b: np.ndarray) -> np.ndarray:
        """rho(b) for points the caller guarantees lie in ``[lo, hi]`` (no masking: the quadrature's fast path)."""
        return self._pdf(b)

    def dpdf_inside(self, b: np.ndarray) -> np.ndarray:
        """rho'(b) for points the caller guarantees lie in ``[lo, hi]``."""
        return self._dpdf(b)

    def dpdf(self, b: np.ndarray | float) -> np.ndarray:
        """rho'(b), vectorized; zero outside ``[lo, hi]``; the right derivative at a kink."""
        return self._masked(self._dpdf, b)

    def cdf(self, b: np.ndarray | float) -> np.ndarray:
        """Pr(B <= b)."""
        b = np.asarray(b, dtype=float)
        return np.clip(self._cdf(np.clip(b, self.lo, self.hi)), 0.0, 1.0)

    def sample(self, rng: np.random.Generator, size: int | tuple[int, ...]) -> np.ndarray:
        """i.i.d. draws from rho using the given ``numpy.random.Generator``."""
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        shape = (size,) if np.isscalar(size) else tuple(size)
        n = int(np.prod(shape))
        return np.asarray(self._sampler(rng, n), dtype=float).reshape(shape)

    def mean(self) -> float:
        """E[B] by Gauss-Legendre quadrature on each analytic piece."""
        x, w = _piecewise_gl(self.breakpoints, 64)
        return float(np.sum(w * x * self.pdf(x)))

    def std(self) -> float:
        x, w = _piecewise_gl(self.breakpoints, 64)
        m = np.sum(w * x * self.pdf(x))
        return float(math.sqrt(max(np.sum(w * (x - m) ** 2 * self.pdf(x)), 0.0)))

    # ------------------------------------------------------------ assumptions
    def assumptions(self) -> AssumptionReport:
        """Report (never assume) Assumptions 1 and 2 of section 2.1 for this density."""
        a1 = bool(0.0 < self.lo < self.hi and math.isfinite(self.hi))
        grid = np.unique(np.concatenate([np.linspace(self.lo, self.hi, 4001), np.asarray(self.breakpoints)]))
        vals = self.pdf(grid)
        i = int(np.argmin(vals))
        min_pdf, arg = float(vals[i]), float(grid[i])
        positive = bool(min_pdf > 0.0)
        if math.isnan(self.smoothness):
            c2: Optional[bool] = None
        else:
            c2 = bool(self.smoothness >= 2)
        a2 = None if c2 is None else bool(c2 and positive)
        parts = []
        parts.append("A1 holds" if a1 else "A1 fails")
        if not positive:
            parts.append(f"rho vanishes at b = {arg:.6g} (min rho = {min_pdf:.3g}), so rho > 0 on the closed interval fails")
        if c2 is False:
            what = f"rho' jumps at {list(self.kinks)}" if self.kinks else f"rho is only C^{int(self.smoothness)} at an endpoint"
            parts.append(f"rho is not C^2 ({what})")
        if c2 is None:
            parts.append("smoothness of a user callable is undeclared: C^2 not verified")
        if a2:
            parts.append("A2 holds")
        return AssumptionReport(a1, positive, c2, a2, min_pdf, arg, self.smoothness, "; ".join(parts))

    def __repr__(self) -> str:  # pragma: no cover - cosmetic
        return f"Density({self.name!r} on [{self.lo}, {self.hi}])"


# --------------------------------------------------------------------------
def _piecewise_gl(breaks: tuple[float, ...], m: int) -> tuple[np.ndarray, np.ndarray]:
    x0, w0 = np.polynomial.legendre.leggauss(m)
    xs, ws = [], []
    for a, b in zip(breaks[:-1], breaks[1:]):
        xs.append(0.5 * (b - a) * x0 + 0.5 * (a + b))
        ws.append(0.5 * (b - a) * w0)
    return np.concatenate(xs), np.concatenate(ws)


def _check_support(lo: float, hi: float) -> tuple[float, float]:
    lo_f = float(check_finite_array("lo (b_min)", lo))
    hi_f = float(check_finite_array("hi (b_max)", hi))
    if not lo_f > 0.0:
        raise ValueError(
            f"support must lie in (0, inf) (Assumption 1: 0 < b_min < b_max); got b_min = {lo_f!r}, "
            "which touches or crosses 0"
        )
    if not hi_f > lo_f:
        raise ValueError(f"support must satisfy b_min < b_max (Assumption 1); got [{lo_f!r}, {hi_f!r}] (reversed or empty)")
    return lo_f, hi_f


def uniform(lo: float, hi: float, name: Optional[str] = None) -> Density:
    """Uniform density on ``[lo, hi]`` (D1 of section 6 is ``uniform(0.5, 1.5)``)."""
    lo, hi = _check_support(lo, hi)
    dist = scipy.stats.uniform(loc=lo, scale=hi - lo)
    c = 1.0 / (hi - lo)
    return Density(
        name=name or f"uniform@[{lo:g},{hi:g}]",
        lo=lo,
        hi=hi,
        _pdf=lambda b: np.full_like(b, c),
        _dpdf=lambda b: np.zeros_like(b),
        _sampler=lambda rng, n: dist.rvs(size=n, random_state=rng),
        _cdf=lambda b: dist.cdf(b),
        family="uniform",
        params=(),
        scale=hi - lo,
        poly_degree=0,
    )


def beta(a: float, b: float, lo: float, hi: float, name: Optional[str] = None) -> Density:
    """Beta(a, b) scaled to ``[lo, hi]``; requires ``a, b >= 1`` (a bounded pdf).

    rho(x) = ((x-lo)/L)^(a-1) (1-(x-lo)/L)^(b-1) / (L B(a,b)),  L = hi - lo.
    D2 of section 6 is ``beta(2, 2, 0.5, 1.5)``.
    """
    lo, hi = _check_support(lo, hi)
    a = check_positive("a (Beta shape)", a)
    b = check_positive("b (Beta shape)", b)
    if a < 1.0 or b < 1.0:
        raise ValueError(f"Beta shapes must satisfy a >= 1 and b >= 1 (a bounded density); got a = {a!r}, b = {b!r}")
    L = hi - lo
    lognorm = scipy.special.betaln(a, b) + math.log(L)
    dist = scipy.stats.beta(a, b, loc=lo, scale=L)

    c0 = math.exp(-lognorm)
    ia, ib = a - 1.0, b - 1.0
    int_powers = ia.is_integer() and ib.is_integer() and ia <= 16 and ib <= 16

    def _pow(x: np.ndarray, k: float) -> np.ndarray:
        if int_powers:
            return x ** int(k) if k != 1.0 else x  # integer power: repeated multiplication
        return x**k

    def pdf(x: np.ndarray) -> np.ndarray:
        t = np.clip((x - lo) / L, 0.0, 1.0)
        out = c0 * _pow(t, ia) if ia != 0.0 else np.full_like(t, c0)
        return out * _pow(1.0 - t, ib) if ib != 0.0 else out

    # a node rounded onto a singular endpoint must not evaluate (1 - t)^(negative) = inf
    t_lo = 2.0**-60 if (ia != 0.0 and ia < 1.0) else 0.0
    t_hi = 1.0 - 2.0**-53 if (ib != 0.0 and ib < 1.0) else 1.0

    def dpdf(x: np.ndarray) -> np.ndarray:
        t = np.clip((x - lo) / L, t_lo, t_hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            left = 0.0 if a == 1.0 else (a - 1.0) * t ** (a - 2.0) * (1.0 - t) ** (b - 1.0)
            right = 0.0 if b == 1.0 else (b - 1.0) * t ** (a - 1.0) * (1.0 - t) ** (b - 2.0)
        d = np.exp(-lognorm) * (np.asarray(left) - np.asarray(right)) / L
        return np.broadcast_to(d, x.shape).astype(float)

    def smooth_at(e: float) -> float:
        k = e - 1.0
        return SMOOTH if float(k).is_integer() else math.floor(k)

    sm = min(smooth_at(a), smooth_at(b))
    return Density(
        name=name or f"beta({a:g},{b:g})@[{lo:g},{hi:g}]",
        lo=lo,
        hi=hi,
        _pdf=pdf,
        _dpdf=dpdf,
        _sampler=lambda rng, n: dist.rvs(size=n, random_state=rng),
        _cdf=lambda x: dist.cdf(x),
        smoothness=sm,
        endpoint_singular=(not float(a - 1.0).is_integer(), not float(b - 1.0).is_integer()),
        family="beta",
        params=(a, b),
        scale=L / max(1.0, (a + b - 2.0) / 6.0),
        poly_degree=int(a + b - 2.0) if int_powers else None,

    )


def truncated_normal(mu: float, sigma: float, lo: float, hi: float, name: Optional[str] = None) -> Density:
    """N(mu, sigma^2) restricted to ``[lo, hi]`` (D3 of section 6: ``truncated_normal(1, 0.3, 0.5, 1.5)``)."""
    lo, hi = _check_support(lo, hi)
    mu = float(check_finite_array("mu", mu))
    sigma = check_positive("sigma", sigma)
    alpha, beta_ = (lo - mu) / sigma, (hi - mu) / sigma
    z = float(scipy.special.ndtr(beta_) - scipy.special.ndtr(alpha))
    if not z > 1e-300:
        raise ValueError(f"truncated normal has no mass on [{lo}, {hi}] for mu = {mu}, sigma = {sigma}")
    dist = scipy.stats.truncnorm(alpha, beta_, loc=mu, scale=sigma)
    c = 1.0 / (sigma * z * math.sqrt(2.0 * math.pi))

    def pdf(x: np.ndarray) -> np.ndarray:
        return c * np.exp(-0.5 * ((x - mu) / sigma) ** 2)

    def dpdf(x: np.ndarray) -> np.ndarray:
        return -(x - mu) / sigma**2 * pdf(x)

    return Density(
        name=name or f"truncnorm({mu:g},{sigma:g})@[{lo:g},{hi:g}]",
        lo=lo,
        hi=hi,
        _pdf=pdf,
        _dpdf=dpdf,
        _sampler=lambda rng, n: dist.rvs(size=n, random_state=rng),
        _cdf=lambda x: dist.cdf(x),
        family="truncnorm",
        params=(mu, sigma),
        scale=min(hi - lo, 1.5 * sigma),
    )


def triangular(lo: float, apex: float, hi: float, name: Optional[str] = None) -> Density:
    """Triangular density on ``[lo, hi]`` with its apex anywhere in ``[lo, hi]``.

    D4 of section 6 is ``triangular(0.5, 1.0, 1.5)``: C^0 with a kink at the apex.
    """
    lo, hi = _check_support(lo, hi)
    apex = float(check_finite_array("apex", apex))
    if not lo <= apex <= hi:
        raise ValueError(f"apex must lie in [lo, hi] = [{lo}, {hi}], got {apex!r}")
    L = hi - lo
    dist = scipy.stats.triang((apex - lo) / L, loc=lo, scale=L)
    up = 2.0 / (L * (apex - lo)) if apex > lo else 0.0
    down = 2.0 / (L * (hi - apex)) if apex < hi else 0.0

    # rising branch on [lo, apex), falling on [apex, hi]; with the apex on an endpoint one branch is the
    # whole support (including that endpoint, where rho = 2/L)
    if apex >= hi:
        rising = lambda x: np.ones(np.shape(x), dtype=bool)
    elif apex <= lo:
        rising = lambda x: np.zeros(np.shape(x), dtype=bool)
    else:
        rising = lambda x: x < apex

    def pdf(x: np.ndarray) -> np.ndarray:
        return np.where(rising(x), up * (x - lo), down * (hi - x))

    def dpdf(x: np.ndarray) -> np.ndarray:
        return np.where(rising(x), up, -down)

    interior = lo < apex < hi
    return Density(
        name=name or f"triangular({lo:g},{apex:g},{hi:g})",
        lo=lo,
        hi=hi,
        _pdf=pdf,
        _dpdf=dpdf,
        _sampler=lambda rng, n: dist.rvs(size=n, random_state=rng),
        _cdf=lambda x: dist.cdf(x),
        kinks=(apex,) if interior else (),
        smoothness=0.0 if interior else SMOOTH,
        family="triangular",
        params=(apex,),
        scale=hi - lo,
        poly_degree=1,
    )


def _richardson_derivative(f: ArrayFn, lo: float, hi: float) -> ArrayFn:
    """rho' by a 4th-order central difference with Richardson extrapolation (one-sided at the ends)."""
    h0 = 1e-3 * (hi - lo)

    def d(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        h = np.minimum(h0, np.maximum(np.minimum(x - lo, hi - x), 0.0))
        central = h > 1e-6 * (hi - lo)
        out = np.empty_like(x)

        def cd(xx: np.ndarray, hh: np.ndarray) -> np.ndarray:
            return (f(xx + hh) - f(xx - hh)) / (2 * hh)

        if np.any(central):
            xc, hc = x[central], h[central]
            d1, d2 = cd(xc, hc), cd(xc, hc / 2)
            out[central] = (4 * d2 - d1) / 3
        if np.any(~central):
            xe = x[~central]
            sgn = np.where(xe - lo < hi - xe, 1.0, -1.0)
            hh = h0 * sgn
            # second-order one-sided difference
            out[~central] = (-3 * f(xe) + 4 * f(xe + hh) - f(xe + 2 * hh)) / (2 * hh)
        return out

    return d


def from_callable(
    pdf: Callable[[np.ndarray], np.ndarray],
    lo: float,
    hi: float,
    *,
    dpdf: Optional[Callable[[np.ndarray], np.ndarray]] = None,
    kinks: tuple[float, ...] = (),
    smoothness: Optional[float] = None,
    sampler: Optional[Callable[[np.random.Generator, int], np.ndarray]] = None,
    name: str = "callable",
    norm_tol: float = 1e-10,
) -> Density:
    """A density from a user's vectorized ``pdf`` (validated).

    The pdf must be finite and nonnegative on ``[lo, hi]`` and integrate to 1
    within ``norm_tol`` (adaptive quadrature split at the kinks).  Without
    ``dpdf`` the derivative is a Richardson-extrapolated central difference
    (about 1e-10 relative).  Without ``sampler``, draws are by inverse-cdf
    interpolation on a 2^14-point grid.  Without ``smoothness`` the C^2 part of
    Assumption 2 is reported as unverified (``None``).
    """
    lo, hi = _check_support(lo, hi)
    if not callable(pdf):
        raise ValueError(f"pdf must be callable, got {type(pdf).__name__}")
    ks = tuple(sorted(float(k) for k in kinks))
    for k in ks:
        if not lo < k < hi:
            raise ValueError(f"kinks must lie strictly inside ({lo}, {hi}), got {k!r}")

    def f(x: np.ndarray) -> np.ndarray:
        y = np.asarray(pdf(np.asarray(x, dtype=float)), dtype=float)
        return np.broadcast_to(y, np.shape(x)).astype(float)

    grid = np.unique(np.concatenate([np.linspace(lo, hi, 2001), np.asarray(ks)]))
    try:
        vals = f(grid)
    except Exception as exc:  # a user's callable may fail in any way
        raise ValueError(f"pdf could not be evaluated on an array over [{lo}, {hi}]: {exc}") from exc
    if not np.all(np.isfinite(vals)):
        bad = grid[~np.isfinite(vals)][0]
        raise ValueError(f"pdf must be finite on [{lo}, {hi}], got {f(np.array([bad]))[0]!r} at b = {bad!r}")
    if np.any(vals < 0):
        bad = grid[vals < 0][0]
        raise ValueError(f"pdf must be nonnegative on [{lo}, {hi}] (valid range: [0, inf)), got {f(np.array([bad]))[0]!r} at b = {bad!r}")
    pts = (lo, *ks, hi)
    total = 0.0
    for a, b in zip(pts[:-1], pts[1:]):
        val, _ = scipy.integrate.quad(lambda x: float(f(np.array([x]))[0]), a, b, epsabs=1e-14, epsrel=1e-13, limit=200)
        total += val
    if abs(total - 1.0) > norm_tol:
        raise ValueError(f"pdf must integrate to 1 on [{lo}, {hi}] within {norm_tol:g}; its integral is {total!r}")
    d = dpdf if dpdf is not None else _richardson_derivative(f, lo, hi)

    def dd(x: np.ndarray) -> np.ndarray:
        y = np.asarray(d(np.asarray(x, dtype=float)), dtype=float)
        return np.broadcast_to(y, np.shape(x)).astype(float)

    # cumulative distribution on a fine grid (piecewise GL per cell)
    cgrid = np.unique(np.concatenate([np.linspace(lo, hi, 2**14 + 1), np.asarray(ks)]))
    x0, w0 = np.polynomial.legendre.leggauss(8)
    mids = 0.5 * (cgrid[1:] + cgrid[:-1])
    half = 0.5 * (cgrid[1:] - cgrid[:-1])
    cell = np.sum(f(mids[:, None] + half[:, None] * x0) * w0, axis=1) * half
    cum = np.concatenate([[0.0], np.cumsum(cell)])
    cum /= cum[-1]

    def cdf(x: np.ndarray) -> np.ndarray:
        return np.interp(x, cgrid, cum)

    def default_sampler(rng: np.random.Generator, n: int) -> np.ndarray:
        u = rng.random(n)
        return np.interp(u, cum, cgrid)

    return Density(
        name=name,
        lo=lo,
        hi=hi,
        _pdf=f,
        _dpdf=dd,
        _sampler=sampler or default_sampler,
        _cdf=cdf,
        kinks=ks,
        smoothness=math.nan if smoothness is None else float(smoothness),
        endpoint_singular=(smoothness is None, smoothness is None),
        family="callable",
        params=(),
        scale=(hi - lo) / 16.0,
    )


PAPER_DENSITY_NAMES = ("D1", "D2", "D3", "D4", "SM5")


def paper_density(name: str) -> Density:
    """The paper's test densities, exactly as section 6 and SM5 define them.

    D1 uniform on [0.5, 1.5]; D2 Beta(2, 2) on [0.5, 1.5]; D3 N(1, 0.3^2)
    truncated to [0.5, 1.5]; D4 triangular on [0.5, 1.5] with apex at 1;
    SM5 the narrow uniform on [0.92, 1.08].
    """
    key = str(name).upper()
    if key == "D1":
        return uniform(0.5, 1.5, name="D1")
    if key == "D2":
        return beta(2.0, 2.0, 0.5, 1.5, name="D2")
    if key == "D3":
        return truncated_normal(1.0, 0.3, 0.5, 1.5, name="D3")
    if key == "D4":
        return triangular(0.5, 1.0, 1.5, name="D4")
    if key == "SM5":
        return uniform(0.92, 1.08, name="SM5")
    raise ValueError(f"name must be one of {PAPER_DENSITY_NAMES}, got {name!r}")
