"""Exact boundaries and closed forms of numerics.baselines (cost oracles, zeroth-order learner,
regularizations): the survivors of tools/mutate.py there.  Expected values are closed forms on the
uniform density or on deterministic oracles, re-typed here; every input is tiny.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate

import numerics
from numerics.baselines import cost_oracles as co
from numerics.baselines import regularizations as reg
from numerics.baselines import zeroth_order as zo
from numerics.streams import ClosedLoopStream, DirectStream

U = numerics.uniform(0.5, 2.5)  # rho = 1/2: E b = 3/2, E b^2 = 31/12
D2 = numerics.paper_density("D2")  # Beta(2, 2) on [1/2, 3/2]: vanishes at both ends


# ------------------------------------------------------------------ regularizations.py
def test_risk_sensitive_cost_and_grad_polynomial_closed_forms():
    """theta = 2, K = -1/5 (pole outside): E v^2 = 1 - 0.4 E b + 0.04 E b^2, E[v b] = E b - 0.2 E b^2."""
    Eb, Eb2 = 1.5, 31.0 / 12.0
    Ev2 = 1.0 - 0.4 * Eb + 0.04 * Eb2
    assert reg.risk_sensitive_cost(U, -0.2, 2.0) == pytest.approx(0.5 * math.log(Ev2), rel=1e-13)
    assert reg.risk_sensitive_grad(U, -0.2, 2.0) == pytest.approx((Eb - 0.2 * Eb2) / Ev2, rel=1e-13)
    # theta = 1: beta^1 = log E v = log(1 - 0.2 E b); grad = E b / E v
    assert reg.risk_sensitive_cost(U, np.array([-0.2]), 1.0)[0] == pytest.approx(math.log(0.7), rel=1e-13)
    assert reg.risk_sensitive_grad(U, [-0.2, -0.2], 1.0)[1] == pytest.approx(1.5 / 0.7, rel=1e-13)


def test_ratio_estimator_closed_form():
    """B = (1, 2), K = -1/4, theta = 2: v = (3/4, 1/2), w = v^2; sum w B/v / sum w = (3/4 + 1)/(9/16 + 1/4)."""
    assert reg.risk_sensitive_ratio_estimator(np.array([1.0, 2.0]), -0.25, 2.0) == pytest.approx(1.75 / 0.8125, rel=1e-15)
    out = reg.risk_sensitive_ratio_estimator(np.array([[1.0, 2.0], [2.0, 2.0]]), -0.25, 1.0)
    assert out == pytest.approx([(1.0 + 2.0) / 1.25, (2.0 + 2.0) / (0.5 + 0.5)], rel=1e-15)  # theta = 1: w B/v = B sgn(v)


def test_numerator_second_moment_threshold_and_edges():
    """Diverges for theta <= 1/2 with the pole strictly inside; at theta = 1/2 with the pole on an end
    point of a density vanishing there (D2) it is the finite int b^2 rho /|1 + bK| db."""
    with pytest.raises(ValueError, match=r"diverges for theta = 0.5 <= 1/2"):
        reg.risk_sensitive_numerator_second_moment(D2, -1.0, 0.5)
    for K, bs in ((-2.0, 0.5), (-1.0 / 1.5, 1.5)):  # pole exactly on b_min, b_max
        ref = scipy.integrate.quad(lambda b: b * b * float(D2.pdf(np.array(b))) / abs(1 + b * K), 0.5, 1.5,
                                   epsabs=1e-13, epsrel=1e-12)[0]
        assert reg.risk_sensitive_numerator_second_moment(D2, K, 0.5) == pytest.approx(ref, rel=1e-9)
    # theta just above 1/2 with the pole inside is finite; exponent 2 theta - 2 = 0 at theta = 1: E b^2
    assert reg.risk_sensitive_numerator_second_moment(U, -1.0, 1.0) == pytest.approx(31.0 / 12.0, rel=1e-12)


def test_moreau_prox_optimality_and_envelope():
    """prox solves J'(x) + (x - K)/eps = 0; envelope J(x) + (K - x)^2/(2 eps); gradient (K - x)/eps."""
    r = reg.moreau_prox(U, np.array([-0.5, -0.45]), 0.1)
    x = r.prox
    assert np.allclose(np.asarray(numerics.grad(U, x)) + (x - np.array([-0.5, -0.45])) / 0.1, 0.0, rtol=0, atol=1e-12)
    assert np.allclose(r.envelope, np.asarray(numerics.cost(U, x)) + (np.array([-0.5, -0.45]) - x) ** 2 / 0.2, rtol=0, atol=1e-15)
    assert np.allclose(r.gradient, (np.array([-0.5, -0.45]) - x) / 0.1, rtol=0, atol=1e-15)
    assert 1 <= r.newton_steps < 60
    assert reg.moreau_envelope(U, -0.5, 0.1) == pytest.approx(float(r.envelope[0]), rel=1e-15)
    assert reg.moreau_grad(U, -0.5, 0.1) == pytest.approx(float(r.gradient[0]), rel=1e-15)
    assert reg.moreau_envelope(U, np.array([-0.5]), 0.1).shape == (1,)
    assert isinstance(reg.moreau_grad(U, -0.5, 0.1), float)
    one = reg.moreau_prox(U, -0.5, 0.1, max_iter=1)
    assert one.newton_steps == 1


