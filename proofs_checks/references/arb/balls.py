"""Arb precision, radius target and ball utilities (signs, midpoints, ulp distances).

Every certified quantity of :mod:`proofs_checks.references.arb` is a python-flint ``arb``
ball computed at :data:`PREC` bits with radius at most :data:`TARGET_RADIUS`.  A float64
value is compared with a ball by :func:`ball_distance_ulp` against :data:`ULP_TOLERANCE`.

>>> from flint import arb
>>> sign(arb(-2)), sign(arb(0)), mid_str(arb(1) / 3, 5)
(-1, 0, '0.33333')
"""

from __future__ import annotations

import math

import flint
from flint import arb

__all__ = ["PREC", "TARGET_RADIUS", "ULP_TOLERANCE", "sign", "to_arb", "mid_str", "rad_up", "ball_distance_ulp"]

PREC = 200
"""Working precision in bits (about 60 digits): far above the 1e-20 target."""

TARGET_RADIUS = 1e-20
"""Largest admissible ball radius for every certified quantity (the brief's requirement)."""

ULP_TOLERANCE = 4.0
"""numerics' float64 values must lie within 4 ulp of the ball: a few roundings in float64."""


def sign(x: arb) -> int:
    """The certified sign of ``x``: 1 or -1, and 0 when the ball contains 0."""
    if x > 0:
        return 1
    if x < 0:
        return -1
    return 0


def to_arb(x: object) -> arb:
    """An arb from an arb, a string, an fmpq or an int; a float through its repr."""
    if isinstance(x, arb):
        return x
    if isinstance(x, float):
        return arb(repr(x))  # a bracket end need not be exact; the certificate re-checks the signs
    return arb(x)


def mid_str(x: arb, digits: int = 30) -> str:
    """The midpoint of ``x`` to ``digits`` significant digits."""
    return x.mid().str(digits, radius=False)


def rad_up(x: arb) -> float:
    """The radius of ``x`` as a float, rounded up."""
    r = float(x.rad())
    return math.nextafter(r, math.inf) if r > 0 else r


def ball_distance_ulp(value: float, ball: arb) -> float:
    """Distance from the float ``value`` to the ball, in units of ulp(value) (0 if inside).

    >>> from flint import arb
    >>> ball_distance_ulp(1.0, arb(1))
    0.0
    """
    if not math.isfinite(value):
        return math.inf
    with flint.ctx.workprec(PREC):
        gap = (abs(arb(value) - ball.mid()) - ball.rad()).upper()
        gap_f = float(gap)
    return max(0.0, gap_f) / math.ulp(value)
