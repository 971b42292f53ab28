"""Tests of the proof_steps suite: every displayed proof step, on D1-D3.

A step that does not hold is a finding about the paper: those are pinned as ``assert not r.passed`` with the
finding named (FINDINGS below); everything else must pass.  Two checks are shown to fail with a wrong constant.
"""

from __future__ import annotations

import math

import pytest

from proofs_checks.basin import setup
from proofs_checks.pl_constant import _C_B, _C_lin, check_pl_boundary_bound, check_pl_linear_term
from proofs_checks.pointwise_delta import check_delta_conclusion, check_kde_event, delta_constant
from proofs_checks.result import CheckResult
from proofs_checks.suites import SUITES, run_suite
from suite_helpers import assert_registry_consistent

ALL_CHECKS = SUITES["proof_steps"]

DENSITIES = ("D1", "D2", "D3")

#: (check name, density) -> the finding (a step of the paper that fails there)
FINDINGS: dict[tuple[str, str], str] = {
    # thm:uniform-epsilon-pl-inequality: the proof's last chain uses mu0^2/2 (K-K_eps*)^2 >= mu0 (J_eps - J_eps*), i.e.
    # J_eps - J_eps* <= mu0/2 (K-K_eps*)^2 -- the reverse of the Taylor step it just proved (the conclusion still holds:
    # strong convexity implies PL with mu0 by another argument).
    **{("check_plineq_chain", d): "reversed Taylor inequality in the PL chain" for d in DENSITIES},
    # prop:uniform-variance-bound: "for b in A_K(R), |s| in [R, delta_K]" is false -- A_K(R) reaches the far endpoint.
    **{("check_pvar_unpaired_domain", d): "A_K(R) extends beyond |s| = delta_K" for d in DENSITIES},
    # ... and with it the middle expression 2 b_max^2 ||rho|| / K_min^2 (1/R - 1/delta_K) undercuts I_A on D1 (the final
    # bound 2 b_max^2 ||rho|| / (K_min^2 R) still holds).
    ("check_pvar_unpaired_bound", "D1"): "I_A exceeds 2 b_max^2 ||rho||/K_min^2 (1/R - 1/delta_K)",
    # thm:total-sample-complexity-pl-basin Step 5: with the section-6 constants (c_R, c_1, c_h) = (0.6, 0.5, 1) and the
    # paper's C_beta, the bias floor (C_beta nu' R)^2/(2 mu0) <= eta/4 fails by factors 1e3 - 1e6.
    **{("check_budget_floors", d): "bias floor violated with section-6 constants" for d in DENSITIES},
    # prop:unbiased-variance-psi-tilde(e): D2 (rho = 0 at b_min, b_max; outside asm:regularity) has rho_min(K) = 0 at
    # b_sing = 1 (K = -1 in N_delta): M_S = inf, sigma_star^2(N_delta) = inf with the paper's constant.
    ("check_sigma_star_sup", "D2"): "sigma_star^2(N_delta) = inf for D2 (rho_min(-1) = 0)",
}

#: checks doing several KDE quadratures per gain (each still < 0.5 s per density); run on D2 only unless slow
KDE_HEAVY = {"check_unbiased_split", "check_unbiased_reflection", "check_pas_mse"}


def _run(check, density: str) -> CheckResult:
    r = check(density)
    assert isinstance(r, CheckResult)
    return r


def _params():
    out = []
    for chk in ALL_CHECKS:
        for d in DENSITIES:
            marks = [pytest.mark.slow] if (chk.__name__ in KDE_HEAVY and d != "D2") else []
            out.append(pytest.param(chk, d, id=f"{chk.__name__}[{d}]", marks=marks))
    return out


@pytest.mark.parametrize("check,density", _params())
def test_step(check, density, shared_results):
    r = _run(shared_results.wrapped(check), density)  # the audit's call (and test_run_suite_shape's): once per session
    assert any(r.ref.startswith(label + " ") or r.ref.startswith(label + ":") for label in {
        "prop:unbiased-variance-psi-tilde", "lem:uniform-PL-constant", "thm:uniform-epsilon-pl-inequality",
        "lem:persistence-regularized-minimizer", "lem:pointwise-bound-delta", "prop:uniform-bias-bound",
        "prop:uniform-variance-bound", "prop:plug-and-solve-rate", "thm:total-sample-complexity-pl-basin",
    }), r.ref
    finding = FINDINGS.get((check.__name__, density))
    if finding is not None:
        assert not r.passed, f"{finding}: expected to fail, got {r}"
    else:
        assert r.passed, f"{r.name}: error {r.error} > tolerance {r.tolerance}; {r.detail}"


def test_all_checks_listed_in_all():
    assert_registry_consistent(ALL_CHECKS)


def test_halved_boundary_constant_fails():
    """Halving C_B (Appendix A, Step 1) makes the boundary-term bound fail on D1 (rho(b_min) = rho(b_max) = 1)."""
    st = setup("D1")
    assert check_pl_boundary_bound("D1").passed
    assert not check_pl_boundary_bound("D1", C_B=_C_B(st) / 2).passed


@pytest.mark.parametrize("density", DENSITIES)
def test_halved_linear_bound_fails(density):
    """Halving 2 sup|g'| R/(|K*|-delta)^2 makes the linear-term bound fail (Appendix A, Step 1)."""
    st = setup(density)
    assert not check_pl_linear_term(density, bound=_C_lin(st) / 2).passed


def test_shrunk_c_delta_fails():
    """A C_Delta 100 times too small breaks lem:pointwise-bound-delta's conclusion on D2."""
    st = setup("D2")
    assert not check_delta_conclusion("D2", C_Delta=delta_constant(st) / 100).passed


def test_d2_literal_rho_min_is_zero():
    """The paper's rho_min(K) (over |s| <= delta_K) vanishes on D2's basin; the constants built on it are infinite."""
    st = setup("D2")
    assert st.rho_min_literal == 0.0
    assert math.isinf(delta_constant(st, st.rho_min_literal))
    r = check_kde_event("D2")
    assert "event nu <= 0 is empty" in r.detail


def test_run_suite_shape(shared_results, monkeypatch):
    from proofs_checks import suites
    from proofs_checks.suites import densities_for

    # the suite's checks share their results with test_step (names and signatures kept: functools.wraps)
    monkeypatch.setitem(suites.SUITES, "proof_steps", tuple(shared_results.wrapped(c) for c in ALL_CHECKS))
    res = [r for entry in run_suite("proof_steps") for r in entry]  # the quick audit: D1-D3, the slow checks D2 only
    want = {f"proof_steps.{c.__name__[len('check_'):]}[{d}]" for c in ALL_CHECKS for d in densities_for(c, "quick")}
    assert len(res) == len(want)
    assert {r.name for r in res} == want
