"""Compare two ``verify --json`` reports, ignoring the ``seconds`` fields.

The redesign invariant (issue "Redesign the house"): the audit's JSON at a fixed seed is the same
before and after a restructuring, apart from wall times.  This script prints every difference as
``claim-id: path: old -> new`` and exits 0 when there is none, 1 otherwise, 2 on unreadable input.

    python tools/compare_reports.py OLD.json NEW.json              # every claim must match
    python tools/compare_reports.py OLD.json NEW.json --subset     # compare the claims NEW has
    python tools/compare_reports.py OLD.json NEW.json --rename proofs_checks.mp_reference=proofs_checks.references.mpmath

``--rename OLD=NEW`` (repeatable; or ``--renames FILE`` of such lines) rewrites OLD (as a whole dotted name) to NEW in every string of the old report before the
comparison, for method labels that name a module that moved; each rename used is printed, so the
comparison says exactly which differences it explained away.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from typing import Any, Iterator

__all__ = ["diff_reports", "main"]

_IGNORED = {"seconds"}


def _strip(x: Any, renames: list[tuple[str, str]], used: set[str]) -> Any:
    if isinstance(x, dict):
        return {_strip(k, renames, used): _strip(v, renames, used) for k, v in x.items() if k not in _IGNORED}
    if isinstance(x, list):
        return [_strip(v, renames, used) for v in x]
    if isinstance(x, str):
        for old, new in renames:
            y = re.sub(re.escape(old) + r"(?![A-Za-z0-9_])", new, x)
            if y != x:
                used.add(f"{old}={new}")
                x = y
    return x


def _walk(a: Any, b: Any, path: str) -> Iterator[tuple[str, Any, Any]]:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a:
                yield f"{path}.{k}", "<absent>", b[k]
            elif k not in b:
                yield f"{path}.{k}", a[k], "<absent>"
            else:
                yield from _walk(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            yield from _walk(x, y, f"{path}[{i}]")
    elif a != b and not (isinstance(a, float) and isinstance(b, float) and a != a and b != b):
        yield path, a, b


def diff_reports(old: dict, new: dict, subset: bool = False,
                 renames: tuple[tuple[str, str], ...] = ()) -> tuple[list[str], set[str]]:
    """Lines describing every difference between two reports (``seconds`` ignored)."""
    used: set[str] = set()
    old = _strip(old, list(renames), used)
    new = _strip(new, [], set())
    out: list[str] = []
    oc = {c["id"]: c for c in old.get("claims", [])}
    nc = {c["id"]: c for c in new.get("claims", [])}
    if not subset:
        for cid in oc.keys() - nc.keys():
            out.append(f"{cid}: claim missing from the new report")
        if [c for c in oc if c in nc] != [c for c in nc if c in oc]:
            out.append("claim order differs")
        for key in sorted((set(old) | set(new)) - {"claims"}):
            for path, a, b in _walk(old.get(key), new.get(key), key):
                out.append(f"(top): {path}: {a!r} -> {b!r}")
    for cid in nc.keys() - oc.keys():
        out.append(f"{cid}: claim new in the new report")
    for cid, c in nc.items():
        if cid in oc:
            for path, a, b in _walk(oc[cid], c, ""):
                out.append(f"{cid}: {path.lstrip('.')}: {a!r} -> {b!r}")
    return out, used


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--subset", action="store_true", help="compare only the claims of NEW (a --claim run)")
    p.add_argument("--rename", action="append", default=[], metavar="OLD=NEW")
    p.add_argument("--renames", action="append", default=[], metavar="FILE",
                   help="a file of OLD=NEW lines (# comments allowed), e.g. tools/renames.txt")
    a = p.parse_args(argv)
    try:
        old = json.load(open(a.old))
        new = json.load(open(a.new))
        pairs = list(a.rename)
        for f in a.renames:
            pairs += [ln.strip() for ln in open(f) if ln.strip() and not ln.lstrip().startswith("#")]
        renames = tuple(tuple(r.split("=", 1)) for r in pairs)
        if any(len(r) != 2 for r in renames):
            raise ValueError(f"--rename takes OLD=NEW, got {a.rename!r}")
    except (OSError, ValueError) as exc:
        print(f"compare_reports: {exc}", file=sys.stderr)
        return 2
    lines, used = diff_reports(old, new, subset=a.subset, renames=renames)  # type: ignore[arg-type]
    for r in sorted(used):
        print(f"rename applied to the old report: {r}")
    for line in lines:
        print(line)
    n_old, n_new = len(old.get("claims", [])), len(new.get("claims", []))
    print(f"{len(lines)} difference(s); {n_old} claims old, {n_new} new")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
