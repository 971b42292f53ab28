"""The one sweep of the numeric proof steps: run a step over a grid, record the worst point.

A check of a displayed proof step evaluates its two sides at every point of a grid (gains K of
N_delta, eps, KDE sample sizes n1, ...) and reports the worst one:

* a bound ``LHS <= RHS``: the largest ratio LHS/RHS (:func:`worse_ratio`, :func:`sweep_ratio`),
  reported by :func:`bound_result` as ``error = LHS/RHS`` with ``tolerance = 1 + BOUND_RTOL``;
* an identity ``value = reference``: the largest ``|value - reference| / scale``
  (:func:`worse_error`, :func:`sweep_error`), reported by :func:`equality_result`.

A point is kept only when it is strictly worse than the current one, so the first of equal
worst points wins (the order of the grid is part of the result).

Example
-------
>>> w = sweep_ratio(lambda x: (x * x, 1.0, f"x={x}"), [0.5, 0.9, 0.7])
>>> w
(0.81, 1.0, 'x=0.9')
>>> bound_result("demo", "D2", "ref", w, "method").passed
True
"""

from __future__ import annotations

import itertools
import math
from typing import Any, Callable, Iterable, Optional

from proofs_checks.basin import BOUND_RTOL
from proofs_checks.result import CheckResult

__all__ = [
    "check_name",
    "bound_result",
    "worse_ratio",
    "equality_result",
    "worse_error",
    "sweep_ratio",
    "sweep_error",
]

#: (lhs, rhs, where) of a bound; (value, reference, error, where) of an identity
Ratio = tuple[float, float, str]
Error = tuple[float, float, float, str]


def check_name(short: str, density: str) -> str:
    return f"proof_steps.{short}[{density}]"


def bound_result(short: str, density: str, ref: str, worst: tuple[float, float, str], method: str, reason: str = "",
                 detail: str = "", tol: float = 1.0 + BOUND_RTOL) -> CheckResult:
    """worst = (lhs, rhs, where) at the largest ratio lhs/rhs."""
    lhs, rhs, where = worst
    ratio = lhs / rhs if rhs not in (0.0, math.inf) else (0.0 if rhs == math.inf or lhs <= 0 else math.inf)
    if math.isnan(ratio):
        ratio = math.inf
    return CheckResult(name=check_name(short, density), ref=ref, reference=rhs, value=lhs, error=ratio, tolerance=tol,
                       passed=bool(ratio <= tol), method=method, reason=reason or "a bound: LHS/RHS <= 1 up to rounding",
                       error_kind="ratio", detail=(f"worst at {where}; " + detail).strip("; "))


def worse_ratio(cur: Optional[tuple[float, float, str]], lhs: float, rhs: float, where: str) -> tuple[float, float, str]:
    def r(t: tuple[float, float, str]) -> float:
        if t[1] == math.inf:
            return 0.0
        return t[0] / t[1] if t[1] > 0 else (math.inf if t[0] > 0 else 0.0)

    new = (float(lhs), float(rhs), where)
    return new if cur is None or r(new) > r(cur) else cur


def equality_result(short: str, density: str, ref: str, worst: tuple[float, float, float, str], tol: float, method: str,
                    reason: str, kind: str = "rel", detail: str = "") -> CheckResult:
    """worst = (value, reference, error, where)."""
    val, refv, err, where = worst
    return CheckResult(name=check_name(short, density), ref=ref, reference=refv, value=val, error=err, tolerance=tol,
                       passed=bool(err <= tol), method=method, reason=reason, error_kind=kind,
                       detail=(f"worst at {where}; " + detail).strip("; "))


def worse_error(cur, val: float, refv: float, scale: float, where: str, kind: str = "rel"):
    err = abs(val - refv) / (abs(scale) if kind == "rel" and scale != 0 else 1.0)
    new = (float(val), float(refv), float(err), where)
    return new if cur is None or err > cur[2] else cur


def _rows(out: Any) -> list:
    return [] if out is None else (out if isinstance(out, list) else [out])


def sweep_ratio(measure: Callable[..., Any], *axes: Iterable[Any], start: Optional[Ratio] = None,
                empty: Optional[Ratio] = None) -> Optional[Ratio]:
    """The worst (lhs, rhs, where) of a bound over the grid ``itertools.product(*axes)``, in grid order.

    ``measure(*point)`` returns one (lhs, rhs, where), a list of them, or None (the point is skipped);
    each is folded in with :func:`worse_ratio`, starting from ``start``; ``empty`` when nothing was measured.
    """
    worst = start
    for point in itertools.product(*axes):
        for lhs, rhs, where in _rows(measure(*point)):
            worst = worse_ratio(worst, lhs, rhs, where)
    return empty if worst is None else worst


def sweep_error(measure: Callable[..., Any], *axes: Iterable[Any], empty: Optional[Error] = None,
                kind: str = "rel") -> Optional[Error]:
    """The worst (value, reference, error, where) of an identity over ``itertools.product(*axes)``.

    ``measure(*point)`` returns one (value, reference, scale, where), a list of them, or None; each is
    folded in with :func:`worse_error` (error ``|value - reference|/|scale|``, or absolute for kind "abs");
    ``empty`` when nothing was measured.
    """
    worst = None
    for point in itertools.product(*axes):
        for val, refv, scale, where in _rows(measure(*point)):
            worst = worse_error(worst, val, refv, scale, where, kind)
    return empty if worst is None else worst
