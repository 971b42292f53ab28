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
        density_fn(lambda x: 0.25 - x, "f")(np.array([0.1, 0.25, 0.3, 0.4]))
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
    small = lambda x: 0.1 * rho.pdf(x)  # noqa: E731 - the weights are scale-free: den = 0.2 * 2 < 1 changes nothing
    np.testing.assert_allclose(weight_discrepancy(b, -1.0, d1, small), [-0.25, 0.0, 0.25], rtol=1e-14, atol=1e-16)


# ----------------------------------------------------------------------------- bounds
def _bump_min():
    """rho = c (2 + cos(w (b - 1))) on [1/2, 3/2] with pi/w = 0.3123: at K = -1 the pairing average
    (rho(1+s) + rho(1-s))/2 = c (2 + cos(w s)) has its minimum c at s = 0.3123, between grid points."""
    w = np.pi / 0.3123
    c = 1.0 / (2.0 + 2.0 * np.sin(0.5 * w) / w)
    return numerics.from_callable(lambda b: c * (2.0 + np.cos(w * (b - 1.0))), 0.5, 1.5), c, w


def test_paired_bounds_off_grid_extremes_are_refined():
    import scipy.optimize

    from numerics.estimators import paired_bounds

    rho, c, w = _bump_min()
    pb = paired_bounds(rho, -1.0)
    assert pb.rho_min == pytest.approx(c, rel=1e-13)
    assert pb.M_S == pytest.approx(pb.h_prime_sup / c, rel=1e-15)
    # sup |h'| of D3 (h = b rho) is interior, at b ~ 0.7928: against scipy's bounded minimizer
    d3 = numerics.paper_density("D3")
    hp = lambda b: -abs(float(d3.pdf(b) + b * d3.dpdf(b)))  # noqa: E731
    ref = -scipy.optimize.minimize_scalar(hp, bounds=(0.79, 0.796), method="bounded", options={"xatol": 1e-13}).fun
    assert paired_bounds(d3, -1.0).h_prime_sup == pytest.approx(ref, rel=1e-13)


def test_paired_bounds_uniform_off_centre_closed_forms():
    from numerics.estimators import paired_bounds

    d1 = numerics.paper_density("D1")
    pb = paired_bounds(d1, -1.25)                              # b_s = 0.8, delta_K = 0.3, A_K = (1.1, 1.5]
    assert (pb.case, pb.K, pb.h_prime_over) == (1, -1.25, "support")
    assert pb.b_sing == pytest.approx(0.8, rel=1e-15) and pb.delta_K == pytest.approx(0.3, rel=1e-14)
    assert (pb.h_prime_sup, pb.rho_min) == (1.0, 1.0)
    assert pb.M_S == pytest.approx(0.8, rel=1e-15)                                # 1 / (|K| 1)
    assert pb.prob_S == pytest.approx(0.6, rel=1e-14)
    assert pb.sup_A == pytest.approx(1.1 / (1.25 * 0.3), rel=1e-14)              # (b_s + delta)/(|K| delta)
    assert pb.sigma2_bound == pytest.approx(0.64 * 0.6 + (1.1 / 0.375) ** 2, rel=1e-14)
    low = paired_bounds(d1, -1.0 / 1.2)                        # b_s = 1.2: A_K = [0.5, 0.9) on the left
    assert low.sup_A == pytest.approx(0.9 / ((1.0 / 1.2) * 0.3), rel=1e-13)      # |b_s - delta| / (|K| delta)


