"""The claim registry: complete against the paper, well-formed, and able to fail (every kind)."""

from __future__ import annotations

import dataclasses
import functools
import re
from pathlib import Path

import pytest

from verify.audit import run_audit, run_claim
from verify.judges import JUDGES, judge
from verify.model import KINDS, AuditContext, Claim, Recomputed
from verify.selection import all_claims, select_claims
from verify.tolerances import TOLERANCES, printed_half_unit
from verify.reports import load_schema, to_json_dict, validate

PAPER = Path(__file__).resolve().parent.parent / "verify" / "data" / "paper.tex"  # the shipped source
NUMBERED = ("prop", "thm", "lem", "cor", "rem", "def", "alg", "tab", "fig", "asm")

#: Every number printed in section 6, rem:A3-generic, the figure captions, SM5 and SM6 (as printed).
PRINTED_NUMBERS = (
    "-0.835", "-0.928", "-0.930", "-0.969", "11.18", "16.97", "16.98", "12.96", "6.96", "31.30", "0.422", "4.96",
    "-1.030", "-1.037", "-1.048", "2.41", "0.25", "0.15", "0.36", "1.1e5", "1.8e6", "-0.90", "-0.94", "-1.11", "-0.84",
    "-0.92", "5e-5", "-1.013", "-0.72", "0.23", "0.39", "-0.79", "4.3e2", "2.6e-2", "1.0e-16", "2.6e-14", "1e1",
    "4", "0", "25.9", "1.5", "7.4", "-0.88", "-0.83",
)


@pytest.fixture(scope="module")
def claims() -> list[Claim]:
    return all_claims()


def test_registry_is_large_and_ids_unique(claims):
    ids = [c.id for c in claims]
    assert len(ids) == len(set(ids))
    assert len(claims) > 150, len(claims)
    for c in claims:
        assert re.fullmatch(r"[A-Za-z0-9:_.\-]+", c.id), c.id
        assert c.kind in KINDS and c.statement and c.ref and c.section


def test_ids_are_stable(claims):
    ids = {c.id for c in claims}
    for must in ("sec6.setup.kstar.D2", "sec6.setup.hessian.D3", "rem:A3-generic.hessian.D1", "sm6.kink.g_left", "tab:complexity.row3",
                 "sec6.setup.assumptions.D2.A2.positive", "fig:variance.naive_slope.D4", "sm5.newton.parity_residual"):
        assert must in ids, must


def test_every_numbered_result_has_a_claim(claims):
    labels = set(re.findall(r"\\label(?:\[[^\]]*\])?\{((?:%s):[^}]+)\}" % "|".join(NUMBERED), PAPER.read_text()))
    assert len(labels) > 30
    text = " ".join(f"{c.id} {c.ref}" for c in claims)
    missing = sorted(l for l in labels if l not in text)
    assert not missing, f"labels without a claim: {missing}"


def test_every_printed_number_has_a_claim(claims):
    paper = PAPER.read_text()
    for p in PRINTED_NUMBERS:
        mant = p.split("e")[0].lstrip("-")
        assert mant in paper, p  # the list is grounded in the paper text
        v = float(p)
        hit = [c for c in claims if c.printed == p or (isinstance(c.paper_value, float) and c.paper_value == v)]
        assert hit, f"no claim for printed number {p}"


def test_assumption_claims_per_density_and_assumption(claims):
    ids = {c.id for c in claims}
    for d in ("D1", "D2", "D3"):
        for a in ("A1", "A2.c2", "A2.positive", "A3"):
            assert f"sec6.setup.assumptions.{d}.{a}" in ids


def test_every_claim_has_a_tolerance_and_reason(claims):
    for c in claims:
        t = c.tolerance
        assert t.reason and t.criterion and c.tolerance_text()
    for rule, t in TOLERANCES.items():
        assert t.rule == rule and t.kind in KINDS and len(t.reason) > 20


def test_printed_half_unit():
    assert printed_half_unit("-0.928") == pytest.approx(5e-4)
    assert printed_half_unit("1.1e5") == pytest.approx(5e3)
    with pytest.raises(ValueError, match="printed"):
        printed_half_unit("abc")


def test_claim_validation():
    f = lambda ctx: Recomputed()
    with pytest.raises(ValueError, match="kind"):
        Claim(id="x", ref="r", statement="s", kind="bogus", recompute=f)
    with pytest.raises(ValueError, match="printed"):
        Claim(id="x", ref="r", statement="s", kind="value", paper_value=1.0, recompute=f)
    with pytest.raises(ValueError, match="rule"):
        Claim(id="x", ref="r", statement="s", kind="identity", rule="value", recompute=f)


# ------------------------------------------------------------------ every kind can fail
def _claim(kind, pv, rule="", printed=None, relation=None):
    return Claim(id=f"t.{kind}.{rule}", ref="test", statement="test", kind=kind, section="sec6", paper_value=pv, printed=printed,
                 relation=relation, rule=rule, recompute=lambda ctx: Recomputed())


CASES = [
    # (claim, recomputed, paper value perturbed beyond its tolerance)
    (_claim("value", -0.928, printed="-0.928"), Recomputed(-0.92769, {"a": -0.92769, "b": -0.927691}), -0.930),
    (_claim("value", 5e-5, rule="value.approx", printed="5e-5"), Recomputed(4.96e-5, {"a": 4.96e-5, "b": 4.961e-5}), 5e-3),
    (_claim("value", 2.41, rule="value.monte_carlo", printed="2.41"), Recomputed(2.40, interval=(2.35, 2.47)), 2.6),
    (_claim("identity", 3.141592653589793), Recomputed(3.141592653589793, {"a": 3.141592653589793}, passed=True), 3.1416),
    (_claim("inequality", 0.002, relation="<="), Recomputed(0.0015), 0.001),
    (_claim("rate", 1.25), Recomputed(1.25, {"sympy": "5/4", "fractions": "5/4"}, passed=True), 1.2),
    (_claim("rate", -1.03), Recomputed(-1.031, interval=(-1.05, -1.01)), -0.98),
    (_claim("assumption", "holds"), Recomputed(True), "fails"),
    (_claim("algorithm", 1.0), Recomputed(1.0, passed=True), 2.0),
]


