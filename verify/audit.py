"""The audit: run claims, judge each against its tolerance rule, time it.

``judge(claim, recomputed)`` turns a :class:`~verify.registry.Recomputed` into a verdict
(confirmed | discrepancy | inconclusive | error) with a referee-ready ``detail``;
``run_audit`` runs a list of claims with one :class:`~verify.registry.AuditContext`,
catching every exception per claim (-> verdict "error"), with a progress bar on a TTY.

Example
-------
>>> from verify.registry import Claim, Recomputed, AuditContext
>>> c = Claim(id="demo", ref="sec6", statement="K* = -0.928", kind="value", paper_value=-0.928,
...           printed="-0.928", recompute=lambda ctx: Recomputed(-0.92801, {"a": -0.92801, "b": -0.928012}))
>>> judge(c, c.recompute(AuditContext())).verdict
'confirmed'
"""

from __future__ import annotations

import math
import time
import traceback
from dataclasses import dataclass
from typing import Any, Callable, Optional, Sequence

from verify.registry import (
    IDENTITY_RTOL,
    METHOD_SPREAD_FRACTION,
    ORDER_OF_MAGNITUDE_DECADES,
    AuditContext,
    Claim,
    Recomputed,
    printed_half_unit,
)

__all__ = ["Outcome", "judge", "run_claim", "run_audit", "AuditResult"]


@dataclass(frozen=True)
class Outcome:
    """The verdict on one claim."""

    claim: Claim
    verdict: str
    detail: str
    recomputed: Optional[Recomputed] = None
    difference: Optional[float] = None
    seconds: float = 0.0
    traceback: str = ""


@dataclass(frozen=True)
class AuditResult:
    outcomes: tuple[Outcome, ...]
    settings: dict[str, Any]
    seconds: float

    def counts(self) -> dict[str, int]:
        out = {v: 0 for v in ("confirmed", "discrepancy", "inconclusive", "error")}
        for o in self.outcomes:
            out[o.verdict] += 1
        return out

    def exit_code(self) -> int:
        c = self.counts()
        if c["error"]:
            return 2
        if c["discrepancy"] or c["inconclusive"]:
            return 1
        return 0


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