def test_paired_bounds_ramp_h_prime_over_support_and_over_S_K():
    from numerics.estimators import paired_bounds

    ramp = _ramp()                                             # h = b rho = 2b^2 - b, h' = 4b - 1
    full = paired_bounds(ramp, -1.25)
    zone = paired_bounds(ramp, -1.25, h_prime_over="S_K")    # S_K = [0.5, 1.1]
    assert full.h_prime_sup == pytest.approx(5.0, rel=1e-14) and zone.h_prime_sup == pytest.approx(3.4, rel=1e-13)
    assert full.rho_min == pytest.approx(0.6, rel=1e-13) and zone.h_prime_over == "S_K"   # (rho(b_s+s)+rho(b_s-s))/2 = 2(b_s - 1/2)
    assert full.M_S == pytest.approx(5.0 / 0.75, rel=1e-13)
    assert full.prob_S == pytest.approx(0.36, rel=1e-13)                          # cdf (b - 1/2)^2 at 1.1
    zero = paired_bounds(ramp, -1.0 / 0.6)                     # rho_min = 2(0.6 - 0.5) = 0.2 at every s
    assert zero.rho_min == pytest.approx(0.2, rel=1e-12)
    with pytest.raises(ValueError, match="h_prime_over must be 'support' or 'S_K'"):
        paired_bounds(ramp, -1.0, h_prime_over="all")
    with pytest.raises(ValueError, match="paired_bounds takes one gain K"):
        paired_bounds(ramp, [-1.0, -0.9])


def test_paired_bounds_rho_min_zero_gives_infinite_M_S():
    from numerics.estimators import paired_bounds

    pb = paired_bounds(numerics.paper_density("D2"), -1.0)    # Beta(2,2): rho(1 +- 1/2) = 0
    assert pb.rho_min == 0.0 and pb.M_S == np.inf and pb.sigma2_bound == np.inf
    one = paired_bounds(numerics.paper_density("D2"), [-1.0])                     # a one-element array is one gain
    assert one.K == -1.0


def test_paired_bounds_case_2_is_the_sup_over_the_support():
    from numerics.estimators import paired_bounds

    d1 = numerics.paper_density("D1")
    for K, sup in ((-0.5, 6.0), (1.0, 0.6), (-0.6, 15.0)):   # |b/(1+bK)| at the ends 0.5, 1.5
        pb = paired_bounds(d1, K)
        assert (pb.case, pb.delta_K, pb.prob_S) == (2, 0.0, 0.0)
        assert np.isnan(pb.M_S) and np.isnan(pb.rho_min) and np.isnan(pb.h_prime_sup)
        assert pb.sup_A == pytest.approx(sup, rel=1e-13) and pb.sigma2_bound == pytest.approx(sup**2, rel=1e-13)
        assert pb.b_sing == -1.0 / K
    assert paired_bounds(d1, -2.0).sup_A == np.inf                              # the pole on b_min: unbounded


def test_paired_bounds_a_K_narrower_than_1e_14_of_the_support_is_empty():
    from numerics.estimators import paired_bounds

    d1 = numerics.paper_density("D1")
    for shift, empty in ((6e-15, False), (3e-15, True), (0.0, True)):
        pb = paired_bounds(d1, -1.0 / (1.0 + shift))
        gap = abs((1.5 - pb.b_sing) - (pb.b_sing - 0.5))
        assert (gap <= 1e-14) is empty
        assert (pb.sup_A == 0.0) is empty
        if not empty:
            assert 1.1e-14 < gap < 1.4e-14
            assert pb.sup_A == pytest.approx(0.5 / (abs(pb.K) * pb.delta_K), rel=1e-13)


# ----------------------------------------------------------------------------- moments
def test_naive_moments_on_the_uniform_closed_form():
    """D1, K = -1, t = 1 - B, a = 1/2, T = atan(a/e):  E psi = int_{-a}^{a} (1-t) t/(t^2+e^2) dt = -1 + 2 e T;
    E psi^2 = 2 int_0^a (1+t^2) t^2/(t^2+e^2)^2 dt = 2 (A + C) with A = T/(2e) - a/(2(a^2+e^2)) and
    C = a - 2 e T + (e^2/2) a/(a^2+e^2) + (e/2) T (t^4 = (t^2+e^2)^2 - 2e^2 (t^2+e^2) + e^4)."""
    from numerics.estimators import estimator_moments

    d1, a = numerics.paper_density("D1"), 0.5
    for eps in (0.5, 1e-3):
        m = estimator_moments("naive", d1, -1.0, eps)
        T = np.arctan(a / eps)
        assert m.mean == pytest.approx(-1.0 + 2.0 * eps * T, rel=1e-13, abs=1e-15)
        A = T / (2.0 * eps) - a / (2.0 * (a * a + eps * eps))
        C = a - 2.0 * eps * T + 0.5 * eps * eps * a / (a * a + eps * eps) + 0.5 * eps * T
        assert m.second_moment == pytest.approx(2.0 * (A + C), rel=1e-13)
        assert m.variance == pytest.approx(2.0 * (A + C) - m.mean**2, rel=1e-13)
        assert (m.kind, m.K, m.eps) == ("naive", -1.0, eps) and type(m.mean) is float


