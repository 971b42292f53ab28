r"""Rigorous extremes and sign changes of a function of one real variable over an interval (Arb).

The function is given as ``f(x0, n)`` -> ``arb_series`` of :math:`f(x_0 + t)` to order
:math:`t^{n-1}` whose coefficients enclose :math:`f^{(j)}(x)/j!` for every :math:`x` in the ball
:math:`x_0` (e.g. :func:`proofs_checks.certified.series.hessian_series`).  On a sub-interval
:math:`I = [u, v]` with midpoint :math:`m` and half-width :math:`r` the *range* of :math:`f` is
enclosed by (:func:`range_enclosure`)

* the hull of :math:`f(u)` and :math:`f(v)` when the derivative ball :math:`f'(I)` excludes 0
  (then :math:`f` is monotone on :math:`I` and its range is :math:`[f(u), f(v)]` exactly), else
* the second-order Taylor form :math:`f(m) + f'(m)[-r, r] + \tfrac12 f''(I)[0, r^2]`
  (Lagrange remainder; width :math:`O(|f'(m)| r + r^2)`).

:func:`extreme` (branch and bound) then encloses :math:`\min_I f` (or :math:`\max`): a lower
bound is the least lower end over the surviving sub-intervals, an upper bound the least
*point* value found; sub-intervals whose lower bound exceeds it are discarded, the one with
the smallest lower bound is bisected, until the enclosure is narrower than ``tol``.
:func:`positive_on` decides :math:`f > 0` on an interval the same way (ArithmeticError if
undecided), and :func:`sign_change` brackets a zero by bisection on certified point signs.

>>> import flint
>>> from flint import arb, arb_series
>>> sq = lambda x0, n: (arb_series([x0, 1], prec=n) - arb(1) / 3) ** 2      # min 0 at x = 1/3
>>> with flint.ctx.workprec(100):
...     e = extreme(sq, arb(0), arb(1), "min", tol=1e-15)
>>> bool(e.value.lower() <= 0) and float(e.value.upper()) < 1e-15
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from flint import arb, arb_series

__all__ = ["SeriesFn", "Extreme", "range_enclosure", "extreme", "positive_on", "sign_change", "MAX_BOXES"]

SeriesFn = Callable[[arb, int], arb_series]

MAX_BOXES = 20000
"""Cap on the number of sub-interval evaluations of one branch and bound (ArithmeticError beyond)."""


@dataclass(frozen=True)
class Extreme:
    """An enclosure ``value`` of the min (or max) over [lo, hi], the point where the bounding value was
    attained (``at``), and the number of sub-interval enclosures it took (``boxes``)."""

    value: arb
    at: arb
    boxes: int


def _point(f: SeriesFn, x: arb) -> arb:
    return f(x, 1).coeffs()[0]


def range_enclosure(f: SeriesFn, u: arb, v: arb) -> arb:
    """A ball containing f([u, v]) (u, v balls; the interval is [u.lower(), v.upper()])."""
    box = u.union(v)
    d = f(box, 2).coeffs()[1]
    if d > 0 or d < 0:
        return _point(f, u).union(_point(f, v))
    m, r = box.mid(), box.rad()
    cm = f(m, 2).coeffs()
    c2 = f(box, 3).coeffs()[2]
    dev = arb(0, r)  # x - m in [-r, r] (the radius is rounded up)
    half = (r * r / 2).upper()  # an exact point >= r^2/2
    sq = arb(half, half)  # contains [0, r^2], the range of (x - m)^2
    return cm[0] + cm[1] * dev + c2 * sq


def extreme(f: SeriesFn, lo: arb, hi: arb, kind: str = "min", tol: float = 1e-12, pieces: int = 16) -> Extreme:
    """Enclosure of min (``kind="min"``) or max of f over [lo, hi], narrower than ``tol``."""
    if kind not in ("min", "max"):
        raise ValueError(f"kind must be 'min' or 'max', got {kind!r}")
    if not lo < hi:
        raise ValueError(f"need lo < hi, got [{lo}, {hi}]")
    sgn = 1 if kind == "min" else -1
    g: SeriesFn = f if sgn == 1 else (lambda x0, n: -f(x0, n))
    cuts = [lo] + [(lo + (hi - lo) * j / pieces).mid() for j in range(1, pieces)] + [hi]
    best, best_at = None, lo
    for x in (lo, hi):
        px = _point(g, x).upper()
        if best is None or px < best:
            best, best_at = px, x
    boxes_list: list = []  # (lower end, u, v); lower ends are exact points, so comparisons decide
    boxes = 0
    for u, v in zip(cuts[:-1], cuts[1:]):
        boxes_list.append((range_enclosure(g, u, v).lower(), u, v))
        boxes += 1
    while True:
        i_low = 0
        for i, item in enumerate(boxes_list):
            if item[0] < boxes_list[i_low][0]:
                i_low = i
        lower, u, v = boxes_list[i_low]
        if best - lower < tol:
            break
        boxes_list.pop(i_low)
        m = ((u.mid() + v.mid()) / 2).mid()
        pm = _point(g, m).upper()
        if pm < best:
            best, best_at = pm, m
        for a, b in ((u, m), (m, v)):
            la = range_enclosure(g, a, b).lower()
            boxes += 1
            if not la > best:
                boxes_list.append((la, a, b))
        boxes_list = [item for item in boxes_list if not item[0] > best]
        if boxes > MAX_BOXES:
            raise ArithmeticError(f"extreme: not decided to {tol} within {MAX_BOXES} sub-intervals")
        if not boxes_list:
            raise ArithmeticError("extreme: every sub-interval was discarded (inconsistent enclosures)")
    low = boxes_list[i_low][0]
    value = low.union(best)
    return Extreme(value if sgn == 1 else -value, best_at, boxes)


def positive_on(f: SeriesFn, lo: arb, hi: arb, pieces: int = 16) -> int:
    """Certify f > 0 on [lo, hi] by subdivision; returns the number of sub-intervals used.
    ArithmeticError if a point with f <= 0 is found or the question is not decided in MAX_BOXES."""
    stack = [(u, v) for u, v in zip([lo] + [(lo + (hi - lo) * j / pieces).mid() for j in range(1, pieces)],
                                    [(lo + (hi - lo) * j / pieces).mid() for j in range(1, pieces)] + [hi])]
    boxes = 0
    while stack:
        u, v = stack.pop()
        boxes += 1
        if boxes > MAX_BOXES:
            raise ArithmeticError(f"positive_on: not decided within {MAX_BOXES} sub-intervals")
        if range_enclosure(f, u, v) > 0:
            continue
        m = ((u.mid() + v.mid()) / 2).mid()
        if not _point(f, m) > 0:
            raise ArithmeticError(f"positive_on: f({m.str(10)}) = {_point(f, m).str(5)} is not certified positive")
        stack += [(u, m), (m, v)]
    return boxes


def sign_change(f: SeriesFn, a: arb, b: arb, width: float = 1e-30) -> tuple[arb, arb]:
    """(a', b') inside [a, b] of width <= ``width`` with certified opposite signs of f at a' and b'
    (bisection; the signs at a and b must be certified and opposite)."""
    fa, fb = _point(f, a), _point(f, b)
    if not ((fa > 0 and fb < 0) or (fa < 0 and fb > 0)):
        raise ArithmeticError(f"sign_change: no certified sign change on [{a.str(8)}, {b.str(8)}]")
    pos_a = fa > 0
    while float((b - a).upper()) > width:
        m = ((a + b) / 2).mid()
        fm = _point(f, m)
        if not (fm > 0 or fm < 0):
            break  # the sign at m is not certified at this precision: [a, b] is as narrow as it gets
        if (fm > 0) == pos_a:
            a = m
        else:
            b = m
    return a, b