def test_moreau_stochastic_grad_inner_loop_and_shapes():
    """n_inner = 1: K'_1 = K - eps * psi~(B; K), so the estimate is psi~(B; K, inner_eps) itself."""
    from numerics.estimators import paired_psi

    B = np.array([[0.9], [1.7]])
    g = reg.moreau_stochastic_grad(U, -0.5, 0.2, B, inner_eps=1e-6)
    assert g == pytest.approx(paired_psi(B, np.full((2, 1), -0.5), 1e-6, U)[:, 0], rel=1e-12)
    g2 = reg.moreau_stochastic_grad(U, -0.5, 0.2, B, inner_eps=1e-6, step_scale=0.5)
    assert g2 == pytest.approx(0.5 * g, rel=1e-12)
    with pytest.raises(ValueError, match=r"B must have shape \(n_seeds, n_inner\)"):
        reg.moreau_stochastic_grad(U, -0.5, 0.2, np.ones(3))
    with pytest.raises(ValueError, match="n_inner"):
        reg.moreau_stochastic_grad(U, -0.5, 0.2, np.ones((2, 0)))


# ------------------------------------------------------------------ cost_oracles.py
class _Fixed:
    """A cost oracle whose costs are a known function of the gain: c = f(K) (every transition)."""

    def __init__(self, f, n_seeds=None):
        self.f, self.n_seeds, self.samples_used, self.calls = f, n_seeds, 0, []

    def costs(self, K, m):
        self.calls.append(m)
        self.samples_used += m
        k = np.atleast_1d(np.asarray(K, float))
        out = np.repeat(self.f(k)[:, None], m, axis=1)
        return out if self.n_seeds is not None else out[0]


def test_mean_costs_chunks_and_checks():
    o = _Fixed(lambda k: k * 2.0, n_seeds=2)
    assert np.array_equal(co.mean_costs(o, [-1.0, -0.5], 5, chunk=2), [-2.0, -1.0]) and o.calls == [2, 2, 1]
    o1 = _Fixed(lambda k: k + 0.0)
    assert co.mean_costs(o1, -0.75, 3, chunk=3) == -0.75 and o1.calls == [3] and o1.samples_used == 3

    class Short(_Fixed):
        def costs(self, K, m):
            return super().costs(K, m)[..., :-1]

    with pytest.raises(ValueError, match=r"oracle.costs\(K, 2\) returned shape \(1,\), expected \(..., 2\)"):
        co.mean_costs(Short(lambda k: k), -1.0, 2)
    with pytest.raises(ValueError, match="non-finite costs"), np.errstate(divide="ignore"):
        co.mean_costs(_Fixed(lambda k: np.log(k + 1.0)), -1.0, 1)
    with pytest.raises(ValueError, match="chunk"):
        co.mean_costs(o1, -1.0, 2, chunk=0)


def test_two_point_gradient_and_smoothed_gradient_closed_forms():
    """c = K^2 (no noise): g_hat = ((K + r)^2 - (K - r)^2)/(2r) = 2K exactly; 2m transitions per run."""
    o = _Fixed(lambda k: k * k, n_seeds=2)
    g = co.two_point_gradient(o, [-1.0, -0.5], 0.25, 3)
    assert g == pytest.approx([-2.0, -1.0], abs=1e-15) and o.samples_used == 6
    with pytest.raises(ValueError, match=r"K \+ r = 0 for some run"):
        co.two_point_gradient(o, [-1.0, -0.25], 0.25, 3)
    with pytest.raises(ValueError, match=r"K - r = 0 for some run"):
        co.two_point_gradient(o, [0.25, -1.0], 0.25, 3)
    # J_r' of numerics.cost
    want = (float(numerics.cost(U, -0.3)) - float(numerics.cost(U, -0.7))) / 0.4
    assert co.smoothed_gradient(U, -0.5, 0.2) == pytest.approx(want, rel=1e-14)
    assert co.smoothed_gradient(U, np.array([-0.5]), 0.2).shape == (1,)
    tp = co.TwoPointGradient(_Fixed(lambda k: k * k), 0.25, 2, 8)
    assert not tp.batched and np.array_equal(tp.gradient(np.array([-1.5]), 0), [-3.0]) and tp.samples_used == 4


