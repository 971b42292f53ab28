"""Which tests run which lines: the per-test coverage map that ``tools/mutate.py`` selects tests from.

As a pytest plugin (``-p mutation_coverage``, with ``tools/`` on ``PYTHONPATH``) it measures coverage
of ``numerics``, ``proofs_checks`` and ``verify`` with one coverage context per test (its node id,
setup and teardown included) and records each test's duration; each pytest-xdist worker writes its
own files.  :func:`build` runs the test suite under the plugin and merges the workers' files into one
JSON map::

    {"tests": {node_id: seconds}, "lines": {"numerics/optimum.py": {"42": [test index, ...]}}}

Lines that run only at import time (no test context) are recorded under the context ``""`` and
mapped to the index ``-1``.  Code that runs in a subprocess (the audit's process pool) is not seen.

    python tools/mutation_coverage.py            # writes .mutation/coverage.json (a few minutes)
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

__all__ = ["build", "load"]

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_MAP = ROOT / ".mutation" / "coverage.json"
_PACKAGES = ("numerics", "proofs_checks", "verify")

_cov = None
_durations: dict[str, float] = {}


# ----------------------------------------------------------------------------- the pytest plugin
def pytest_configure(config) -> None:  # pragma: no cover - runs inside pytest
    global _cov
    import coverage

    base = os.environ.get("MUTATION_COVERAGE_DATA")
    if not base:
        return
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    _cov = coverage.Coverage(data_file=f"{base}.{worker}", source=[str(ROOT / p) for p in _PACKAGES], config_file=False)
    _cov.start()


def pytest_runtest_protocol(item, nextitem):  # pragma: no cover - runs inside pytest
    if _cov is not None:
        _cov.switch_context(item.nodeid)
    return None


def pytest_runtest_logreport(report) -> None:  # pragma: no cover - runs inside pytest
    if _cov is not None:
        _durations[report.nodeid] = _durations.get(report.nodeid, 0.0) + report.duration


def pytest_unconfigure(config) -> None:  # pragma: no cover - runs inside pytest
    global _cov
    if _cov is None:
        return
    _cov.stop()
    _cov.save()
    base = os.environ["MUTATION_COVERAGE_DATA"]
    worker = os.environ.get("PYTEST_XDIST_WORKER", "main")
    Path(f"{base}.{worker}.durations.json").write_text(json.dumps(_durations))
    _cov = None


# ----------------------------------------------------------------------------- building the map
def build(out: Path = DEFAULT_MAP, pytest_args: list[str] | None = None, update: bool = False) -> Path:
    """Run the tests under the plugin and write the merged map to ``out``; returns ``out``.

    ``update``: merge into the map already at ``out`` (the tests run now replace their old entries),
    e.g. after adding a test file: ``python tools/mutation_coverage.py --update tests/test_new.py``."""
    from coverage import CoverageData

    out.parent.mkdir(parents=True, exist_ok=True)
    base = out.parent / "cov"
    for old in out.parent.glob("cov.*"):
        old.unlink()
    env = dict(os.environ, MUTATION_COVERAGE_DATA=str(base), PYTHONPATH=os.pathsep.join([str(ROOT / "tools"), str(ROOT)]))
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "mutation_coverage", *(pytest_args or [])]
    if update:  # a few files: in one process (xdist workers of a short run recorded no test contexts)
        cmd += ["-n", "0"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, env=env)
    print(f"mutation_coverage: tests ran in {time.perf_counter() - t0:.0f} s (exit {r.returncode})", flush=True)
    tests: dict[str, float] = {}
    for f in sorted(out.parent.glob("cov.*.durations.json")):
        tests.update(json.loads(f.read_text()))
    lines: dict[str, dict[str, set[int]]] = {}
    if update and out.exists():
        old_names, old_durations, old_lines = load(out)
        whole_files = {arg for arg in (pytest_args or []) if arg.endswith(".py")}  # re-run wholesale: renamed tests go

        def gone(name: str) -> bool:
            path = name.split("::")[0]
            return name in tests or path in whole_files or not (ROOT / path).exists()

        keep = {i for i, n in enumerate(old_names) if not gone(n)}
        tests = {**{old_names[i]: old_durations[i] for i in sorted(keep)}, **tests}
        for rel, per in old_lines.items():
            for ln, ids in per.items():
                lines.setdefault(rel, {}).setdefault(str(ln), set()).update(old_names[i] if i >= 0 else "" for i in ids if i < 0 or i in keep)
    index = {t: i for i, t in enumerate(sorted(tests))}
    lines = {rel: {ln: {index[n] if n else -1 for n in names} for ln, names in per.items()} for rel, per in lines.items()}
    for f in sorted(out.parent.glob("cov.*")):
        if f.name.endswith(".json"):
            continue
        data = CoverageData(basename=str(f))
        data.read()
        for measured in data.measured_files():
            rel = os.path.relpath(measured, ROOT)
            per = lines.setdefault(rel, {})
            for line, contexts in data.contexts_by_lineno(measured).items():
                ids = per.setdefault(str(line), set())
                for c in contexts:
                    ids.add(index.get(c, -1) if c else -1)
    payload = {
        "tests": dict(sorted(tests.items())),
        "lines": {rel: {ln: sorted(ids) for ln, ids in sorted(per.items(), key=lambda kv: int(kv[0]))} for rel, per in sorted(lines.items())},
    }
    out.write_text(json.dumps(payload))
    return out


def load(path: Path = DEFAULT_MAP) -> tuple[list[str], list[float], dict[str, dict[int, list[int]]]]:
    """(test node ids, their durations, {module: {line: [test index]}}) of a map written by :func:`build`."""
    data = json.loads(Path(path).read_text())
    names = list(data["tests"])
    durations = [float(data["tests"][n]) for n in names]
    lines = {rel: {int(ln): ids for ln, ids in per.items()} for rel, per in data["lines"].items()}
    return names, durations, lines


if __name__ == "__main__":
    import argparse

    p = argparse.ArgumentParser(description="Write the per-test coverage map of the test suite.")
    p.add_argument("--out", type=Path, default=DEFAULT_MAP)
    p.add_argument("--update", action="store_true", help="merge into the existing map (after adding tests)")
    p.add_argument("pytest_args", nargs="*", help="extra pytest arguments (e.g. a subset of tests/)")
    a = p.parse_args()
    print(build(a.out, a.pytest_args, a.update))
