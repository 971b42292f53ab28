"""The zeroth-order two-point PG of section 5.1 (numerics.baselines.zeroth_order) and its verify claims.

References (each independent of the code under test): closed forms for the uniform density
(E log^2|1 + bK| from the antiderivative u log^2|u| - 2u log|u| + 2u; J''' by sympy from the closed
form of J'), Monte Carlo for Var[log|1 + BK|], numerics.cost quadrature for the smoothed gradient
(J(K + r) - J(K - r))/(2r) against the sampled estimator, DirectStream draws for the closed-loop
costs, the parameter formulas re-typed here with math, and Kolmogorov--Smirnov against rho.cdf for
the fast samplers.
"""

from __future__ import annotations

import dataclasses

import math

import numpy as np
import pytest
import scipy.stats
import sympy
from hypothesis import given
from hypothesis import strategies as st

import numerics
from numerics.streams import ClosedLoopStream, DirectStream
from numerics.baselines.cost_oracles import fast_sampler
from numerics.baselines.zeroth_order import (
    PRESCRIPTIONS,
    ClosedLoopCostOracle,
    DirectCostOracle,
    ZerothOrderConstants,
    cost_variance,
    mean_costs,
    projected_zeroth_order,
    smoothed_gradient,
    third_derivative,
    two_point_gradient,
    zeroth_order_constants,
    zeroth_order_parameters,
    zeroth_order_pg,
)

D1, D2, D3 = (numerics.paper_density(n) for n in ("D1", "D2", "D3"))
DELTA = 0.14
ZC3 = zeroth_order_constants(D3, DELTA)

#: CLT tolerance in standard errors: 4.5 sd has two-sided probability 7e-6 per check
Z_TOL = 4.5
#: sample variance over n runs vs its prediction: 64 runs -> sd of s^2/sigma^2 is sqrt(2/63) = 0.18; 0.6 is > 3 sd
VAR_RTOL = 0.6
#: closed-loop costs vs log|1 + BK| of the same draws: the state ratio is exact to a few ulps (numerics.closed_loop)
CLOSED_LOOP_ATOL = 1e-12
#: quadrature of the log^2 kernel against a closed form: the parity-shell rule reaches ~1e-13
QUAD_ATOL = 1e-11
#: J''' by central differences of the Hessian (step 1e-4): truncation h^2 J^(5)/6 and rounding 1e-12/h ~ 1e-8 relative
J3_RTOL = 1e-5
#: Kolmogorov--Smirnov p-value floor for the fast samplers (seeded: a fixed draw, not a random test)
KS_P_MIN = 1e-3


# ------------------------------------------------------------------ only costs are used
class _NoGainsClosedLoop(ClosedLoopStream):
    """A closed loop whose recovered gains are unavailable (NaN): only the transitions carry information."""

    def draw(self, n: int) -> np.ndarray:
        super().draw(n)
        return np.full((self.n_seeds, n) if self.n_seeds else (n,), np.nan)


class _CostOnly:
    """A cost-only interface: costs log|1 + B K| from a hidden sampler, no density, no B, no stream."""

    def __init__(self, seed: int, n_seeds: int) -> None:
        self._inner = DirectCostOracle(D3, seed, n_seeds)
        self.n_seeds = n_seeds

    @property
    def samples_used(self) -> int:
        return self._inner.samples_used

    def costs(self, K, m):
        return self._inner.costs(K, m)


def test_closed_loop_costs_are_the_per_step_log_growth():
    K, a, n = -0.9, 2.0, 500
    st_ = ClosedLoopStream(D2, a, K, seed=5, n_seeds=3)
    c = ClosedLoopCostOracle(st_).costs(K, n)
    b = DirectStream(D2, seed=5, n_seeds=3).draw(n)  # the same draws behind the transitions
    np.testing.assert_allclose(c, np.log(np.abs(1.0 + b * K)), rtol=0, atol=CLOSED_LOOP_ATOL)


def test_estimator_ignores_the_recovered_gains():
    args = dict(a=1.5, K=-0.9, seed=11, n_seeds=4)
    g_ok = two_point_gradient(ClosedLoopCostOracle(ClosedLoopStream(D1, **args)), -0.9, 0.02, 300)
    g_nan = two_point_gradient(ClosedLoopCostOracle(_NoGainsClosedLoop(D1, **args)), -0.9, 0.02, 300)
    assert np.all(np.isfinite(g_nan))
    np.testing.assert_array_equal(g_ok, g_nan)


def test_algorithm_runs_on_a_cost_only_interface():
    res = zeroth_order_pg(0.05, _CostOnly(3, 4), ZC3, k0=ZC3.k_star + 0.05)
    ref = zeroth_order_pg(0.05, DirectCostOracle(D3, 3, 4), ZC3, k0=ZC3.k_star + 0.05)
    np.testing.assert_array_equal(res.k_hat, ref.k_hat)
    assert res.samples_used == 2 * res.params.m * res.params.n_star


