"""The parametric channel families and the paper's test densities (section 6, SM5).

:func:`uniform`, :func:`beta`, :func:`truncated_normal` and :func:`triangular` build a
:class:`~numerics.channel.density.Density` from closed-form numpy pdfs (fast, vectorized);
the cdfs and normalizing constants come from ``scipy.stats`` / ``scipy.special``, the samplers
from :mod:`numerics.channel.sampling` (exact inverse cdfs for the uniform and triangular laws,
and the truncated normal, UNU.RAN's PINV at u-error <= 1e-12 for the Beta), and the tests hold
every pdf against ``scipy.stats``' own and every sampler against the exact cdf.  :func:`paper_density` gives
D1-D4 of section 6 and the narrow SM5 channel by name.

Example
-------
>>> from numerics.channel.families import beta, paper_density
>>> paper_density("D4").kinks                 # triangular: rho' jumps at the apex
(1.0,)
>>> round(float(beta(2.0, 2.0, 0.5, 1.5).pdf(1.0)), 12)
1.5
"""

from __future__ import annotations

import math
from typing import Any, Callable, Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

from numerics.channel.density import SMOOTH, ArrayFn, Density, check_support
from numerics.channel.sampling import Sampler, pinv_sampler, triangular_sampler, truncnorm_sampler, uniform_sampler
from numerics.validation import check_finite_array, check_positive

__all__ = ["uniform", "beta", "truncated_normal", "triangular", "paper_density", "PAPER_DENSITY_NAMES"]


def _from_scipy(dist: Callable[[Any], Any], *, name: str, lo: float, hi: float, pdf: ArrayFn, dpdf: ArrayFn, sampler: Sampler,
                **fields: Any) -> Density:
    """A Density whose cdf is that of the frozen ``scipy.stats`` distribution ``dist(scipy.stats)``, built on the
    first cdf call (importing scipy.stats costs 0.3 s, and most uses of a density never need its cdf)."""
    frozen: list = []

    def cdf(x):
        if not frozen:
            import scipy.stats

            frozen.append(dist(scipy.stats))
        return frozen[0].cdf(x)

    return Density(
        name=name,
        lo=lo,
        hi=hi,
        _pdf=pdf,
        _dpdf=dpdf,
        _sampler=sampler,
        _cdf=cdf,
        **fields,
    )


#: PINV samplers by (family, parameters): the paper densities are rebuilt often, their table once
_PINV_CACHE: dict[tuple, Sampler] = {}


def _pinv_cached(key: tuple, pdf: ArrayFn, lo: float, hi: float, center: Optional[float], scalar_pdf=None) -> Sampler:
    """The PINV sampler of ``pdf`` on [lo, hi], one per ``key`` (its table is built on the first draw)."""
    if key not in _PINV_CACHE:
        if len(_PINV_CACHE) > 256:
            _PINV_CACHE.clear()
        _PINV_CACHE[key] = pinv_sampler(pdf, lo, hi, center=center, scalar_pdf=scalar_pdf)
    return _PINV_CACHE[key]


def _beta_scalar_pdf(ia: float, ib: float, lo: float, L: float):
    """x -> t^ia (1 - t)^ib, t = (x - lo)/L clipped to [0, 1] (unnormalized, in floats: PINV's setup)."""

    def f(x: float) -> float:
        t = min(max((x - lo) / L, 0.0), 1.0)
        return (t**ia if ia else 1.0) * ((1.0 - t) ** ib if ib else 1.0)

    return f


def uniform(lo: float, hi: float, name: Optional[str] = None) -> Density:
    """Uniform density on ``[lo, hi]`` (D1 of section 6 is ``uniform(0.5, 1.5)``)."""
    lo, hi = check_support(lo, hi)
    dist = lambda st: st.uniform(loc=lo, scale=hi - lo)
    c = 1.0 / (hi - lo)
    return _from_scipy(
        dist,
        name=name or f"uniform@[{lo:g},{hi:g}]",
        lo=lo,
        hi=hi,
        pdf=lambda b: np.full_like(b, c),
        dpdf=lambda b: np.zeros_like(b),
        sampler=uniform_sampler(lo, hi),
        family="uniform",
        params=(),
        scale=hi - lo,
        poly_degree=0,
    )


def _beta_pdf(ia: float, ib: float, lo: float, L: float, c0: float, int_powers: bool) -> ArrayFn:
    """x -> c0 t^ia (1 - t)^ib with t = (x - lo)/L clipped to [0, 1] (integer powers by multiplication)."""

    def _pow(x: np.ndarray, k: float) -> np.ndarray:
        if int_powers:
            return x ** int(k) if k != 1.0 else x  # integer power: repeated multiplication
        return x**k

    def pdf(x: np.ndarray) -> np.ndarray:
        t = np.clip((x - lo) / L, 0.0, 1.0)
        out = c0 * _pow(t, ia) if ia != 0.0 else np.full_like(t, c0)
        return out * _pow(1.0 - t, ib) if ib != 0.0 else out

    return pdf


def _beta_dpdf(a: float, b: float, lo: float, L: float, lognorm: float) -> ArrayFn:
    """x -> rho'(x) of Beta(a, b) on [lo, lo + L], log normalizer ``lognorm``."""
    ia, ib = a - 1.0, b - 1.0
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

    return dpdf


