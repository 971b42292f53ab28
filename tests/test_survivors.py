"""Tests written against the surviving mutants of issue 17 (modules: basin, objective.hessian_parts,
estimators.bounds/checks/moments): each asserts the exact behaviour a named mutant changes."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate

import numerics
from numerics.estimators import bounds as est_bounds
from numerics.estimators.checks import support_pair
from numerics.estimators.moments import estimator_moments

DENSE = 20001  # grid spacing <= 1.4e-5 on N_0.14: the grid extreme is within ~1e-8 of the true one


@pytest.mark.parametrize("name,delta", [("D1", 0.1), ("D2", 0.14), ("D3", 0.14)])
def test_local_constants_extremes_two_sided(name, delta):
    """mu0 / L0 are the min / max of the Hessian on N_delta, from both sides of a dense grid, and are
    the Hessian's value at the reported argmin / argmax (kills sign * res.fun -> sign / res.fun and
    the Brent brackets idx -+ 1)."""
    rho = numerics.paper_density(name)
    c = numerics.local_constants(rho, delta)
    Kg = np.linspace(c.k_star - delta, c.k_star + delta, DENSE)
    H = np.asarray(numerics.hessian(rho, Kg))
    assert H.min() - 1e-7 <= c.mu0 <= H.min() + 1e-12
    assert H.max() - 1e-12 <= c.L0 <= H.max() + 1e-7
    assert c.mu0 == pytest.approx(float(numerics.hessian(rho, c.mu0_at[0])), rel=1e-13)
    assert c.L0 == pytest.approx(float(numerics.hessian(rho, c.L0_at[0])), rel=1e-13)
    cb = np.asarray(numerics.basin.bias_coefficient(rho, Kg))
    assert cb.max() - 1e-12 <= c.cb_bar_sup <= cb.max() + 1e-8


def test_interior_maximum_is_refined_by_brent():
    """D3 on N_0.14 has its L0 inside the basin (not at an end): the refined max is at least the
    dense-grid max and its argmin is not a grid end."""
    rho = numerics.paper_density("D3")
    c = numerics.local_constants(rho, 0.14)
    assert abs(c.L0_at[0] - c.k_star) < 0.13
    Kg = np.linspace(c.k_star - 0.14, c.k_star + 0.14, 561)  # the module's grid
    assert c.L0 >= float(np.max(numerics.hessian(rho, Kg)))


def test_hessian_parts_raw_is_none_with_the_pole_on_an_endpoint_and_exact_outside():
    rho = numerics.paper_density("D1")
    inside = numerics.hessian_parts(rho, -1.0, 0.0)  # pole at b = 1, inside: the raw integral diverges
    assert inside.raw is None
    with pytest.raises(ValueError, match=r"K = -2.0 puts the pole on the support endpoint 0.5"):
        numerics.hessian_parts(rho, -1.0 / rho.lo, 0.0)  # K = -2: the pole exactly on b_min, where rho(b_min) > 0
    K = -0.5  # pole at b = 2, outside [0.5, 1.5]: hess_raw = int b^2 rho / (1 + bK)^2 is a plain integral
    p = numerics.hessian_parts(rho, K, 0.0)
    ref, _ = scipy.integrate.quad(lambda b: b * b * float(rho.pdf(b)) / (1 + b * K) ** 2, rho.lo, rho.hi, epsabs=1e-14, epsrel=1e-13)
    assert p.raw is not None and float(p.raw) == pytest.approx(-ref, rel=1e-12)  # d2/dK2 log|1+bK| = -b^2/(1+bK)^2
    assert float(p.boundary + p.integral) == pytest.approx(float(numerics.hessian(rho, K)), rel=1e-12)


def test_abs_h_prime_takes_the_left_one_sided_value_at_a_kink():
    """D4's h' = rho + b rho' jumps at the apex b = 1: h'(1-) = 2 + 4 = 6, h'(1+) = 2 - 4 = -2, so the
    value reported at the kink is the larger |.|, 6 (kills x[at] - nudge -> + nudge)."""
    rho = numerics.paper_density("D4")
    f = est_bounds._abs_h_prime(rho)
    v = f(np.array([1.0, 0.75]))
    assert v[0] == pytest.approx(6.0, rel=1e-9)
    assert v[1] == pytest.approx(abs(float(rho.pdf(0.75)) + 0.75 * float(rho.dpdf(0.75))), rel=1e-15)


@pytest.mark.parametrize("bad", [(0.0, 1.0), (1.0, 1.0), (1.5, 0.5), (-1.0, 1.0), (float("nan"), 1.0)])
def test_support_pair_rejects_non_assumption_1_supports(bad):
    with pytest.raises(ValueError, match="0 < b_min < b_max"):
        support_pair(bad)


def test_support_pair_accepts_a_valid_pair():
    assert support_pair((0.5, 1.5)) == (0.5, 1.5)


def test_estimator_moments_error_estimate_and_minimum_rule():
    rho = numerics.paper_density("D1")
    m = estimator_moments("naive", rho, -1.0, 1e-3)
    # the error field is the gap to a coarser rule: small, positive, and reported
    assert 0.0 <= float(m.error_estimate) < 1e-8
    m8 = estimator_moments("naive", rho, -1.0, 1e-3, n_gl=8)
    assert float(m8.variance) == pytest.approx(float(m.variance), rel=1e-6)
    with pytest.raises(ValueError, match="n_gl"):
        estimator_moments("naive", rho, -1.0, 1e-3, n_gl=7)
    # exact: Var[psi] under uniform rho on [0.5, 1.5], against an independent quad of E[psi^2] - E[psi]^2
    K, e = -1.0, 1e-3
    psi = lambda b: b * (1 + b * K) / ((1 + b * K) ** 2 + e * e)
    pts = [1.0]
    m1, _ = scipy.integrate.quad(psi, 0.5, 1.5, points=pts, limit=400, epsabs=1e-13)
    m2, _ = scipy.integrate.quad(lambda b: psi(b) ** 2, 0.5, 1.5, points=pts, limit=400, epsabs=1e-11, epsrel=1e-12)
    assert float(m.mean) == pytest.approx(m1, rel=1e-9, abs=1e-12)
    assert float(m.variance) == pytest.approx(m2 - m1 * m1, rel=1e-8)


def test_naive_estimator_kernel_is_naive_psi_bit_for_bit():
    """The validation-free kernel of the naive estimator gives exactly naive_psi's values (kills the
    mutants of NaiveKernel.__call__ and naive_estimator that no estimator test reached)."""
    from numerics.estimators import naive_psi
    from numerics.estimators.naive import naive_estimator

    rng = np.random.default_rng(3)
    B = numerics.paper_density("D1").sample(rng, 1000)
    for eps in (1e-1, 1e-4):
        est = naive_estimator(eps)
        got = est(B, np.full_like(B, -0.9))
        assert np.array_equal(got, naive_psi(B, -0.9, eps))
    with pytest.raises(ValueError, match="eps"):
        naive_estimator(0.0)


def test_sup_errors_accepts_the_smallest_grid_and_rejects_one_point():
    """n_grid >= 2 is the documented range: 2 points work (both ends of I), 1 is refused by name."""
    from numerics.kde.sup_norm import sup_errors

    rho = numerics.paper_density("D2")
    est = numerics.kde(rho.sample(np.random.default_rng(0), 500), h=0.1, s=2)
    two = sup_errors(est, rho, (0.7, 1.3), n_grid=2)
    assert np.isfinite(two.nu) and np.isfinite(two.nu_prime)
    with pytest.raises(ValueError, match="n_grid"):
        sup_errors(est, rho, (0.7, 1.3), n_grid=1)


def _const_gradient(B, K):
    return np.full_like(B, 0.37)  # a known constant gradient: the iterates follow the step rule exactly


def test_robbins_monro_step_rule_and_tail_average_exactly():
    """alpha_n = 2/(mu0 (n + offset)), the recorded iterates follow K_{n+1} = K_n - alpha_n g exactly
    (constant g, no projection), and the tail average is the mean of K_k over floor(n/2) < k <= n."""
    from numerics.algorithms.step_rules import robbins_monro
    from numerics.streams import DirectStream

    d2 = numerics.paper_density("D2")
    kc, mu0, n = -0.93, 7.0, 9
    r = robbins_monro(DirectStream(d2, 0, n_seeds=2), _const_gradient, kc, mu0, 0.14, kc, n, step_offset=50)
    assert r.n_seeds == 2
    alpha = 2.0 / (mu0 * (np.arange(n) + 50.0))
    assert np.allclose(r.step(np.arange(n)), alpha, rtol=1e-15)
    path = kc - np.concatenate([[0.0], np.cumsum(alpha * 0.37)])
    assert np.allclose(r.k_final, path[-1], rtol=0, atol=1e-15)
    assert np.allclose(r.k_tail_average, path[n // 2 + 1:].mean(), rtol=0, atol=1e-14)
    one = robbins_monro(DirectStream(d2, 0, n_seeds=1), _const_gradient, kc, mu0, 0.14, kc, 1)  # the smallest run
    assert np.allclose(one.k_final, kc - alpha[0] * 0.37, rtol=0, atol=1e-15)


def test_projected_pg_fixed_step_tail_average_and_smallest_run():
    """K_{n+1} = K_n - step g (no projection), tail average over the last half; n_iter = 1 and N = 1
    are the smallest valid run."""
    from numerics.algorithms.step_rules import projected_pg
    from numerics.streams import DirectStream

    d2 = numerics.paper_density("D2")
    kc, step, n = -0.93, 0.01, 8
    r = projected_pg(DirectStream(d2, 0, n_seeds=3), _const_gradient, kc, step, 0.14, kc, n, 2)
    assert r.n_seeds == 3
    path = kc - step * 0.37 * np.arange(n + 1)
    assert np.allclose(r.k_final, path[-1], rtol=0, atol=1e-15)
    assert np.allclose(r.k_tail_average, path[n // 2 + 1:].mean(), rtol=0, atol=1e-14)
    assert np.allclose(r.tail_average_path([n]), path[n // 2 + 1:].mean(), rtol=0, atol=1e-14)
    one = projected_pg(DirectStream(d2, 0, n_seeds=1), _const_gradient, kc, step, 0.14, kc, 1, 1)
    assert one.samples_used == 1 and np.allclose(one.k_final, kc - step * 0.37, rtol=0, atol=1e-15)