def test_moments_shapes_error_estimate_and_node_count():
    from numerics.estimators import estimator_moments

    d4 = numerics.paper_density("D4")
    K = np.array([[-1.0, -1.0 / 1.2]])
    m = estimator_moments("paired", d4, K, 1e-3)
    assert np.shape(m.mean) == (1, 2) and np.shape(m.variance) == (1, 2) and np.shape(m.K) == (1, 2)
    one = estimator_moments("paired", d4, -1.0, 1e-3)
    assert one.mean == pytest.approx(float(m.mean[0, 0]), rel=1e-13, abs=1e-15)
    assert one.n_nodes == estimator_moments("paired", d4, -1.0, 1e-3, n_gl=20).n_nodes   # 20 Gauss nodes per panel
    assert one.n_nodes % 20 == 0
    fine, coarse = (estimator_moments("paired", d4, -1.0, 1e-3, n_gl=n) for n in (20, 14))
    want = max(abs(fine.mean - coarse.mean), abs(fine.second_moment - coarse.second_moment) / max(1.0, abs(fine.second_moment)))
    assert fine.error_estimate == pytest.approx(want, rel=1e-9, abs=1e-300)
    low, low_c = (estimator_moments("paired", d4, -1.0, 1e-3, n_gl=n) for n in (9, 8))   # the coarse rule has >= 8 nodes
    assert low.error_estimate == pytest.approx(max(abs(low.mean - low_c.mean), abs(low.second_moment - low_c.second_moment)
                                                   / max(1.0, abs(low.second_moment))), rel=1e-9, abs=1e-300)
    assert estimator_moments("paired", d4, -1.0, 1e-3, n_gl=8).n_nodes % 8 == 0
    with pytest.raises(ValueError, match="n_gl must be an integer >= 8"):
        estimator_moments("paired", d4, -1.0, 1e-3, n_gl=7)


def test_sup_variance_grid_is_the_closed_interval():
    from numerics.estimators import estimator_moments, sup_paired_variance

    d1 = numerics.paper_density("D1")
    single = sup_paired_variance(d1, -1.0, 0.1, 1e-3, 1)
    assert single.k_argmax == pytest.approx(-1.1, rel=1e-15) and single.n_grid == 1      # linspace(a, b, 1) = [a]
    assert single.value == estimator_moments("paired", d1, np.array([-1.1]), 1e-3).variance[0]
    three = sup_paired_variance(d1, -1.0, 0.1, 1e-3, 3)
    var = estimator_moments("paired", d1, np.array([-1.1, -1.0, -0.9]), 1e-3).variance
    assert three.value == float(np.max(var)) and three.k_argmax == pytest.approx([-1.1, -1.0, -0.9][int(np.argmax(var))], rel=1e-15)


def test_refined_extreme_refines_next_to_an_end_of_the_grid():
    """The grid's best point is an end, the extreme lies inside its first (last) cell: golden section finds it."""
    from numerics.estimators.bounds import _refined_extreme

    for c in (1e-5, 1.0 - 1e-5, 0.3 + 1e-5):
        top = _refined_extreme(lambda x: -((x - c) ** 2), 0.0, 1.0, [], maximize=True)
        low = _refined_extreme(lambda x: (x - c) ** 2 + 2.0, 0.0, 1.0, [], maximize=False)
        assert -1e-18 < top <= 0.0 and 2.0 <= low < 2.0 + 1e-15
    assert _refined_extreme(lambda x: x, 0.0, 1.0, [0.25], maximize=True) == 1.0
    assert _refined_extreme(lambda x: x, 0.0, 1.0, [0.25], maximize=False) == 0.0
