"""The audit: run claims, judge each against its tolerance rule, time it.

``run_claim`` recomputes one claim and judges it (:func:`verify.judges.judge`), catching every
exception (-> verdict "error"; a :class:`~verify.model.CheckNotFound` without a traceback);
every discrepancy gets its severity, correction and cause (:func:`verify.findings.classify`);
``run_audit`` runs a list of claims with one :class:`~verify.model.AuditContext` (its cache shared
across claims, the proofs_checks suites the claims read started in a background worker first),
with a progress callback.

Example
-------
>>> from verify.model import Claim, Recomputed, AuditContext
>>> c = Claim(id="demo", ref="sec6", statement="K* = -0.928", kind="value", paper_value=-0.928,
...           printed="-0.928", recompute=lambda ctx: Recomputed(-0.92801, {"a": -0.92801, "b": -0.928012}))
>>> run_claim(c, AuditContext()).verdict
'confirmed'
"""

from __future__ import annotations

import dataclasses
import time
import traceback
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Optional, Sequence

from verify.certify import certify
from verify.findings import SEVERITIES, classify
from verify.judges import judge
from verify.model import VERDICTS, AuditContext, CheckNotFound, Claim, Outcome

__all__ = ["run_claim", "run_audit", "AuditResult"]


@dataclass(frozen=True)
class AuditResult:
    """The outcomes of an audit, in the order of the claims, with its settings and wall time."""

    outcomes: tuple[Outcome, ...]
    settings: dict[str, Any]
    seconds: float

    def counts(self) -> dict[str, int]:
        out = {v: 0 for v in VERDICTS}
        for o in self.outcomes:
            out[o.verdict] += 1
        return out

    def severity_counts(self) -> dict[str, int]:
        """Discrepancies per severity (:data:`verify.findings.SEVERITIES`), most serious first."""
        out = {s: 0 for s in SEVERITIES}
        for o in self.outcomes:
            if o.verdict == "discrepancy" and o.severity in out:
                out[o.severity] += 1
        return out

    def exit_code(self) -> int:
        c = self.counts()
        if c["error"]:
            return 2
        if c["discrepancy"] or c["inconclusive"] or c["stale"]:
            return 1
        return 0


def run_claim(claim: Claim, ctx: AuditContext) -> Outcome:
    """Recompute and judge one claim; any exception becomes verdict "error"."""
    t0 = time.perf_counter()
    try:
        rec = claim.recompute(ctx)
        o = judge(claim, rec)
        tb = ""
    except CheckNotFound as exc:  # a claim names a check that does not exist: the message says which
        o = Outcome(claim, "error", f"Check could not run: {exc}", None)
        tb = ""
    except Exception as exc:  # a check that could not run
        o = Outcome(claim, "error", f"Check could not run: {type(exc).__name__}: {exc}", None)
        tb = traceback.format_exc(limit=6)
    dt = time.perf_counter() - t0
    return _with_enclosure_method(certify(classify(dataclasses.replace(o, seconds=dt, traceback=tb)), ctx))


def _with_enclosure_method(o: Outcome) -> Outcome:
    """An Arb enclosure of the claim's quantity (:mod:`verify.certify`) is an independent method: its
    midpoint joins the evidence (``methods``), beside the methods the verdict was judged from."""
    if o.enclosure is None or o.recomputed is None:
        return o
    lo, hi = o.enclosure
    label = "arb enclosure midpoint (verify.certify, python-flint)"
    return dataclasses.replace(o, recomputed=dataclasses.replace(o.recomputed, methods={**o.recomputed.methods, label: 0.5 * (lo + hi)}))


def run_audit(
    claims: Sequence[Claim],
    ctx: AuditContext,
    progress: Optional[Callable[[int, int, str], None]] = None,
    stale: Optional[Mapping[str, str]] = None,
) -> AuditResult:
    """Run ``claims`` in order with one shared context (its cache is reused across claims); a claim
    in ``stale`` (id -> detail: its quote is not in the audited paper, :func:`verify.anchors.resolve_all`)
    is not recomputed but gets verdict "stale"."""
    stale = stale or {}
    t0 = time.perf_counter()
    outs = []
    n = len(claims)
    suites: list[str] = []
    for c in claims:
        for m in (() if c.id in stale else c.prefetch):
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
            c = claims[i]
            done[i] = Outcome(c, "stale", stale[c.id]) if c.id in stale else run_claim(c, ctx)
        outs = [done[i] for i in range(n)]
        if progress is not None:
            progress(n, n, "")
    finally:
        ctx.close()
    return AuditResult(tuple(outs), ctx.settings(), time.perf_counter() - t0)
