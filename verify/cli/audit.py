"""``verify [--full] [--claim GLOB] ...``: the audit of the paper's claims (the default command).

Runs the selected claims (:func:`verify.selection.select_claims`, :func:`verify.audit.run_audit`),
prints the summary (:func:`verify.reports.summary_text`, or the counts with ``--quiet``), writes
the requested reports and figures (:data:`verify.figures.FIGURES`).  Exit status 0 every selected
claim confirmed, 1 any discrepancy or inconclusive, 2 the suite itself failed or bad arguments.

Example
-------
>>> import argparse
>>> p = argparse.ArgumentParser(prog="verify")
>>> add_arguments(p)
>>> p.parse_args(["--claim", "sm3.*", "--seed", "3"]).seed
3
"""

from __future__ import annotations

import argparse
import sys
import traceback
from pathlib import Path

from verify.cli import listing

__all__ = ["add_arguments", "run"]


def _nonneg_int(s: str) -> int:
    try:
        v = int(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {s!r}")
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {s!r}")
    return v


def _dps(s: str) -> int:
    v = _nonneg_int(s)
    if v < 10:
        raise argparse.ArgumentTypeError(f"must be an integer >= 10, got {s!r}")
    return v


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The audit's options (on the top-level parser: the audit is what ``verify`` runs by default)."""
    p.add_argument("--full", action="store_true", help="paper-scale audit (default: quick, <= 60 s on 2 cores)")
    listing.add_claim_argument(p)
    p.add_argument("--list", action="store_true", help="list claim ids with kind and reference, and exit")
    p.add_argument("--seed", type=_nonneg_int, default=0, help="root seed (default 0)")
    p.add_argument("--dps", type=_dps, default=30, help="mpmath digits for the reference methods (default 30; quick mode caps at 20)")
    p.add_argument("--json", metavar="PATH", help="write the JSON report (schema verify/report_schema.json)")
    p.add_argument("--markdown", metavar="PATH", help="write a Markdown report grouped by paper section")
    p.add_argument("--junit", metavar="PATH", help="write a JUnit XML report (one testcase per claim)")
    p.add_argument("--figures", metavar="DIR", help="write the figures of verify.figures.FIGURES into DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar, summary counts only")
    p.add_argument("--profile", action="store_true", help="also print the ten slowest claims and each section's share of the wall time")


def _write_figures(ctx: object, outdir: str) -> int:
    """Every figure of :data:`verify.figures.FIGURES` into ``outdir``; 2 if one failed, else 0."""
    from verify.figures import FIGURES

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    code = 0
    for name, fn in FIGURES:
        try:
            fn(ctx, out)
        except Exception as exc:
            print(f"verify: figure {name!r} failed: {type(exc).__name__}: {exc}", file=sys.stderr)
            code = 2
    return code


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """Run the audit (or ``--list``) for the parsed ``args``; returns the exit status."""
    if args.list:
        return listing.run(args, parser)
    try:
        claims = listing.selected(args, parser)
        if claims is None:
            return 2
        from verify import reports
        from verify.audit import run_audit
        from verify.model import AuditContext
        from verify.progress import Progress

        ctx = AuditContext(mode="full" if args.full else "quick", seed=args.seed, dps=args.dps)
        res = run_audit(claims, ctx, progress=Progress(enabled=not args.quiet))
        if args.quiet:
            c = res.counts()
            print(f"verify: {len(res.outcomes)} claims: " + ", ".join(f"{k} {v}" for k, v in c.items()))
        else:
            print(reports.summary_text(res))
        if args.profile:
            from verify.profile import profile_text

            print(profile_text(res.outcomes, res.seconds))
        if args.json:
            reports.write_json(res, args.json)
        if args.markdown:
            reports.write_markdown(res, args.markdown)
        if args.junit:
            reports.write_junit(res, args.junit)
        code = res.exit_code()
        if args.figures:
            code = max(code, _write_figures(ctx, args.figures))
        return code
    except Exception:  # the suite itself failed
        traceback.print_exc()
        return 2
