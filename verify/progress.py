"""A progress indicator for the audit: a bar on a TTY (stderr), plain lines otherwise.

Example
-------
>>> import io
>>> p = Progress(stream=io.StringIO(), enabled=True)
>>> p(0, 2, "a"); p(2, 2, "")
"""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO

__all__ = ["Progress"]


class Progress:
    """Callable ``progress(i, n, claim_id)``: draws a bar on a TTY; plain text otherwise.

    When the stream is not a TTY it prints one line every ``plain_every`` claims (and at the
    end), so CI logs stay short; ``enabled=False`` prints nothing.
    """

    WIDTH = 30

    def __init__(self, stream: Optional[TextIO] = None, enabled: bool = True, plain_every: int = 25) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.plain_every = max(1, int(plain_every))
        self.t0 = time.perf_counter()

    def __call__(self, i: int, n: int, claim_id: str) -> None:
        if not self.enabled or n == 0:
            return
        el = time.perf_counter() - self.t0
        if self.tty:
            filled = int(self.WIDTH * i / n)
            bar = "#" * filled + "-" * (self.WIDTH - filled)
            line = f"\r[{bar}] {i}/{n} {el:5.1f}s {claim_id[:40]:<40}"
            self.stream.write(line)
            if i == n:
                self.stream.write("\n")
            self.stream.flush()
        elif i == n or i % self.plain_every == 0:
            self.stream.write(f"verify: {i}/{n} claims ({el:.1f}s){' next ' + claim_id if claim_id else ''}\n")
            self.stream.flush()
