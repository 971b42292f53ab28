"""Progress for long runs (the audit, ``verify --figures``, ``verify channel --learn`` / ``--figures``), with tqdm.

On a TTY: a tqdm bar on stderr.  Otherwise (CI logs): the same tqdm, its refreshes written as
plain lines, at most one every :data:`PLAIN_INTERVAL` seconds (and the last one), so logs stay short.
``enabled=False`` prints nothing.  :class:`Progress` is the audit's callback ``progress(i, n, claim_id)``;
:func:`bar` is a tqdm for any loop.

Example
-------
>>> import io
>>> s = io.StringIO()
>>> p = Progress(stream=s, enabled=True)
>>> p(0, 2, "a"); p(2, 2, "")
>>> "2/2" in s.getvalue()
True
"""

from __future__ import annotations

import sys
from typing import Any, Iterable, Optional, TextIO

from tqdm import tqdm

__all__ = ["PLAIN_INTERVAL", "Progress", "bar"]

#: seconds between two progress lines when the stream is not a TTY
PLAIN_INTERVAL = 10.0


class _Lines:
    """A file for tqdm that turns its carriage-return refreshes into whole lines (non-TTY streams)."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream

    def write(self, s: str) -> None:
        text = s.replace("\r", "\n")
        for line in text.split("\n"):
            if line.strip():
                self.stream.write(line.rstrip() + "\n")

    def flush(self) -> None:
        self.stream.flush()


def bar(iterable: Optional[Iterable[Any]] = None, *, total: Optional[int] = None, desc: str = "", unit: str = "it",
        enabled: bool = True, stream: Optional[TextIO] = None) -> tqdm:
    """A tqdm over ``iterable`` (or ``total`` steps): a bar on a TTY, sparse plain lines otherwise."""
    s = stream if stream is not None else sys.stderr
    tty = bool(getattr(s, "isatty", lambda: False)())
    if tty:
        return tqdm(iterable, total=total, desc=desc, unit=unit, file=s, disable=not enabled, leave=True, dynamic_ncols=True)
    return tqdm(iterable, total=total, desc=desc, unit=unit, file=_Lines(s), disable=not enabled, leave=True, ncols=90,
                mininterval=PLAIN_INTERVAL, maxinterval=10 * PLAIN_INTERVAL, ascii=True)


class Progress:
    """Callable ``progress(i, n, claim_id)`` for :func:`verify.audit.run_audit`, drawn by tqdm (:func:`bar`)."""

    def __init__(self, stream: Optional[TextIO] = None, enabled: bool = True, desc: str = "verify") -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.desc = desc
        self._bar: Optional[tqdm] = None

    def __call__(self, i: int, n: int, claim_id: str) -> None:
        if not self.enabled or n == 0:
            return
        if self._bar is None:
            self._bar = bar(total=n, desc=self.desc, unit="claim", stream=self.stream)
        self._bar.update(i - self._bar.n)
        if claim_id:
            self._bar.set_postfix_str(claim_id[:40], refresh=False)
        if i >= n:
            self._bar.close()
            self._bar = None
