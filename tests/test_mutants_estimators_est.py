"""Closed forms and exact boundaries of numerics.estimators (checks, pairing, moments, bounds).

Written against the survivors of the mutation run (tools/mutate.py).  The expected values are the
definitions of section 4 evaluated by hand on densities where they are exact in binary: the uniform
law (rho(B) = rho(B_bar), so psi~ is the even part psi_e) and the linear law rho(b) = 2(b - 1/2) on
[1/2, 3/2] (the triangular law with its apex at b_max).
"""

from __future__ import annotations

import numpy as np
import pytest

import numerics
from numerics.estimators.checks import (
    SUPPORT_SLACK,
    check_in_support,
    check_radius,
    check_samples,
    checked_density,
    density_fn,
    support_of,
    support_pair,
)
from numerics.estimators.pairing import (
    PerRunEstimator,
    odd_weight,
    paired_estimator,
    paired_psi,
    paired_value,
    pairing_weight,
    pairing_zone,
    plugin_estimator,
    plugin_paired_psi,
    weight_discrepancy,
)


def _psi(b, k, eps):
    """psi(B; K, eps) = B(1+BK)/((1+BK)^2 + eps^2) of section 4.1, written out."""
    u = 1.0 + b * k
    return b * u / (u * u + eps * eps)


def _ramp():
    """rho(b) = 2(b - 1/2) on [1/2, 3/2]: triangular with the apex at b_max."""
    return numerics.triangular(0.5, 1.5, 1.5)


# ----------------------------------------------------------------------------- checks
def test_support_pair_and_support_of():
    assert support_pair((0.5, 1.5)) == (0.5, 1.5)
    assert support_pair(numerics.paper_density("SM5")) == (0.92, 1.08)
    assert support_of(numerics.paper_density("D1")) == (0.5, 1.5)
    for bad in ((0.0, 1.0), (1.0, 1.0), (1.5, 0.5), (0.5, np.inf), (-1.0, 1.0)):
        with pytest.raises(ValueError, match=r"support must satisfy 0 < b_min < b_max \(Assumption 1\)"):
            support_pair(bad)
    with pytest.raises(ValueError, match="support must be a Density or a pair"):
        support_pair(3.0)
    with pytest.raises(ValueError, match="rho must be a numerics Density"):
        support_of((0.5, 1.5))


def test_support_slack_is_a_closed_band_of_1e_12_of_the_width():
    lo, hi = 0.5, 2.5
    slack = SUPPORT_SLACK * (hi - lo)
    edge = np.array([lo - slack, hi + slack, lo, hi])
    assert check_in_support(edge, (lo, hi)) is edge                                # the band's ends are inside
    assert check_in_support(np.array([9.0]), None).tolist() == [9.0]             # no support: no check
    for outside in (hi + 1.3e-12 * (hi - lo), lo - 1.3e-12 * (hi - lo)):
        with pytest.raises(ValueError, match=r"must lie in the support \[b_min, b_max\] = \[0\.5, 2\.5\]"):
            check_in_support(np.array([1.0, outside]), (lo, hi))
    with pytest.raises(ValueError, match=r"got 3\.0$"):                           # the first bad sample is named
        check_samples([1.0, 3.0, 4.0], (lo, hi))
    assert check_samples([1.0, 2.0], (lo, hi)).tolist() == [1.0, 2.0]


def test_density_fn_values_shapes_and_refusals():
    ev = density_fn(numerics.paper_density("D1"), "rho")
    assert ev(np.array([[0.75, 1.0]])).tolist() == [[1.0, 1.0]]
    const = density_fn(lambda x: 2.0, "f")                                         # a constant broadcasts
    assert const(np.array([0.1, 0.2, 0.3])).tolist() == [2.0, 2.0, 2.0]
    with pytest.raises(ValueError, match=r"f must be nonnegative .* it is negative at b = 0\.3"):
        density_fn(lambda x: 0.25 - x, "f")(np.array([0.1, 0.3, 0.4]))
    with pytest.raises(ValueError, match=r"f returned a non-finite value"):
        density_fn(lambda x: np.full_like(x, np.inf), "f")(np.array([1.0]))
    with pytest.raises(ValueError, match="one value per point"):
        density_fn(lambda x: np.ones(2), "f")(np.array([1.0, 2.0, 3.0]))
    with pytest.raises(ValueError, match="f must be a Density or a callable"):
        density_fn(3.0, "f")
    lean = checked_density(lambda x: 0.5, "g")
    assert lean(np.array([1.0, 2.0])).tolist() == [0.5, 0.5]
    assert checked_density(lambda x: 2.0 * x, "g")(np.array([1.0, 0.0])).tolist() == [2.0, 0.0]
    for bad in (lambda x: -x, lambda x: x + np.inf):
        with pytest.raises(ValueError, match="g must be finite and nonnegative"):
            checked_density(bad, "g")(np.array([1.0]))


