"""The verify CLI through a subprocess: exit codes, listings, reports."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import verify
from verify.reports import load_schema, validate

ROOT = Path(__file__).resolve().parents[1]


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
    for args in (("--seed", "-3"), ("--bogus",)):
        r = run(*args)
        assert r.returncode == 2, args
        assert "usage:" in r.stderr, args


def test_glob_matching_nothing_is_one_line_exit_2():
    r = run("--claim", "no.such.claim*")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "matches no claim id" in r.stderr


def test_output_into_missing_folder_is_one_line_exit_2(tmp_path):
    for opt in ("--json", "--markdown", "--junit", "--figures"):
        r = run("--claim", "sm3.frullani", "--quiet", opt, str(tmp_path / "missing" / "out"))
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and opt in r.stderr and "does not exist" in r.stderr, (opt, r.stderr)
        assert "Traceback" not in r.stderr and r.stdout == ""  # checked before the audit runs


def test_list_into_closed_pipe_has_no_traceback():
    p = subprocess.run(f"{sys.executable} -m verify --list | head -1", shell=True, capture_output=True, text=True, timeout=120)
    assert p.stdout.count("\n") == 1 and "Traceback" not in p.stderr and "BrokenPipe" not in p.stderr, p.stderr


def test_help_lists_commands_and_exit_codes():
    out = run("--help").stdout
    assert "channel" in out and "list" in out and "exit status" in out
    assert "0  every selected claim confirmed" in out and "stale" in out and "2  the suite itself failed" in out


def test_reports_written_and_parseable(tmp_path):
    j, m, x = tmp_path / "r.json", tmp_path / "r.md", tmp_path / "r.xml"
    r = run("--claim", "sm3.frullani", "--claim", "sm6.kink.kink_unaware", "--claim", "sm6.kink.g_left", "--quiet",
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
    assert cases["sm6.kink.kink_unaware"].find("failure").get("type") == "inconclusive"
    assert cases["sm3.frullani"].find("failure") is None


#: a claim module for the test below: its claims() adds a claim whose recompute raises
FAILING_PLUGIN = """
import verify.claims
from verify.model import Claim

def _boom(ctx):
    raise RuntimeError("simulated failure of the suite")

_collect = verify.claims.collect
verify.claims.collect = lambda: _collect() + [Claim(id="zz.suite_failure", ref="test", statement="a check that cannot run",
                                                     kind="identity", section="checks", recompute=_boom)]
"""


def test_check_that_cannot_run_exits_2(tmp_path):
    """A check whose recompute raises is verdict "error" and the audit exits 2, naming the exception."""
    (tmp_path / "failing_plugin.py").write_text(FAILING_PLUGIN)
    code = "import sys, failing_plugin; from verify.cli import main; sys.exit(main(sys.argv[1:]))"
    r = subprocess.run([sys.executable, "-c", code, "--claim", "zz.suite_failure", "--claim", "sm3.frullani", "--json", str(tmp_path / "r.json")],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path,
                       env={**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), str(ROOT)])})
    assert r.returncode == 2, r.stdout + r.stderr
    assert "ERROR (1):" in r.stdout and "zz.suite_failure" in r.stdout
    assert "Check could not run: RuntimeError: simulated failure of the suite" in r.stdout
    d = json.loads((tmp_path / "r.json").read_text())
    assert d["exit_code"] == 2 and d["counts"] == {"confirmed": 1, "discrepancy": 0, "inconclusive": 0, "stale": 0, "error": 1}


def test_subcommands():
    """``verify list`` is ``verify --list``; ``verify channel`` usage errors are one line, exit 2."""
    a, b = run("list", "--claim", "sm3.*"), run("--list", "--claim", "sm3.*")
    assert a.returncode == b.returncode == 0 and a.stdout == b.stdout and a.stdout.startswith("sm3.")
    r = run("channel", "D2", "--bogus")
    assert r.returncode == 2 and r.stderr.strip() == "verify channel: error: unrecognized arguments: --bogus (see verify channel --help)"
    r = run("list", "--claim", "no.such.claim*")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and r.stderr.startswith("verify list: error:") and "matches no claim id" in r.stderr


def test_channel_report_into_a_missing_folder_is_one_line_before_the_analysis():
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "verify", "channel", "D2", "--json", "/no/such/folder/x.json"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().count("\n") == 0 and "/no/such/folder" in r.stderr and r.stdout == ""
