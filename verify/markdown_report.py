"""The Markdown report of an audit (``verify --markdown PATH``): what matters first.

It opens with the counts (per verdict, per severity of the discrepancies) and the list of causes
(:func:`verify.errata.group_causes`: each error of the paper once, with its severity, correction and
every claim it explains), then gives one table per paper section with the statement of each claim
that is not confirmed, and puts the confirmed claims of the section in a collapsed ``<details>``.

Example
-------
>>> from verify.audit import AuditResult
>>> markdown_text(AuditResult((), {"mode": "quick", "seed": 0}, 0.0)).splitlines()[0]
"# Audit of the paper's claims"
"""

from __future__ import annotations

from pathlib import Path

from verify.audit import AuditResult
from verify.errata import group_causes
from verify.model import SECTION_ORDER
from verify.text import paper_text, recomputed_text

__all__ = ["markdown_text", "write_markdown"]

_ORDER = ("discrepancy", "stale", "error", "inconclusive", "confirmed")


def _md(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def markdown_text(res: AuditResult) -> str:
    c = res.counts()
    out = ["# Audit of the paper's claims", "", f"Mode `{res.settings.get('mode')}`, seed {res.settings.get('seed')}, "
           f"{len(res.outcomes)} claims, {res.seconds:.1f} s.", "",
           "| verdict | count |", "|---|---|"] + [f"| {v} | {n} |" for v, n in c.items()] + [""]
    groups = group_causes(res.outcomes)
    if groups:
        out += ["| severity | discrepancies |", "|---|---|"] + [f"| {k} | {v} |" for k, v in res.severity_counts().items()] + [""]
        out += [f"## What the audit found: {len(groups)} causes, most serious first", ""]
        for i, g in enumerate(groups, 1):
            ids = ", ".join(f"`{x}`" for x in g.claim_ids)
            out += [f"{i}. **[{g.severity}] {_md(g.title)}** ({g.where}). *Correction:* {_md(g.correction)} *Claims:* {ids}", ""]
    rank = {v: i for i, v in enumerate(_ORDER)}
    secs = sorted({o.claim.section for o in res.outcomes}, key=lambda s: SECTION_ORDER.index(s) if s in SECTION_ORDER else 99)
    for s in secs:
        sel = sorted((o for o in res.outcomes if o.claim.section == s), key=lambda o: rank.get(o.verdict, 9))
        open_ = [o for o in sel if o.verdict != "confirmed"]
        conf = [o for o in sel if o.verdict == "confirmed"]
        out += [f"## {s}", ""]
        if open_:
            out += ["| verdict | id | statement | paper | recomputed | detail |", "|---|---|---|---|---|---|"]
            for o in open_:
                v = o.verdict + (f" ({o.severity}, cause `{o.cause}`)" if o.verdict == "discrepancy" else "")
                out.append(f"| {v} | `{o.claim.id}` | {_md(o.claim.statement)} | {_md(paper_text(o))} | "
                           f"{_md(recomputed_text(o))} | {_md(o.detail)} |")
            out.append("")
        if conf:
            out += [f"<details><summary>{len(conf)} confirmed</summary>", "", "| id | statement | paper | recomputed |", "|---|---|---|---|"]
            out += [f"| `{o.claim.id}` | {_md(o.claim.statement)} | {_md(paper_text(o))} | {_md(recomputed_text(o))} |" for o in conf]
            out += ["", "</details>", ""]
    return "\n".join(out) + "\n"


def write_markdown(res: AuditResult, path: str | Path) -> None:
    """Write :func:`markdown_text` of ``res`` to ``path``."""
    Path(path).write_text(markdown_text(res))