def test_check_radius_is_the_half_open_interval_up_to_tau_over_2():
    assert check_radius(0.2, tau=0.4) == 0.2
    assert check_radius(5.0) == 5.0
    with pytest.raises(ValueError, match=r"R must lie in \(0, tau/2\] = \(0, 0\.2\], got R = 0\.2000000001"):
        check_radius(0.2000000001, tau=0.4)
    with pytest.raises(ValueError, match="R \\(pairing radius\\) must be a finite positive number"):
        check_radius(0.0)
    with pytest.raises(ValueError, match="tau must be a finite positive number"):
        check_radius(0.1, tau=-1.0)


# ----------------------------------------------------------------------------- pairing geometry and arithmetic
def test_pairing_zone_open_support_and_delta():
    bs, delta, case1 = pairing_zone(np.array([-1.0, -2.0, -0.5, -0.8, 1.0]), (0.5, 2.0))
    assert bs.tolist() == [1.0, 0.5, 2.0, 1.25, -1.0]
    assert case1.tolist() == [True, False, False, True, False]      # b_s on an end is not in the open support
    assert delta.tolist() == [0.5, 0.0, 0.0, 0.75, 0.0]              # min(b_s - b_min, b_max - b_s)


def test_odd_weight_and_paired_value():
    assert odd_weight(np.array([3.0, 0.0, 0.0, 1.0]), np.array([1.0, 0.0, 2.0, 1.0])).tolist() == [0.5, 1.0, -1.0, 0.0]
    # (K s^2 - s D) / den
    assert paired_value(np.array([-2.0]), np.array([0.5]), np.array([0.5]), np.array([4.0])).tolist() == [-0.1875]


def test_paired_psi_uniform_is_the_even_part_on_S_K_and_psi_on_A_K():
    rho = numerics.uniform(0.5, 2.0)                # K = -1: b_s = 1, delta_K = 0.5, S_K = [0.5, 1.5]
    eps = 0.5
    B = np.array([0.5, 0.75, 1.25, 1.5, 1.75, 2.0])
    s = B - 1.0
    even = -s * s / (s * s + eps * eps)                                            # psi_e = K s^2/(K^2 s^2 + eps^2)
    want = np.where(np.abs(s) <= 0.5, even, _psi(B, -1.0, eps))
    assert want[3] == -0.5 and want[4] != even[4]                                  # S_K closed; A_K is psi
    got = paired_psi(B, -1.0, eps, rho)
    np.testing.assert_allclose(got, want, rtol=1e-15, atol=0.0)
    kern = paired_estimator(rho, eps)(B[None, :], np.array([[-1.0]]))[0]
    np.testing.assert_allclose(kern, want, rtol=1e-15, atol=0.0)
    # pole outside the open support (b_s = 2 = b_max, or K > 0): psi~ = psi
    for k in (-0.5, 0.5):
        np.testing.assert_allclose(paired_psi(B, k, eps, rho), _psi(B, k, eps), rtol=1e-15, atol=0.0)
        np.testing.assert_allclose(paired_estimator(rho, eps)(B, np.full_like(B, k)), _psi(B, k, eps), rtol=1e-15, atol=0.0)


