"""Reports of an audit: terminal summary, JSON (validated against report_schema.json), Markdown, JUnit XML.

The JSON is written by the suite's one serializer (:mod:`verify.serialize`), as ``verify channel``'s.

Example
-------
>>> from verify.audit import AuditResult
>>> print(summary_text(AuditResult((), {"mode": "quick"}, 0.0)).splitlines()[0])
verify: 0 claims in 0.0 s (mode quick)
"""

from __future__ import annotations

import json
import textwrap
import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path
from typing import Any

from verify import serialize
from verify.audit import AuditResult
from verify.errata import group_causes
from verify.markdown_report import write_markdown
from verify.text import paper_text, recomputed_text
from verify.model import Outcome
from verify.serialize import json_scalar, package_versions

__all__ = ["summary_text", "paper_text", "recomputed_text", "to_json_dict", "write_json", "write_markdown", "write_junit", "load_schema", "validate"]


def _outcome_dict(o: Outcome) -> dict[str, Any]:
    c, r = o.claim, o.recomputed
    return {
        "id": c.id,
        "ref": c.ref,
        "section": c.section,
        "statement": c.statement,
        "kind": c.kind,
        "rule": c.rule,
        "tolerance": c.tolerance_text(),
        "tolerance_reason": c.tolerance.reason,
        "paper_value": json_scalar(c.paper_value),
        "printed": c.printed,
        "relation": c.relation,
        "verdict": o.verdict,
        "detail": o.detail,
        "difference": json_scalar(o.difference),
        "seconds": round(o.seconds, 4),
        "severity": o.severity,
        "correction": o.correction,
        "cause": o.cause,
        "certified": o.certified,
        "enclosure": None if o.enclosure is None else [json_scalar(o.enclosure[0]), json_scalar(o.enclosure[1])],
        "quote": c.quote,
        "quote_pick": c.quote_pick,
        "quote_note": c.quote_note,
        "certified_reason": o.certified_reason,
        "recomputed": None if r is None else {
            "value": json_scalar(r.value),
            "methods": {str(k): json_scalar(v) for k, v in r.methods.items()},
            "interval": None if r.interval is None else [json_scalar(r.interval[0]), json_scalar(r.interval[1])],
            "settings": {str(k): json_scalar(v) if not isinstance(v, (list, tuple)) else [json_scalar(u) for u in v] for k, v in r.settings.items()},
            "inconclusive_reason": r.inconclusive_reason,
        },
    }


def to_json_dict(res: AuditResult) -> dict[str, Any]:
    from verify import __version__

    return {
        "schema_version": 1,
        "verify_version": __version__,
        "settings": {k: json_scalar(v) for k, v in res.settings.items()},
        "seed": res.settings.get("seed"),
        "versions": package_versions(),
        "seconds": round(res.seconds, 3),
        "counts": res.counts(),
        "severity_counts": res.severity_counts(),
        "causes": [{"id": g.cause, "severity": g.severity, "title": g.title, "where": g.where,
                    "correction": g.correction, "claims": list(g.claim_ids)} for g in group_causes(res.outcomes)],
        "exit_code": res.exit_code(),
        "claims": [_outcome_dict(o) for o in res.outcomes],
    }


def load_schema() -> dict[str, Any]:
    return json.loads(resources.files("verify").joinpath("report_schema.json").read_text())


_TYPES = {"object": dict, "array": list, "string": str, "integer": int, "number": (int, float), "boolean": bool, "null": type(None)}


def validate(instance: Any, schema: dict[str, Any], path: str = "$") -> list[str]:
    """Errors of ``instance`` against the JSON-Schema subset used by report_schema.json
    (type [list], properties, required, additionalProperties: false, items, enum, minimum)."""
    errs: list[str] = []
    types = schema.get("type")
    if types is not None:
        tl = types if isinstance(types, list) else [types]
        ok = False
        for t in tl:
            py = _TYPES[t]
            if isinstance(instance, bool) and t in ("integer", "number"):
                continue
            if isinstance(instance, py):
                ok = True
        if not ok:
            return [f"{path}: expected {tl}, got {type(instance).__name__}"]
    if "enum" in schema and instance not in schema["enum"]:
        errs.append(f"{path}: {instance!r} not in {schema['enum']}")
    if "minimum" in schema and isinstance(instance, (int, float)) and not isinstance(instance, bool) and instance < schema["minimum"]:
        errs.append(f"{path}: {instance} < minimum {schema['minimum']}")
    if isinstance(instance, dict):
        props = schema.get("properties", {})
        for k in schema.get("required", []):
            if k not in instance:
                errs.append(f"{path}: missing required key {k!r}")
        for k, v in instance.items():
            if k in props:
                errs.extend(validate(v, props[k], f"{path}.{k}"))
            elif schema.get("additionalProperties") is False:
                errs.append(f"{path}: unexpected key {k!r}")
            elif isinstance(schema.get("additionalProperties"), dict):
                errs.extend(validate(v, schema["additionalProperties"], f"{path}.{k}"))
    if isinstance(instance, list) and "items" in schema:
        for i, v in enumerate(instance):
            errs.extend(validate(v, schema["items"], f"{path}[{i}]"))
    return errs


