"""The errata: every discrepancy of an audit grouped by its cause and ordered by severity.

:func:`group_causes` turns the outcomes of an audit into :class:`CauseGroup` s -- one per cause of
:mod:`verify.causes` that explains at least one discrepancy (plus one per unclassified claim), with
the most serious severity among its claims, ordered by :data:`verify.findings.SEVERITIES` and then
by the paper order of their first claim.  :func:`errata_markdown` writes the list a referee sends
to the authors (``verify --errata PATH``): for each cause its paper location, the paper's words
(each claim's quote when it has one, else its statement), the correction, and the evidence (every
method and its value).

Example
-------
>>> from verify.audit import AuditResult
>>> errata_markdown(AuditResult((), {"mode": "quick", "seed": 0}, 0.0)).splitlines()[0]
'# Errata'
>>> group_causes(())
()
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Optional

from verify.audit import AuditResult
from verify.causes import CAUSES, UNCLASSIFIED
from verify.findings import SEVERITIES
from verify.model import Outcome
from verify.text import short

__all__ = ["CauseGroup", "group_causes", "errata_markdown", "write_errata", "evidence_text", "paper_words"]


@dataclass(frozen=True)
class CauseGroup:
    """One cause and the discrepancies it explains (``outcomes``, in paper order)."""

    cause: str
    severity: str
    title: str
    where: str
    correction: str
    outcomes: tuple[Outcome, ...]

    @property
    def claim_ids(self) -> tuple[str, ...]:
        return tuple(o.claim.id for o in self.outcomes)


def _rank(sev: Optional[str]) -> int:
    return SEVERITIES.index(sev) if sev in SEVERITIES else len(SEVERITIES)


def group_causes(outcomes: Iterable[Outcome]) -> tuple[CauseGroup, ...]:
    """The discrepancies of ``outcomes`` grouped by cause, most serious first."""
    by_id = {c.id: c for c in CAUSES}
    groups: dict[str, list[Outcome]] = {}
    for o in outcomes:
        if o.verdict != "discrepancy":
            continue
        key = o.cause if o.cause and o.cause != UNCLASSIFIED else f"{UNCLASSIFIED}:{o.claim.id}"
        groups.setdefault(key, []).append(o)
    out = []
    for key, outs in groups.items():
        sev = min((o.severity for o in outs), key=_rank)
        c = by_id.get(key)
        if c is None:  # unclassified: its own group
            o = outs[0]
            out.append(CauseGroup(key, sev or "statement", o.claim.statement, o.claim.ref, o.correction or "", tuple(outs)))
        else:
            corr = outs[0].correction if len(outs) == 1 else c.correction
            if "{" in (corr or ""):
                corr = outs[0].correction  # the cause's text needs one claim's values
            out.append(CauseGroup(c.id, sev or c.severity, c.title, c.where, corr or "", tuple(outs)))
    order = {g.cause: i for i, g in enumerate(out)}
    return tuple(sorted(out, key=lambda g: (_rank(g.severity), order[g.cause])))


def paper_words(o: Outcome) -> str:
    """What the paper says: the claim's quote when it carries one, else its statement."""
    q = getattr(o.claim, "quote", None)
    return q if q else o.claim.statement


def evidence_text(o: Outcome) -> str:
    """The methods and their values, then the 95 % interval when there is one."""
    r = o.recomputed
    if r is None:
        return o.detail
    parts = [f"{k} = {short(v)}" for k, v in r.methods.items()]
    if r.interval is not None:
        parts.append(f"95 % interval [{short(r.interval[0])}, {short(r.interval[1])}]")
    if getattr(o, "certified", None):
        lo, hi = o.enclosure or (None, None)
        parts.append(f"CERTIFIED (Arb) enclosure [{lo!r}, {hi!r}], disjoint from the printed interval" if o.verdict == "discrepancy"
                     else f"CERTIFIED (Arb) enclosure [{lo!r}, {hi!r}]")
    elif getattr(o, "certified", None) is False and o.severity == "value":
        parts.append(f"not certified: {getattr(o, 'certified_reason', None) or 'no enclosure'}")
    return "; ".join(parts) if parts else o.detail


def _md(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def errata_markdown(res: AuditResult) -> str:
    """The errata list (Markdown), one section per cause, most serious first."""
    groups = group_causes(res.outcomes)
    n = sum(len(g.outcomes) for g in groups)
    counts = {s: 0 for s in SEVERITIES}
    for g in groups:
        for o in g.outcomes:
            if o.severity in counts:
                counts[o.severity] += 1
    out = ["# Errata", "",
           f"Audit mode `{res.settings.get('mode')}`, seed {res.settings.get('seed')}: {n} discrepancies from "
           f"{len(groups)} causes (" + ", ".join(f"{k} {v}" for k, v in counts.items()) + ").", ""]
    for i, g in enumerate(groups, 1):
        out += [f"## {i}. [{g.severity}] {g.title}", "", f"- **Cause:** `{g.cause}`", f"- **Where:** {g.where}",
                f"- **Correction:** {g.correction}", "", "| claim | paper location | the paper's words | correction | evidence |",
                "|---|---|---|---|---|"]
        for o in g.outcomes:
            out.append(f"| `{o.claim.id}` ({o.severity}) | {_md(o.claim.ref)} | {_md(paper_words(o))} | "
                       f"{_md(o.correction or '')} | {_md(evidence_text(o))} |")
        out.append("")
    if not groups:
        out.append("No discrepancy.")
    return "\n".join(out) + "\n"


def write_errata(res: AuditResult, path: str | Path) -> None:
    """Write :func:`errata_markdown` of ``res`` to ``path``."""
    Path(path).write_text(errata_markdown(res))
