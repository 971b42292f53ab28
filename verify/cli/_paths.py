"""Output options of the ``verify`` commands, checked before any work is done.

:func:`add_output` adds an option that names a file (or, ``directory=True``, a folder) the command
writes, and registers it; :func:`check_outputs` then checks every registered option that was given:
the folder a file goes into must exist (a folder option: its parent), and the path must not be a
folder (a file option) or a file (a folder option).  A bad path is one line and exit status 2, not a
``FileNotFoundError`` traceback after the audit.  :func:`quiet_broken_pipe` lets ``verify --list |
head`` end without a ``BrokenPipeError`` traceback.

Example
-------
>>> import argparse
>>> p = argparse.ArgumentParser(prog="demo")
>>> add_output(p, "--demo-json", "write a demo report")
>>> check_outputs(p.parse_args(["--demo-json", "/no/such/folder/x.json"]))
Traceback (most recent call last):
ValueError: --demo-json '/no/such/folder/x.json': the folder '/no/such/folder' does not exist
>>> check_outputs(p.parse_args([]))
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

__all__ = ["OUTPUTS", "add_output", "check_output", "check_outputs", "quiet_broken_pipe"]

#: argparse dest -> (flag, directory?) of every output option registered by :func:`add_output`
OUTPUTS: dict[str, tuple[str, bool]] = {}


def add_output(p: Any, flag: str, help: str, metavar: str = "PATH", directory: bool = False) -> None:
    """``p.add_argument(flag, metavar=..., help=...)`` and register it for :func:`check_outputs`."""
    action = p.add_argument(flag, metavar=metavar, help=help)
    OUTPUTS[action.dest] = (flag, directory)


def check_output(path: str, flag: str, directory: bool = False) -> None:
    """ValueError (one line, naming the option and the path) when ``path`` cannot be written."""
    p = Path(path)
    if directory:
        if p.exists() and not p.is_dir():
            raise ValueError(f"{flag} {path!r}: exists and is not a folder")
        parent = p.parent if not p.exists() else p
    else:
        if p.is_dir():
            raise ValueError(f"{flag} {path!r}: is a folder, expected a file path")
        parent = p.parent
    if not parent.exists():
        raise ValueError(f"{flag} {path!r}: the folder '{parent}' does not exist")
    if not parent.is_dir():
        raise ValueError(f"{flag} {path!r}: '{parent}' is not a folder")
    if not os.access(parent, os.W_OK):
        raise ValueError(f"{flag} {path!r}: the folder '{parent}' is not writable")


def check_outputs(args: argparse.Namespace) -> None:
    """:func:`check_output` for every registered output option present in ``args``."""
    for dest, (flag, directory) in OUTPUTS.items():
        path = getattr(args, dest, None)
        if path:
            check_output(path, flag, directory)


def quiet_broken_pipe() -> None:
    """After a BrokenPipeError on stdout (the reader went away): point stdout at /dev/null so the
    interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # no real file descriptor (captured stdout): nothing to redirect
        pass
