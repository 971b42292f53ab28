"""Exact parameters and local precision for the mpmath reference.

Every public function of :mod:`proofs_checks.references.mp` takes ``dps`` (default
:data:`DEFAULT_DPS`), works inside ``mpmath.workdps(dps + guard)`` and returns an ``mpf``
rounded to ``dps`` digits (:func:`round_to`).  Parameters are *exact*: decimal strings,
``Fraction``, ints, or floats taken at their exact binary value (:data:`Exact`,
:func:`to_mpf`), converted at the precision in force when they are used.

>>> import mpmath
>>> from fractions import Fraction
>>> with mpmath.workdps(30):
...     print(to_mpf(Fraction(1, 3)), to_mpf("0.1"))
0.333333333333333333333333333333 0.1
>>> mpmath.nstr(round_to(mpmath.pi, 5), 20)       # pi to the 20 bits that hold 5 digits
'3.14159393310546875'
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from typing import Union

import mpmath
from mpmath import mpf

__all__ = ["DEFAULT_DPS", "GUARD_DPS", "Exact", "to_mpf", "exact_key", "round_to"]

#: default working precision (decimal digits) of every public function.
DEFAULT_DPS = 40
#: guard digits added internally: quadrature and the cancellation in PV
#: subtraction / the eps-peak lose a few digits, and the result is rounded back.
GUARD_DPS = 10

Exact = Union[str, int, Fraction, float, mpf]


def to_mpf(x: Exact) -> mpf:
    """An exact parameter as an mpf at the current precision (floats at their binary value).

    >>> to_mpf(True)
    Traceback (most recent call last):
    ...
    ValueError: a numeric parameter is required, got True
    """
    if isinstance(x, (str, Fraction)):  # parsing is slow: cached per (value, precision)
        return _parsed(type(x), x, mpmath.mp.prec)
    if isinstance(x, bool):
        raise ValueError(f"a numeric parameter is required, got {x!r}")
    if isinstance(x, (int, float, str, mpf)):
        v = mpf(x)
        if not mpmath.isfinite(v):
            raise ValueError(f"parameter must be finite, got {x!r}")
        return v
    try:  # numpy scalars
        return mpf(float(x))
    except Exception as exc:  # pragma: no cover - defensive
        raise ValueError(f"cannot read {x!r} as an exact number") from exc


@lru_cache(maxsize=4096)
def _parsed(kind: type, x: Union[str, Fraction], prec: int) -> mpf:
    """A decimal string or Fraction as an mpf at ``prec`` bits (mpf is immutable: safe to share)."""
    if kind is Fraction:
        return mpf(x.numerator) / x.denominator
    v = mpf(x)
    if not mpmath.isfinite(v):
        raise ValueError(f"parameter must be finite, got {x!r}")
    return v


def exact_key(x: Exact) -> Union[str, Fraction, float, int]:
    """A hashable, exact key for a parameter (mpf as its exact repr).

    >>> exact_key("0.3"), exact_key(mpf(2))
    ('0.3', "mpf('2.0')")
    """
    if isinstance(x, mpf):
        return repr(x)
    if isinstance(x, (str, int, Fraction)):
        return x
    return float(x)


def round_to(x: mpf, dps: int) -> mpf:
    """``x`` rounded to ``dps`` decimal digits (the return precision of every public function)."""
    with mpmath.workdps(dps):
        return +x
