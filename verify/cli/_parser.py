"""The argparse parser of the ``verify`` commands: subparsers can be looked up, and a command may
report a usage error on one line (``verify channel: error: ... (see verify channel --help)``).

Example
-------
>>> p = CommandParser(prog="demo")
>>> sub = p.add_subparsers(dest="command")
>>> _ = sub.add_parser("one", one_line_errors=True)
>>> p.subparser("one").prog, p.subparser("one").one_line_errors
('demo one', True)
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, NoReturn, Optional

__all__ = ["CommandParser"]


class CommandParser(argparse.ArgumentParser):
    """argparse with ``one_line_errors`` (a usage error is one line on stderr, exit status 2) and
    :meth:`subparser` (the parser of a subcommand, by name)."""

    def __init__(self, *args: Any, one_line_errors: bool = False, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.one_line_errors = one_line_errors

    def error(self, message: str) -> NoReturn:
        if not self.one_line_errors:
            super().error(message)
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(2)

    def subparser(self, name: Optional[str]) -> "CommandParser":
        """The parser of subcommand ``name`` (KeyError if there is none)."""
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                return action.choices[name]
        raise KeyError(name)
