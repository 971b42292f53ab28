"""Severity, correction and cause of every discrepancy (verify.findings, verify.causes, verify.errata)."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from fnmatch import fnmatchcase

import pytest

from verify import reports
from verify.audit import AuditResult, run_audit
from verify.causes import CAUSES, SEVERITIES, UNCLASSIFIED, Cause
from verify.errata import errata_markdown, group_causes
from verify.findings import cause_of, classify
from verify.model import AuditContext, Claim, Outcome, Recomputed
from verify.selection import all_claims, select_claims

IDS = [c.id for c in all_claims()]


def test_every_cause_pattern_matches_a_registered_claim():
    for c in CAUSES:
        for p in c.claims:
            assert any(fnmatchcase(i, p) for i in IDS), (c.id, p)


def test_no_claim_is_explained_by_two_causes():
    for i in IDS:
        hits = [c.id for c in CAUSES if c.explains(i)]
        assert len(hits) <= 1, (i, hits)


def test_cause_ids_unique_and_texts_format():
    assert len({c.id for c in CAUSES}) == len(CAUSES)
    for c in CAUSES:
        assert c.severity in SEVERITIES and c.title and c.correction and c.where
        for i in IDS:
            if c.explains(i):
                c.correction_for(i).format(value="1", interval="[0, 2]")  # no stray placeholder


def test_cause_rejects_bad_severity_and_stray_override():
    with pytest.raises(ValueError, match="severity"):
        Cause("x", "grave", "t", "w", "c", ("a.*",))
    with pytest.raises(ValueError, match="override"):
        Cause("x", "typo", "t", "w", "c", ("a.*",), severity_of={"b": "proof"})


def _claim(cid: str, **kw) -> Claim:
    return Claim(id=cid, ref="r", statement="s", kind="value", paper_value=12.96, printed="12.96",
                 recompute=lambda ctx: Recomputed(25.9), **kw)


def test_classify_attaches_the_cause_and_formats_the_value():
    o = Outcome(_claim("sm6.kink.g_left"), "discrepancy", "d", Recomputed(8.0, {"a": 8.0}))
    c = classify(o)
    assert (c.cause, c.severity) == ("d4-kink", "value")
    assert "= 8 " in c.correction and "{" not in c.correction
    # an override: the factor-two claim is an interpretation
    o2 = classify(Outcome(_claim("sm6.kink.factor_two"), "discrepancy", "d", Recomputed(1.05)))
    assert o2.severity == "interpretation" and "1.05" in o2.correction


def test_classify_leaves_other_verdicts_alone_and_falls_back():
    o = Outcome(_claim("sm6.kink.g_left"), "confirmed", "d", Recomputed(4.0))
    assert classify(o) is o
    u = classify(Outcome(_claim("demo.unknown"), "discrepancy", "d", Recomputed(3.0)))
    assert u.cause == UNCLASSIFIED and u.severity == "value" and "3" in u.correction
    nc = Claim(id="checks.demo.x", ref="r", statement="s", kind="identity", recompute=lambda ctx: Recomputed(passed=False))
    assert classify(Outcome(nc, "discrepancy", "d", Recomputed(passed=False))).severity == "proof"


def test_grouping_orders_by_severity_and_lists_each_cause_once():
    outs = [classify(Outcome(_claim(i), "discrepancy", "d", Recomputed(1.0)))
            for i in ("checks.exponents.step3_complement_threshold", "sm6.kink.H4", "sm6.kink.factor_two", "sm6.kink.g_left")]
    g = group_causes(outs)
    assert [x.cause for x in g] == ["d4-kink", "step3-strict"]
    assert g[0].severity == "value" and g[0].claim_ids == ("sm6.kink.H4", "sm6.kink.factor_two", "sm6.kink.g_left")
    text = errata_markdown(AuditResult(tuple(outs), {"mode": "quick", "seed": 0}, 0.0))
    assert text.index("[value]") < text.index("[typo]")
    assert "sm6.kink.g_left" in text and "step3" in text


@pytest.fixture(scope="module")
def kink_audit():
    claims = select_claims(["sm6.kink.*", "sec6.setup.hessian.*", "sec6.setup.cbar_sup.D2", "sec6.setup.tau_basin.D2"])
    return run_audit(claims, AuditContext(parallel=False))


def test_real_discrepancies_have_severity_correction_and_cause(kink_audit):
    disc = [o for o in kink_audit.outcomes if o.verdict == "discrepancy"]
    assert {o.claim.id for o in disc} >= {"sec6.setup.hessian.D4", "sm6.kink.g_left", "sm6.kink.H4", "sec6.setup.cbar_sup.D2"}
    for o in disc:
        assert o.severity in SEVERITIES and o.cause not in (None, UNCLASSIFIED) and o.correction and "{" not in o.correction
    d = reports.to_json_dict(kink_audit)
    assert reports.validate(d, reports.load_schema()) == []
    assert sum(d["severity_counts"].values()) == len(disc)
    assert {c["id"] for c in d["causes"]} >= {"d4-kink", "tau-basin", "cb-definition"}
    for c in d["claims"]:
        assert (c["severity"] is None) == (c["verdict"] != "discrepancy")
    s = reports.summary_text(kink_audit)
    assert "CAUSES" in s and "DISCREPANCY" in s and s.count("d4-kink;") == 1 and "None" not in s


def test_markdown_opens_with_causes_and_collapses_confirmed(kink_audit, tmp_path):
    p = tmp_path / "r.md"
    reports.write_markdown(kink_audit, p)
    t = p.read_text()
    assert t.index("What the audit found") < t.index("## sec6")
    assert "<details><summary>" in t and "The Hadamard finite-part Hessian of D1" in t


def test_errata_from_the_cli(tmp_path):
    p = tmp_path / "errata.md"
    r = subprocess.run([sys.executable, "-m", "verify", "--claim", "sm6.kink.*", "--quiet", "--errata", str(p)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stderr
    t = p.read_text()
    assert t.startswith("# Errata") and "`d4-kink`" in t and "sm6.kink.g_left" in t


def test_classify_formats_the_interval_and_yes_no_values():
    from verify.findings import severity_of

    o = classify(Outcome(_claim("fig:plugin.naive_no_improvement"), "discrepancy", "d", Recomputed(-0.14, interval=(-0.2, -0.06))))
    assert "[-0.2, -0.06]" in o.correction and "-0.14" in o.correction and o.severity == "interpretation"
    nc = Claim(id="demo.flag", ref="r", statement="s", kind="assumption", paper_value="holds", recompute=lambda ctx: Recomputed(False))
    u = classify(Outcome(nc, "discrepancy", "d", Recomputed(False)))
    assert u.severity == "statement" and "recomputes no " in u.correction
    assert severity_of("sm6.kink.factor_two") == "interpretation" and severity_of("sm6.kink.H4") == "value"
    assert severity_of("no.such.claim") is None


def test_corrections_show_four_significant_digits():
    o = classify(Outcome(_claim("fig:plugin.naive_no_improvement"), "discrepancy", "d",
                         Recomputed(-0.1423456, interval=(-0.2012345, -0.0612345))))
    assert "slope -0.1423 over" in o.correction
    assert "[-0.2012, -0.06123]" in o.correction