def test_closed_loop_and_direct_oracles_agree_in_distribution():
    """Same seed and density-sampler: the closed loop reproduces the direct costs up to recovery rounding."""
    K = ZC3.k_star
    cl = ClosedLoopCostOracle(ClosedLoopStream(D3, 1.0, K, seed=2, n_seeds=2)).costs(K, 200)
    dc = DirectCostOracle(D3, 2, 2, sampler="density").costs(K, 200)
    np.testing.assert_allclose(cl, dc, rtol=0, atol=CLOSED_LOOP_ATOL)


#: closed-loop vs direct runs of the whole algorithm: cost differences 1e-12 enter g_hat divided by 2r ~ 0.13,
#: and the projected iteration contracts them (step 1/L0 < 1/H)
CLOSED_LOOP_RUN_TOL = 1e-9


def test_algorithm_fed_by_the_closed_loop():
    k0 = ZC3.k_star + 0.05
    cl = ClosedLoopCostOracle(ClosedLoopStream(D3, 1.0, k0, seed=17, n_seeds=2))
    a = zeroth_order_pg(0.05, cl, ZC3, k0=k0)
    b = zeroth_order_pg(0.05, DirectCostOracle(D3, 17, 2, sampler="density"), ZC3, k0=k0)
    np.testing.assert_allclose(a.iterates, b.iterates, rtol=0, atol=CLOSED_LOOP_RUN_TOL)
    assert a.samples_used == b.samples_used == 2 * a.params.m * a.params.n_star


# ------------------------------------------------------------------ unbiased for the smoothed gradient
def test_unbiased_for_smoothed_gradient_and_variance():
    K, r, m, n = ZC3.k_star + 0.03, 0.02, 20_000, 64
    g = two_point_gradient(DirectCostOracle(D3, 7, n), K, r, m)
    ref = smoothed_gradient(D3, K, r)
    se = g.std(ddof=1) / math.sqrt(n)
    assert abs(g.mean() - ref) <= Z_TOL * se, (g.mean(), ref, se)
    pred = (cost_variance(D3, K + r) + cost_variance(D3, K - r)) / (4.0 * m * r * r)
    assert abs(g.var(ddof=1) / pred - 1.0) <= VAR_RTOL, (g.var(ddof=1), pred)


def test_biased_for_the_true_gradient_at_large_radius():
    """The check above can fail: at r = 0.12 the smoothing bias (J_r' - J')(K) is many standard errors."""
    K, r, m, n = ZC3.k_star + 0.03, 0.12, 20_000, 64
    g = two_point_gradient(DirectCostOracle(D3, 8, n), K, r, m)
    se = g.std(ddof=1) / math.sqrt(n)
    assert abs(g.mean() - numerics.grad(D3, K)) > Z_TOL * se


# ------------------------------------------------------------------ constants
def _uniform_log_moments(lo: float, hi: float, K: float) -> tuple[float, float]:
    """E log|1+BK| and E log^2|1+BK| for B ~ U[lo, hi] from the antiderivatives (u = 1 + bK, db = du/K)."""
    def F1(u):
        return u * math.log(abs(u)) - u

    def F2(u):
        return u * math.log(abs(u)) ** 2 - 2.0 * u * math.log(abs(u)) + 2.0 * u

    ua, ub = 1.0 + lo * K, 1.0 + hi * K
    w = (hi - lo) * K
    return (F1(ub) - F1(ua)) / w, (F2(ub) - F2(ua)) / w


@pytest.mark.parametrize("K", [-1.0, -0.835, -0.75, -1.6, -0.5])
def test_cost_variance_uniform_closed_form(K):
    m1, m2 = _uniform_log_moments(0.5, 1.5, K)
    assert abs(cost_variance(D1, K) - (m2 - m1 * m1)) <= QUAD_ATOL


@pytest.mark.parametrize("rho", [D2, D3], ids=["D2", "D3"])
def test_cost_variance_monte_carlo(rho):
    K, n = -0.95, 400_000
    c = DirectCostOracle(rho, 13, None).costs(K, n)
    d = c - c.mean()
    se = math.sqrt((np.mean(d**4) - np.mean(d**2) ** 2) / n)  # CLT sd of the sample variance: sqrt((mu4 - sigma^4)/n)
    assert abs(c.var() - cost_variance(rho, K)) <= Z_TOL * se