def beta(a: float, b: float, lo: float, hi: float, name: Optional[str] = None) -> Density:
    """Beta(a, b) scaled to ``[lo, hi]``; requires ``a, b >= 1`` (a bounded pdf).

    rho(x) = ((x-lo)/L)^(a-1) (1-(x-lo)/L)^(b-1) / (L B(a,b)),  L = hi - lo.
    D2 of section 6 is ``beta(2, 2, 0.5, 1.5)``.
    """
    lo, hi = check_support(lo, hi)
    a = check_positive("a (Beta shape)", a)
    b = check_positive("b (Beta shape)", b)
    if a < 1.0 or b < 1.0:
        raise ValueError(f"Beta shapes must satisfy a >= 1 and b >= 1 (a bounded density); got a = {a!r}, b = {b!r}")
    L = hi - lo
    lognorm = scipy.special.betaln(a, b) + math.log(L)
    dist = lambda st: st.beta(a, b, loc=lo, scale=L)
    ia, ib = a - 1.0, b - 1.0
    int_powers = ia.is_integer() and ib.is_integer() and ia <= 16 and ib <= 16
    pdf = _beta_pdf(ia, ib, lo, L, math.exp(-lognorm), int_powers)
    dpdf = _beta_dpdf(a, b, lo, L, lognorm)

    def smooth_at(e: float) -> float:
        k = e - 1.0
        return SMOOTH if float(k).is_integer() else math.floor(k)

    sm = min(smooth_at(a), smooth_at(b))
    return _from_scipy(
        dist,
        name=name or f"beta({a:g},{b:g})@[{lo:g},{hi:g}]",
        lo=lo,
        hi=hi,
        pdf=pdf,
        dpdf=dpdf,
        sampler=_pinv_cached(("beta", a, b, lo, hi), pdf, lo, hi, lo + L * (a - 1.0) / (a + b - 2.0) if a + b > 2.0 else None,
                             _beta_scalar_pdf(ia, ib, lo, L)),
        smoothness=sm,
        endpoint_singular=(not float(a - 1.0).is_integer(), not float(b - 1.0).is_integer()),
        family="beta",
        params=(a, b),
        scale=L / max(1.0, (a + b - 2.0) / 6.0),
        poly_degree=int(a + b - 2.0) if int_powers else None,
    )


def truncated_normal(mu: float, sigma: float, lo: float, hi: float, name: Optional[str] = None) -> Density:
    """N(mu, sigma^2) restricted to ``[lo, hi]`` (D3 of section 6: ``truncated_normal(1, 0.3, 0.5, 1.5)``)."""
    lo, hi = check_support(lo, hi)
    mu = float(check_finite_array("mu", mu))
    sigma = check_positive("sigma", sigma)
    alpha, beta_ = (lo - mu) / sigma, (hi - mu) / sigma
    z = float(scipy.special.ndtr(beta_) - scipy.special.ndtr(alpha))
    if not z > 1e-300:
        raise ValueError(f"truncated normal has no mass on [{lo}, {hi}] for mu = {mu}, sigma = {sigma}")
    dist = lambda st: st.truncnorm(alpha, beta_, loc=mu, scale=sigma)
    c = 1.0 / (sigma * z * math.sqrt(2.0 * math.pi))

    def pdf(x: np.ndarray) -> np.ndarray:
        return c * np.exp(-0.5 * ((x - mu) / sigma) ** 2)

    def dpdf(x: np.ndarray) -> np.ndarray:
        return -(x - mu) / sigma**2 * pdf(x)

    return _from_scipy(
        dist,
        name=name or f"truncnorm({mu:g},{sigma:g})@[{lo:g},{hi:g}]",
        lo=lo,
        hi=hi,
        pdf=pdf,
        dpdf=dpdf,
        sampler=truncnorm_sampler(mu, sigma, lo, hi),
        family="truncnorm",
        params=(mu, sigma),
        scale=min(hi - lo, 1.5 * sigma),
    )


def triangular(lo: float, apex: float, hi: float, name: Optional[str] = None) -> Density:
    """Triangular density on ``[lo, hi]`` with its apex anywhere in ``[lo, hi]``.

    D4 of section 6 is ``triangular(0.5, 1.0, 1.5)``: C^0 with a kink at the apex.
    """
    lo, hi = check_support(lo, hi)
    apex = float(check_finite_array("apex", apex))
    if not lo <= apex <= hi:
        raise ValueError(f"apex must lie in [lo, hi] = [{lo}, {hi}], got {apex!r}")
    L = hi - lo
    dist = lambda st: st.triang((apex - lo) / L, loc=lo, scale=L)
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
    return _from_scipy(
        dist,
        name=name or f"triangular({lo:g},{apex:g},{hi:g})",
        lo=lo,
        hi=hi,
        pdf=pdf,
        dpdf=dpdf,
        sampler=triangular_sampler(lo, apex, hi),
        kinks=(apex,) if interior else (),
        smoothness=0.0 if interior else SMOOTH,
        family="triangular",
        params=(apex,),
        scale=hi - lo,
        poly_degree=1,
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
