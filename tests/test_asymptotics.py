"""The asymptotic-constant checks (the asymptotics suite) for D1-D3 and a drawn channel.

Every check must pass, except where the paper is wrong; there the test asserts the
specific finding (with the numbers in the failure message of the check):
* SM4 step (ii) / eq. (R-form): the named remainder term is f1/K^2 log|s+/s-| with no
  sgn(K): for K* < 0 the measured term is minus the paper's.
* Theorem 4.1 ("|R(K)| -> inf logarithmically at an endpoint"): for rho(b_max) > 0
  (D1, D3) R grows like 1/d, d = b_max - b_sing (exponent ~ 1).
"""

from __future__ import annotations

import mpmath
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

import numerics
from proofs_checks.eps_limits import COEFF_RTOL, LIMIT_RTOL, channel, kstar
from proofs_checks.hessian_decomposition import (
    check_hessian_eps_rate, check_hessian_identity, check_hessian_parts_numerics,
)
from proofs_checks.naive_variance.limits import (
    _measured_remainder, check_variance_endpoint_growth, check_variance_leading, check_variance_named_term,
    remainder_closed_form,
)
from proofs_checks.persistence import (
    check_persistence_ck_bound, check_persistence_gap, check_persistence_gradient, check_persistence_k_shift,
    check_persistence_numerics,
)
from proofs_checks.pv_gradient import check_nonlebesgue_log_slope, check_pv_directional_derivative
from proofs_checks.regularized_objective import check_bias_at_kstar, check_bias_at_optimum
from proofs_checks.suites import SUITES

ALL_CHECKS = SUITES["asymptotics"]

DENSITIES = ("D1", "D2", "D3")
#: checks whose claim holds: they must pass.
HOLDING = [c for c in ALL_CHECKS if c not in (check_variance_named_term, check_variance_endpoint_growth)]
#: the expensive ones (K_eps* root finding, Richardson of Var, the 40-digit identity).
SLOW = {check_bias_at_optimum, check_variance_leading, check_hessian_identity, check_hessian_eps_rate,
        check_hessian_parts_numerics, check_persistence_k_shift, check_persistence_ck_bound, check_persistence_gap}
#: a power law 1/d has exponent 1; measured between d = 1e-3 and 1e-4 (log corrections: > 0.9).
POWER_LAW_MIN_EXPONENT = 0.9


def _params():
    out = []
    for name in DENSITIES:
        for chk in HOLDING:
            marks = [pytest.mark.highprec] + ([pytest.mark.slow] if chk in SLOW else [])
            out.append(pytest.param(name, chk, marks=marks, id=f"{chk.__name__}-{name}"))
    return out


@pytest.mark.parametrize("name,check", _params())
def test_check_passes(name, check, shared_results):
    r = shared_results.check(check, name)  # the same call as the quick audit's suite: once per session
    assert r.passed, f"{r.name}: reference {r.reference}, value {r.value}, error {r.error} > {r.tolerance} ({r.detail})"


@pytest.mark.highprec
@pytest.mark.parametrize("name", DENSITIES)
def test_paper_named_remainder_term_has_wrong_sign_for_negative_gain(name, shared_results):
    # Finding: eq. (R-form)/SM4 carry sgn(K); the b-integral of the linear term has none.
    r = shared_results.check(check_variance_named_term, name)
    assert not r.passed
    with mpmath.workdps(30):
        measured, paper = mpmath.mpf(r.value), mpmath.mpf(r.reference)
        assert abs(measured + paper) <= LIMIT_RTOL * abs(paper), r.detail


@pytest.mark.highprec
@pytest.mark.parametrize("name", DENSITIES)
def test_remainder_equals_minus_hessian_minus_grad_squared(name):
    # Var = E[psi^2] - E[psi]^2 and E[psi^2] + d2J_eps/dK2 = int rho b^2 eps^2/(v^2+eps^2)^2
    # = pi rho(b_s)/(2|K|^3 eps) + O(eps), so R(K) = -H_0(K) - G(K)^2 (= -H* at K*).
    md, _, _ = channel(name)
    R, _ = _measured_remainder(md)
    cf = remainder_closed_form(md, kstar(md).k_star)
    with mpmath.workdps(30):
        assert abs(R - cf["minus_H_minus_G2"]) <= COEFF_RTOL * abs(R)


@pytest.mark.highprec
@pytest.mark.parametrize("name", ["D1", "D3"])
def test_remainder_grows_like_inverse_distance_not_logarithmically(name, shared_results):
    # Finding: Theorem 4.1 says |R| -> inf logarithmically; with rho(b_max) > 0 it is ~ -F(b_max)/(K^2 d).
    r = shared_results.check(check_variance_endpoint_growth, name)
    assert not r.passed and float(r.value) > POWER_LAW_MIN_EXPONENT, r.detail


def test_endpoint_growth_is_slow_when_rho_vanishes_at_the_end(shared_results):
    # D2 = Beta(2,2): rho(b_max) = 0 removes the 1/d term; the paper's claim survives there.
    assert shared_results.check(check_variance_endpoint_growth, "D2").passed


def test_suite_covers_every_check():
    # the suite's wiring (the checks themselves are tested above)
    assert len(ALL_CHECKS) == 18 and all(callable(c) for c in ALL_CHECKS)
    with pytest.raises(ValueError, match="density must be"):
        channel(3.0)


DRAWN_CHECKS = (check_bias_at_kstar, check_persistence_gradient, check_nonlebesgue_log_slope,
                check_pv_directional_derivative, check_persistence_numerics)


@pytest.mark.slow
@pytest.mark.highprec
@settings(max_examples=1, phases=(Phase.explicit, Phase.generate))
@given(lo=st.floats(0.3, 1.5), width=st.floats(0.5, 1.5), mu_frac=st.floats(0.2, 0.8), sigma=st.floats(0.2, 1.0))
def test_drawn_truncnorm_channel(lo, width, mu_frac, sigma):
    nd = numerics.truncated_normal(lo + mu_frac * width, sigma, lo, lo + width)
    for chk in DRAWN_CHECKS:
        r = chk(nd)
        assert r.passed, f"{r.name}: reference {r.reference}, value {r.value}, error {r.error} ({r.detail})"
