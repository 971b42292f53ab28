"""Input validation shared by every public function of :mod:`numerics`.

Every user mistake becomes a ``ValueError`` that names the parameter, the
offending value and the valid range -- never a silent NaN and never a
traceback from deep inside numpy.

Example
-------
>>> from numerics.validation import check_eps, check_gain
>>> check_eps(1e-3)
0.001
>>> check_gain(0.0)
Traceback (most recent call last):
...
ValueError: K = 0 is not allowed: b_sing(K) = -1/K and the 1/K of Theorem 3.3 need a nonzero gain (valid range: finite reals except 0), got 0.0
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "check_finite_array",
    "check_gain",
    "check_eps",
    "check_positive",
    "check_int_at_least",
    "check_open_unit",
    "check_eta",
    "check_interval",
    "flat_gains",
    "reshape_gains",
]


def _show(value: Any) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return repr(arr.item())
    bad = arr.ravel()[:4]
    return f"array of shape {arr.shape} (first values {bad.tolist()})"


def _as_real(name: str, value: Any) -> float:
    """float(value), or a ValueError naming the parameter."""
    try:
        return float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real number, got {value!r}") from exc


def check_finite_array(name: str, value: Any) -> np.ndarray:
    """Return ``value`` as a float64 array, or raise if any entry is NaN or inf."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a real number or array of real numbers, got {value!r}") from exc
    if not np.all(np.isfinite(arr)):
        idx = np.flatnonzero(~np.isfinite(arr.ravel()))[0]
        raise ValueError(
            f"{name} must be finite (valid range: finite reals), got {arr.ravel()[idx]!r} "
            f"in {_show(arr)}"
        )
    return arr


def check_gain(value: Any, name: str = "K") -> np.ndarray:
    """Gains must be finite and nonzero (``b_sing = -1/K`` and the Hessian's ``1/K`` need K != 0)."""
    arr = check_finite_array(name, value)
    if np.any(arr == 0.0):
        raise ValueError(
            f"{name} = 0 is not allowed: b_sing(K) = -1/K and the 1/K of Theorem 3.3 need a "
            f"nonzero gain (valid range: finite reals except 0), got {_show(arr)}"
        )
    return arr


def check_eps(value: Any, name: str = "eps", allow_zero: bool = True) -> float:
    """The regularization parameter: a finite float, ``eps >= 0`` (or ``> 0``)."""
    eps = _as_real(name, value)
    if not math.isfinite(eps):
        raise ValueError(f"{name} must be finite (valid range: {'[0, inf)' if allow_zero else '(0, inf)'}), got {eps!r}")
    if eps < 0.0 or (eps == 0.0 and not allow_zero):
        rng = "[0, inf)" if allow_zero else "(0, inf)"
        raise ValueError(f"{name} must lie in {rng}, got {eps!r}")
    return eps


def check_positive(name: str, value: Any) -> float:
    """A finite, strictly positive float."""
    x = _as_real(name, value)
    if not math.isfinite(x) or x <= 0.0:
        raise ValueError(f"{name} must be a finite positive number (valid range: (0, inf)), got {x!r}")
    return x


def check_open_unit(name: str, value: Any) -> float:
    """A float in the open interval (0, 1)."""
    x = _as_real(name, value)
    if not (math.isfinite(x) and 0.0 < x < 1.0):
        raise ValueError(f"{name} must lie in the open interval (0, 1), got {x!r}")
    return x


def check_int_at_least(name: str, value: Any, minimum: int = 1) -> int:
    """An integer ``>= minimum`` (sample sizes, batch sizes, iteration counts)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum} (valid range: [{minimum}, inf)), got {value!r}")
    return int(value)


def check_eta(eta: Any) -> float:
    """The target accuracy eta of the algorithms: a float in the open interval (0, 1)."""
    return check_open_unit("eta (target accuracy)", eta)


def check_interval(interval: Any, name: str = "interval") -> tuple[float, float]:
    """A pair (lo, hi) of finite reals with lo < hi, as floats."""
    try:
        a, b = (float(v) for v in interval)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a pair (lo, hi) of reals, got {interval!r}") from exc
    if not (math.isfinite(a) and math.isfinite(b) and a < b):
        raise ValueError(f"{name} must satisfy finite lo < hi, got {interval!r}")
    return (a, b)


def flat_gains(K: Any) -> tuple[np.ndarray, tuple[int, ...], bool]:
    """The checked gains flattened, with their shape and whether ``K`` was a scalar.

    >>> flat_gains([[-1.0, -0.5]])
    (array([-1. , -0.5]), (1, 2), False)
    """
    arr = check_gain(K)
    return arr.ravel(), arr.shape, arr.ndim == 0


def reshape_gains(x: np.ndarray, shape: tuple[int, ...], scalar: bool) -> Any:
    """Undo :func:`flat_gains` on a result: a float for a scalar gain, else ``x`` in the gains' shape.

    >>> reshape_gains(np.array([2.0]), (), True)
    2.0
    """
    return float(x[0]) if scalar else x.reshape(shape)