def test_paired_psi_ramp_is_the_weighted_average_of_the_definition():
    rho, eps = _ramp(), 0.5                           # K = -1: b_s = 1, S_K = [0.5, 1.5] = the support
    B = np.array([0.5, 0.75, 1.0, 1.25, 1.5])
    Bb = 2.0 - B
    r, rb = 2.0 * (B - 0.5), 2.0 * (Bb - 0.5)
    want = (r * _psi(B, -1.0, eps) + rb * _psi(Bb, -1.0, eps)) / (r + rb)
    assert want[3] == pytest.approx(-0.6, rel=1e-15)                              # (1.5 (-1) + 0.5 (0.6)) / 2
    np.testing.assert_allclose(paired_psi(B, -1.0, eps, rho), want, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(paired_estimator(rho, eps)(B, np.full_like(B, -1.0)), want, rtol=1e-14, atol=1e-15)


def test_plugin_pairs_on_the_radius_only():
    rho, eps, R = _ramp(), 0.5, 0.25
    B = np.array([0.6, 0.75, 1.0, 1.25, 1.4])
    s = B - 1.0
    Bb = 2.0 - B
    r, rb = 2.0 * (B - 0.5), 2.0 * (Bb - 0.5)
    paired = (r * _psi(B, -1.0, eps) + rb * _psi(Bb, -1.0, eps)) / (r + rb)
    want = np.where(np.abs(s) <= R, paired, _psi(B, -1.0, eps))
    got = plugin_paired_psi(B, -1.0, eps, rho, R, (0.5, 1.5), tau=0.5)
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)
    est = plugin_estimator(rho.pdf, R, (0.5, 1.5), eps, tau=0.5)
    np.testing.assert_allclose(est(B, np.full_like(B, -1.0)), want, rtol=1e-14, atol=1e-15)
    # R > delta_K pairs on S_K(delta_K) (here the whole support): the density-aware estimator
    np.testing.assert_allclose(plugin_paired_psi(B, -1.0, eps, rho, 0.9, rho), paired_psi(B, -1.0, eps, rho), rtol=1e-15)


def test_plugin_density_is_not_evaluated_outside_the_pairing_zone():
    """b_s = b_min: delta_K = 0, nothing is paired, so a negative rho_hat is never evaluated."""
    neg = lambda x: x - 10.0  # noqa: E731
    B = np.array([0.5, 1.0])
    np.testing.assert_allclose(plugin_paired_psi(B, -2.0, 0.5, neg, 0.1, (0.5, 1.5)), _psi(B, -2.0, 0.5), rtol=1e-15)
    assert plugin_paired_psi(B, -2.0, 0.5, neg, 0.1, (0.5, 1.5))[0] == 0.0


def test_per_run_estimator_gives_each_run_its_own_kernel_and_row():
    seen = []

    def kern(scale):
        def f(B, K):
            seen.append((scale, B.shape, K.shape))
            return scale * B * K
        return f

    est = PerRunEstimator([kern(1.0), kern(10.0)])
    B = np.array([[1.0, 2.0], [3.0, 4.0]])
    out = est(B, np.array([[2.0], [-1.0]]))
    assert out.tolist() == [[2.0, 4.0], [-30.0, -40.0]]
    assert seen == [(1.0, (1, 2), (1, 1)), (10.0, (1, 2), (1, 1))]


def test_pairing_weight_and_discrepancy_closed_forms():
    rho = _ramp()
    b = np.array([0.75, 1.0, 1.25])                                                # K = -1: b_bar = 2 - b
    w = pairing_weight(b, -1.0, rho)
    np.testing.assert_allclose(w, [0.25, 0.5, 0.75], rtol=1e-15)                  # 2(b-1/2) / 2
    assert pairing_weight(np.array([2.0]), -0.5, rho).tolist() == [1.0]          # both vanish: 1
    d1 = numerics.paper_density("D1")
    # Delta = w_rho_hat - w_rho with rho_hat = ramp, rho = uniform: w_ramp - 1/2
    np.testing.assert_allclose(weight_discrepancy(b, -1.0, d1, rho), [-0.25, 0.0, 0.25], rtol=1e-15, atol=1e-16)
    np.testing.assert_allclose(weight_discrepancy(b, -1.0, rho, d1), [0.25, 0.0, -0.25], rtol=1e-15, atol=1e-16)
    assert weight_discrepancy(np.array([2.0]), -0.5, rho, d1).tolist() == [0.0]  # a vanishing factor: 0
