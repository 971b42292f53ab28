"""The pytest plugin: claims as test items, run in a subprocess so pytest's own exit status is checked."""

from __future__ import annotations

import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from importlib.metadata import entry_points
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def pytest_run(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    """``python -m pytest ARGS`` in an empty folder (no test files: only the claims), with this checkout's verify."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    registered = any(e.value == "verify.pytest_plugin" for e in entry_points(group="pytest11"))
    plug = [] if registered else ["-p", "verify.pytest_plugin"]
    return subprocess.run([sys.executable, "-m", "pytest", *plug, "-p", "no:cacheprovider", "-q", "-rA", *args],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path, env=env)


def test_pass_and_fail_through_pytest_exit_status(tmp_path):
    xml = tmp_path / "j.xml"
    r = pytest_run(tmp_path, "--verify-claims", "sec6.setup.kstar.*", "--verify-claims", "sec6.setup.hessian.D4", "--junitxml", str(xml))
    assert r.returncode == 1, r.stdout + r.stderr  # pytest: some tests failed
    assert "4 passed" in r.stdout and "1 failed" in r.stdout
    assert "FAILED verify-claims::sec6.setup.hessian.D4" in r.stdout and "Paper prints 12.96" in r.stdout  # the evidence
    cases = {tc.get("name"): tc for tc in ET.parse(xml).getroot().iter("testcase")}
    assert set(cases) == {f"sec6.setup.kstar.D{i}" for i in range(1, 5)} | {"sec6.setup.hessian.D4"}
    assert cases["sec6.setup.hessian.D4"].find("failure") is not None and cases["sec6.setup.kstar.D2"].find("failure") is None


def test_all_confirmed_exits_0_and_k_selects(tmp_path):
    r = pytest_run(tmp_path, "--verify-claims", "sec6.setup.kstar.*", "--verify-claims", "sec6.setup.hessian.*", "-k", "kstar and not D4")
    assert r.returncode == 0 and "3 passed" in r.stdout and "deselected" in r.stdout, r.stdout + r.stderr


def test_stale_is_skipped_with_the_reason(tmp_path):
    src = (ROOT / "verify" / "data" / "paper.tex").read_text()
    (tmp_path / "v2.tex").write_text(src.replace("are $\\{-0.835, -0.928, -0.930, -0.969\\}$ with", "are listed with"))
    r = pytest_run(tmp_path, "--verify-claims", "sec6.setup.kstar.D1", "--verify-paper", str(tmp_path / "v2.tex"))
    assert r.returncode == 0 and "1 skipped" in r.stdout and "stale: quote not found" in r.stdout, r.stdout + r.stderr


def test_bad_glob_is_one_line_exit_2(tmp_path):
    r = pytest_run(tmp_path, "--verify-claims", "no.such.claim*")
    assert r.returncode == 2 and "matches no claim id" in r.stdout + r.stderr and "Traceback" not in r.stdout + r.stderr


@pytest.mark.skipif(not any(e.name == "xdist" for e in entry_points(group="pytest11")), reason="pytest-xdist not installed")
def test_xdist(tmp_path):
    r = pytest_run(tmp_path, "-n", "2", "--verify-claims", "sec6.setup.kstar.*", "--verify-claims", "sec6.setup.hessian.D4")
    assert r.returncode == 1 and "4 passed" in r.stdout and "1 failed" in r.stdout, r.stdout + r.stderr


def test_plain_run_collects_nothing_extra(tmp_path):
    (tmp_path / "test_one.py").write_text("def test_one():\n    assert True\n")
    r = pytest_run(tmp_path)
    assert r.returncode == 0 and "1 passed" in r.stdout and "verify-claims" not in r.stdout, r.stdout + r.stderr


def test_the_library_is_imported_without_assertion_rewriting():
    """pytest rewrites the asserts of test modules; the plugin keeps the library's ~200 modules out of that
    (verify.pytest_plugin._library_asserts_plain), while this test module is still rewritten."""
    import numerics
    import proofs_checks.suites
    import verify.audit
    from _pytest.assertion.rewrite import AssertionRewritingHook

    assert isinstance(sys.modules[__name__].__loader__, AssertionRewritingHook)
    for mod in (numerics, proofs_checks.suites, verify.audit):
        assert not isinstance(mod.__loader__, AssertionRewritingHook), mod.__name__
