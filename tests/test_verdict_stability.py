"""tools/verdict_stability.py and the readings rule (verify.readings)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from verify.model import Recomputed
from verify.readings import QUICK_UNDER_RESOLVED, ReadingFamily, judge_family, outside_regime, reproduced

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import verdict_stability as vs  # noqa: E402


def _report(path: Path, verdicts: dict[str, str]) -> str:
    path.write_text(json.dumps({"claims": [{"id": k, "verdict": v} for k, v in verdicts.items()]}))
    return str(path)


def test_counts_and_flips():
    cnt, flips, n = vs.changes({"a": "confirmed", "b": "inconclusive", "c": "discrepancy"},
                               {"a": "discrepancy", "b": "confirmed", "c": "discrepancy"})
    assert n == 3 and cnt[("confirmed", "discrepancy")] == 1 and cnt[("inconclusive", "confirmed")] == 1
    assert flips == [("a", "confirmed", "discrepancy")]


def test_subset_ignores_missing_claims():
    cnt, flips, n = vs.changes({"a": "confirmed", "b": "confirmed"}, {"a": "confirmed"}, subset=True)
    assert n == 1 and not cnt
    cnt, _, _ = vs.changes({"a": "confirmed", "b": "confirmed"}, {"a": "confirmed"})
    assert cnt[("confirmed", "absent")] == 1


def test_cli_exit_codes(tmp_path):
    q0 = _report(tmp_path / "q0.json", {"a": "confirmed", "b": "inconclusive"})
    q1 = _report(tmp_path / "q1.json", {"a": "confirmed", "b": "discrepancy"})
    f0 = _report(tmp_path / "f0.json", {"a": "discrepancy", "b": "inconclusive"})
    run = lambda *a: subprocess.run([sys.executable, str(ROOT / "tools" / "verdict_stability.py"), *a],  # noqa: E731
                                    capture_output=True, text=True)
    ok = run("--quick", q0, q1)
    assert ok.returncode == 0 and "inconclusive -> discrepancy" in ok.stdout
    bad = run("--quick", q0, q1, "--full", f0)
    assert bad.returncode == 1 and "FLIP a: confirmed -> discrepancy" in bad.stdout
    assert run("--quick", str(tmp_path / "missing.json")).returncode == 2


FAM = ReadingFamily("a fit range", ("natural", "wide", "narrow"), "natural", "documented")


def test_family_rule():
    assert judge_family(FAM, {"natural": True, "wide": False, "narrow": True}).reason is None
    j = judge_family(FAM, {"natural": False, "wide": True, "narrow": False})
    assert j.status == "other" and "wide" in j.reason and j.reproducing == ("wide",)
    j = judge_family(FAM, {"natural": False, "wide": False, "narrow": False})
    assert j.status == "none" and j.reason is None


def test_family_validation():
    with pytest.raises(ValueError, match="natural"):
        ReadingFamily("x", ("a", "b"), "c", "")
    with pytest.raises(ValueError, match="missing"):
        judge_family(FAM, {"natural": True})


def test_reproduced_uses_the_claims_judge():
    rec = Recomputed(value=0.2496, interval=(0.2491, 0.2501))
    assert reproduced("value.monte_carlo", 0.25, rec, printed="0.25")
    assert not reproduced("value.monte_carlo", 0.27, rec, printed="0.27")
    with pytest.raises(ValueError, match="rule"):
        reproduced("nonsense", 0.25, rec)


def test_reasons():
    assert "run --full" in QUICK_UNDER_RESOLVED
    assert "capped" in outside_regime("R capped")


def test_quick_checks_on_d2_only_are_undecided():
    """A per-density check run on D2 only in quick mode cannot confirm (the full run covers D1-D3)."""
    from proofs_checks.suites import SUITES, quick_undecided

    names = {fn.__name__: i for i, fn in enumerate(SUITES["asymptotics"])}
    assert quick_undecided("asymptotics", names["check_variance_leading"], "quick")
    assert not quick_undecided("asymptotics", names["check_variance_leading"], "full")
    assert not quick_undecided("asymptotics", names["check_variance_endpoint_growth"], "quick")
