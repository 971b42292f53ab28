"""The ``verify`` command: argparse subcommands over the library, composed here.

* (no subcommand) the audit of the paper's claims -- :mod:`verify.cli.audit`
  (``verify``, ``verify --full``, ``verify --claim 'sec6.setup.*' --json out.json``, ``verify --list``);
* ``verify channel SPEC`` -- any actuation channel, :mod:`verify.cli.channel`;
* ``verify list`` -- id, kind and paper reference of the claims, :mod:`verify.cli.listing`.

Each command module adds its arguments and runs from the parsed namespace; the library does the
work.  Exit status (also in ``verify --help``): 0 every selected claim confirmed (``channel``:
success; ``--baseline``: no claim got worse); 1 any discrepancy, inconclusive or stale claim
(``--baseline``: a claim got worse); 2 the suite itself failed (a check that could not run, an
exception) or bad input.

Example
-------
>>> build_parser().parse_args(["list", "--claim", "sm3.*"]).command
'list'
>>> build_parser().parse_args(["--full"]).command is None
True
"""

from __future__ import annotations

import argparse
import sys
from typing import Optional

from verify.cli import audit, channel, listing
from verify.cli._parser import CommandParser
from verify.cli._paths import quiet_broken_pipe

__all__ = ["main", "build_parser", "COMMANDS"]

#: subcommand name -> its module (``add_parser(subparsers)``, ``run(args, parser)``); no name: the audit
COMMANDS = {"channel": channel, "list": listing}

EPILOG = """commands:
  verify [options]         the audit of the paper's claims (the default)
  verify channel SPEC      K*, local constants and algorithm parameters for any actuation channel
  verify list [--claim G]  id, kind and paper reference of the claims (also: verify --list)

exit status:
  0  every selected claim confirmed (with --baseline: no claim got worse; channel: success)
  1  a discrepancy, an inconclusive or a stale claim (with --baseline: a claim got worse)
  2  the suite itself failed, or bad input (one line on stderr)"""


def build_parser() -> CommandParser:
    """The ``verify`` parser: the audit's options at the top level, one subparser per command."""
    from verify import __version__

    p = CommandParser(prog="verify", description="Audit the claims of 'Sample Complexity of Policy Gradient for Log-Growth Control'.",
                      epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"verify {__version__}")
    audit.add_arguments(p)
    sub = p.add_subparsers(dest="command", metavar="COMMAND", title="commands (default: the audit)")
    for mod in COMMANDS.values():
        mod.add_parser(sub)
    return p


def main(argv: Optional[list[str]] = None) -> int:
    """Parse ``argv`` (default ``sys.argv[1:]``) and run the command; returns the exit status."""
    if argv is None:
        argv = sys.argv[1:]
    parser = build_parser()
    try:
        args, extra = parser.parse_known_args(argv)
        command = COMMANDS.get(args.command)
        cmd_parser = parser.subparser(args.command) if command is not None else parser
        if extra:  # as parse_args, but reported by the parser of the command they were given to
            cmd_parser.error(f"unrecognized arguments: {' '.join(extra)}")
    except SystemExit as exc:  # argparse: usage error -> 2, --version/--help -> 0
        return int(exc.code or 0)
    try:
        if command is None:
            return audit.run(args, parser)
        return command.run(args, cmd_parser)
    except BrokenPipeError:  # the reader of stdout went away (verify --list | head): no traceback
        quiet_broken_pipe()
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
