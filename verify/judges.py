"""The judges: one function per tolerance rule, turning a :class:`~verify.model.Recomputed` into a verdict.

:data:`JUDGES` maps each rule of :data:`verify.tolerances.TOLERANCES` to its judge
``fn(claim, rec) -> Judgement`` (verdict, detail, difference recomputed - paper).
:func:`judge` does what every rule shares (a recompute that returned something else, an
inconclusive setting) and appends the recompute's own detail.

Example
-------
>>> from verify.model import Claim, Recomputed, AuditContext
>>> c = Claim(id="demo", ref="sec6", statement="K* = -0.928", kind="value", paper_value=-0.928,
...           printed="-0.928", recompute=lambda ctx: Recomputed(-0.92801, {"a": -0.92801, "b": -0.928012}))
>>> judge(c, c.recompute(AuditContext())).verdict
'confirmed'
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping, NamedTuple, Optional, Union

from verify.model import Claim, Outcome, Recomputed
from verify.tolerances import APPROX_FACTOR, IDENTITY_RTOL, METHOD_SPREAD_FRACTION, TOLERANCES, printed_half_unit

__all__ = ["Judgement", "JUDGES", "judge"]


class Judgement(NamedTuple):
    """A judge's decision: ``verdict``, ``detail`` (before the recompute's own detail), ``difference``."""

    verdict: str
    detail: str
    difference: Optional[float] = None


def _num(x: Any) -> Optional[float]:
    if isinstance(x, bool) or x is None:
        return None
    if isinstance(x, (int, float)):
        return float(x)
    try:
        return float(x)  # numpy scalars, mpf
    except (TypeError, ValueError):
        return None


def _fmt(x: Any) -> str:
    v = _num(x)
    if v is None:
        return str(x)
    return f"{v:.6g}"


def _numeric_methods(rec: Recomputed) -> dict[str, float]:
    out: dict[str, float] = {}
    for k, v in rec.methods.items():
        f = _num(v)
        if f is not None:
            out[k] = f
    return out


def _relation_holds(x: float, rel: str, bound: float) -> bool:
    return {"<": x < bound, "<=": x <= bound, ">": x > bound, ">=": x >= bound}[rel]


def _printed_number(claim: Claim, rec: Recomputed) -> Union[Judgement, tuple[float, float, dict[str, float]]]:
    """(paper value, recomputed value, numeric methods), or the error when the "value" rules cannot
    apply: they need a finite value, two numeric methods and a numeric paper value."""
    x, methods = _num(rec.value), _numeric_methods(rec)
    if x is None or not math.isfinite(x):
        return Judgement("error", f"recomputed value {rec.value!r} is not a finite number.")
    if len(methods) < 2:
        return Judgement("error", f"only {len(methods)} independent method(s) ({', '.join(methods) or 'none'}); two are required for a printed number.")
    pv = _num(claim.paper_value)
    if pv is None:
        return Judgement("error", "claim has no numeric paper_value.")
    return pv, x, methods


def judge_printed_value(claim: Claim, rec: Recomputed) -> Judgement:
    """Rule "value": rounds to the printed number, the methods agreeing to a tenth of its half-unit."""
    got = _printed_number(claim, rec)
    if isinstance(got, Judgement):
        return got
    pv, x, methods = got
    half = printed_half_unit(claim.printed or repr(pv))
    spread = max(methods.values()) - min(methods.values())
    if spread > METHOD_SPREAD_FRACTION * half:
        return Judgement("error", f"independent methods disagree by {spread:.3g} (> {METHOD_SPREAD_FRACTION} x half-unit {half:g}): {', '.join(f'{k}={v:.10g}' for k, v in methods.items())}.")
    diff = x - pv
    if abs(diff) <= half * (1 + 1e-9):
        return Judgement("confirmed", f"Recomputed {x:.6g} rounds to the printed {claim.printed} (difference {diff:+.2g}; methods agree to {spread:.1g}).", diff)
    return Judgement("discrepancy", f"Paper prints {claim.printed}; recomputed {x:.6g} (difference {diff:+.3g}, {abs(diff) / half:.1f} half-units of the last printed digit; methods agree to {spread:.1g}: {', '.join(f'{k}={v:.8g}' for k, v in methods.items())}).", diff)


def judge_order_of_magnitude(claim: Claim, rec: Recomputed) -> Judgement:
    """Rule "value.approx": within a factor APPROX_FACTOR of the paper's "~" number (1/2 <= x/p <= 2),
    same sign, the methods agreeing with each other to the same factor."""
    got = _printed_number(claim, rec)
    if isinstance(got, Judgement):
        return got
    pv, x, methods = got
    vals = list(methods.values())
    shown = claim.printed or _fmt(pv)
    if pv == 0 or x == 0 or any(v == 0 for v in vals):
        if all(v == pv for v in vals) and x == pv:
            return Judgement("confirmed", f"Recomputed {x:.3g} equals the paper's ~{shown}.", 0.0)
        return Judgement("discrepancy", f"Paper says ~{shown}; recomputed {x:.3g} (a zero on one side only: no factor relates them).", x - pv)
    if any((v > 0) != (pv > 0) for v in vals) or (x > 0) != (pv > 0):
        return Judgement("discrepancy", f"Paper says ~{shown}; recomputed {x:.3g} has the opposite sign.", x - pv)
    spread = max(abs(v) for v in vals) / min(abs(v) for v in vals)
    if spread > APPROX_FACTOR:
        return Judgement("error", f"methods disagree by a factor {spread:.3g} (> {APPROX_FACTOR:g}): {methods}.")
    ratio = x / pv
    if 1.0 / APPROX_FACTOR <= ratio <= APPROX_FACTOR:
        return Judgement("confirmed", f"Recomputed {x:.3g} is {ratio:.3g} x the paper's ~{shown} (within a factor {APPROX_FACTOR:g}).", x - pv)
    return Judgement("discrepancy", f"Paper says ~{shown}; recomputed {x:.3g} is {ratio:.3g} x it (allowed: a factor {APPROX_FACTOR:g} either way).", x - pv)


def judge_interval(claim: Claim, rec: Recomputed) -> Judgement:
    """Rule "value.monte_carlo" (and an empirical "rate"): the paper's number in the 95% interval; a
    printed Monte-Carlo figure stands for every value that rounds to it."""
    pv, x = _num(claim.paper_value), _num(rec.value)
    if rec.interval is None:
        return Judgement("error", "a Monte-Carlo claim needs a 95% interval.")
    lo, hi = (float(rec.interval[0]), float(rec.interval[1]))
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        return Judgement("error", f"invalid interval {rec.interval!r}.")
    if pv is None:
        return Judgement("error", "claim has no numeric paper_value.")
    if lo <= pv <= hi:
        return Judgement("confirmed", f"Paper's {claim.printed or _fmt(pv)} lies in the recomputed 95% interval [{lo:.4g}, {hi:.4g}] (estimate {_fmt(rec.value)}).", (x - pv) if x is not None else None)
    if claim.rule == "value.monte_carlo" and claim.printed is not None:
        half = printed_half_unit(claim.printed)
        if lo <= pv + half and hi >= pv - half:
            return Judgement("confirmed", f"The recomputed 95% interval [{lo:.4g}, {hi:.4g}] contains values that round to the printed {claim.printed} (estimate {_fmt(rec.value)}).", (x - pv) if x is not None else None)
    gap = lo - pv if pv < lo else pv - hi
    return Judgement("discrepancy", f"Paper's {claim.printed or _fmt(pv)} lies outside the recomputed 95% interval [{lo:.4g}, {hi:.4g}] by {gap:.3g} (estimate {_fmt(rec.value)}).", (x - pv) if x is not None else gap)


def judge_rate(claim: Claim, rec: Recomputed) -> Judgement:
    """Rule "rate": a fitted slope (with an interval) through :func:`judge_interval`; a theoretical
    exponent exactly (to IDENTITY_RTOL, its check passed)."""
    if rec.interval is not None:
        return judge_interval(claim, rec)
    pv, x = _num(claim.paper_value), _num(rec.value)
    if x is None or pv is None:
        return Judgement("error", "a rate claim needs a numeric recomputed exponent and paper value.")
    tol = IDENTITY_RTOL * max(1.0, abs(pv))
    if rec.passed is False:
        return Judgement("discrepancy", f"the exponent check failed (recomputed {x:.6g}, paper {_fmt(pv)}).", x - pv)
    if abs(x - pv) <= tol:
        return Judgement("confirmed", f"Exponent {x:.6g} equals the paper's {claim.printed or _fmt(pv)}.", x - pv)
    return Judgement("discrepancy", f"Paper's exponent {claim.printed or _fmt(pv)}; recomputed {x:.6g} (difference {x - pv:+.3g}).", x - pv)


def judge_inequality(claim: Claim, rec: Recomputed) -> Judgement:
    """Rule "inequality": the relation holds (a whole interval on the claimed side; straddling = inconclusive)."""
    rel, pv, x = claim.relation, _num(claim.paper_value), _num(rec.value)
    if rel is None or pv is None:
        if rec.passed is None:
            return Judgement("error", "an inequality claim needs a relation and bound, or a passed flag.")
        return Judgement("confirmed" if rec.passed else "discrepancy", "The inequality check passed." if rec.passed else "The inequality check FAILED.")
    if rec.interval is not None:
        lo, hi = float(rec.interval[0]), float(rec.interval[1])
        both = [_relation_holds(lo, rel, pv), _relation_holds(hi, rel, pv)]
        if all(both):
            return Judgement("confirmed", f"The whole 95% interval [{lo:.4g}, {hi:.4g}] satisfies {rel} {_fmt(pv)}.")
        if not any(both):
            return Judgement("discrepancy", f"The whole 95% interval [{lo:.4g}, {hi:.4g}] violates {rel} {_fmt(pv)}.", (x - pv) if x is not None else None)
        return Judgement("inconclusive", f"Inconclusive: the 95% interval [{lo:.4g}, {hi:.4g}] straddles the bound {_fmt(pv)} at this sample size.")
    if x is None or math.isnan(x):
        return Judgement("error", f"recomputed value {rec.value!r} is not a number.")
    if math.isinf(x) and not math.isinf(pv):
        return Judgement("error", f"recomputed value {rec.value!r} is not a finite number.")
    holds = _relation_holds(x, rel, pv)  # x infinite against an infinite bound ("sup < inf"): decided by the relation
    if rec.passed is False:
        holds = False
    if holds:
        return Judgement("confirmed", f"Recomputed {x:.6g} {rel} {_fmt(pv)} holds (margin {abs(x - pv):.3g}).", x - pv)
    by = f" (violated by {abs(x - pv):.3g})" if math.isfinite(x - pv) else ""
    return Judgement("discrepancy", f"Paper claims x {rel} {claim.printed or _fmt(pv)}; recomputed x = {x:.6g}{by}.", x - pv if math.isfinite(x - pv) else None)


def judge_assumption(claim: Claim, rec: Recomputed) -> Judgement:
    """Rule "assumption": the density reports the property ("holds" / "fails") the paper asserts."""
    p = claim.paper_value
    if not isinstance(rec.value, bool):
        return Judgement("error", f"an assumption check must return a bool value; got {rec.value!r}.")
    says = {"holds": True, "fails": False}.get(str(p))
    if says is None:
        return Judgement("error", f"assumption paper_value must be 'holds' or 'fails'; got {p!r}.")
    if rec.value == says:
        return Judgement("confirmed", f"The paper says it {p}; the density reports it {'holds' if rec.value else 'fails'}.")
    return Judgement("discrepancy", f"The paper says it {p}; the density reports it {'holds' if rec.value else 'FAILS'}.")


def judge_exact(claim: Claim, rec: Recomputed) -> Judgement:
    """Rules "identity" and "algorithm": the check passed and the value equals the paper's (IDENTITY_RTOL)."""
    p, pv, x = claim.paper_value, _num(claim.paper_value), _num(rec.value)
    if rec.passed is False:
        return Judgement("discrepancy", "The underlying check FAILED.", (x - pv) if (x is not None and pv is not None) else None)
    if pv is not None:
        if x is None:
            if isinstance(p, str) and rec.value is not None:
                if str(rec.value) == p:
                    return Judgement("confirmed", f"Recomputed {rec.value!r} equals the paper's {p!r}.")
                return Judgement("discrepancy", f"Paper says {p!r}; recomputed {rec.value!r}.")
            return Judgement("error", f"recomputed value {rec.value!r} is not numeric.")
        tol = IDENTITY_RTOL * max(1.0, abs(pv))
        if abs(x - pv) <= tol:
            return Judgement("confirmed", f"Recomputed {x:.12g} equals the paper's {claim.printed or _fmt(pv)} (difference {x - pv:+.2g}).", x - pv)
        return Judgement("discrepancy", f"Paper says {claim.printed or _fmt(pv)}; recomputed {x:.12g} (difference {x - pv:+.3g}, tolerance {tol:.1g}).", x - pv)
    if rec.passed is None:
        return Judgement("error", "no paper value and no check result.")
    return Judgement("confirmed", "The underlying check passed.")


