"""A second method outside numerics on a numeric proof-step check (issue 11 point 8).

Most numeric proof-step checks evaluate both sides of a displayed step with float64 code (numerics'
cost, Hessian, paired estimator, the numpy densities).  :func:`attach` records an *independent*
second method on such a :class:`~proofs_checks.result.CheckResult` -- an mpmath re-evaluation at the
worst point of the sweep, exact rationals, sympy -- under a label naming its source (the convention
of :mod:`verify.independence`), and makes the check pass only when that method agrees too: a
disagreement turns the check into a failure whose detail says so.

:func:`where_point` reads the worst point back from a sweep's ``where`` string ("K=-1.25, eps=0.001,
s=0.0123"), so the independent method is evaluated where the float64 sweep found the step tightest.

Example
-------
>>> from proofs_checks.result import CheckResult
>>> r = CheckResult("demo", "ref", 1.0, 1.0, 0.0, 1e-9, True, "float64")
>>> a = attach(r, "mpmath: demo at 30 digits", 1.0, True)
>>> a.passed, a.independent
(True, (('mpmath: demo at 30 digits', 1.0),))
>>> attach(r, "mpmath: demo", 2.0, False, "differs").passed
False
>>> where_point("K=-1.25, eps=0.001, s=1e-05 (J vs K)")
{'K': -1.25, 'eps': 0.001, 's': 1e-05}
>>> where_point("K~=-0.7, eps=0.1 (J(Pi K~) vs J(K~))")
{'K~': -0.7, 'eps': 0.1}
"""

from __future__ import annotations

import dataclasses
import functools
import re
from typing import Any, Callable, Union

from proofs_checks.result import CheckResult

__all__ = ["attach", "where_point", "worst_where", "second_method"]

_NUM = re.compile(r"(?<![A-Za-z0-9_'~])([A-Za-z_][A-Za-z0-9_'~]*)=([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)")


def attach(r: CheckResult, label: str, value: Union[float, int, str, None], agrees: bool, note: str = "") -> CheckResult:
    """``r`` with the independent method ``(label, value)`` recorded; it passes only if ``agrees`` too.

    ``label`` must name the method's source (mpmath, sympy, exact rationals, ...); ``note`` says what
    was compared (it is appended to the detail, and flagged when the methods disagree)."""
    if isinstance(value, float) or hasattr(value, "__float__") and not isinstance(value, (int, str)):
        value = float(value)  # mpf -> float for the report
    text = f"{label}: {note}" if note else label
    detail = "; ".join(x for x in (r.detail, ("" if agrees else "INDEPENDENT METHOD DISAGREES: ") + text) if x)
    return dataclasses.replace(r, independent=(*r.independent, (label, value)), passed=bool(r.passed and agrees), detail=detail)


def where_point(where: str) -> dict[str, float]:
    """The ``name=number`` pairs of a sweep's ``where`` string, in order (later names do not overwrite)."""
    out: dict[str, float] = {}
    for k, v in _NUM.findall(str(where)):
        out.setdefault(k, float(v))
    return out


def worst_where(r: CheckResult) -> dict[str, float]:
    """:func:`where_point` of the "worst at ..." part of ``r.detail`` ({} when there is none)."""
    m = re.search(r"worst at ([^;]*)", r.detail or "")
    return where_point(m.group(1)) if m else {}


def second_method(companion: Callable[[CheckResult, str], CheckResult]) -> Callable[[Callable[..., CheckResult]], Callable[..., CheckResult]]:
    """Decorate a per-density check ``fn(density, ...)``: its result goes through ``companion(result, density)``,
    which attaches the independent method (and so decides, with the float64 sweep, whether it passes)."""

    def deco(fn: Callable[..., CheckResult]) -> Callable[..., CheckResult]:
        @functools.wraps(fn)
        def wrapped(density: str, *args: Any, **kwargs: Any) -> CheckResult:
            return companion(fn(density, *args, **kwargs), density)

        return wrapped

    return deco
