"""Validation of the KDE's inputs: the sample B_1..B_n1, a support and an interval (section 4.3).

:func:`check_interval` lives in :mod:`numerics.validation` (the preliminary phase checks its target
with it too) and is re-exported here.

Each check returns the validated value or raises a ValueError that names the argument, its value and
the valid range.

>>> from numerics.kde.inputs import check_interval, check_sample
>>> check_sample([1.0, 2.0]).shape, check_interval([0, 1])
((2,), (0.0, 1.0))
>>> check_interval((1.0, 0.5), "support")
Traceback (most recent call last):
...
ValueError: support must satisfy finite lo < hi, got (1.0, 0.5)
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from numerics.validation import check_finite_array, check_interval

__all__ = ["check_sample", "check_interval", "check_support"]


def check_sample(sample: Any) -> np.ndarray:
    """A finite, one-dimensional, non-empty sample B_1..B_n1 as a float array."""
    x = check_finite_array("sample", sample)
    if x.ndim != 1:
        raise ValueError(f"sample must be one-dimensional (B_1..B_n1), got shape {x.shape}")
    if x.size < 1:
        raise ValueError("sample must be non-empty: n1 = 0 (valid range: n1 >= 1)")
    return x


def check_support(support: Any) -> Optional[tuple[float, float]]:
    """An optional known support [b_min, b_max]: ``None`` or an interval (:func:`check_interval`)."""
    if support is None:
        return None
    return check_interval(support, "support")
