"""``verify --baseline OLD.json``: what changed since an earlier JSON report, and the CI gate.

:func:`load_baseline` reads a ``verify --json`` report (ValueError, one line, when the file is
missing or is not a report of this schema); :func:`compare` lines up the verdicts of this run with
it, claim by claim:

* ``newly confirmed`` -- confirmed now, something else before;
* ``newly discrepant`` / ``newly inconclusive`` / ``newly error`` -- that verdict now, another before;
* ``stale`` -- the claim's quote is no longer in the audited paper (verdict "stale" now, not before);
* ``revised`` -- same verdict, but the paper prints another number (``printed`` changed);
* ``added`` -- in this run, not in the baseline; ``removed`` -- in the baseline, no longer in the
  registry (claim ids are a public interface: a removed claim counts as got worse).

A claim *got worse* when its verdict moved down the order confirmed < inconclusive < discrepancy,
or became stale or error, or was removed.  :meth:`Comparison.exit_code`: 0 when no claim got worse,
1 otherwise (``verify --baseline`` exits with it; 2 is for a baseline that cannot be read).

Example
-------
>>> old = {"claims": [{"id": "a", "verdict": "discrepancy", "printed": "-0.930"}, {"id": "b", "verdict": "confirmed"}]}
>>> new = {"claims": [{"id": "a", "verdict": "confirmed", "printed": "-0.928"}, {"id": "b", "verdict": "stale"}]}
>>> cmp = compare(new, old)
>>> [(c.id, c.change, c.worse) for c in cmp.changes], cmp.exit_code()
([('a', 'newly confirmed', False), ('b', 'stale', True)], 1)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional

from verify.model import VERDICTS

__all__ = ["Change", "Comparison", "load_baseline", "compare", "RANK"]

#: how bad a verdict is (a claim got worse when its rank rises); stale and error are always worse
RANK = {"confirmed": 0, "inconclusive": 1, "discrepancy": 2, "stale": 3, "error": 3}


@dataclass(frozen=True)
class Change:
    """One claim that changed: id, kind of change, verdicts before/after (None: absent), printed values."""

    id: str
    change: str
    before: Optional[str]
    after: Optional[str]
    worse: bool
    printed_before: Optional[str] = None
    printed_after: Optional[str] = None


@dataclass(frozen=True)
class Comparison:
    """The changes between a run and its baseline (claims that did not change are not listed)."""

    source: str
    changes: tuple[Change, ...]
    unchanged: int

    def exit_code(self) -> int:
        return 1 if any(c.worse for c in self.changes) else 0

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for c in self.changes:
            out[c.change] = out.get(c.change, 0) + 1
        return out

    def table(self) -> str:
        """The terminal table: one line per change, then the gate's verdict."""
        worse = sum(c.worse for c in self.changes)
        head = (f"verify: baseline {self.source}: {len(self.changes)} changed, {self.unchanged} unchanged"
                + ("" if not self.changes else " (" + ", ".join(f"{k} {v}" for k, v in sorted(self.counts().items())) + ")"))
        lines = [head]
        if self.changes:
            w = max(len(c.id) for c in self.changes)
            lines.append(f"  {'change':<19} {'claim':<{w}}  {'before':<12} -> {'after':<12} printed")
            for c in self.changes:
                pr = "" if c.printed_before == c.printed_after else f"{c.printed_before or '-'} -> {c.printed_after or '-'}"
                lines.append(f"  {c.change:<19} {c.id:<{w}}  {c.before or '-':<12} -> {c.after or '-':<12} {pr}".rstrip())
        lines.append(f"verify: {worse} claim(s) got worse than the baseline" if worse else "verify: no claim got worse than the baseline")
        return "\n".join(lines)


def load_baseline(path: str | Path) -> dict[str, Any]:
    """The report at ``path``; ValueError (one line) when it cannot be read or is not a verify report."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"--baseline {str(path)!r}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"--baseline {str(path)!r}: cannot be read ({type(exc).__name__})") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"--baseline {str(path)!r}: not JSON ({exc.msg} at line {exc.lineno})") from None
    if isinstance(data, dict) and data.get("schema_version", 1) != 1:
        raise ValueError(f"--baseline {str(path)!r}: report schema_version {data.get('schema_version')!r}, this verify reads version 1")
    claims = data.get("claims") if isinstance(data, dict) else None
    if not isinstance(claims, list) or not all(isinstance(c, dict) and isinstance(c.get("id"), str) and c.get("verdict") in VERDICTS
                                              for c in claims):
        raise ValueError(f"--baseline {str(path)!r}: not a verify --json report (expected 'claims': a list of objects with 'id' and "
                         f"'verdict' in {list(VERDICTS)})")
    return data


def _change(before: Optional[str], after: str) -> str:
    if after == "confirmed":
        return "newly confirmed"
    if after == "stale":
        return "stale"
    return {"discrepancy": "newly discrepant"}.get(after, f"newly {after}")


def compare(new: Mapping[str, Any], old: Mapping[str, Any], source: str = "baseline",
            registry: Optional[Iterable[str]] = None) -> Comparison:
    """The changes from report ``old`` to report ``new`` (both as JSON dicts).  A claim of ``old``
    missing from ``new`` is *removed* only when it is not in ``registry`` either (default: not in
    ``new``), so that a run on a ``--claim`` subset does not list the rest as removed."""
    o = {c["id"]: c for c in old["claims"]}
    n = {c["id"]: c for c in new["claims"]}
    known = set(n) if registry is None else set(registry) | set(n)
    changes, unchanged = [], 0
    for cid, c in n.items():
        if cid not in o:
            changes.append(Change(cid, "added", None, c["verdict"], False, None, c.get("printed")))
            continue
        b, a = o[cid]["verdict"], c["verdict"]
        pb, pa = o[cid].get("printed"), c.get("printed")
        if a != b:
            worse = RANK[a] > RANK[b] or a in ("stale", "error")
            changes.append(Change(cid, _change(b, a), b, a, worse, pb, pa))
        elif pb != pa:
            changes.append(Change(cid, "revised", b, a, False, pb, pa))
        else:
            unchanged += 1
    for cid, c in o.items():
        if cid not in known:
            changes.append(Change(cid, "removed", c["verdict"], None, True, c.get("printed"), None))
    return Comparison(source, tuple(changes), unchanged)