def judge(claim: Claim, rec: Recomputed) -> Outcome:
    """Decide the verdict of ``claim`` from ``rec`` by the claim's tolerance rule."""

    def out(verdict: str, detail: str, diff: Optional[float] = None) -> Outcome:
        full = detail if not rec.detail else f"{detail} {rec.detail}"
        return Outcome(claim, verdict, full.strip(), rec, diff)

    if not isinstance(rec, Recomputed):
        return Outcome(claim, "error", f"recompute returned {type(rec).__name__}, not Recomputed", None)
    if rec.inconclusive_reason:
        return out("inconclusive", f"Inconclusive: {rec.inconclusive_reason}.")
    rule = claim.rule
    p = claim.paper_value
    pv = _num(p)
    x = _num(rec.value)
    methods = _numeric_methods(rec)

    if rule in ("value", "value.approx"):
        if x is None or not math.isfinite(x):
            return out("error", f"recomputed value {rec.value!r} is not a finite number.")
        if len(methods) < 2:
            return out("error", f"only {len(methods)} independent method(s) ({', '.join(methods) or 'none'}); two are required for a printed number.")
        if pv is None:
            return out("error", "claim has no numeric paper_value.")
        if rule == "value":
            half = printed_half_unit(claim.printed or repr(pv))
            spread = max(methods.values()) - min(methods.values())
            if spread > METHOD_SPREAD_FRACTION * half:
                return out("error", f"independent methods disagree by {spread:.3g} (> {METHOD_SPREAD_FRACTION} x half-unit {half:g}): {', '.join(f'{k}={v:.10g}' for k, v in methods.items())}.")
            diff = x - pv
            if abs(diff) <= half * (1 + 1e-9):
                return out("confirmed", f"Recomputed {x:.6g} rounds to the printed {claim.printed} (difference {diff:+.2g}; methods agree to {spread:.1g}).", diff)
            return out("discrepancy", f"Paper prints {claim.printed}; recomputed {x:.6g} (difference {diff:+.3g}, {abs(diff) / half:.1f} half-units of the last printed digit; methods agree to {spread:.1g}: {', '.join(f'{k}={v:.8g}' for k, v in methods.items())}).", diff)
        # order of magnitude
        vals = list(methods.values())
        if pv == 0 or any(v == 0 for v in vals) or x == 0:
            ok = all(v == pv for v in vals)
            dec = 0.0 if ok else math.inf
        else:
            if any((v > 0) != (pv > 0) for v in vals):
                return out("discrepancy", f"Paper says ~{claim.printed or _fmt(pv)}; recomputed {x:.3g} has the opposite sign.", x - pv)
            logs = [math.log10(abs(v)) for v in vals]
            if max(logs) - min(logs) > ORDER_OF_MAGNITUDE_DECADES:
                return out("error", f"methods disagree by {max(logs) - min(logs):.2f} decades: {methods}.")
            dec = abs(math.log10(abs(x) / abs(pv)))
        if dec <= ORDER_OF_MAGNITUDE_DECADES:
            return out("confirmed", f"Recomputed {x:.3g} is within {dec:.2f} decades of the paper's ~{claim.printed or _fmt(pv)}.", x - pv)
        return out("discrepancy", f"Paper says ~{claim.printed or _fmt(pv)}; recomputed {x:.3g} is {dec:.2f} decades away (allowed {ORDER_OF_MAGNITUDE_DECADES}).", x - pv)

    if rule == "value.monte_carlo" or (rule == "rate" and rec.interval is not None):
        if rec.interval is None:
            return out("error", "a Monte-Carlo claim needs a 95% interval.")
        lo, hi = (float(rec.interval[0]), float(rec.interval[1]))
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            return out("error", f"invalid interval {rec.interval!r}.")
        if pv is None:
            return out("error", "claim has no numeric paper_value.")
        if lo <= pv <= hi:
            return out("confirmed", f"Paper's {claim.printed or _fmt(pv)} lies in the recomputed 95% interval [{lo:.4g}, {hi:.4g}] (estimate {_fmt(rec.value)}).", (x - pv) if x is not None else None)
        if rule == "value.monte_carlo" and claim.printed is not None:
            # a printed Monte-Carlo figure stands for every value that rounds to it
            half = printed_half_unit(claim.printed)
            if lo <= pv + half and hi >= pv - half:
                return out("confirmed", f"The recomputed 95% interval [{lo:.4g}, {hi:.4g}] contains values that round to the printed {claim.printed} (estimate {_fmt(rec.value)}).", (x - pv) if x is not None else None)
        gap = lo - pv if pv < lo else pv - hi
        return out("discrepancy", f"Paper's {claim.printed or _fmt(pv)} lies outside the recomputed 95% interval [{lo:.4g}, {hi:.4g}] by {gap:.3g} (estimate {_fmt(rec.value)}).", (x - pv) if x is not None else gap)

    if rule == "rate":  # exact exponent
        if x is None or pv is None:
            return out("error", "a rate claim needs a numeric recomputed exponent and paper value.")
        tol = IDENTITY_RTOL * max(1.0, abs(pv))
        if rec.passed is False:
            return out("discrepancy", f"the exponent check failed (recomputed {x:.6g}, paper {_fmt(pv)}).", x - pv)
        if abs(x - pv) <= tol:
            return out("confirmed", f"Exponent {x:.6g} equals the paper's {claim.printed or _fmt(pv)}.", x - pv)
        return out("discrepancy", f"Paper's exponent {claim.printed or _fmt(pv)}; recomputed {x:.6g} (difference {x - pv:+.3g}).", x - pv)

    if rule == "inequality":
        rel = claim.relation
        if rel is None or pv is None:
            if rec.passed is None:
                return out("error", "an inequality claim needs a relation and bound, or a passed flag.")
            return out("confirmed" if rec.passed else "discrepancy", "The inequality check passed." if rec.passed else "The inequality check FAILED.")
        if rec.interval is not None:
            lo, hi = float(rec.interval[0]), float(rec.interval[1])
            both = [_relation_holds(lo, rel, pv), _relation_holds(hi, rel, pv)]
            if all(both):
                return out("confirmed", f"The whole 95% interval [{lo:.4g}, {hi:.4g}] satisfies {rel} {_fmt(pv)}.")
            if not any(both):
                return out("discrepancy", f"The whole 95% interval [{lo:.4g}, {hi:.4g}] violates {rel} {_fmt(pv)}.", (x - pv) if x is not None else None)
            return out("inconclusive", f"Inconclusive: the 95% interval [{lo:.4g}, {hi:.4g}] straddles the bound {_fmt(pv)} at this sample size.")
        if x is None or not math.isfinite(x):
            return out("error", f"recomputed value {rec.value!r} is not a finite number.")
        holds = _relation_holds(x, rel, pv)
        if rec.passed is False:
            holds = False
        if holds:
            return out("confirmed", f"Recomputed {x:.6g} {rel} {_fmt(pv)} holds (margin {abs(x - pv):.3g}).", x - pv)
        return out("discrepancy", f"Paper claims x {rel} {claim.printed or _fmt(pv)}; recomputed x = {x:.6g} (violated by {abs(x - pv):.3g}).", x - pv)

    if rule == "assumption":
        if not isinstance(rec.value, bool):
            return out("error", f"an assumption check must return a bool value; got {rec.value!r}.")
        says = {"holds": True, "fails": False}.get(str(p))
        if says is None:
            return out("error", f"assumption paper_value must be 'holds' or 'fails'; got {p!r}.")
        if rec.value == says:
            return out("confirmed", f"The paper says it {p}; the density reports it {'holds' if rec.value else 'fails'}.")
        return out("discrepancy", f"The paper says it {p}; the density reports it {'holds' if rec.value else 'FAILS'}.")

    if rule in ("identity", "algorithm"):
        if rec.passed is False:
            return out("discrepancy", "The underlying check FAILED.", (x - pv) if (x is not None and pv is not None) else None)
        if pv is not None:
            if x is None:
                if isinstance(p, str) and rec.value is not None:
                    if str(rec.value) == p:
                        return out("confirmed", f"Recomputed {rec.value!r} equals the paper's {p!r}.")
                    return out("discrepancy", f"Paper says {p!r}; recomputed {rec.value!r}.")
                return out("error", f"recomputed value {rec.value!r} is not numeric.")
            tol = IDENTITY_RTOL * max(1.0, abs(pv))
            if abs(x - pv) <= tol:
                return out("confirmed", f"Recomputed {x:.12g} equals the paper's {claim.printed or _fmt(pv)} (difference {x - pv:+.2g}).", x - pv)
            return out("discrepancy", f"Paper says {claim.printed or _fmt(pv)}; recomputed {x:.12g} (difference {x - pv:+.3g}, tolerance {tol:.1g}).", x - pv)
        if rec.passed is None:
            return out("error", "no paper value and no check result.")
        return out("confirmed", "The underlying check passed.")

    return out("error", f"unknown rule {rule!r}.")


