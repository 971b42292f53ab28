"""Tests of the identities suite (sympy): every exact identity holds, or is a recorded finding.

A finding (the paper's identity does not hold as printed) is asserted as such:
``not r.passed`` plus a key phrase of the correction in ``r.detail``.  A few
deliberately wrong claims show that the machinery fails on a wrong value.
"""

from __future__ import annotations


import mpmath
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from proofs_checks import symbolic
from proofs_checks.naive_variance.exact import check_cauchy_square_tail, check_variance_linear_term_sign
from proofs_checks.regularized_objective import check_frullani_integral
from proofs_checks.symbolic import Kneg, T, exact_check, is_identically_zero, t, verified_antiderivative
from proofs_checks.suites import SUITES
from suite_helpers import assert_holds_or_finding, assert_registry_consistent

ALL_CHECKS = SUITES["identities"]

# name -> phrase the finding's detail must contain (the corrected expression / the reason)
FINDINGS: dict[str, str] = {
    # eq. (R-form): coefficient of log|s+/s-| is f1/K^2, not sgn(K) f1/K^2 (wrong sign for K < 0)
    "identity.variance_linear_term_sign": "R(K) = (f_1(K)/K^2) log|s_+/s_-| + O(1)",
    # App. B.2 (iii) / SM4: the quadratic remainder of E[psi^2] is O(1), not O(eps)
    "identity.variance_quadratic_term_order": "O(1), not O(eps)",
    # Thm 4.1 remark: R(K) diverges like 1/dist(b_sing, endpoint), not logarithmically
    "identity.variance_remainder_endpoint_behaviour": "not logarithmically",
    # lem:persistence (b.1): bound should be ||f''|| R^2 / (2|K*|)
    "identity.persistence_quadratic_bound": "||f''|| R^2/(2|K*|)",
    # thm:uniform-epsilon-pl-inequality: last step of the proof is invalid (conclusion true)
    "identity.pl_proof_step": "strong convexity",
    # prop:plug-and-solve-rate: Var[F] = Theta(1/(n1 h)), not O(1/n1)
    "identity.plug_and_solve_functional_variance": "Theta(1/(n1 h))",
}

SLOW = {"check_hess_ibp_polynomial"}  # exact integration with 6 symbols, ~10 s

# mpmath cross-check tolerance: quadrature at 30 digits vs a closed form; 1e-12
# relative is far above quadrature error and far below any wrong closed form.
QUAD_RTOL = 1e-12


def _params():
    for fn in ALL_CHECKS:
        marks = [pytest.mark.slow] if fn.__name__ in SLOW else []
        yield pytest.param(fn, id=fn.__name__, marks=marks)


@pytest.mark.parametrize("check", list(_params()))
def test_identity(check, shared_results) -> None:
    assert_holds_or_finding(shared_results.check(check), "identity", FINDINGS)  # the audit's call: once per session


def test_registry_is_consistent() -> None:
    assert_registry_consistent(ALL_CHECKS, "identity", FINDINGS)


# --- the machinery fails on wrong values -------------------------------------------------
def test_wrong_frullani_value_fails() -> None:
    assert not check_frullani_integral(claimed=2 * sp.pi).passed


def test_wrong_tail_constant_fails() -> None:
    # one-sided 1/T claimed for the two-sided tail
    assert not check_cauchy_square_tail(claimed_two_sided=1 / T).passed


def test_corrected_R_form_coefficient_passes() -> None:
    # the corrected coefficient 1/K^2 (no sgn(K)) is accepted by the same check
    assert check_variance_linear_term_sign(claimed_factor=1 / Kneg**2).passed


def test_exact_check_rejects_wrong_identity() -> None:
    r = exact_check("x", "y", sp.sin(t) ** 2, 1 - sp.cos(t) ** 2 + t**3)
    assert not r.passed and "!= 0" in r.detail
    assert exact_check("x", "y", sp.sin(t) ** 2, 1 - sp.cos(t) ** 2).passed


def test_verified_antiderivative_rejects_wrong_antiderivative(monkeypatch) -> None:
    # simulate sympy returning an antiderivative without its log part (the sympy 1.14 failure mode)
    monkeypatch.setattr(symbolic, "_integrate_factor", lambda factor, x: sp.Integer(0))
    with pytest.raises(ArithmeticError, match="does not differentiate back"):
        verified_antiderivative(t / (1 + t**2), t)


def test_is_identically_zero_requires_a_proof() -> None:
    assert not is_identically_zero(sp.pi - sp.Rational(355, 113))  # numerically 3e-7, not zero


# --- independent numeric cross-checks (mpmath) of two closed forms ------------------------
@given(
    K=st.one_of(st.floats(-3.0, -0.2), st.floats(0.2, 3.0)),
    eps=st.floats(1e-3, 1.0),
    R=st.floats(0.05, 1.0),
)
def test_parity_closed_forms_match_quadrature(K: float, eps: float, R: float) -> None:
    with mpmath.workdps(30):
        Km, em, Rm = mpmath.mpf(K), mpmath.mpf(eps), mpmath.mpf(R)
        pts = [-Rm, -em, 0, em, Rm] if em < Rm else [-Rm, 0, Rm]
        lin = mpmath.quad(lambda x: Km * x**2 / (Km**2 * x**2 + em**2), pts)
        lin_cf = (2 * Rm - 2 * em / abs(Km) * mpmath.atan(abs(Km) * Rm / em)) / Km
        sq = mpmath.quad(lambda x: x**2 / (Km**2 * x**2 + em**2), pts)
        sq_cf = 2 * Rm / Km**2 - 2 * em / abs(Km) ** 3 * mpmath.atan(abs(Km) * Rm / em)
        assert abs(lin - lin_cf) <= QUAD_RTOL * abs(lin_cf)
        assert abs(sq - sq_cf) <= QUAD_RTOL * abs(sq_cf)


@given(c=st.floats(0.01, 0.9))
def test_sm1_closed_forms_match_quadrature(c: float) -> None:
    d = 1.0
    with mpmath.workdps(30):
        cm, dm = mpmath.mpf(c), mpmath.mpf(d)
        i0 = mpmath.quad(lambda y: mpmath.log(abs(1 - cm / y)), [-dm, 0, cm, dm])
        i1 = mpmath.quad(lambda y: y * mpmath.log(abs(1 - cm / y)), [-dm, 0, cm, dm])
        i0_cf = (dm - cm) * mpmath.log(dm - cm) + (dm + cm) * mpmath.log(dm + cm) - 2 * dm * mpmath.log(dm)
        i1_cf = (dm**2 - cm**2) / 2 * mpmath.log((dm - cm) / (dm + cm)) - cm * dm
        assert abs(i0 - i0_cf) <= QUAD_RTOL * max(1.0, abs(i0_cf))
        assert abs(i1 - i1_cf) <= QUAD_RTOL * max(1.0, abs(i1_cf))
