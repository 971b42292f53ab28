"""The naive single-sample gradient estimator psi of section 4.1.

    psi(B; K, eps) = B (1 + BK) / ((1 + BK)^2 + eps^2),      E[psi(B; K, eps)] = dJ_eps/dK,

unbiased for the eps-regularized gradient but with Var[psi] = Theta(1/eps)
(thm:variance-scaling-naive-estimator).  :func:`naive_psi` validates its inputs on every call;
:func:`naive_estimator` returns the same values as a callable ``est(B, K)`` validated once (for the
loops of :mod:`numerics.algorithms`).

>>> round(float(naive_psi(1.0, -0.5, 0.1)), 12)    # 0.5 / (0.25 + 0.01)
1.923076923077
>>> float(naive_estimator(0.1)(1.0, -0.5)) == float(naive_psi(1.0, -0.5, 0.1))
True
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from numerics.estimators.checks import check_samples, support_pair
from numerics.validation import check_eps, check_gain

__all__ = ["Estimator", "naive_psi", "psi_s", "NaiveKernel", "naive_estimator"]

#: an estimator evaluated by the algorithms: est(B, K) with B (n_seeds, batch) and K (n_seeds, 1)
Estimator = Callable[[np.ndarray, np.ndarray], np.ndarray]


def naive_psi(B: Any, K: Any, eps: Any, support: Any = None) -> np.ndarray:
    """psi(B; K, eps) = B(1+BK)/((1+BK)^2 + eps^2) (section 4.1), elementwise; K broadcasts against B.

    ``support`` (a Density or (b_min, b_max)), if given, validates the samples.
    """
    e = check_eps(eps, allow_zero=False)
    k = check_gain(K)
    sup = None if support is None else support_pair(support)
    b = check_samples(B, sup)
    u = 1.0 + b * k
    return b * u / (u * u + e * e)


def psi_s(s: np.ndarray, bs: np.ndarray, K: np.ndarray, eps: float) -> np.ndarray:
    """psi at B = b_s + s, with 1 + BK = K s (the offset form the quadrature of the moments uses).

    >>> float(psi_s(np.array(0.5), np.array(1.0), np.array(-1.0), 0.0))    # B = 1.5, 1 + BK = -0.5
    -3.0
    """
    u = K * s
    return (bs + s) * u / (u * u + eps * eps)


class NaiveKernel:
    """est(B, K) = psi(B; K, eps) without per-call validation (same operations as :func:`naive_psi`)."""

    def __init__(self, eps: float):
        self.eps = eps

    def __call__(self, B: np.ndarray, K: np.ndarray) -> np.ndarray:
        u = 1.0 + B * K
        return B * u / (u * u + self.eps * self.eps)


def naive_estimator(eps: float) -> Estimator:
    """est(B, K) = psi(B; K, eps) = B(1+BK)/((1+BK)^2 + eps^2) (section 4.1; same values as naive_psi)."""
    return NaiveKernel(check_eps(eps, allow_zero=False))