def run_claim(claim: Claim, ctx: AuditContext) -> Outcome:
    """Recompute and judge one claim; any exception becomes verdict "error"."""
    t0 = time.perf_counter()
    try:
        rec = claim.recompute(ctx)
        o = judge(claim, rec)
        tb = ""
    except NotImplementedError as exc:
        o = Outcome(claim, "error", f"Check could not run: {exc}", None)
        tb = ""
    except Exception as exc:  # a check that could not run
        o = Outcome(claim, "error", f"Check could not run: {type(exc).__name__}: {exc}", None)
        tb = traceback.format_exc(limit=6)
    dt = time.perf_counter() - t0
    return Outcome(o.claim, o.verdict, o.detail, o.recomputed, o.difference, dt, tb)


def run_audit(
    claims: Sequence[Claim],
    ctx: AuditContext,
    progress: Optional[Callable[[int, int, str], None]] = None,
) -> AuditResult:
    """Run ``claims`` in order with one shared context (its cache is reused across claims)."""
    t0 = time.perf_counter()
    outs = []
    n = len(claims)
    suites: list[str] = []
    for c in claims:
        for m in c.prefetch:
            if m not in suites:
                suites.append(m)
    try:
        if suites:
            from verify.claims._sources import prefetch

            prefetch(ctx, sorted(suites, key=lambda m: (m != "asymptotics", m != "identities")))  # the slowest suites first
        # claims that read a background suite run last, so the worker overlaps the rest
        order = [i for i, c in enumerate(claims) if not c.prefetch] + [i for i, c in enumerate(claims) if c.prefetch]
        done: dict[int, Outcome] = {}
        for j, i in enumerate(order):
            if progress is not None:
                progress(j, n, claims[i].id)
            done[i] = run_claim(claims[i], ctx)
        outs = [done[i] for i in range(n)]
        if progress is not None:
            progress(n, n, "")
    finally:
        ctx.close()
    return AuditResult(tuple(outs), ctx.settings(), time.perf_counter() - t0)