def write_json(res: AuditResult, path: str | Path) -> None:
    d = to_json_dict(res)
    errs = validate(d, load_schema())
    if errs:
        raise ValueError("report does not validate against verify/report_schema.json: " + "; ".join(errs[:5]))
    serialize.write_json(d, path)


#: the terminal summary's line width: prose (titles, corrections, details) is wrapped to it
SUMMARY_WIDTH = 100


def _wrap(text: str, indent: str) -> list[str]:
    """``text`` wrapped at :data:`SUMMARY_WIDTH` columns, continuation lines indented by ``indent``
    (long tokens such as claim ids are never broken)."""
    return textwrap.wrap(text, SUMMARY_WIDTH, subsequent_indent=indent, break_long_words=False, break_on_hyphens=False) or [text]


def summary_text(res: AuditResult, show_all: bool = False) -> str:
    """The terminal summary: counts per verdict and per severity, each cause once (severity,
    correction, the claims it explains), then the inconclusive and failed claims."""
    c = res.counts()
    lines = [f"verify: {len(res.outcomes)} claims in {res.seconds:.1f} s (mode {res.settings.get('mode')})"]
    lines.append("  " + "  ".join(f"{v}: {c[v]}" for v in c))
    groups = group_causes(res.outcomes)
    if groups:
        sc = res.severity_counts()
        lines.append("  discrepancies by severity: " + "  ".join(f"{k}: {v}" for k, v in sc.items()))
        lines.append("")
        n = sum(len(g.outcomes) for g in groups)
        lines.append(f"DISCREPANCY ({n} claims) -- CAUSES ({len(groups)}, most serious first):")
        for i, g in enumerate(groups, 1):
            lines += _wrap(f" {i:2d}. [{g.severity}] {g.title}  ({g.cause}; {g.where})", "     ")
            lines += _wrap(f"     correction: {g.correction}", "       ")
            for o in g.outcomes:
                lines.append(f"     - {o.claim.id}: paper {paper_text(o)}, recomputed {recomputed_text(o)}")
    for v in ("inconclusive", "stale", "error"):
        sel = [o for o in res.outcomes if o.verdict == v]
        if not sel:
            continue
        lines.append("")
        lines.append(f"{v.upper()} ({len(sel)}):")
        for o in sel:
            lines.append(f"  {o.claim.id}  [{o.claim.ref}]")
            lines.append(f"    paper: {paper_text(o)}   recomputed: {recomputed_text(o)}")
            lines += _wrap(f"    {o.detail}", "    ")
    if show_all:
        lines.append("")
        for o in res.outcomes:
            lines.append(f"  {o.verdict:<12} {o.claim.id} ({o.seconds:.2f}s)")
    return "\n".join(lines)


def write_junit(res: AuditResult, path: str | Path) -> None:
    c = res.counts()
    suite = ET.Element("testsuite", name="verify", tests=str(len(res.outcomes)),
                       failures=str(c["discrepancy"] + c["inconclusive"] + c["stale"]), errors=str(c["error"]), skipped="0", time=f"{res.seconds:.3f}")
    for o in res.outcomes:
        tc = ET.SubElement(suite, "testcase", classname=f"verify.{o.claim.section}", name=o.claim.id, time=f"{o.seconds:.3f}")
        if o.verdict == "discrepancy":
            ET.SubElement(tc, "failure", type="discrepancy", message=o.detail[:500]).text = o.detail
        elif o.verdict in ("inconclusive", "stale"):
            ET.SubElement(tc, "failure", type=o.verdict, message=o.detail[:500]).text = o.detail
        elif o.verdict == "error":
            ET.SubElement(tc, "error", type="error", message=o.detail[:500]).text = o.detail + ("\n" + o.traceback if o.traceback else "")
    ET.ElementTree(suite).write(str(path), encoding="utf-8", xml_declaration=True)
