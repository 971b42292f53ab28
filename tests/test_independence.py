"""Independence (issue 11 point 8): every numeric claim has at least one method outside numerics.

The convention is :mod:`verify.independence`: a method label is independent when it names its source
(mpmath, mp_reference, proofs_checks, arb, sympy, exact rationals) as a word.  Three tests:

* the convention itself;
* the claims this issue fixed (quick-mode mu0 and L0, the basin ratios, the budget rules, the rates,
  the one-sided limits, ...), recomputed here (a few seconds);
* ``slow``: a whole quick audit (the report named by $VERIFY_QUICK_REPORT, e.g. the JSON of
  ``python -m verify --json PATH``, or one run here), where every numeric claim without an independent
  method must be listed in :data:`KNOWN_NUMERICS_ONLY` with the reason -- and every entry of that list
  must still be needed, so it can only shrink.
"""

from __future__ import annotations

import fnmatch
import json
import os

import pytest

from verify.selection import all_claims
from verify.independence import independent_methods, is_independent, is_numeric_result
from verify.model import AuditContext

#: numeric claims whose methods all come from numerics today, by glob, with the reason (the remaining work)
KNOWN_NUMERICS_ONLY: dict[str, str] = {
    # empty: the last entries (the KDE-integral proof steps and the plug-in PV equation) have second methods in
    # proofs_checks.mp_steps.kde_integral_steps and proofs_checks.mp_steps.plugin_pv
}


def test_the_convention() -> None:
    assert is_independent("proofs_checks.references.mp.k_star (mpmath, subtracted PV)")
    assert is_independent("vs mp_reference.grad (subtraction)") and is_independent("arb certified H > 0")
    assert is_independent("sympy: exponent of the paper's rules") and is_independent("exact rationals: the paper's rule")
    for label in ("numerics.hessian grid", "central difference of numerics.grad", "Monte Carlo", "float64 grid", "lhs", "quadrature (estimator_moments)",
                  "barbed", "sympyish", "mpmath_like"):
        assert not is_independent(label), label
    assert independent_methods({"numerics": 1.0, "mpmath: x": 1.0}) == ["mpmath: x"]
    assert is_numeric_result(0.5, {}) and not is_numeric_result(True, {"a": "True"})


#: claims this issue made independent, recomputed in the default test run
FIXED = (
    "sec6.setup.mu0.D2", "sec6.setup.L0.D2", "sm6.basin.ratio.delta0.05", "sm6.basin.ratio.delta0.20", "sm6.basin.mu0_positive",
    "alg:density-known-pg.[!i]*", "alg:density-unknown-pg.[!i]*", "tab:complexity.row1", "tab:complexity.row5", "lem:uniform-kde-rates.*",
    "prop:uniform-variance-bound.R_exponent", "prop:non-lebesgue-gradient.*", "thm:hessian-decomposition.D2", "sm3.*", "sm4.*",
    "sec6.setup.assumptions.D4.A2.c2", "sec6.setup.gap_quadratic", "thm:uniform-epsilon-pl-inequality.eps0", "lem:parity-weight-discrepancy.odd",
    "sec5.3.bandwidth.sd_rate", "sec7.L3.mu1_scaling", "sm6.basin.condition_monotone", "fig:variance.*",
    "tab:complexity.newton_zero_samples", "tab:complexity.row2", "sec2.3.no_lebesgue_lipschitz", "rem:A3-generic.open", "sec4.3.reflection_in_I",
    "thm:variance-scaling-naive-estimator.R_log_divergence", "alg:density-*-pg.impl.*", "appA.boundary_bound",
    "prop:properties-J-epsilon.c.remainder_order", "sm2.prelim.enters_N_delta.*", "prop:plug-and-solve-rate.uniqueness.D2",
)


def test_the_fixed_claims_have_an_independent_method() -> None:
    ctx = AuditContext(parallel=False)
    claims = [c for c in all_claims() if any(fnmatch.fnmatchcase(c.id, p) for p in FIXED)]
    assert len(claims) >= 30, len(claims)
    missing = []
    try:
        for c in claims:
            rec = c.recompute(ctx)
            if is_numeric_result(rec.value, rec.methods) and not independent_methods(rec.methods):
                missing.append((c.id, list(rec.methods)))
    finally:
        ctx.close()
    assert not missing, missing


def _report() -> list[dict]:
    path = os.environ.get("VERIFY_QUICK_REPORT")
    if path:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)["claims"]
    from verify.audit import run_audit
    from verify.reports import to_json_dict

    return to_json_dict(run_audit(all_claims(), AuditContext()))["claims"]


@pytest.mark.slow
def test_every_numeric_claim_of_a_quick_audit_has_an_independent_method(shared_results, monkeypatch) -> None:
    from proofs_checks import suites

    # the suites' checks share their results with the tests of each suite (test_asymptotics, test_identities, ...):
    # each call once per session (names and signatures kept: functools.wraps; the audit's workers are forked)
    for suite, fns in list(suites.SUITES.items()):
        monkeypatch.setitem(suites.SUITES, suite, tuple(shared_results.wrapped(f) for f in fns))
    # and the quick experiments with test_experiments' module fixtures (the same deterministic runs)
    import verify.experiments

    monkeypatch.setattr(verify.experiments, "_run_one", shared_results.experiment)
    dependent = []
    for c in _report():
        r = c.get("recomputed") or {}
        methods = r.get("methods") or {}
        if is_numeric_result(r.get("value"), methods) and not independent_methods(methods):
            dependent.append(c["id"])
    unlisted = [cid for cid in dependent if not any(fnmatch.fnmatchcase(cid, p) for p in KNOWN_NUMERICS_ONLY)]
    stale = [p for p in KNOWN_NUMERICS_ONLY if not any(fnmatch.fnmatchcase(cid, p) for cid in dependent)]
    assert not unlisted, f"numeric claims with every method from numerics: {unlisted}"
    assert not stale, f"entries of KNOWN_NUMERICS_ONLY no longer needed (remove them): {stale}"
