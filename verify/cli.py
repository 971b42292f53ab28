"""The ``verify`` command: audit the paper's claims.

Exit status: 0 every selected claim confirmed; 1 any discrepancy or inconclusive; 2 the suite
itself failed (a check that could not run, an exception) or bad arguments.

Examples
--------
``verify`` (quick audit of every claim), ``verify --full``, ``verify --claim 'sec6.setup.*' --json out.json``,
``verify --list``, ``python -m verify --version``; ``verify channel SPEC`` (any channel: verify/channel.py).
"""

from __future__ import annotations

import argparse
import sys
import traceback
from pathlib import Path
from typing import Optional

__all__ = ["main", "build_parser"]


def build_parser() -> argparse.ArgumentParser:
    from verify import __version__

    p = argparse.ArgumentParser(prog="verify", description="Audit the claims of 'Sample Complexity of Policy Gradient for Log-Growth Control'.")
    p.add_argument("--version", action="version", version=f"verify {__version__}")
    p.add_argument("--full", action="store_true", help="paper-scale audit (default: quick, <= 60 s on 2 cores)")
    p.add_argument("--claim", action="append", metavar="ID", default=[], help="claim id or fnmatch glob (repeatable)")
    p.add_argument("--list", action="store_true", help="list claim ids with kind and reference, and exit")
    p.add_argument("--seed", type=_nonneg_int, default=0, help="root seed (default 0)")
    p.add_argument("--dps", type=_dps, default=30, help="mpmath digits for the reference methods (default 30; quick mode caps at 20)")
    p.add_argument("--json", metavar="PATH", help="write the JSON report (schema verify/report_schema.json)")
    p.add_argument("--markdown", metavar="PATH", help="write a Markdown report grouped by paper section")
    p.add_argument("--junit", metavar="PATH", help="write a JUnit XML report (one testcase per claim)")
    p.add_argument("--figures", metavar="DIR", help="call the registered figure hooks, writing into DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar, summary counts only")
    return p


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


def main(argv: Optional[list[str]] = None) -> int:
    if argv is None:
        argv = sys.argv[1:]
    if argv and argv[0] == "channel":  # ``verify channel SPEC ...``: see verify/channel.py
        from verify.channel import main as channel_main

        return channel_main(list(argv[1:]))
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: usage error -> 2, --version/--help -> 0
        return int(exc.code or 0)
    try:
        from verify.registry import AuditContext, figure_hooks, select_claims

        try:
            claims = select_claims(args.claim or None)
        except ValueError as exc:
            parser.print_usage(sys.stderr)
            print(f"verify: error: {exc}", file=sys.stderr)
            return 2
        if args.list:
            for c in claims:
                print(f"{c.id}\t{c.kind}\t{c.ref}")
            return 0
        from verify.audit import run_audit
        from verify.progress import Progress
        from verify import reports

        ctx = AuditContext(mode="full" if args.full else "quick", seed=args.seed, dps=args.dps)
        res = run_audit(claims, ctx, progress=Progress(enabled=not args.quiet))
        if args.quiet:
            c = res.counts()
            print(f"verify: {len(res.outcomes)} claims: " + ", ".join(f"{k} {v}" for k, v in c.items()))
        else:
            print(reports.summary_text(res))
        if args.json:
            reports.write_json(res, args.json)
        if args.markdown:
            reports.write_markdown(res, args.markdown)
        if args.junit:
            reports.write_junit(res, args.junit)
        code = res.exit_code()
        if args.figures:
            out = Path(args.figures)
            out.mkdir(parents=True, exist_ok=True)
            import verify.experiments_hooks  # noqa: F401  (registers the experiments' figure hooks)
            import verify.beyond.zeroth_order  # noqa: F401
            import verify.claims.regularization  # noqa: F401

            hooks = figure_hooks()
            if not hooks and not args.quiet:
                print("verify: no figure hooks registered (experiments not available yet); no figures written", file=sys.stderr)
            for name, fn in hooks.items():
                try:
                    fn(ctx, out)
                except Exception as exc:
                    print(f"verify: figure {name!r} failed: {type(exc).__name__}: {exc}", file=sys.stderr)
                    code = 2
        return code
    except Exception:  # the suite itself failed
        traceback.print_exc()
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