def test_third_derivative_uniform_sympy():
    k, b = sympy.symbols("K b", real=True)
    # J'(K) = (1/w) [b/K - log|1 + bK|/K^2]_{lo}^{hi}; for K in (-2, -2/3): 1 + 0.5K > 0 > 1 + 1.5K
    lo, hi = sympy.Rational(1, 2), sympy.Rational(3, 2)
    anti = lambda bb, sgn: bb / k - sympy.log(sgn * (1 + bb * k)) / k**2  # noqa: E731
    Jp = anti(hi, -1) - anti(lo, 1)
    J3 = sympy.lambdify(k, sympy.diff(Jp, k, 2))
    for K in (-0.9, -0.8351177305313562, -1.3):
        ref = float(J3(K))
        assert abs(third_derivative(D1, K) - ref) <= J3_RTOL * abs(ref)


def test_constants_record():
    assert ZC3.radius_cap == pytest.approx(DELTA / 2)
    assert ZC3.delta_bar == pytest.approx(ZC3.L0 * DELTA**2 / 2)
    assert ZC3.sigma_c_sq >= ZC3.sigma_c_sq_kstar > 0
    assert ZC3.L3 >= abs(third_derivative(D3, ZC3.k_star))


# ------------------------------------------------------------------ parameter rules
def _retyped(eta: float, zc: ZerothOrderConstants, pres: str) -> tuple[float, int, int]:
    if pres == "literature":
        r = min(math.sqrt(2 * eta / zc.L0), zc.radius_cap)
        m = math.ceil(3 * zc.sigma_c_sq / (4 * zc.mu0 * r * r * eta))
        n = math.ceil(zc.L0 / zc.mu0 * math.log(3 * zc.delta_bar / eta))
    else:
        r = min((9 * zc.mu0 * eta) ** 0.25 / math.sqrt(zc.L3), zc.radius_cap)
        m = math.ceil(2 * zc.sigma_c_sq / (zc.mu0 * r * r * eta))
        n = math.ceil(zc.L0 / zc.mu0 * math.log(8 * zc.delta_bar / eta))
    return r, m, n


@given(eta=st.floats(1e-6, 0.2), pres=st.sampled_from(PRESCRIPTIONS))
def test_parameter_rules_and_budget(eta, pres):
    p = zeroth_order_parameters(eta, ZC3, pres)
    r, m, n = _retyped(eta, ZC3, pres)
    assert (p.m, p.n_star) == (m, n) and p.radius == pytest.approx(r, rel=1e-15)
    assert p.total_samples == 2 * m * n
    assert p.bound_total <= eta * (1 + 1e-12)  # the three budgeted terms add up to at most eta


@pytest.mark.parametrize("pres, exponent", [("literature", -2.0), ("c3", -1.5)])
def test_rule_exponents(pres, exponent):
    """Uncapped (small eta) the per-iteration batch 2m scales as eta^-2 resp. eta^-3/2."""
    e = np.geomspace(1e-7, 1e-9, 3)
    m = np.array([zeroth_order_parameters(x, ZC3, pres).m for x in e], dtype=float)
    slope = np.polyfit(np.log(e), np.log(m), 1)[0]
    assert abs(slope - exponent) < 1e-3


# ------------------------------------------------------------------ the algorithm
def test_reproducible_bits():
    a = zeroth_order_pg(0.05, DirectCostOracle(D3, 21, 3), ZC3, k0=ZC3.k_star + 0.05)
    b = zeroth_order_pg(0.05, DirectCostOracle(D3, 21, 3), ZC3, k0=ZC3.k_star + 0.05)
    c = zeroth_order_pg(0.05, DirectCostOracle(D3, 22, 3), ZC3, k0=ZC3.k_star + 0.05)
    np.testing.assert_array_equal(a.iterates, b.iterates)
    assert a.k_hat.tobytes() == b.k_hat.tobytes()
    assert not np.array_equal(a.k_hat, c.k_hat)


def test_projection_keeps_iterates_in_basin():
    lo, hi = ZC3.k_star - DELTA, ZC3.k_star + DELTA
    res = projected_zeroth_order(DirectCostOracle(D3, 4, 8), ZC3.k_star, step=50.0, radius=0.05, m=20, n_iter=40,
                                 delta=DELTA, k_center=ZC3.k_star)
    assert np.all((res.iterates >= lo) & (res.iterates <= hi))
    assert np.any(res.iterates == lo) or np.any(res.iterates == hi)  # the step is large enough to hit an edge
    assert res.interval == (lo, hi)


def test_guarantee_smoke():
    """E[J(K_hat) - J*] <= eta on D3 at eta = 0.05 (the rule has large slack: ratios ~0.05-0.1)."""
    n = 24
    for pres in PRESCRIPTIONS:
        res = zeroth_order_pg(0.05, DirectCostOracle(D3, 31, n), ZC3, k0=ZC3.k_star + 0.05, prescription=pres)
        gap = np.asarray(numerics.cost(D3, res.k_hat)) - ZC3.j_star
        assert gap.mean() + Z_TOL * gap.std(ddof=1) / math.sqrt(n) <= 0.05