def test_gain_per_run_shapes():
    assert co.gain_per_run(-1.0, None).shape == () and np.array_equal(co.gain_per_run(-1.0, 3), [-1.0] * 3)
    with pytest.raises(ValueError, match=r"K must be a scalar or have shape \(2,\) \(one gain per run\), got shape \(3,\)"):
        co.gain_per_run([-1.0, -1.0, -1.0], 2)


def test_direct_cost_oracle_is_log_abs_one_plus_BK():
    """sampler='density': the B_t are DirectStream's draws, c_t = log|1 + B_t K|."""
    o = co.DirectCostOracle(D2, 5, n_seeds=2, sampler="density")
    c = o.costs([-1.0, -0.8], 4)
    B = DirectStream(D2, 5, n_seeds=2).draw(4)
    assert np.allclose(c, np.log(np.abs(1.0 + B * np.array([[-1.0], [-0.8]]))), rtol=0, atol=1e-15)
    assert o.samples_used == 4 and c.shape == (2, 4)
    single = co.DirectCostOracle(D2, 5, sampler="density")
    assert np.allclose(single.costs(-1.0, 3), np.log(np.abs(1.0 - DirectStream(D2, 5).draw(3))), rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match=r"sampler must be 'fast' or 'density', got 'slow'"):
        co.DirectCostOracle(D2, 0, sampler="slow")


def test_fast_samplers_exact_transforms():
    """uniform: lo + w U; Beta(2, 2): x = 1/2 + sin(arcsin(2U - 1)/3) on [0, 1], scaled to [lo, hi]."""
    out = np.empty(5)
    co.fast_sampler(U)(np.random.default_rng(3), out)
    u = np.random.default_rng(3).random(5)
    assert np.allclose(out, 0.5 + 2.0 * u, rtol=0, atol=1e-15)
    co.fast_sampler(D2)(np.random.default_rng(4), out)
    u = np.random.default_rng(4).random(5)
    x = 0.5 + np.sin(np.arcsin(2.0 * u - 1.0) / 3.0)
    assert np.allclose(out, 0.5 + x, rtol=0, atol=1e-15)
    F = 3 * x**2 - 2 * x**3  # the inverse cdf: F(x) = U
    assert np.allclose(F, u, rtol=0, atol=1e-12)


def test_closed_loop_cost_oracle_matches_log_growth():
    """c_t = log|X_{t+1}/X_t| - log|a| = log|1 + B_t K| (B_t = the DirectStream draws of the same seed)."""
    s = ClosedLoopStream(D2, 3.0, -1.0, 2)
    o = co.ClosedLoopCostOracle(s)
    c = o.costs(-0.9, 5)
    B = DirectStream(D2, 2).draw(5)
    assert np.allclose(c, np.log(np.abs(1.0 - 0.9 * B)), rtol=0, atol=1e-12) and o.samples_used == 5
    with pytest.raises(ValueError, match=r"missing .a"):
        co.ClosedLoopCostOracle(DirectStream(D2, 0))


# ------------------------------------------------------------------ zeroth_order.py
ZC = zo.ZerothOrderConstants("demo", -0.9, -0.9, 15.0, 0.14, 5.0, 30.0, 100.0, -0.8, 1.2, -0.8, 1.1, 0.3, 0.07)


def test_zeroth_order_documented_constants():
    assert zo.RADIUS_CAP_FRACTION == 0.5 and zo.PRESCRIPTIONS == ("literature", "c3")
    assert zo.DEFAULT_MAX_SAMPLES == 2 * 10**8


