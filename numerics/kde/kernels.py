"""Order-s polynomial kernels kappa_s(t) = P_s(t) (1 - t^2)^2 of section 4.3 (``43-kernel-density-estimate``).

The KDE of section 4.3 needs an order-s kernel kappa: C^1(R), supp kappa in [-1, 1], int kappa = 1,
int t^j kappa = 0 for j = 1..s-1.  Here kappa is the polynomial kernel

    kappa_s(t) = P_s(t) (1 - t^2)^2  on [-1, 1],   0 outside,

with P_s even of degree s - 2, solved *exactly* (rational arithmetic) from the
moment conditions.  The factor (1 - t^2)^2 makes kappa and kappa' vanish at
+-1, so kappa is C^1 on R (kappa'' jumps at +-1 by 8 P_s(1)).  s = 2 gives the
biweight 15/16 (1 - t^2)^2, s = 4 gives 105/64 (1 - 3t^2)(1 - t^2)^2.  Only even s
exist in this (symmetric) family: a symmetric kernel of order s is also of
order s + 1, so an odd smoothness s is served by the kernel of order s + 1.

Example
-------
>>> from numerics.kde.kernels import order_s_kernel
>>> k = order_s_kernel(2)
>>> k.coeffs, k.moment_s
((Fraction(15, 16),), Fraction(1, 7))
>>> float(k(0.0)), float(k(1.0))
(0.9375, 0.0)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Sequence

import numpy as np

from numerics.validation import check_int_at_least

__all__ = ["MAX_KERNEL_ORDER", "Kernel", "check_kernel_order", "order_s_kernel"]

#: largest supported kernel order: beyond it the monomial coefficients of kappa_s
#: exceed ~1e4 and float64 evaluation loses more than ~4 digits to cancellation.
MAX_KERNEL_ORDER = 12


def _bump_moment(m: int) -> Fraction:
    """int_{-1}^{1} t^{2m} (1 - t^2)^2 dt, exactly."""
    return 2 * (Fraction(1, 2 * m + 1) - Fraction(2, 2 * m + 3) + Fraction(1, 2 * m + 5))


def _solve_exact(a: list[list[Fraction]], rhs: list[Fraction]) -> list[Fraction]:
    """Gauss-Jordan elimination over the rationals (the systems here are tiny)."""
    n = len(rhs)
    a = [row[:] for row in a]
    rhs = rhs[:]
    for i in range(n):
        p = next(r for r in range(i, n) if a[r][i] != 0)
        a[i], a[p] = a[p], a[i]
        rhs[i], rhs[p] = rhs[p], rhs[i]
        for r in range(n):
            if r != i and a[r][i] != 0:
                f = a[r][i] / a[i][i]
                a[r] = [x - f * y for x, y in zip(a[r], a[i])]
                rhs[r] -= f * rhs[i]
    return [rhs[i] / a[i][i] for i in range(n)]


def check_kernel_order(s: Any) -> int:
    """The kernel order s: an even integer in [2, MAX_KERNEL_ORDER] (ValueError otherwise)."""
    if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 2 or s % 2 or s > MAX_KERNEL_ORDER:
        raise ValueError(
            f"s (kernel order) must be an even integer in [2, {MAX_KERNEL_ORDER}] (symmetric order-s kernels "
            f"have even order; use s + 1 for an odd smoothness exponent), got {s!r}"
        )
    return int(s)


def _poly_sup_bound(c: np.ndarray) -> float:
    """A rigorous (up to float rounding) upper bound of sup_{[-1,1]} |p| for monomial coefficients c.

    max over a uniform grid of spacing d plus (d/2) * sup|p'|, with sup|p'| <= sum |coef of p'|.
    """
    if c.size == 0:
        return 0.0
    t = np.linspace(-1.0, 1.0, 20001)
    d = t[1] - t[0]
    vmax = float(np.max(np.abs(np.polynomial.polynomial.polyval(t, c))))
    lip = float(np.sum(np.abs(np.polynomial.polynomial.polyder(c)))) if c.size > 1 else 0.0
    return (vmax + 0.5 * d * lip) * (1.0 + 1e-12)


@dataclass(frozen=True)
class Kernel:
    """An order-s polynomial kernel kappa_s(t) = P_s(t) (1 - t^2)^2 on [-1, 1] (section 4.3).

    Attributes
    ----------
    s: the order (even, 2 <= s <= MAX_KERNEL_ORDER): moments 1..s-1 vanish, moment s does not.
    coeffs: P_s(t) = sum_k coeffs[k] t^(2k), exact rationals (k = 0..s/2 - 1).
    poly: monomial coefficients of kappa_s on [-1, 1], exact rationals, degree s + 2.

    Example
    -------
    >>> k = order_s_kernel(2)
    >>> k.coeffs
    (Fraction(15, 16),)
    >>> k.moments(2)
    (Fraction(1, 1), Fraction(0, 1), Fraction(1, 7))
    """

    s: int
    coeffs: tuple[Fraction, ...]
    poly: tuple[Fraction, ...]

    @property
    def degree(self) -> int:
        return len(self.poly) - 1

    @functools.cached_property
    def _poly_f(self) -> np.ndarray:
        return np.array([float(c) for c in self.poly])

    @functools.cached_property
    def _p_f(self) -> np.ndarray:
        return np.array([float(c) for c in self.coeffs])

    @functools.cached_property
    def _dp_f(self) -> np.ndarray:
        """Float coefficients of p' (P_s(t) = p(t^2)); [0] for s = 2."""
        c = self._p_f
        return np.polynomial.polynomial.polyder(c) if c.size > 1 else np.zeros(1)

    def poly_derivative(self, m: int) -> np.ndarray:
        """Float monomial coefficients of kappa^(m) on [-1, 1] (the polynomial, not cut off)."""
        c = self._poly_f
        return np.polynomial.polynomial.polyder(c, m) if m else c.copy()

    def __call__(self, t: Any) -> np.ndarray:
        """kappa(t) = p(t^2) (1 - t^2)^2 for |t| < 1 (P_s(t) = p(t^2)), 0 otherwise (vectorized)."""
        t = np.asarray(t, dtype=float)
        t2 = t * t
        one = 1.0 - t2
        val = np.polynomial.polynomial.polyval(t2, self._p_f) * one * one
        return np.where(one > 0.0, val, 0.0)

    def derivative(self, t: Any) -> np.ndarray:
        """kappa'(t) = 2t (1 - t^2) [p'(t^2)(1 - t^2) - 2 p(t^2)] for |t| < 1 (P_s(t) = p(t^2)), 0 otherwise."""
        t = np.asarray(t, dtype=float)
        t2 = t * t
        one = 1.0 - t2
        p = np.polynomial.polynomial.polyval(t2, self._p_f)
        dp = np.polynomial.polynomial.polyval(t2, np.polynomial.polynomial.polyder(self._p_f)) if self._p_f.size > 1 else 0.0
        val = 2.0 * t * one * (dp * one - 2.0 * p)
        return np.where(one > 0.0, val, 0.0)

    def _eval_near(self, t: np.ndarray, deriv: bool) -> np.ndarray:
        """kappa (or kappa') on the direct-sum windows (|t| <= 1 + rounding), in place; the cut-off is max(1 - t^2, 0)."""
        t2 = t * t
        one = np.maximum(1.0 - t2, 0.0)
        c = self._p_f
        p = np.full_like(t, c[-1])
        for ck in c[-2::-1]:
            p *= t2
            p += ck
        if not deriv:
            p *= one
            p *= one
            return p
        # kappa' = 2t(1 - t^2)[p'(t^2)(1 - t^2) - 2 p(t^2)]
        dc = self._dp_f
        dp = np.full_like(t, dc[-1])
        for ck in dc[-2::-1]:
            dp *= t2
            dp += ck
        dp *= one
        dp -= 2.0 * p
        dp *= one
        dp *= 2.0 * t
        return dp

    def moments(self, jmax: int) -> tuple[Fraction, ...]:
        """(int t^j kappa(t) dt for j = 0..jmax), exact polynomial integration."""
        jmax = check_int_at_least("jmax", jmax, 0)
        out = []
        for j in range(jmax + 1):
            out.append(sum((c * Fraction(2, j + d + 1) for d, c in enumerate(self.poly) if (j + d) % 2 == 0), Fraction(0)))
        return tuple(out)

    @property
    def moment_s(self) -> Fraction:
        """mu_s = int t^s kappa (nonzero: the kernel has order exactly s)."""
        return self.moments(self.s)[self.s]

    @staticmethod
    def _integrate_square(c: Sequence[Fraction]) -> Fraction:
        tot = Fraction(0)
        for i, a in enumerate(c):
            for j, b in enumerate(c):
                if (i + j) % 2 == 0:
                    tot += a * b * Fraction(2, i + j + 1)
        return tot

    @property
    def roughness(self) -> Fraction:
        """R(kappa) = int kappa^2 (the variance constant of rho_hat), exact."""
        return self._integrate_square(self.poly)

    @property
    def derivative_roughness(self) -> Fraction:
        """R(kappa') = int kappa'^2 (the variance constant of rho_hat'), exact."""
        return self._integrate_square([d * c for d, c in enumerate(self.poly)][1:])

    @functools.cached_property
    def jump_second_derivative(self) -> Fraction:
        """kappa''(1-) = 8 P(1): the jump of kappa'' at t = +-1 (why kappa is C^1 but not C^2)."""
        return 8 * sum(self.coeffs, Fraction(0))

    def sup_abs(self, m: int) -> float:
        """Upper bound of sup_{-1<=t<=1} |kappa^(m)(t)| (one-sided limits included)."""
        return _poly_sup_bound(self.poly_derivative(m))


@functools.lru_cache(maxsize=None)
def _kernel_cached(s: int) -> Kernel:
    r = s // 2
    a = [[_bump_moment(k + j) for k in range(r)] for j in range(r)]
    rhs = [Fraction(1)] + [Fraction(0)] * (r - 1)
    p = _solve_exact(a, rhs)
    poly = [Fraction(0)] * (s + 3)
    for k, ak in enumerate(p):
        poly[2 * k] += ak
        poly[2 * k + 2] -= 2 * ak
        poly[2 * k + 4] += ak
    return Kernel(s=s, coeffs=tuple(p), poly=tuple(poly))


def order_s_kernel(s: int) -> Kernel:
    """The order-s kernel kappa_s(t) = P_s(t)(1 - t^2)^2 of section 4.3 (cached).

    P_s is the even polynomial of degree s - 2 with int kappa_s = 1 and
    int t^(2j) kappa_s = 0 for j = 1..s/2 - 1 (odd moments vanish by symmetry),
    solved in exact rational arithmetic.

    >>> order_s_kernel(4).coeffs
    (Fraction(105, 64), Fraction(-315, 64))
    """
    return _kernel_cached(check_kernel_order(s))