@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4", "SM5"])
def test_fast_samplers_have_the_density(name):
    rho = numerics.paper_density(name)
    x = np.empty(100_000)
    fast_sampler(rho)(np.random.default_rng(np.random.SeedSequence(99)), x)
    assert scipy.stats.kstest(x, rho.cdf).pvalue > KS_P_MIN
    assert x.min() >= rho.lo and x.max() <= rho.hi


def test_ks_check_can_fail():
    x = np.empty(100_000)
    fast_sampler(D3)(np.random.default_rng(1), x)
    assert scipy.stats.kstest(x, D2.cdf).pvalue < KS_P_MIN


# ------------------------------------------------------------------ bad inputs
@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: zeroth_order_parameters(0.0, ZC3), "eta"),
        (lambda: zeroth_order_parameters(1.5, ZC3), "eta"),
        (lambda: zeroth_order_parameters(0.1, ZC3, "cubic"), "prescription"),
        (lambda: zeroth_order_parameters(0.1, object()), "constants"),
        (lambda: two_point_gradient(DirectCostOracle(D3, 0, 2), -0.9, 0.0, 10), "radius"),
        (lambda: two_point_gradient(DirectCostOracle(D3, 0, 2), -0.9, 0.1, 0), "m"),
        (lambda: two_point_gradient(DirectCostOracle(D3, 0, 2), -0.1, 0.1, 10), "K \\+ r = 0"),
        (lambda: DirectCostOracle(D3, 0, 2).costs(0.0, 10), "K = 0"),
        (lambda: DirectCostOracle(D3, 0, 2).costs(np.array([-0.9, -0.8, -0.7]), 10), "one gain per run"),
        (lambda: DirectCostOracle(D3, 0, 0), "n_seeds"),
        (lambda: DirectCostOracle(D3, -1, 2), "seed"),
        (lambda: DirectCostOracle(D3, 0, 2, sampler="slow"), "sampler"),
        (lambda: DirectCostOracle("D3", 0, 2), "rho"),
        (lambda: ClosedLoopCostOracle(DirectStream(D3, 0)), "ClosedLoopStream"),
        (lambda: mean_costs(DirectCostOracle(D3, 0, 2), -0.9, 10, chunk=0), "chunk"),
        (lambda: zeroth_order_pg(0.05, DirectCostOracle(D3, 0, 2), ZC3, k0=ZC3.k_star + 0.5), "N_delta"),
        (lambda: zeroth_order_pg(1e-4, DirectCostOracle(D3, 0, 2), ZC3, k0=ZC3.k_star, max_samples=10**6), "max_samples"),
        (lambda: projected_zeroth_order(object(), -0.9, step=0.1, radius=0.1, m=1, n_iter=1, delta=0.1, k_center=-0.9), "CostOracle"),
        (lambda: projected_zeroth_order(DirectCostOracle(D3, 0, 2), -0.9, step=-1.0, radius=0.1, m=1, n_iter=1, delta=0.1,
                                        k_center=-0.9), "step"),
        (lambda: projected_zeroth_order(DirectCostOracle(D3, 0, 2), -0.2, step=0.1, radius=0.1, m=1, n_iter=1, delta=0.15,
                                        k_center=-0.2), "N_delta"),
        (lambda: zeroth_order_constants(D3, 0.14, constants=numerics.local_constants(D3, 0.1)), "delta"),
        (lambda: cost_variance("D1", -1.0), "Density"),
        (lambda: third_derivative(D1, -1.0, step=0.0), "step"),
    ],
)
def test_bad_inputs(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# ------------------------------------------------------------------ registry wiring
def test_claims_registered():
    from verify.claims import beyond
    from verify.selection import all_claims

    ids = {c.id for c in all_claims()}
    mine = [c.id for c in beyond.claims()]
    assert len(mine) == len(set(mine)) and set(mine) <= ids
    for m in ("first_order", "algorithm2", "zeroth_order_literature", "zeroth_order_c3"):
        for d in ("D1", "D2", "D3"):
            assert f"sec5.1.{m}.slope.{d}" in ids and f"sec5.1.{m}.guarantee.{d}" in ids


def test_bias_variance_exponent_claim():
    from verify.judges import judge
    from verify.claims import beyond
    from verify.model import AuditContext

    c = next(c for c in beyond.claims() if c.id == "sec5.1.zeroth_order.bias_variance_exponent")
    rec = c.recompute(AuditContext())
    # natural reading: the cited L-smooth analyses (function-value bias); the C^3 gradient-bias reading is a note
    assert rec.value == pytest.approx(-2.0)
    assert rec.methods["sympy (gradient bias ~ delta^2: a central difference on a C^3 cost)"] == "-3/2"
    assert judge(c, rec).verdict == "confirmed"
    wrong = dataclasses.replace(c, paper_value=-1.0)
    assert judge(wrong, rec).verdict == "discrepancy"
