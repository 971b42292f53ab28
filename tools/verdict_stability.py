"""Verdict stability between audit runs: quick vs full at one seed, and quick across seeds.

Issue 11 ("Quick never contradicts full"): the quick audit is what CI gates on, so no claim may be
confirmed in one run and a discrepancy in another.  Given ``verify --json`` reports, this script
prints, for each pair compared, the count of every ``from -> to`` verdict change and the list of
confirmed <-> discrepancy flips; it exits 1 when there is such a flip, 0 otherwise, 2 on bad input.

    python tools/verdict_stability.py --quick Q0.json Q1.json Q2.json --full F0.json
    python tools/verdict_stability.py --quick Q0.json Q1.json --subset    # only claims in every report

The first ``--quick`` report is compared with ``--full`` (quick vs full at the same seed) and with
each further quick report (seed to seed).  ``--subset`` compares only the claims present in both
reports of a pair (for runs restricted with ``--claim``); otherwise a claim missing from one side
is counted as ``absent``.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from typing import Any, Optional, Sequence

__all__ = ["FLIP", "verdicts", "changes", "format_pair", "main"]

#: the verdict pair that must never change between runs (either direction)
FLIP = frozenset({"confirmed", "discrepancy"})


def verdicts(report: dict[str, Any]) -> dict[str, str]:
    """{claim id: verdict} of one ``verify --json`` report.

    >>> verdicts({"claims": [{"id": "a", "verdict": "confirmed"}]})
    {'a': 'confirmed'}
    """
    out = {}
    for c in report.get("claims", []):
        out[str(c["id"])] = str(c["verdict"])
    return out


def changes(a: dict[str, str], b: dict[str, str], subset: bool = False) -> tuple[Counter, list[tuple[str, str, str]], int]:
    """(Counter of (from, to) over changed claims, list of (id, from, to) confirmed<->discrepancy flips,
    number of claims compared).

    >>> c, f, n = changes({"x": "confirmed", "y": "inconclusive"}, {"x": "discrepancy", "y": "inconclusive"})
    >>> dict(c), f, n
    ({('confirmed', 'discrepancy'): 1}, [('x', 'confirmed', 'discrepancy')], 2)
    """
    ids = sorted(set(a) & set(b)) if subset else sorted(set(a) | set(b))
    cnt: Counter = Counter()
    flips = []
    for i in ids:
        va, vb = a.get(i, "absent"), b.get(i, "absent")
        if va != vb:
            cnt[(va, vb)] += 1
            if {va, vb} == FLIP:
                flips.append((i, va, vb))
    return cnt, flips, len(ids)


def format_pair(title: str, a: dict[str, str], b: dict[str, str], subset: bool = False) -> tuple[str, int]:
    """The table of one comparison, and its number of confirmed <-> discrepancy flips."""
    cnt, flips, n = changes(a, b, subset)
    lines = [f"== {title}: {sum(cnt.values())} of {n} claims change verdict, {len(flips)} confirmed<->discrepancy"]
    for (va, vb), k in sorted(cnt.items(), key=lambda kv: (-kv[1], kv[0])):
        lines.append(f"   {va:>12} -> {vb:<12} {k:4d}")
    for i, va, vb in flips:
        lines.append(f"   FLIP {i}: {va} -> {vb}")
    return "\n".join(lines), len(flips)


def _load(path: str) -> dict[str, str]:
    try:
        with open(path, encoding="utf-8") as f:
            return verdicts(json.load(f))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise SystemExit(f"error: cannot read report {path!r}: {exc}") from None


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", nargs="+", required=True, metavar="JSON", help="quick reports; the first is the reference seed")
    p.add_argument("--full", metavar="JSON", help="full report at the seed of the first quick report")
    p.add_argument("--subset", action="store_true", help="compare only claims present in both reports of a pair")
    try:
        args = p.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        quick = [(q, _load(q)) for q in args.quick]
        full = _load(args.full) if args.full else None
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    total = 0
    (q0name, q0) = quick[0]
    if full is not None:
        txt, k = format_pair(f"quick {q0name} vs full {args.full}", q0, full, args.subset)
        print(txt)
        total += k
    for qname, q in quick[1:]:
        txt, k = format_pair(f"quick {q0name} vs quick {qname}", q0, q, args.subset)
        print(txt)
        total += k
    for i in range(1, len(quick)):
        for j in range(i + 1, len(quick)):
            txt, k = format_pair(f"quick {quick[i][0]} vs quick {quick[j][0]}", quick[i][1], quick[j][1], args.subset)
            print(txt)
            total += k
    print(f"confirmed<->discrepancy flips in total: {total}")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
