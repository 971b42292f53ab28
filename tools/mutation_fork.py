"""The forked children of ``tools/mutate.py``: one parent imports the third-party stack once, each
mutant runs in a fork that imports the repository afresh with the mutated module served from memory.

pytest runs with ``--assert=plain``: the repository is an installed distribution with a pytest11
plugin, so pytest's assertion rewriter would otherwise claim (and load from disk) its modules; and
without the unraisable-exception plugin, whose five ``gc.collect()`` calls at the end of a session
cost more than most selections (the preloaded heap is also frozen out of the collector).
"""

from __future__ import annotations

import gc
import importlib
import importlib.abc
import importlib.util
import os
import signal
import sys
import time
from pathlib import Path

__all__ = ["Served", "Pool", "module_name", "preload", "status_of"]

ROOT = Path(__file__).resolve().parent.parent
_OWN = ("numerics", "proofs_checks", "verify", "tests", "benchmarks", "conftest")


class Served(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Serve one module's (mutated) source from memory; every other import is untouched."""

    def __init__(self, name: str, path: Path, source: str) -> None:
        self.name, self.path, self.source = name, path, source

    def find_spec(self, fullname, path=None, target=None):
        if fullname != self.name:
            return None
        pkg = [str(self.path.parent)] if self.path.name == "__init__.py" else None
        return importlib.util.spec_from_file_location(fullname, self.path, loader=self, submodule_search_locations=pkg)

    def create_module(self, spec):
        return None

    def exec_module(self, module) -> None:
        exec(compile(self.source, str(self.path), "exec"), module.__dict__)


def module_name(rel: str) -> str:
    parts = list(Path(rel).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _child(rel: str, source: str, tests: list[str]) -> None:  # pragma: no cover - runs in a fork
    os.setpgid(0, 0)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    try:
        sys.meta_path.insert(0, Served(module_name(rel), ROOT / rel, source))
        import pytest

        args = ["-x", "-q", "-p", "no:cacheprovider", "-p", "no:xdist", "-p", "no:randomly", "-p", "no:unraisableexception", "-o", "addopts=", "--assert=plain", "--doctest-modules", *tests]
        code = int(pytest.main(args))
    except BaseException:
        code = 3
    os._exit(code)


def preload() -> None:
    """Import the heavy third-party packages once, before any fork (never the repository's own)."""
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ["PYTHONDONTWRITEBYTECODE"] = "1"
    sys.dont_write_bytecode = True
    os.chdir(ROOT)
    sys.path.insert(0, str(ROOT))
    for name in ("numpy", "scipy.stats", "scipy.integrate", "scipy.optimize", "scipy.special", "scipy.interpolate",
                 "scipy.stats.sampling", "sympy", "mpmath", "flint", "matplotlib.pyplot", "hypothesis", "pytest",
                 "_pytest.doctest", "tqdm"):
        try:
            importlib.import_module(name)
        except ImportError:
            pass
    for name in list(sys.modules):
        if name.split(".")[0] in _OWN:  # a third-party import pulled one in: drop it, the child re-imports
            del sys.modules[name]
    gc.collect()
    gc.freeze()  # the preloaded heap is never traversed again: a child's collections stay cheap


class Pool:
    """At most ``jobs`` forked children at once, each with a deadline."""

    def __init__(self, jobs: int) -> None:
        self.jobs, self.running = jobs, {}

    def submit(self, tag, rel: str, source: str, tests: list[str], timeout: float) -> list[tuple[object, str]]:
        done = []
        while len(self.running) >= self.jobs:
            done += self._reap(block=True)
        pid = os.fork()
        if pid == 0:
            _child(rel, source, tests)
        self.running[pid] = (tag, time.monotonic() + timeout)
        return done + self._reap(block=False)

    def drain(self) -> list[tuple[object, str]]:
        done = []
        while self.running:
            done += self._reap(block=True)
        return done

    def _reap(self, block: bool) -> list[tuple[object, str]]:
        done = []
        while True:
            now = time.monotonic()
            for pid, (tag, deadline) in list(self.running.items()):
                if now > deadline:
                    try:
                        os.killpg(pid, signal.SIGKILL)
                    except ProcessLookupError:
                        pass
                    os.waitpid(pid, 0)
                    del self.running[pid]
                    done.append((tag, "killed (timeout)"))
            try:
                pid, status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                pid = 0
            if pid and pid in self.running:
                tag, _ = self.running.pop(pid)
                code = os.waitstatus_to_exitcode(status)
                done.append((tag, status_of(code)))
            if done or not block or not self.running:
                return done
            time.sleep(0.02)


def status_of(code: int) -> str:
    if code == 0:
        return "survived"
    if code in (1, 2, 3):
        return "killed"
    if code in (4, 5):
        return f"error (pytest exit {code}: bad selection)"
    return f"killed (exit {code})"