@pytest.mark.parametrize("eta", [0.01, 0.5, 1e-6])
def test_zeroth_order_parameters_literature_rules(eta):
    """r = min(sqrt(2 eta/L0), delta/2), m = ceil(3 sigma_c^2/(4 mu0 r^2 eta)), n* = ceil((L0/mu0) log(3 Dbar/eta));
    contraction gamma^n* Dbar, variance sigma_c^2/(4 mu0 m r^2), bias L0 r^2/6, total their sum."""
    p = zo.zeroth_order_parameters(eta, ZC, "literature")
    rule = math.sqrt(2 * eta / 30.0)
    r = min(rule, 0.07)
    m = math.ceil(3 * 1.2 / (4 * 5.0 * r * r * eta))
    n = max(0, math.ceil(6.0 * math.log(3 * 0.3 / eta))) if 3 * 0.3 / eta > 1 else 0
    assert (p.radius_rule, p.radius, p.radius_capped, p.m, p.n_star) == (rule, r, r < rule, m, n)
    assert p.step == 1 / 30.0 and p.total_samples == 2 * m * n
    assert p.bound_contraction == pytest.approx((1 - 5.0 / 30.0) ** n * 0.3, rel=1e-14)
    assert p.bound_variance == pytest.approx(1.2 / (4 * 5.0 * m * r * r), rel=1e-14)
    assert p.bound_bias == pytest.approx(30.0 * r * r / 6, rel=1e-14)
    assert p.bound_total == pytest.approx(p.bound_contraction + p.bound_variance + p.bound_bias, rel=1e-14)
    assert (p.eta, p.prescription, p.mu0, p.L0, p.L3, p.sigma_c_sq, p.delta_bar) == (eta, "literature", 5.0, 30.0, 100.0, 1.2, 0.3)


@pytest.mark.parametrize("eta", [0.01, 0.5, 1e-6])
def test_zeroth_order_parameters_c3_rules(eta):
    """r = min((9 mu0 eta)^(1/4)/sqrt(L3), delta/2), m = ceil(2 sigma_c^2/(mu0 r^2 eta)), n* = ceil((L0/mu0) log(8 Dbar/eta));
    bias (L3 r^2/6)^2 2/mu0, total 2(contraction + variance) + bias."""
    p = zo.zeroth_order_parameters(eta, ZC, "c3")
    rule = (9 * 5.0 * eta) ** 0.25 / 10.0
    r = min(rule, 0.07)
    m = math.ceil(2 * 1.2 / (5.0 * r * r * eta))
    n = math.ceil(6.0 * math.log(8 * 0.3 / eta))
    assert (p.radius_rule, p.radius, p.m, p.n_star) == (pytest.approx(rule, rel=1e-15), pytest.approx(r, rel=1e-15), m, n)
    assert p.bound_bias == pytest.approx((100.0 * r * r / 6) ** 2 * 2 / 5.0, rel=1e-14)
    assert p.bound_total == pytest.approx(2 * (p.bound_contraction + p.bound_variance) + p.bound_bias, rel=1e-14)


def test_zeroth_order_parameters_cap_boundary_and_no_iterations():
    import dataclasses

    # r_rule = sqrt(2 eta/L0) = 1 at eta = 1/2, L0 = 1: a cap equal to it does not count as capped
    zc = dataclasses.replace(ZC, L0=1.0, mu0=0.5, radius_cap=1.0, delta_bar=0.1)
    p = zo.zeroth_order_parameters(0.5, zc, "literature")
    assert p.radius == 1.0 == p.radius_rule and p.radius_capped is False
    assert p.n_star == 0 and p.total_samples == 0 and p.bound_contraction == 0.1  # 3 Dbar/eta = 0.6 <= 1
    with pytest.raises(ValueError, match=r"prescription must be one of \('literature', 'c3'\), got 'c4'"):
        zo.zeroth_order_parameters(0.5, ZC, "c4")
    with pytest.raises(ValueError, match="constants must be a ZerothOrderConstants"):
        zo.zeroth_order_parameters(0.5, object())


