"""``verify list [--claim GLOB]`` (also ``verify --list``): id, kind and paper reference of the claims.

One line per claim, tab-separated, in report order.  ``--claim`` takes fnmatch globs (repeatable);
a glob that matches no claim is a usage error (exit status 2).

Example
-------
>>> import argparse
>>> p = argparse.ArgumentParser(prog="verify list")
>>> add_claim_argument(p)
>>> run(p.parse_args(["--claim", "sm3.frullani"]), p)  # doctest: +NORMALIZE_WHITESPACE
sm3.frullani identity SM3; appB (B.1); prop:properties-J-epsilon(c)
0
"""

from __future__ import annotations

import argparse
import sys
import traceback
from typing import Any, Optional

__all__ = ["add_claim_argument", "add_parser", "selected", "run"]


def add_claim_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--claim", action="append", metavar="ID", default=[], help="claim id or fnmatch glob (repeatable)")


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("list", help="list claim ids with kind and reference", description="List claim ids with kind and paper reference.")
    add_claim_argument(p)


def selected(args: argparse.Namespace, parser: argparse.ArgumentParser, resolve: bool = True) -> Optional[list]:
    """The claims ``--claim`` selects (all without it; ``resolve``: see :func:`verify.selection.all_claims`);
    None after printing the one-line error of a glob that matches nothing."""
    from verify.selection import select_claims

    try:
        return select_claims(args.claim or None, resolve=resolve)
    except ValueError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return None


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """Print the selected claims; 0, or 2 on a bad glob or a failure."""
    try:
        claims = selected(args, parser, resolve=False)  # id, kind and ref do not depend on the paper's numbers
        if claims is None:
            return 2
        for c in claims:
            print(f"{c.id}\t{c.kind}\t{c.ref}")
        sys.stdout.flush()
        return 0
    except BrokenPipeError:  # verify --list | head: the reader has what it wanted
        raise
    except Exception:  # the suite itself failed
        traceback.print_exc()
        return 2
