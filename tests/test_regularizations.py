"""Risk-sensitive and Moreau regularizations (sections 1.2, 5.6) against mpmath references."""

import mpmath
import numpy as np
import pytest

import numerics
from numerics.baselines.regularizations import (
    moreau_envelope,
    moreau_grad,
    moreau_prox,
    moreau_stochastic_grad,
    risk_sensitive_cost,
    risk_sensitive_grad,
    risk_sensitive_numerator_second_moment,
    risk_sensitive_ratio_estimator,
)

#: mpmath tanh-sinh at 30 digits, split at the pole: reference good to ~1e-25
DPS = 30
#: float64 power-kernel quadrature (log-graded panels): 1e-12 relative
RS_RTOL = 1e-12


def mp_uniform_moment(K, p, weight_b=0):
    """∫_{0.5}^{1.5} b^weight |1+bK|^p db (D1 has rho = 1), split at the pole; at the caller's precision
    (mpmath.diff raises the working precision internally, so this must not pin it)."""
    K = mpmath.mpf(K)
    bs = -1 / K
    f = lambda b: b**weight_b * abs(1 + b * K) ** p
    pts = [mpmath.mpf("0.5"), mpmath.mpf("1.5")]
    if 0.5 < bs < 1.5:
        pts.insert(1, bs)
    return mpmath.quad(f, pts)


@pytest.mark.parametrize("K", [-1.2, -0.835, -0.7, 0.4])
@pytest.mark.parametrize("theta", [2.0, 1.0, 0.3, 0.01])
def test_risk_sensitive_cost_against_mpmath(K, theta):
    d1 = numerics.paper_density("D1")
    with mpmath.workdps(DPS):
        ref = mpmath.log(mp_uniform_moment(K, theta)) / theta
    val = risk_sensitive_cost(d1, K, theta)
    assert abs(val - float(ref)) <= RS_RTOL * max(1.0, abs(float(ref))) / min(1.0, theta)


@pytest.mark.parametrize("K", [-1.2, -0.835, 0.4])
@pytest.mark.parametrize("theta", [1.0, 0.3, 0.01])
def test_risk_sensitive_gradient_formula_of_section_1_2(K, theta):
    """d beta/dK = E[|v|^theta b/v]/E[|v|^theta] (section 1.2), checked against mpmath.diff of beta."""
    d1 = numerics.paper_density("D1")
    with mpmath.workdps(DPS):
        beta = lambda k: mpmath.log(mp_uniform_moment(k, theta)) / theta
        ref = mpmath.diff(beta, mpmath.mpf(K))
    assert abs(risk_sensitive_grad(d1, K, theta) - float(ref)) <= 1e-10 * max(1.0, abs(float(ref)))


def test_risk_sensitive_tends_to_J():
    d2 = numerics.paper_density("D2")
    K = numerics.k_star(d2).k_star
    gaps = [risk_sensitive_cost(d2, K, th) - numerics.cost(d2, K) for th in (1e-2, 1e-3, 1e-4)]
    # beta^theta - J = (theta/2) Var[log|v|] + O(theta^2): linear in theta
    assert gaps[0] > gaps[1] > gaps[2] > 0
    assert abs(gaps[1] / gaps[2] - 10.0) < 0.1


def test_risk_sensitive_numerator_variance_infinite_below_half():
    d2 = numerics.paper_density("D2")
    K = numerics.k_star(d2).k_star
    with pytest.raises(ValueError, match="diverges"):
        risk_sensitive_numerator_second_moment(d2, K, 0.4)
    m = [risk_sensitive_numerator_second_moment(d2, K, th) for th in (0.9, 0.7, 0.55, 0.51)]
    assert all(np.diff(m) > 0)  # blows up as theta -> 1/2


def test_ratio_estimator_is_consistent(rng):
    d2 = numerics.paper_density("D2")
    K, th = -0.8, 1.0
    B = d2.sample(rng, (20, 50_000))
    est = risk_sensitive_ratio_estimator(B, K, th)
    assert abs(est.mean() - risk_sensitive_grad(d2, K, th)) < 5 * est.std() / np.sqrt(est.size) + 1e-4


def test_moreau_envelope_properties():
    d2 = numerics.paper_density("D2")
    ks = numerics.k_star(d2)
    eps = 1e-2
    # same minimum value as J, attained at K*
    assert abs(moreau_envelope(d2, ks.k_star, eps) - ks.j_star) < 1e-13
    K = np.array([ks.k_star - 0.05, ks.k_star + 0.05])
    r = moreau_prox(d2, K, eps)
    # first-order condition of the prox: J'(p) + (p - K)/eps = 0
    np.testing.assert_allclose(numerics.grad(d2, r.prox) + (r.prox - K) / eps, 0.0, atol=1e-11)
    assert np.all(r.envelope <= numerics.cost(d2, K) + 1e-15)
    h = 1e-6
    fd = (moreau_envelope(d2, K + h, eps) - moreau_envelope(d2, K - h, eps)) / (2 * h)
    np.testing.assert_allclose(moreau_grad(d2, K, eps), fd, rtol=1e-6)


def test_moreau_stochastic_gradient_unbiased_in_the_limit(rng):
    d2 = numerics.paper_density("D2")
    K = numerics.k_star(d2).k_star + 0.03
    B = d2.sample(rng, (200, 400))
    est = moreau_stochastic_grad(d2, K, 1e-2, B)
    ref = moreau_grad(d2, K, 1e-2)
    assert abs(est.mean() - ref) < 5 * est.std() / np.sqrt(est.size) + 0.05 * abs(ref)


def test_regularization_comparison_quick(tmp_path):
    """The section 5.6 comparison: Cauchy bias ~ C_b eps, Moreau bias 0, risk-sensitive numerator
    variance infinite exactly for theta <= 1/2; the figure is written."""
    from verify.beyond.regularization import compare_regularizations, plot_regularizations

    d = compare_regularizations("D2", quick=True, seed=1)
    cb = numerics.local_constants(numerics.paper_density("D2"), 0.14).cb_bar_kstar
    # J_eps* - J* = C_b eps + O(eps^2): within 2% at eps = 1e-3
    assert abs(d.cauchy_bias[-1] / d.eps[-1] / cb - 1) < 0.02
    assert max(abs(b) for b in d.moreau_bias) < 1e-12
    for th, v in zip(d.theta, d.rs_numerator_var):
        assert (v == np.inf) == (th <= 0.5)
    assert d == compare_regularizations("D2", quick=True, seed=1)  # seeded
    plot_regularizations(d, str(tmp_path / "r.png"))
    assert (tmp_path / "r.png").stat().st_size > 10_000
