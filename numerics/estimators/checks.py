"""Input checks shared by the estimators and the algorithms that evaluate them in a loop.

Every check raises a ``ValueError`` naming the argument, its value and the valid range
(the rule of :mod:`numerics.validation`).  The support of the samples is [b_min, b_max]
(Assumption 1), up to :data:`SUPPORT_SLACK`.

>>> support_pair((0.5, 1.5))
(0.5, 1.5)
>>> check_radius(0.3, tau=0.4)
Traceback (most recent call last):
...
ValueError: R must lie in (0, tau/2] = (0, 0.2], got R = 0.3
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Callable, Optional, Union

import numpy as np

from numerics.validation import check_finite_array, check_positive

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = [
    "SUPPORT_SLACK",
    "DensityLike",
    "support_of",
    "support_pair",
    "check_in_support",
    "check_samples",
    "density_fn",
    "checked_density",
    "check_radius",
    "clip_ufunc",
]

try:  # the clip ufunc itself, without np.clip's Python wrapper (same values, less overhead in tight loops)
    from numpy._core.umath import clip as clip_ufunc  # numpy >= 2
except ImportError:  # pragma: no cover - numpy 1.26
    from numpy.core.umath import clip as clip_ufunc

#: samples may exceed the support by this fraction of (b_max - b_min): gains recovered from
#: closed-loop transitions carry a relative rounding error of a few 1e-16 (numerics.closed_loop).
SUPPORT_SLACK = 1e-12

DensityLike = Union["Density", Callable[[np.ndarray], Any]]


def support_of(rho: Any) -> tuple[float, float]:
    """(b_min, b_max) of a numerics Density (anything else is refused)."""
    if hasattr(rho, "support"):
        return float(rho.lo), float(rho.hi)
    raise ValueError(f"rho must be a numerics Density (with .support), got {type(rho).__name__}")


def support_pair(support: Any) -> tuple[float, float]:
    """(b_min, b_max) of a Density or of a pair, checked 0 < b_min < b_max (Assumption 1)."""
    if hasattr(support, "support"):
        return float(support.lo), float(support.hi)
    try:
        lo, hi = (float(v) for v in support)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"support must be a Density or a pair (b_min, b_max), got {support!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ValueError(f"support must satisfy 0 < b_min < b_max (Assumption 1), got ({lo!r}, {hi!r})")
    return lo, hi


def check_in_support(b: np.ndarray, support: Optional[tuple[float, float]]) -> np.ndarray:
    """``b`` unchanged if it lies in [b_min - slack, b_max + slack] (no check when ``support`` is None)."""
    if support is not None:
        lo, hi = support
        slack = SUPPORT_SLACK * (hi - lo)
        bad = (b < lo - slack) | (b > hi + slack)
        if np.any(bad):
            v = float(b[bad].ravel()[0])
            raise ValueError(f"B (samples) must lie in the support [b_min, b_max] = [{lo!r}, {hi!r}], got {v!r}")
    return b


def check_samples(B: Any, support: Optional[tuple[float, float]]) -> np.ndarray:
    """Samples as a finite float array inside the support (see :func:`check_in_support`)."""
    return check_in_support(check_finite_array("B (samples)", B), support)


def density_fn(dens: Any, name: str) -> Callable[[np.ndarray], np.ndarray]:
    """A vectorized, validated evaluator b -> density(b) (finite, >= 0) of a Density or a callable."""
    f = dens.pdf if hasattr(dens, "pdf") else dens
    if not callable(f):
        raise ValueError(f"{name} must be a Density or a callable b -> density(b), got {type(dens).__name__}")

    def ev(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        y = np.asarray(f(x.ravel()), dtype=float)
        try:
            y = np.broadcast_to(y, (x.size,)).reshape(x.shape)
        except ValueError as exc:
            raise ValueError(f"{name} must return one value per point, got shape {np.shape(y)} for {x.size} points") from exc
        if not np.all(np.isfinite(y)):
            raise ValueError(f"{name} returned a non-finite value (valid range: [0, inf))")
        if np.any(y < 0.0):
            v = float(x[y < 0.0].ravel()[0])
            raise ValueError(
                f"{name} must be nonnegative where the pairing evaluates it (valid range: [0, inf)); "
                f"it is negative at b = {v!r} (clip a higher-order KDE: max(rho_hat, 0))"
            )
        return y

    return ev


def checked_density(f: Callable[[np.ndarray], Any], name: str) -> Callable[[np.ndarray], np.ndarray]:
    """The lean form of :func:`density_fn` for in-loop kernels: same shape as the input, finite and >= 0."""
    def ev(x: np.ndarray) -> np.ndarray:
        y = np.asarray(f(x), dtype=float)
        if y.shape != x.shape:
            y = np.broadcast_to(y, x.shape)
        if not np.all(np.isfinite(y)) or np.any(y < 0.0):
            raise ValueError(f"{name} must be finite and nonnegative where the pairing evaluates it (valid range: [0, inf))")
        return y

    return ev


def check_radius(R: Any, tau: Any = None) -> float:
    """The plug-in pairing radius R > 0, and R <= tau/2 when tau is given (def:plug-in-symmetric-pairing-estimator)."""
    r = check_positive("R (pairing radius)", R)
    if tau is not None:
        t = check_positive("tau", tau)
        if r > 0.5 * t:
            raise ValueError(f"R must lie in (0, tau/2] = (0, {0.5 * t!r}], got R = {r!r}")
    return r
