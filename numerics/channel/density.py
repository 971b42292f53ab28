"""The channel density: the gain density rho on [b_min, b_max] (section 2.1).

A :class:`Density` carries a vectorized pdf and its derivative, the support,
the kink locations (interior points where rho' jumps), a sampler that takes a
``numpy.random.Generator``, and its smoothness.  It *reports* whether the
paper's Assumptions 1 and 2 hold (:meth:`Density.assumptions`, an
:class:`AssumptionReport`); nothing in the suite assumes them.

The parametric families (uniform, Beta, truncated normal, triangular and the
paper's D1-D4, SM5) are in :mod:`numerics.channel.families`; a user's own pdf
becomes a Density through :func:`numerics.channel.from_callable`.

Example
-------
>>> from numerics.channel import paper_density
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

from numerics.validation import check_finite_array

__all__ = ["Density", "AssumptionReport", "SMOOTH", "ArrayFn", "check_support", "check_density", "piecewise_gauss_legendre"]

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
        x, w = piecewise_gauss_legendre(self.breakpoints, 64)
        return float(np.sum(w * x * self.pdf(x)))

    def std(self) -> float:
        x, w = piecewise_gauss_legendre(self.breakpoints, 64)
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
        # rho > 0 fails -> A2 fails whatever the smoothness; undecided only when positivity holds and C^2 is unknown
        a2 = False if not positive else (None if c2 is None else bool(c2))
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
def piecewise_gauss_legendre(breaks: tuple[float, ...], m: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of m-point Gauss--Legendre on each piece [breaks[i], breaks[i+1]].

    >>> x, w = piecewise_gauss_legendre((0.0, 1.0, 3.0), 4)
    >>> x.shape, round(float(w.sum()), 14)
    ((8,), 3.0)
    """
    x0, w0 = np.polynomial.legendre.leggauss(m)
    xs, ws = [], []
    for a, b in zip(breaks[:-1], breaks[1:]):
        xs.append(0.5 * (b - a) * x0 + 0.5 * (a + b))
        ws.append(0.5 * (b - a) * w0)
    return np.concatenate(xs), np.concatenate(ws)


def check_support(lo: float, hi: float) -> tuple[float, float]:
    """The support [lo, hi] as floats, validated against Assumption 1 (0 < b_min < b_max).

    >>> check_support(0.5, 1.5)
    (0.5, 1.5)
    >>> check_support(1.5, 0.5)
    Traceback (most recent call last):
    ...
    ValueError: support must satisfy b_min < b_max (Assumption 1); got [1.5, 0.5] (reversed or empty)
    """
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


def check_density(rho: object) -> Density:
    """``rho`` itself when it is a :class:`Density`, else a ValueError naming what was passed.

    >>> check_density(3.0)
    Traceback (most recent call last):
    ...
    ValueError: rho must be a numerics.Density (see numerics.uniform, beta, ...), got float
    """
    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density (see numerics.uniform, beta, ...), got {type(rho).__name__}")
    return rho
