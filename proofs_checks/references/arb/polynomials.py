r"""Exact polynomial algebra for the Arb densities: division by (b - s), Taylor shift, PV and log integrals.

Polynomials are tuples of ``fmpq`` coefficients in increasing powers (:data:`Poly`).  For a
piece [a, c] and a pole s, divide exactly, p(b) = q(b)(b - s) + p(s), so

.. math:: \mathrm{PV}\!\int_a^c \frac{p(b)}{b-s}\,db = \int_a^c q(b)\,db + p(s)\log\Big|\frac{c-s}{a-s}\Big|

(:func:`pv_cauchy_poly`, valid whether or not s lies in (a, c)); and with the Taylor shift
p(b) = sum_j d_j (b - s)^j,

.. math:: \int_a^c p(b)\log|b-s|\,db = \sum_j d_j\big[F_j(c-s) - F_j(a-s)\big],\qquad
          F_j(t) = \frac{t^{j+1}}{j+1}\Big(\log|t| - \frac{1}{j+1}\Big)

(:func:`log_moment_poly`; F_j is continuous at t = 0, so the formula holds across the pole).

>>> from flint import arb, fmpq
>>> q, r = synthetic_division((fmpq(-1), fmpq(0), fmpq(1)), arb(1))      # b^2 - 1 = (b + 1)(b - 1) + 0
>>> [float(c.mid()) for c in q], float(r.mid())
([1.0, 1.0], 0.0)
"""

from __future__ import annotations

from typing import Sequence

from flint import arb, fmpq

__all__ = [
    "Poly",
    "poly_mul_x",
    "poly_deriv",
    "poly_mul",
    "poly_pow",
    "poly_eval",
    "synthetic_division",
    "taylor_shift",
    "pv_cauchy_poly",
    "log_moment_poly",
    "poly_integral",
]

Poly = tuple  # tuple[fmpq, ...]


def poly_mul_x(p: Poly) -> Poly:
    """b p(b)."""
    return (fmpq(0),) + tuple(p)


def poly_deriv(p: Poly) -> Poly:
    """p'(b)."""
    return tuple(k * p[k] for k in range(1, len(p))) or (fmpq(0),)


def poly_mul(p: Poly, q: Poly) -> Poly:
    """p(b) q(b), exactly."""
    out = [fmpq(0)] * (len(p) + len(q) - 1)
    for i, pi in enumerate(p):
        for j, qj in enumerate(q):
            out[i + j] += pi * qj
    return tuple(out)


def poly_pow(p: Poly, k: int) -> Poly:
    """p(b)^k, exactly."""
    out: Poly = (fmpq(1),)
    for _ in range(k):
        out = poly_mul(out, p)
    return out


def poly_eval(p: Sequence, x):
    """p(x) by Horner in Arb."""
    acc = arb(0)
    for coef in reversed(p):
        acc = acc * x + arb(coef)
    return acc


def synthetic_division(p: Sequence, s: arb) -> tuple[list, arb]:
    """p(b) = q(b)(b - s) + r with r = p(s); returns (q coefficients, r)."""
    n = len(p) - 1
    if n == 0:
        return [], arb(p[0])
    q = [arb(0)] * n
    q[n - 1] = arb(p[n])
    for k in range(n - 1, 0, -1):
        q[k - 1] = arb(p[k]) + s * q[k]
    return q, arb(p[0]) + s * q[0]


def taylor_shift(p: Sequence, s: arb) -> list:
    """Coefficients d_j with p(b) = sum_j d_j (b - s)^j (repeated synthetic division)."""
    coeffs = [arb(c) for c in p]
    out = []
    while coeffs:
        q, r = synthetic_division(coeffs, s)
        out.append(r)
        coeffs = q
    return out


def pv_cauchy_poly(p: Poly, a: fmpq, c: fmpq, s: arb) -> arb:
    """PV int_a^c p(b)/(b - s) db = int_a^c q + p(s) log|(c - s)/(a - s)| (exact division)."""
    q, r = synthetic_division(p, s)
    aa, cc = arb(a), arb(c)
    integral_q = arb(0)
    for k, qk in enumerate(q):
        integral_q += qk * (cc ** (k + 1) - aa ** (k + 1)) / (k + 1)
    return integral_q + r * (abs(cc - s) / abs(aa - s)).log()


def log_moment_poly(p: Poly, a: fmpq, c: fmpq, s: arb) -> arb:
    """int_a^c p(b) log|b - s| db via the Taylor shift and F_j(t) = t^{j+1}/(j+1)(log|t| - 1/(j+1))."""
    d = taylor_shift(p, s)

    def antiderivative(t: arb, j: int) -> arb:
        return t ** (j + 1) / (j + 1) * (abs(t).log() - arb(1) / (j + 1))

    ta, tc = arb(a) - s, arb(c) - s
    return sum((dj * (antiderivative(tc, j) - antiderivative(ta, j)) for j, dj in enumerate(d)), arb(0))


def poly_integral(p: Poly, a: fmpq, c: fmpq) -> arb:
    """int_a^c p(b) db."""
    return sum((arb(pk) * (arb(c) ** (k + 1) - arb(a) ** (k + 1)) / (k + 1) for k, pk in enumerate(p)), arb(0))
