r"""mpmath's low-level arithmetic for the reference's quadrature integrands.

An ``mpf`` holds a raw value ``x._mpf_`` (sign, mantissa, exponent, bit count); each mpf operation
looks up the precision and rounding in force, dispatches on the other operand's type and calls one
function of :mod:`mpmath.libmp` (``a * b`` is ``mpf_mul(a._mpf_, b._mpf_, prec, rnd)``, ``1 + a`` is
``mpf_add(a._mpf_, from_int(1), prec, rnd)``, ``mpmath.log(a)`` is ``mpf_log(a._mpf_, prec, rnd)``).
The integrands of :mod:`~proofs_checks.references.mp.cost`, ``.gradient``, ``.hessian`` and
``.variance`` are evaluated ~10^6 times per audit, and that dispatch is a third of their cost, so
they call the libmp functions themselves: the same operations in the order of the written formula,
hence the same digits (each integrand's docstring gives its formula, and
``tests/test_mp_reference.py`` compares every one with that formula in mpf arithmetic, digit for digit).

>>> import mpmath
>>> from mpmath.libmp import mpf_add, mpf_mul
>>> with mpmath.workdps(30):
...     a, b = mpmath.mpf(2) / 3, mpmath.mpf(5) / 7
...     prec, rnd = mpmath.mp._prec_rounding
...     make_mpf(mpf_add(mpf_mul(a._mpf_, b._mpf_, prec, rnd), ONE, prec, rnd)) == 1 + a * b
True
"""

from __future__ import annotations

import mpmath
from mpmath.libmp import from_int, mpf_add, mpf_mul

__all__ = ["ONE", "TWO", "make_mpf", "one_plus_product"]

#: the raw values of the integers 1 and 2 (what mpf arithmetic converts an int operand to)
ONE = from_int(1)
TWO = from_int(2)


def make_mpf(v: tuple) -> mpmath.mpf:
    """The mpf of the raw value ``v`` (of mpmath's default context ``mpmath.mp``)."""
    return mpmath.mp.make_mpf(v)


def one_plus_product(b: tuple, k: tuple, prec: int, rnd: str) -> tuple:
    """``1 + b * k`` on raw values as mpf arithmetic evaluates it: the product rounded, then 1 added (the
    factor v = 1 + bK of every integrand)."""
    return mpf_add(mpf_mul(b, k, prec, rnd), ONE, prec, rnd)
