"""verify --paper on a revised copy of the paper and verify --baseline (the CI gate), through the CLI."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from verify.baseline import compare, load_baseline
from verify.paper import shipped_paper

ROOT = Path(__file__).resolve().parents[1]
CHEAP = ["--claim", "sec6.setup.kstar.*", "--claim", "sec6.setup.hessian.*", "--claim", "rem:A3-generic.hessian.*"]


def run(*args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "verify", *args], capture_output=True, text=True, timeout=300, cwd=ROOT, env=env)


def revised_copy(tmp_path: Path) -> Path:
    """The paper with: the wrong D4 Hessian of rem:A3-generic corrected (12.96 -> 25.91), a correct K*
    made wrong (D2: -0.928 -> -0.950), the sentence of the section-6 Hessians deleted."""
    src = (ROOT / "verify" / "data" / "paper.tex").read_text()
    edits = [(r"\in \{11.18, 16.97, 16.98, 12.96\}$. A sharp", r"\in \{11.18, 16.97, 16.98, 25.91\}$. A sharp"),
             ("-0.835, -0.928, -0.930", "-0.835, -0.950, -0.930"),
             ("with Hadamard\nfinite-part Hessians $H \\in \\{11.18, 16.97, 16.98, 12.96\\}$ via\n", "with Hadamard ")]
    for a, b in edits:
        assert src.count(a) == 1, a
        src = src.replace(a, b)
    p = tmp_path / "paper_v2.tex"
    p.write_text(src)
    return p


def test_revision_and_baseline_gate(tmp_path):
    base = tmp_path / "base.json"
    r = run(*CHEAP, "--quiet", "--json", str(base))
    assert r.returncode == 1 and base.exists(), r.stdout + r.stderr
    r0 = run(*CHEAP, "--quiet", "--baseline", str(base))
    assert r0.returncode == 0 and "no claim got worse" in r0.stdout, r0.stdout + r0.stderr
    new = tmp_path / "new.json"
    r = run(*CHEAP, "--quiet", "--paper", str(revised_copy(tmp_path)), "--baseline", str(base), "--json", str(new))
    assert r.returncode == 1, r.stdout + r.stderr
    v = {c["id"]: c for c in json.loads(new.read_text())["claims"]}
    assert v["rem:A3-generic.hessian.D4"]["verdict"] == "confirmed" and v["rem:A3-generic.hessian.D4"]["printed"] == "25.91"
    assert v["sec6.setup.kstar.D2"]["verdict"] == "discrepancy" and v["sec6.setup.kstar.D2"]["printed"] == "-0.950"
    assert {cid for cid, c in v.items() if c["verdict"] == "stale"} == {f"sec6.setup.hessian.D{i}" for i in range(1, 5)}
    assert "closest passage" in v["sec6.setup.hessian.D1"]["detail"]
    rows = [l.split() for l in r.stdout.splitlines() if l.startswith("  ") and "->" in l and not l.lstrip().startswith("change")]
    got = {(row[1] if row[0] == "newly" else row[0], row[2] if row[0] == "newly" else row[1]) for row in rows}
    assert got == {("confirmed", "rem:A3-generic.hessian.D4"), ("discrepant", "sec6.setup.kstar.D2")} | {("stale", f"sec6.setup.hessian.D{i}") for i in range(1, 5)}, r.stdout


@pytest.mark.parametrize("content, msg", [(None, "no such file"), ("not json", "not JSON"), ('{"claims": [{"id": 3}]}', "not a verify --json report"),
                                          ("[1, 2]", "not a verify --json report"), ('{"schema_version": 9, "claims": []}', "schema_version")])
def test_bad_baseline_is_one_line_exit_2(tmp_path, content, msg):
    p = tmp_path / "old.json"
    if content is not None:
        p.write_text(content)
    with pytest.raises(ValueError, match=msg):
        load_baseline(p)
    r = run("--claim", "sec6.setup.kstar.D1", "--quiet", "--baseline", str(p))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and msg in r.stderr and "Traceback" not in r.stderr


def test_compare_ranks():
    old = {"claims": [{"id": "a", "verdict": "inconclusive"}, {"id": "b", "verdict": "discrepancy"}, {"id": "gone", "verdict": "confirmed"}]}
    new = {"claims": [{"id": "a", "verdict": "discrepancy"}, {"id": "b", "verdict": "inconclusive"}, {"id": "c", "verdict": "error"}]}
    cmp = compare(new, old, registry=["a", "b", "c"])
    assert {(c.id, c.change, c.worse) for c in cmp.changes} == {("a", "newly discrepant", True), ("b", "newly inconclusive", False),
                                                                 ("c", "added", False), ("gone", "removed", True)}
    assert cmp.exit_code() == 1 and compare(old, old).exit_code() == 0


def test_bad_paper_is_one_line_exit_2(tmp_path):
    (tmp_path / "b.bin").write_bytes(bytes(range(256)))
    for path in (tmp_path / "none.tex", tmp_path / "b.bin", tmp_path):
        r = run("--claim", "sec6.setup.kstar.D1", "--quiet", "--paper", str(path))
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--paper" in r.stderr and "Traceback" not in r.stderr, r.stderr
