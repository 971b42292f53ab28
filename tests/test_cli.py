"""The verify CLI through a subprocess: exit codes, listings, reports."""

from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import verify
from verify.reports import load_schema, validate


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "verify", *args], capture_output=True, text=True, timeout=120)


def test_version():
    r = run("--version")
    assert r.returncode == 0 and verify.__version__ in r.stdout


def test_list():
    r = run("--list")
    assert r.returncode == 0
    lines = r.stdout.strip().splitlines()
    assert len(lines) > 150 and any(l.startswith("sec6.setup.kstar.D2\t") for l in lines)


def test_confirmed_subset_exits_0():
    r = run("--claim", "sm3.frullani", "--claim", "tab:complexity.row*", "--quiet")
    assert r.returncode == 0, r.stdout + r.stderr


def test_discrepancy_exits_1_and_is_printed():
    r = run("--claim", "sm6.kink.g_left")
    assert r.returncode == 1, r.stdout + r.stderr
    assert "DISCREPANCY" in r.stdout and "sm6.kink.g_left" in r.stdout


def test_bad_arguments_exit_2_with_usage():
    for args in (("--seed", "-3"), ("--bogus",), ("--claim", "no.such.claim*")):
        r = run(*args)
        assert r.returncode == 2, args
        assert "usage:" in r.stderr, args


def test_reports_written_and_parseable(tmp_path):
    j, m, x = tmp_path / "r.json", tmp_path / "r.md", tmp_path / "r.xml"
    r = run("--claim", "sm3.frullani", "--claim", "sec6.setup.gap_quadratic", "--claim", "sm6.kink.g_left", "--quiet",
            "--json", str(j), "--markdown", str(m), "--junit", str(x), "--figures", str(tmp_path / "figs"))
    assert r.returncode == 1, r.stdout + r.stderr
    d = json.loads(j.read_text())
    assert validate(d, load_schema()) == [] and d["seed"] == 0 and d["counts"]["confirmed"] >= 1
    md = m.read_text()
    assert "| discrepancy |" in md and "sm6.kink.g_left" in md
    root = ET.parse(x).getroot()
    cases = {tc.get("name"): tc for tc in root.iter("testcase")}
    assert len(cases) == 3 and root.find(".//skipped") is None
    assert cases["sm6.kink.g_left"].find("failure").get("type") == "discrepancy"
    assert cases["sec6.setup.gap_quadratic"].find("failure").get("type") == "inconclusive"
    assert cases["sm3.frullani"].find("failure") is None


def test_check_that_cannot_run_exits_2():
    from verify import experiments_hooks
    from verify.registry import AuditContext

    try:
        experiments_hooks.sm5_pole_sweep_max_error(AuditContext(parallel=False), "cutoff")
    except NotImplementedError:
        r = run("--claim", "sm5.sweep.cutoff", "--quiet")
        assert r.returncode == 2, r.stdout + r.stderr