#: rule -> its judge (every rule of TOLERANCES has one)
JUDGES: Mapping[str, Callable[[Claim, Recomputed], Judgement]] = {
    "value": judge_printed_value,
    "value.approx": judge_order_of_magnitude,
    "value.monte_carlo": judge_interval,
    "identity": judge_exact,
    "inequality": judge_inequality,
    "rate": judge_rate,
    "assumption": judge_assumption,
    "algorithm": judge_exact,
}
assert set(JUDGES) == set(TOLERANCES), "every tolerance rule needs exactly one judge"


def judge(claim: Claim, rec: Recomputed) -> Outcome:
    """Decide the verdict of ``claim`` from ``rec`` by the judge of the claim's tolerance rule."""
    if not isinstance(rec, Recomputed):
        return Outcome(claim, "error", f"recompute returned {type(rec).__name__}, not Recomputed", None)
    if rec.inconclusive_reason:
        j = Judgement("inconclusive", f"Inconclusive: {rec.inconclusive_reason}.")
    else:
        fn = JUDGES.get(claim.rule)
        j = fn(claim, rec) if fn is not None else Judgement("error", f"unknown rule {claim.rule!r}.")
    full = j.detail if not rec.detail else f"{j.detail} {rec.detail}"
    return Outcome(claim, j.verdict, full.strip(), rec, j.difference)
