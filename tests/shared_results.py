"""The results of proofs_checks' checks, computed once per test session and shared by every test that reads them.

The per-density checks of :data:`proofs_checks.suites.SUITES` are deterministic and some cost several seconds
(K_eps* root finding, Richardson sequences at 40 digits).  The same calls are made by the tests of each suite
(test_asymptotics, test_identities, test_exponents, test_proof_steps) and by the quick audit of
test_independence, whose audit also reads the quick experiments that test_experiments' module fixtures run
(:meth:`SharedResults.experiment`).  :class:`SharedResults` makes each call once per session: one pickle per call in a folder that
the pytest-xdist workers (and the audit's forked worker processes) share, written under a file lock -- the
pattern of pytest-xdist's documentation ("making session-scoped fixtures execute only once").

Only plain calls of module-level functions are shared (the key is the function's module and name): a check
called with keyword arguments or a non-string argument (a drawn density, a changed constant), and a function
that its module does not hold under its name (a closure, e.g. the four ``arb_D*`` of proofs_checks.certificates,
which share one qualified name), are computed as usual.

>>> import tempfile
>>> from proofs_checks.regularized_objective import check_frullani_integral as frullani
>>> with tempfile.TemporaryDirectory() as d:
...     cache = SharedResults(Path(d))
...     first, again = cache.check(frullani), cache.check(frullani)    # the second is read back
...     (first == again, len(list(Path(d).glob("*.pkl"))))
(True, 1)
"""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import sys
from pathlib import Path
from typing import Any, Callable

from verify.experiments import _run_one as _run_experiment  # the original, whatever a test patches later

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: no sharing, every call computes
    fcntl = None  # type: ignore[assignment]

__all__ = ["SharedResults"]


class SharedResults:
    """``get(key, compute)``: ``compute()`` once per session and ``key``, under a file lock in ``folder``."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def get(self, key: str, compute: Callable[[], Any]) -> Any:
        if fcntl is None:  # pragma: no cover
            return compute()
        stem = self.folder / hashlib.sha256(key.encode()).hexdigest()[:32]
        path = stem.with_suffix(".pkl")
        with open(stem.with_suffix(".lock"), "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # a second process asking for the same call waits for the first
            try:
                if path.exists():
                    with open(path, "rb") as fh:
                        return pickle.load(fh)
                value = compute()  # an exception propagates and nothing is stored
                tmp = stem.with_suffix(f".{os.getpid()}.tmp")
                try:
                    with open(tmp, "wb") as fh:
                        pickle.dump(value, fh)
                    os.replace(tmp, path)
                except Exception:  # a value that does not pickle is not shared (the next call computes it again)
                    tmp.unlink(missing_ok=True)
                return value
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)

    def check(self, fn: Callable[..., Any], *args: str) -> Any:
        """``fn(*args)`` for a check ``fn`` and density names ``args`` (or none), once per session."""
        name = getattr(fn, "__name__", None)
        if name is None or getattr(sys.modules.get(getattr(fn, "__module__", "")), name, None) is not fn:
            return fn(*args)  # not a module-level function: no unique key
        return self.get(f"{fn.__module__}.{name}{args!r}", lambda: fn(*args))

    def wrapped(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        """``fn`` sharing its plain calls (name, signature and docstring kept: ``functools.wraps``)."""

        @functools.wraps(fn)
        def call(*args: Any, **kw: Any) -> Any:
            if kw or not all(isinstance(a, str) for a in args):
                return fn(*args, **kw)
            return self.check(fn, *args)

        return call

    def experiment(self, name: str, mode: str = "quick", seed: int = 0) -> Any:
        """The run of experiment ``name`` of :mod:`verify.experiments` (``mode``, ``seed``), once per session:
        the module fixtures of test_experiments and the quick audit of test_independence read the same run."""
        return self.get(f"verify.experiments.{name}({mode!r}, {seed!r})", lambda: _run_experiment(name, mode, seed))