def test_projected_zeroth_order_on_a_noiseless_quadratic():
    """c = K^2: g_hat = 2K exactly, so K_{n+1} = clip(K_n (1 - 2 step)) on N_delta."""
    o = _Fixed(lambda k: k * k, n_seeds=2)
    res = zo.projected_zeroth_order(o, [-0.6, -0.9], step=0.25, radius=0.1, m=2, n_iter=3, delta=0.4, k_center=-0.6)
    want = np.array([[-0.6, -0.3, -0.2, -0.2], [-0.9, -0.45, -0.225, -0.2]])  # halving, clipped at -0.2
    assert np.allclose(res.iterates, want, rtol=0, atol=1e-15) and np.array_equal(res.k_hat, res.iterates[:, -1])
    assert np.allclose(res.k_tail_average, want[:, 2:].mean(axis=1), rtol=0, atol=1e-15)  # 1 < k <= 3
    assert res.samples_used == 3 * 2 * 2 and res.interval == (-1.0, -0.19999999999999996) and res.k_center == -0.6
    assert res.params == zo.RawSettings(0.25, 0.1, 2, 3) and np.array_equal(res.k0, [-0.6, -0.9])
    zero = zo.projected_zeroth_order(o, -0.7, step=0.25, radius=0.1, m=2, n_iter=0, delta=0.2, k_center=-0.5)
    assert np.array_equal(zero.k_hat, [-0.7, -0.7]) and np.array_equal(zero.k_tail_average, [-0.7, -0.7])
    with pytest.raises(ValueError, match=r"k0 must lie in N_delta = \[-0.7, -0.3\], got -0.29"):
        zo.projected_zeroth_order(o, [-0.5, -0.29], step=0.25, radius=0.1, m=2, n_iter=1, delta=0.2, k_center=-0.5)
    with pytest.raises(ValueError, match="must not contain K = 0"):  # K + r reaches 0: [-0.5 - 0.6, -0.5 + 0.6]
        zo.projected_zeroth_order(o, -0.5, step=0.25, radius=0.3, m=2, n_iter=1, delta=0.3, k_center=-0.5)
    with pytest.raises(ValueError, match=r"oracle must be a CostOracle .* missing .costs"):
        zo.projected_zeroth_order(object(), -0.5, step=0.25, radius=0.1, m=2, n_iter=1, delta=0.2, k_center=-0.5)


def test_zeroth_order_pg_max_samples_inclusive():
    p = zo.zeroth_order_parameters(0.5, ZC, "literature")  # m = 74, n* = 4
    o = _Fixed(lambda k: k * k, n_seeds=1)
    r = zo.zeroth_order_pg(0.5, o, ZC, k0=-0.9, max_samples=p.total_samples)
    assert r.samples_used == p.total_samples == 2 * p.m * p.n_star and r.params == p
    assert r.k_center == ZC.k_star and r.interval == (ZC.k_star - ZC.delta, ZC.k_star + ZC.delta)
    with pytest.raises(ValueError, match=rf"needs 2 m n\* = 2 x {p.m} x {p.n_star} = .* above max_samples"):
        zo.zeroth_order_pg(0.5, o, ZC, k0=-0.9, max_samples=p.total_samples - 1)


def test_sup_on_refines_between_grid_points():
    """max of -(x - 0.3)^2 on a 5-point grid of [0, 1] (spacing 1/4): the 41-point refinement hits 0.3."""
    v, x = zo._sup_on(lambda x: -((x - 0.3) ** 2), 0.0, 1.0, 5)
    assert x == pytest.approx(0.3, abs=1e-15) and v == pytest.approx(0.0, abs=1e-30)
    v, x = zo._sup_on(lambda x: x, 0.0, 1.0, 5)  # at the end point the refinement stays inside [lo, hi]
    assert (v, x) == (1.0, 1.0)


def test_zeroth_order_constants_fields_on_uniform():
    from types import SimpleNamespace

    c = numerics.local_constants(U, 0.05)
    zc = zo.zeroth_order_constants(U, 0.05, constants=c)
    ks = numerics.k_star(U)
    assert (zc.k_star, zc.j_star, zc.hessian_kstar, zc.mu0, zc.L0) == (c.k_star, ks.j_star, ks.hessian, c.mu0, c.L0)
    assert zc.delta_bar == c.L0 * 0.05 * 0.05 / 2 and zc.radius_cap == 0.025 and zc.rho_name == U.name
    assert zc.sigma_c_sq_kstar == pytest.approx(zo.cost_variance(U, c.k_star), rel=1e-15)
    assert zc.sigma_c_sq >= zc.sigma_c_sq_kstar and c.k_star - 0.05 <= zc.sigma_c_sq_at <= c.k_star + 0.05
    assert zc.L3 == pytest.approx(abs(zo.third_derivative(U, zc.L3_at)), rel=1e-12)
    bad = SimpleNamespace(**{**c.__dict__, "delta": 0.05 * (1 + 1.2e-12)})
    with pytest.raises(ValueError, match="constants were computed for delta"):
        zo.zeroth_order_constants(U, 0.05, constants=bad)
    inf = SimpleNamespace(**{**c.__dict__, "L0": math.inf})
    with pytest.raises(ValueError, match="L0 = inf"):
        zo.zeroth_order_constants(U, 0.05, constants=inf)
