"""The KDE of section 4.3 in exact rational arithmetic, and the KDE proof steps' second methods.

rho_hat(b) = 1/(n1 h) sum_i kappa((b - B_i)/h) with the order-2 (biweight) kernel kappa(t) = 15/16 (1 - t^2)^2
on [-1, 1] (an order-2, C^1 kernel as section 4.3 asks).  Over the samples within h of b,
sum (h^2 - (b - B_i)^2)^2 is a polynomial in b whose coefficients are the power sums S_k = sum B_i^k
(k <= 4); the samples are binary floats, so S_k are exact integers at a common scale and rho_hat(b),
rho_hat'(b) come out as exact rationals (:class:`ExactKde`) -- a different algorithm from numerics' binned
FFT evaluation (and its direct sum), with no rounding at all.

The companions re-evaluate the KDE steps of lem:pointwise-bound-delta, prop:uniform-variance-bound and
Step 3 of thm:total-sample-complexity-pl-basin at the sweep's worst point with the exact KDE and the mpmath
densities (:mod:`~.density`), and attach the result (:mod:`proofs_checks.independent`).

Example
-------
>>> import numpy as np
>>> from numerics.kde import kde
>>> est = kde(np.array([0.9, 1.0, 1.3]), 0.25)
>>> ex = ExactKde(est)
>>> float(ex.pdf(1.1)) == round(est.pdf_exact(1.1), 17) or abs(float(ex.pdf(1.1)) - est.pdf_exact(1.1)) < 1e-15
True
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import comb
from typing import Any

import numpy as np

__all__ = ["ExactKde", "exact_kde"]

_SCALE = 2 ** 64  # samples in [2^-11, 2^11) with 53-bit mantissas are integers at this scale


class ExactKde:
    """rho_hat and rho_hat' of a biweight KDE (``est.sample``, ``est.h``) as exact rationals."""

    def __init__(self, est: Any) -> None:
        if int(est.s) != 2:
            raise ValueError(f"ExactKde supports the order-2 (biweight) kernel only, got s = {est.s}")
        xs = np.asarray(est.sample, dtype=float)
        self.x = xs
        self.n = len(xs)
        self.h = Fraction(float(est.h))
        ints = [int(v * _SCALE) for v in xs.tolist()]
        if any(Fraction(i, _SCALE) != Fraction(v) for i, v in zip(ints[:: max(1, len(ints) // 64)], xs.tolist()[:: max(1, len(ints) // 64)])):
            raise ValueError("a sample is not an integer multiple of 2^-64 (outside [2^-11, 2^11))")
        self.prefix = [[0] * (self.n + 1) for _ in range(5)]
        for j, v in enumerate(ints):
            p = 1
            for k in range(5):
                self.prefix[k][j + 1] = self.prefix[k][j] + p
                p *= v

    def _sums(self, b: Fraction) -> list[Fraction]:
        """S_k = sum over |b - B_i| < h of B_i^k, k = 0..4 (exact)."""
        i = int(np.searchsorted(self.x, float(b - self.h), side="right"))
        j = int(np.searchsorted(self.x, float(b + self.h), side="left"))
        return [Fraction(self.prefix[k][j] - self.prefix[k][i], _SCALE ** k) for k in range(5)]

    def _moments(self, b: Fraction) -> list[Fraction]:
        """sum (b - B_i)^m, m = 0..4, over the window."""
        S = self._sums(b)
        return [sum(comb(m, j) * b ** (m - j) * (-1) ** j * S[j] for j in range(m + 1)) for m in range(5)]

    def pdf(self, b: Any) -> Fraction:
        b = Fraction(float(b)) if not isinstance(b, Fraction) else b
        U, h2 = self._moments(b), self.h ** 2
        total = h2 * h2 * U[0] - 2 * h2 * U[2] + U[4]  # sum (h^2 - u^2)^2
        return Fraction(15, 16) * total / (self.n * self.h ** 5)

    def dpdf(self, b: Any) -> Fraction:
        b = Fraction(float(b)) if not isinstance(b, Fraction) else b
        U, h2 = self._moments(b), self.h ** 2
        total = -4 * (h2 * U[1] - U[3])  # d/db sum (h^2 - u^2)^2 = -4 sum u (h^2 - u^2)
        return Fraction(15, 16) * total / (self.n * self.h ** 5)


@lru_cache(maxsize=None)
def exact_kde(name: str, n1: int) -> ExactKde:
    """The exact KDE of the seeded case (``proofs_checks.kde_cases.kde_case(name, n1)``)."""
    from proofs_checks.kde_cases import kde_case

    return ExactKde(kde_case(name, n1).est)
