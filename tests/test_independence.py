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
    # the coverage pass (issue 13): checks of numerics' own behaviour or of a measured property, whose
    # second method is plain numpy/scipy in the claim module (not a labelled mpmath/sympy/Arb method yet)
    "tab:complexity.newton_zero_samples": "Newton's sample count and iterate against Brent's K*: both numerics (a property of the implementation)",
    "sec2.3.no_lebesgue_lipschitz": "the predicted 2 rho(b_s) b_s^2/K^2 (closed form in the claim) against numerics' integrals at three h",
    "rem:A3-generic.open": "difference quotients of numerics.hessian along explicit perturbations of D2",
    "thm:variance-scaling-naive-estimator.R_log_divergence": "numerics' remainder against the predicted log slope (closed form in the claim)",
    "sec4.3.reflection_in_I": "exact corner arithmetic in the claim and a numpy grid",
    "alg:density-*-pg.impl.*": "properties of numerics' runs (projection, split, bandwidth, kernel order) against the paper's rule in plain numpy",
    "sec5.3.bandwidth.sd_rate": "a Monte-Carlo slope of numpy's sample standard deviation",
    "prop:plug-and-solve-rate.uniqueness.D2": "monotonicity of numerics' plug-in F on a grid",
    "sec7.L3.mu1_scaling": "min of numerics' Hessian of J_1 on a grid (the mpmath cross-check of the same minimum is on sm2.prelim.convex_away_from_edges)",
    "sm2.prelim.enters_N_delta.D*": "runs of numerics' preliminary phase (a random run has no mpmath counterpart)",
    "sm5.sweep.*_band": "error bands of the schemes of SM5 against numerics' parity-shell reference",
    "sm5.sweep.cutoff_grows_near_endpoint": "the cutoff scheme's errors along the sweep against the predicted 2h|f'|/|K| (closed form)",
    "sm6.basin.condition_monotone": "L0/mu0 from numerics' Hessian at four deltas (certified by Arb on sm6.basin.ratio.*)",
    "sec5.1.*.slope.D*": "Monte-Carlo sample-complexity slopes of the runs of numerics' algorithms (no exact reference for a random run's N(eta))",
    "sec5.1.*.guarantee.D*": "Monte-Carlo mean gaps of numerics' algorithms (a random run has no mpmath counterpart)",
    "fig:sgd-rate.*": "fitted slopes of Monte-Carlo trajectories (the exact gap is numerics.cost; an mpmath gap per iterate is too slow)",
    "fig:plugin.*": "fitted slopes and ratios of Monte-Carlo trajectories of numerics' plug-in algorithms",
    "fig:variance.*": "Monte Carlo and numerics.estimator_moments quadrature (the exact-integral reference is the other helper's issue-11 point 4)",
    "sm6.d4.*": "Monte-Carlo slope and variance on D4 (numerics runs)",
    "sm6.tail.*": "Monte-Carlo trajectories (tail averaging vs raw iterate)",
    "sm5.newton.*": "Newton residuals of numerics' own quadratures (the claim is about what those schemes compute)",
    "sm6.kink.kink_unaware": "the kink-unaware integrator is the object under test (a numerics/scipy scheme)",
    "sec5.6.why_regularization.risk_sensitive_estimation": "Monte-Carlo variance of the ratio estimator",
    "sec5.6.why_regularization.cauchy_parity": "estimator_moments quadrature of Var[psi], Var[psi~] (numerics)",
    "tab:complexity.row2": "Newton errors of numerics' PV gradient and Hessian",
    "prop:properties-J-epsilon.c.remainder_order": "slopes of numerics.cost differences",
    "appA.boundary_bound": "numerics.hessian_parts on a grid",
    "lem:uniform-PL-constant.b.joint_continuity": "proofs_checks proof_steps checks whose references are numerics grids",
    "*.checks": "proofs_checks checks citing a lemma whose references are numerics grids (proof_steps)",
    "checks.proof_steps.*": "proof_steps checks evaluate the proof's inequalities on numerics grids (numerics.hessian, numerics.cost)",
    "checks.asymptotics.*": "asymptotics checks compare numerics evaluations at several eps",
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
