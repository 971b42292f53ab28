"""Tests of the exponents suite: every rate exponent / budget holds, or is a recorded finding."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from proofs_checks.budgets.rates import (
    check_figure_slope, check_kde_rate_special_cases, check_parametric_n1_constant, check_sm2_preliminary_cost,
    check_step3_complement_threshold, check_step6_exponent_sum, check_step6_optimal_R,
)
from proofs_checks.exponent_algebra import c_R, eta, log_slope, mu0, s
from proofs_checks.naive_variance.exact import check_sm4_quadratic_order
from proofs_checks.suites import SUITES
from suite_helpers import assert_holds_or_finding, assert_registry_consistent

ALL_CHECKS = SUITES["exponents"]

# name -> phrase the finding's detail must contain
FINDINGS: dict[str, str] = {
    # Algorithm 2's n1 lacks the log factor the Step-5 bias floor needs
    "exponent.alg2_n1_log_factor": "log(1/eta)",
    # Step 3: "c >= 6s/(2s+1)" must be strict (equality gives Theta(eta))
    "exponent.step3_complement_threshold": "must be strict",
    # cor:parametric-special-case: n1 >= 2R^2/(mu0 eta), not R^2/(mu0 eta)
    "exponent.parametric_n1_constant": "twice the printed",
    # Delta_init <= L0 delta^2/2 is not implied (K_eps* != K*)
    "exponent.delta_init_bound": "(L0/2)(delta + C_K eps)^2",
    # eps = eta/(4 Cb) leaves no slack for the O(eps^2) term
    "exponent.regularization_budget_slack": "needs slack",
    # SM2: T0 N0 = O(d0^-8 log), not O(d0^-4 log)
    "exponent.sm2_preliminary_cost": "O(d0^-8 log",
    # App. B.1: O(eps) * eps * O(1/eps) is O(eps), the prefactor should be O(eps^2)
    "exponent.appB1_quadratic_order": "O(eps^2)",
    # SM4 / B.2 (iii): quadratic remainder is O(1), not O(eps)
    "exponent.sm4_quadratic_order": "O(1), not O(eps)",
}


@pytest.mark.parametrize("check", ALL_CHECKS, ids=[f.__name__ for f in ALL_CHECKS])
def test_exponent(check, shared_results) -> None:
    assert_holds_or_finding(shared_results.check(check), "exponent", FINDINGS)  # the audit's call: once per session


def test_registry_is_consistent() -> None:
    assert_registry_consistent(ALL_CHECKS, "exponent", FINDINGS)


# --- wrong values fail, corrected statements pass ----------------------------------------
def test_wrong_exponent_sum_fails() -> None:
    assert not check_step6_exponent_sum(claimed=(2 * s + 1) / (s - 1)).passed


def test_wrong_optimal_R_fails() -> None:
    assert not check_step6_optimal_R(claimed=1 / s).passed


def _registry_value(claim_id: str) -> sp.Expr:
    """The paper's numeral, as the claim registry records it (paper numbers live only there)."""
    from verify.selection import select_claims

    (c,) = select_claims([claim_id])
    return sp.nsimplify(c.paper_value, rational=False, tolerance=1e-12)


def _printed_kde_rates() -> dict[str, sp.Expr]:
    return {
        "kde_rate_s2": _registry_value("lem:uniform-kde-rates.s2.nu"),
        "kde_deriv_rate_s2": _registry_value("lem:uniform-kde-rates.s2.nu_prime"),
        "kde_rate_s4": _registry_value("lem:uniform-kde-rates.s4.nu"),
        "kde_deriv_rate_s4": _registry_value("lem:uniform-kde-rates.s4.nu_prime"),
    }


def test_printed_kde_rates_match_and_a_wrong_one_fails() -> None:
    printed = _printed_kde_rates()
    assert check_kde_rate_special_cases(printed=printed).passed
    wrong = dict(printed, kde_rate_s2=sp.Rational(3, 5))
    assert not check_kde_rate_special_cases(printed=wrong).passed


def test_printed_figure_slope_matches_and_a_wrong_one_fails() -> None:
    assert check_figure_slope(printed=_registry_value("fig:plugin.theory_slope")).passed
    assert not check_figure_slope(printed=sp.Rational(-3, 4)).passed


def test_corrected_statements_pass() -> None:
    assert check_step3_complement_threshold(printed_relation=">").passed
    R = sp.Symbol("R", positive=True)
    assert check_parametric_n1_constant(claimed=2 * R**2 / (mu0 * eta)).passed
    assert check_sm2_preliminary_cost(claimed_d0_exponent=sp.Integer(-8)).passed
    assert check_sm4_quadratic_order(claimed=sp.Integer(0)).passed


def test_log_slope_reads_exponents() -> None:
    assert log_slope(3 * eta ** sp.Rational(-5, 4)) == sp.Rational(-5, 4)
    assert log_slope(c_R * eta ** (1 / (2 * s))) == sp.simplify(1 / (2 * s))


# --- independent arithmetic (fractions) of the Step-6 chain, concrete s -------------------
@given(sv=st.integers(2, 200))
def test_step6_chain_with_fractions(sv: int) -> None:
    a = Fraction(2 * sv + 1, sv - 1)
    assert a + 1 == Fraction(3 * sv, sv - 1)
    assert a / 2 - 1 == Fraction(3, 2 * (sv - 1))
    x = Fraction(3, 2 * (sv - 1)) / Fraction(3 * sv, sv - 1)  # R = eta^x
    assert x == Fraction(1, 2 * sv)
    n1_exp = a * (x - Fraction(1, 2))
    N_exp = -x - 1
    assert n1_exp == N_exp == -Fraction(2 * sv + 1, 2 * sv)
    # Step 3 threshold: eps^-2 n1^-c = eta^(c(2s+1)/(2s) - 2) is o(eta) iff c > 6s/(2s+1)
    c_star = Fraction(6 * sv, 2 * sv + 1)
    assert c_star * Fraction(2 * sv + 1, 2 * sv) - 2 == 1
