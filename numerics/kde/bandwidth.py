"""Bandwidth rules of the KDE: lem:uniform-kde-rates and Algorithm 2 (sections 4.3, 5.3).

* ``lemma_bandwidth``: h_{n1} = c_h (log n1/n1)^{1/(2s+1)}, the rate-optimal choice of
  lem:uniform-kde-rates (it balances the bias h^s against the stochastic term sqrt(log n1/(n1 h))).
* ``algorithm2_bandwidth``: h = c_h sigma_hat_B (log n1/n1)^{1/(2s+1)}, the scale-equivariant rule
  Algorithm 2 uses (sigma_hat_B the sample standard deviation, ddof = 1).

Example
-------
>>> from numerics.kde.bandwidth import algorithm2_bandwidth, lemma_bandwidth
>>> algorithm2_bandwidth([0.0, 2.0], 2) == 2 ** 0.5 * lemma_bandwidth(2, 2)
True
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from numerics.kde.inputs import check_sample
from numerics.validation import check_int_at_least, check_positive

__all__ = ["check_smoothness", "lemma_bandwidth", "algorithm2_bandwidth"]


def check_smoothness(s: Any) -> int:
    """The smoothness exponent s of lem:uniform-kde-rates: an integer >= 2 (ValueError otherwise)."""
    if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 2:
        raise ValueError(f"s (smoothness exponent) must be an integer >= 2 (valid range: [2, inf)), got {s!r}")
    return int(s)


def lemma_bandwidth(n1: int, s: int, c_h: float = 1.0) -> float:
    """h_{n1} = c_h (log n1 / n1)^{1/(2s+1)} of lem:uniform-kde-rates.

    n1 >= 2 (log 1 = 0 would give h = 0); s is the smoothness exponent (integer >= 2).

    >>> round(lemma_bandwidth(100, 2), 6)
    0.540318
    """
    n1 = check_int_at_least("n1", n1, 2)
    s = check_smoothness(s)
    c_h = check_positive("c_h", c_h)
    return c_h * (math.log(n1) / n1) ** (1.0 / (2 * s + 1))


def algorithm2_bandwidth(sample: Any, s: int, c_h: float = 1.0) -> float:
    """h = c_h * sigma_hat_B * (log n1 / n1)^{1/(2s+1)} of Algorithm 2 (section 5.3).

    sigma_hat_B = stdev(B_1..B_n1) is the sample standard deviation with ddof = 1
    (the unbiased-variance convention); n1 >= 2 and the sample must not be constant.

    >>> algorithm2_bandwidth([0.9, 1.1], 2) == 0.1 * 2 ** 0.5 * (math.log(2) / 2) ** 0.2
    True
    """
    x = check_sample(sample)
    check_int_at_least("n1 (sample size)", x.size, 2)
    sd = float(np.std(x, ddof=1))
    if not sd > 0.0:
        raise ValueError(f"sample must not be constant: its standard deviation is {sd!r}, so h would be 0 (valid range: sd > 0)")
    return sd * lemma_bandwidth(x.size, s, c_h)
