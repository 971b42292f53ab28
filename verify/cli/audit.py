"""``verify [--full] [--claim GLOB] ...``: the audit of the paper's claims (the default command).

Runs the selected claims (:func:`verify.selection.select_claims`, :func:`verify.audit.run_audit`),
prints the summary (:func:`verify.reports.summary_text`, or the counts with ``--quiet``), writes
the requested reports and figures (:data:`verify.figures.FIGURES`).  ``--paper PATH`` audits another
version of the paper's source (each claim's quote looked up there, :mod:`verify.anchors`; a claim
whose quote is gone is "stale"); ``--baseline OLD.json`` prints what changed since an earlier
report (:mod:`verify.baseline`) and exits with its gate.  Exit status 0 every selected claim
confirmed, 1 any discrepancy, inconclusive or stale claim (with ``--baseline``: a claim got worse),
2 the suite itself failed or bad input (one line, no traceback: an output path whose folder does
not exist, a ``--paper`` that is not a text file, a baseline that is not a report, a glob that
matches no claim).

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
from typing import TYPE_CHECKING

from verify.cli import listing
from verify.cli._paths import add_output, check_outputs

if TYPE_CHECKING:  # pragma: no cover
    from verify.model import AuditContext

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
    p.add_argument("--paper", metavar="PATH", help="audit this version of the paper's LaTeX source (default: the shipped one)")
    p.add_argument("--baseline", metavar="OLD.json", help="compare with an earlier --json report; exit 1 if a claim got worse")
    add_output(p, "--json", "write the JSON report (schema verify/report_schema.json)")
    add_output(p, "--markdown", "write a Markdown report grouped by paper section")
    add_output(p, "--junit", "write a JUnit XML report (one testcase per claim)")
    add_output(p, "--errata", "write the errata list (Markdown): every discrepancy by cause, most serious first")
    add_output(p, "--figures", "write the figures of verify.figures.FIGURES into DIR", metavar="DIR", directory=True)
    p.add_argument("--quiet", action="store_true", help="no progress bar, summary counts only")
    p.add_argument("--profile", action="store_true", help="also print the ten slowest claims and each section's share of the wall time")


def _write_figures(ctx: object, outdir: str, claim_ids: list, progress: bool) -> int:
    """The figures of the selected claims (:func:`verify.figures.write_figures`) into ``outdir``; 2 if one failed, else 0."""
    from verify.figures import write_figures

    return write_figures(ctx, outdir, claim_ids, progress=progress)


def _fail(msg: str) -> int:
    print(f"verify: error: {msg}", file=sys.stderr)
    return 2


def _start_paper_scale_runs(ctx: AuditContext) -> None:
    """The whole full audit: start the paper-scale runs in the two background workers before the
    proofs_checks suites, longest first (CPU seconds, 2-core machine: plugin 42, asymptotics 35, the
    section 5.1 comparison 23, sm5 19, sgd 14, variance 8), so that they overlap each other and the
    claims of the main process instead of starting, all at once, when the first of them is read."""
    from verify.beyond import zeroth_order
    from verify.claims._sources import prefetch as prefetch_suites
    from verify.experiments import prefetch as prefetch_experiments

    prefetch_experiments(ctx, ("plugin",))
    prefetch_suites(ctx, ["asymptotics"])
    zeroth_order.prefetch(ctx)
    prefetch_experiments(ctx)  # the others (a started one is not started again)


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """Run the audit (or ``--list``) for the parsed ``args``; returns the exit status."""
    if args.list:
        return listing.run(args, parser)
    try:
        from verify import anchors, baseline
        from verify.paper import load_paper

        check_outputs(args)
        paper = load_paper(args.paper)
        old = baseline.load_baseline(args.baseline) if args.baseline else None
    except ValueError as exc:  # bad input: one line, exit 2
        return _fail(str(exc))
    try:
        claims = listing.selected(args, parser, resolve=False)
        if claims is None:
            return 2
        from verify import reports
        from verify.audit import run_audit
        from verify.model import AuditContext
        from verify.progress import Progress

        claims, stale = anchors.resolve_all(claims, paper)
        ctx = AuditContext(mode="full" if args.full else "quick", seed=args.seed, dps=args.dps)
        if args.full and not args.claim:
            _start_paper_scale_runs(ctx)
        res = run_audit(claims, ctx, progress=Progress(enabled=not args.quiet), stale=stale)
        if args.quiet:
            c = res.counts()
            print(f"verify: {len(res.outcomes)} claims: " + ", ".join(f"{k} {v}" for k, v in c.items()))
        else:
            print(reports.summary_text(res))
        if args.profile:
            from verify.profile import profile_text

            print(profile_text(res.outcomes, res.seconds))
        try:
            if args.json:
                reports.write_json(res, args.json)
            if args.markdown:
                reports.write_markdown(res, args.markdown)
            if args.junit:
                reports.write_junit(res, args.junit)
            if args.errata:
                from verify.errata import write_errata

                write_errata(res, args.errata)
        except OSError as exc:
            return _fail(f"cannot write a report: {exc}")
        code = res.exit_code()
        if args.figures:
            code = max(code, _write_figures(ctx, args.figures, [c.id for c in claims] if args.claim else None, not args.quiet))
        if old is not None:
            from verify.selection import all_claims

            cmp = baseline.compare(reports.to_json_dict(res), old, source=args.baseline,
                                   registry=[c.id for c in all_claims(resolve=False)])
            print(cmp.table())
            code = cmp.exit_code()
        return code
    except BrokenPipeError:
        raise
    except Exception:  # the suite itself failed
        traceback.print_exc()
        return 2
