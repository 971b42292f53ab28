r"""The implemented KDE kernels are order-s, C^1 kernels on [-1, 1] (section 4.3): sympy checks.

Section 4.3 requires kappa in C^1(R), supp kappa in [-1, 1], int kappa = 1 and int t^j kappa = 0
for j = 1..s-1.  :func:`kernel_moments` integrates the implemented polynomial (its exact rational
coefficients, ascending powers) symbolically; :func:`c1_defects` returns kappa(+-1) and kappa'(+-1),
the jumps of kappa and kappa' of the zero extension at the edges of the support (all must be 0).

Example
-------
>>> import sympy
>>> m = kernel_moments([sympy.Rational(15, 16), 0, -sympy.Rational(15, 8), 0, sympy.Rational(15, 16)], 3)
>>> m                          # the biweight: order 2 (int t^2 kappa = 1/7 != 0)
[1, 0, 1/7, 0]
>>> c1_defects([sympy.Rational(15, 16), 0, -sympy.Rational(15, 8), 0, sympy.Rational(15, 16)])
[0, 0, 0, 0]
"""

from __future__ import annotations

from typing import Any, Sequence

import sympy

__all__ = ["kernel_polynomial", "kernel_moments", "c1_defects", "order_of"]

_T = sympy.Symbol("t", real=True)


def kernel_polynomial(coeffs: Sequence[Any]) -> sympy.Expr:
    """sum_k c_k t^k from exact (Fraction / Rational / int) ascending coefficients."""
    return sympy.expand(sum(sympy.Rational(str(c)) * _T**k for k, c in enumerate(coeffs)))


def kernel_moments(coeffs: Sequence[Any], jmax: int) -> list[sympy.Rational]:
    """[int_{-1}^{1} t^j kappa(t) dt for j = 0..jmax], exactly."""
    p = sympy.Poly(kernel_polynomial(coeffs), _T)
    out = []
    for j in range(jmax + 1):
        anti = (p * sympy.Poly(_T**j, _T)).integrate()  # exact antiderivative (sympy.Poly over QQ)
        out.append(sympy.Rational(anti.eval(1) - anti.eval(-1)))
    return out


def c1_defects(coeffs: Sequence[Any]) -> list[sympy.Rational]:
    """[kappa(-1), kappa(1), kappa'(-1), kappa'(1)]: the zero extension is C^1 iff all vanish."""
    p = kernel_polynomial(coeffs)
    dp = sympy.diff(p, _T)
    return [p.subs(_T, -1), p.subs(_T, 1), dp.subs(_T, -1), dp.subs(_T, 1)]


def order_of(coeffs: Sequence[Any], jmax: int = 14) -> int:
    """The order of the kernel: the smallest j >= 1 with a nonzero j-th moment (jmax + 1 if none)."""
    m = kernel_moments(coeffs, jmax)
    return next((j for j in range(1, jmax + 1) if m[j] != 0), jmax + 1)
