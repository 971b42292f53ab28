"""``verify channel SPEC``: K*, local constants and algorithm parameters for any actuation channel.

Parses the channel options, runs :func:`verify.channel.build_channel`, :func:`~verify.channel.analyze`
and (``--learn``) :func:`~verify.channel.learn`, prints :func:`~verify.channel.summary_text` and
writes the JSON / Markdown reports.  Exit status 0 on success, 2 on bad input (one line on
stderr, no traceback) or an internal failure (its traceback with ``VERIFY_DEBUG=1``).

Example
-------
>>> from verify.cli import main
>>> main(["channel", "D2", "--eta", "2"])
2
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import traceback
from typing import Any, Optional

from verify.channel.defaults import DEFAULT_ETA, DEFAULT_MAX_SAMPLES, DEFAULT_RESAMPLES

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("channel", one_line_errors=True, help="K*, local constants and algorithm parameters for any actuation channel",
                              description="K*, local constants and algorithm parameters for any actuation channel.")
    p.add_argument("spec", nargs="?", help="beta:2,5@0.3,1.8 | truncnorm:MU,SIGMA@LO,HI | triangular:LO,APEX,HI | uniform:LO,HI | D1..D4, SM5 | MODULE:FUNCTION")
    p.add_argument("--support", metavar="LO,HI", help="support of a MODULE:FUNCTION pdf (required there) or of --gains-file data")
    p.add_argument("--gains-file", metavar="PATH", help="observed gains, one per line (or a CSV with --column)")
    p.add_argument("--column", metavar="NAME|INDEX", help="CSV column of --gains-file (header name or 0-based index)")
    p.add_argument("--smoothness", type=float, default=None, help="declared C^k smoothness of a MODULE:FUNCTION pdf (for Assumption 2)")
    p.add_argument("--eta", type=float, default=DEFAULT_ETA, help=f"target accuracy eta in (0, 1) (default {DEFAULT_ETA:g})")
    p.add_argument("--delta", type=float, default=None, help="use this delta instead of the recommended one")
    p.add_argument("--sigma-sq", choices=("variance", "bound"), default="variance", help="sigma^2 that Algorithm 1 runs with (both are reported)")
    p.add_argument("--c-sigma", choices=("variance", "formula", "section6"), default="variance", help="C_sigma of Algorithm 2")
    p.add_argument("--learn", action="store_true", help="run Algorithm 1, Algorithm 2 and plug-and-solve on samples from the channel")
    p.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    p.add_argument("--seeds", type=int, default=20, help="independent runs for --learn (default 20)")
    p.add_argument("--k0", type=float, default=None,
                   help="start gain in N_delta (default: the centre of the stationary interval, moved into N_delta by the preliminary phase)")
    p.add_argument("--resamples", type=int, default=DEFAULT_RESAMPLES, help=f"bootstrap resamples of --gains-file data (default {DEFAULT_RESAMPLES})")
    p.add_argument("--figures", metavar="DIR", help="write the density, J(K) and dJ/dK, and (--learn) the learning curves as PNGs into DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--max-samples", type=int, default=DEFAULT_MAX_SAMPLES, help="per-run sample cap of each algorithm")
    p.add_argument("--json", metavar="PATH", help="write the report as JSON (sorted keys)")
    p.add_argument("--markdown", metavar="PATH", help="write the report as Markdown")


def _fail(msg: str) -> int:
    from verify.channel.source import plain_numbers

    print(f"verify channel: error: {plain_numbers(msg)}", file=sys.stderr)
    return 2


def run(args: argparse.Namespace, parser: Optional[argparse.ArgumentParser] = None) -> int:
    """Run ``verify channel`` for the parsed ``args``: 0 on success, 2 on bad input (one-line message on stderr)."""
    from verify.channel import SpecError, analyze, build_channel, learn, summary_text, write_json, write_markdown

    if not (0.0 < args.eta < 1.0):
        return _fail(f"expected --eta in (0, 1), got {args.eta!r}")
    if args.seed < 0:
        return _fail(f"expected --seed >= 0, got {args.seed}")
    if args.seeds < 1:
        return _fail(f"expected --seeds >= 1, got {args.seeds}")
    if args.delta is not None and not args.delta > 0:
        return _fail(f"expected --delta > 0, got {args.delta}")
    if args.resamples < 20:
        return _fail(f"expected --resamples >= 20, got {args.resamples}")
    from verify.cli._paths import check_output

    try:  # before the analysis: a report path that cannot be written is bad input
        for flag, path, folder in (("--json", args.json, False), ("--markdown", args.markdown, False), ("--figures", args.figures, True)):
            if path:
                check_output(path, flag, folder)
    except ValueError as exc:
        return _fail(str(exc))
    try:
        ch = build_channel(args.spec, support=args.support, gains_file=args.gains_file, column=args.column, smoothness=args.smoothness)
        rep = analyze(ch, args.eta, delta=args.delta, sigma_sq=args.sigma_sq, c_sigma=args.c_sigma, seed=args.seed,
                      n_resamples=args.resamples)
        if args.learn:
            L = learn(rep, seed=args.seed, seeds=args.seeds, k0=args.k0, max_samples=args.max_samples, progress=not args.quiet,
                      curves=bool(args.figures))
            rep = dataclasses.replace(rep, learn=L, settings={**rep.settings, "seed": args.seed, "seeds": args.seeds,
                                                              "max_samples": args.max_samples})
        print(summary_text(rep))
        if args.json:
            write_json(rep, args.json)
        if args.markdown:
            write_markdown(rep, args.markdown)
        if args.figures:
            from verify.channel.figures import write_figures

            paths = write_figures(rep, args.figures, progress=not args.quiet)
            print(f"figures written to {args.figures}:\n  {', '.join(p.name for p in paths)}")
        return 0
    except SpecError as exc:
        return _fail(str(exc))
    except OSError as exc:
        return _fail(f"cannot write a report: {exc}")
    except Exception as exc:  # an internal failure: one line (the traceback with VERIFY_DEBUG=1), still exit 2
        if os.environ.get("VERIFY_DEBUG"):
            traceback.print_exc()
        return _fail(f"internal error: {type(exc).__name__}: {exc}")