@pytest.mark.parametrize("claim,rec,perturbed", CASES, ids=[f"{c.kind}-{c.rule}-{i}" for i, (c, _, _) in enumerate(CASES)])
def test_each_kind_confirms_and_then_fails_when_perturbed(claim, rec, perturbed):
    assert judge(claim, rec).verdict == "confirmed"
    bad = dataclasses.replace(claim, paper_value=perturbed, printed=None if claim.rule != "value" else "-0.930")
    o = judge(bad, rec)
    assert o.verdict == "discrepancy", o.detail


def test_failed_check_is_discrepancy_and_disagreeing_methods_are_error():
    c = _claim("identity", None)
    assert judge(c, Recomputed(False, passed=False)).verdict == "discrepancy"
    v = _claim("value", -0.928, printed="-0.928")
    assert judge(v, Recomputed(-0.928, {"a": -0.928, "b": -0.9272})).verdict == "error"
    assert judge(v, Recomputed(-0.928, {"a": -0.928})).verdict == "error"  # one method is not enough
    assert judge(v, Recomputed(-0.928, {"a": -0.928, "b": -0.928}, inconclusive_reason="unspecified")).verdict == "inconclusive"
    ineq = _claim("inequality", 0.001, relation="<=")
    assert judge(ineq, Recomputed(0.001, interval=(0.0005, 0.002))).verdict == "inconclusive"


def test_real_claims_fail_when_perturbed():
    ctx = AuditContext(parallel=False)
    for cid, bad in (("sec6.setup.kstar.D1", -0.845), ("sm3.frullani", None), ("tab:complexity.row3", 1.2), ("sec6.setup.assumptions.D1.A1", "fails")):
        (c,) = select_claims([cid])
        assert run_claim(c, ctx).verdict == "confirmed", cid
        if cid == "sm3.frullani":
            bad_c = dataclasses.replace(c, paper_value=3.0)
        elif cid == "sec6.setup.kstar.D1":
            bad_c = dataclasses.replace(c, paper_value=bad, printed="-0.845")
        else:
            bad_c = dataclasses.replace(c, paper_value=bad)
        assert run_claim(bad_c, ctx).verdict == "discrepancy", cid


def test_exception_becomes_error():
    def boom(ctx):
        raise RuntimeError("no")

    c = Claim(id="t.boom", ref="r", statement="s", kind="identity", recompute=boom)
    o = run_claim(c, AuditContext(parallel=False))
    assert o.verdict == "error" and "RuntimeError" in o.detail


def test_misspelled_check_name_is_an_error_naming_it(monkeypatch):
    """A claim whose wrap_checks names no existing check: verdict error, the message names it, no traceback."""
    from types import SimpleNamespace

    from verify.claims import _sources as src

    fake = SimpleNamespace(name="identity.frullani", ref="SM3", passed=True, error=0.0, method="sympy")
    monkeypatch.setattr(src, "suite_results", lambda ctx, module: [fake])
    c = Claim(id="t.typo", ref="r", statement="s", kind="identity", recompute=src.wrap_checks("identities", names=("identity.frulani",)))
    o = run_claim(c, AuditContext(parallel=False))
    assert o.verdict == "error" and "identity.frulani" in o.detail and o.traceback == "", o.detail
    ok = dataclasses.replace(c, recompute=src.wrap_checks("identities", names=("identity.frullani",)))
    assert run_claim(ok, AuditContext(parallel=False)).verdict == "confirmed"


def _experiment_function(c: Claim):
    """The verify.experiments function a claim's recompute calls directly (None for other claims)."""
    fn = c.recompute.func if isinstance(c.recompute, functools.partial) else c.recompute
    return fn if getattr(fn, "__module__", "").startswith("verify.experiments.") else None


def test_experiment_claims_call_the_experiments_directly(claims):
    measured = [c for c in claims if _experiment_function(c) is not None]
    assert len(measured) >= 38  # every Monte-Carlo / SM5 / SM6 experiment number of section 6 and the supplement
    for c in measured:
        kw = c.recompute.keywords if isinstance(c.recompute, functools.partial) else {}
        if "paper_value" in kw:  # the experiment is told the paper's number, not left to look it up
            assert kw["paper_value"] == c.paper_value, c.id


def test_figures_are_an_explicit_table():
    from verify.figures import FIGURES

    names = [n for n, _ in FIGURES]
    assert len(names) == len(set(names)) and {"experiments", "beyond.zeroth_order", "regularizations"} <= set(names)
    assert all(callable(fn) for _, fn in FIGURES)


def test_every_rule_has_one_judge():
    assert set(JUDGES) == set(TOLERANCES)


def test_json_report_validates_against_schema():
    cl = select_claims(["sm3.*", "tab:complexity.row1", "sec6.setup.assumptions.D2.*"])
    res = run_audit(cl, AuditContext(parallel=False))
    d = to_json_dict(res)
    schema = load_schema()
    assert validate(d, schema) == []
    assert set(d["versions"]) >= {"numpy", "scipy", "mpmath", "sympy", "flint", "matplotlib", "python"}
    d["claims"][0]["verdict"] = "maybe"
    assert validate(d, schema)
    del d["seed"]
    assert any("seed" in e for e in validate(d, schema))
