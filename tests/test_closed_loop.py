"""Closed loop (eq. (sys)), the learner's gain recovery (section 1.1) and the sample streams.

References are independent of the code under test: plain sequential float products for short
horizons, the drawn B_t for the recovery, scipy.integrate.quad for J(K) and Var[log|1+BK|].
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
from hypothesis import given
from hypothesis import strategies as st

import numerics
from numerics.closed_loop import (
    Transitions,
    closed_loop_from_gains,
    observe_gains,
    predicted_growth_rate,
)
from numerics.streams import ClosedLoopStream, DirectStream, GainStream, make_generators, simulate_closed_loop

#: recovered B_t vs drawn B_t, max relative error (brief: 1e-12; the representation gives ~1e-15).
RECOVERY_RTOL = 1e-12
#: growth rate vs log|a| + J(K): CLT, 4 standard errors sd(log|a(1+BK)|)/sqrt(T) (two-sided p ~ 6e-5).
GROWTH_N_SE = 4.0
#: mantissa/exponent states vs a plain sequential float product over <= 1000 steps (identical ops).
RAW_STATE_RTOL = 1e-13
#: log|X_t| from the representation vs log of the plain float state (|log x| <= 700, ulp ~ 1e-13).
LOG_STATE_ATOL = 1e-12
#: J(K), E[log^2|1+BK|] by scipy quad: requested accuracy (log singularity at b_sing handled by QAGS).
QUAD_EPS = 1e-11
LONG = 10**6


def _quad_expect(f, rho, K):
    """E[f(B)] under rho by scipy.integrate.quad, split at b_sing(K) (if inside) and the kinks."""
    pts = sorted({rho.lo, rho.hi, *rho.kinks, *([-1.0 / K] if rho.lo < -1.0 / K < rho.hi else [])})
    tot = 0.0
    for a, b in zip(pts[:-1], pts[1:]):
        val, _ = scipy.integrate.quad(lambda x: f(x) * float(rho.pdf(np.array(x))), a, b,
                                      epsabs=QUAD_EPS, epsrel=QUAD_EPS, limit=400)
        tot += val
    return tot


def _log_growth_moments(rho, a, K):
    """(log|a| + J(K), sd of log|a(1+BK)|) by scipy quad -- an independent reference."""
    j = _quad_expect(lambda b: math.log(abs(1.0 + b * K)), rho, K)
    j2 = _quad_expect(lambda b: math.log(abs(1.0 + b * K)) ** 2, rho, K)
    return math.log(abs(a)) + j, math.sqrt(max(j2 - j * j, 0.0))


# ------------------------------------------------------------------ recovery
@pytest.mark.slow
@pytest.mark.parametrize(
    "name, a, K",
    [("D2", 1.0, -1.0), ("D4", 2.0, -1.0 / 0.93), ("D1", -1.5, -0.8), ("D2", 3.0, 0.7), ("D4", 1.0, -1.0 / 1.6)],
)
def test_recovery_exact_over_a_million_steps(name, a, K):
    rho = numerics.paper_density(name)
    res = simulate_closed_loop(rho, a, K, LONG, seed=20260101)
    # the state really does leave the float range: a plain float trajectory could not hold it
    assert np.max(np.abs(res.log_abs_x)) > 700.0
    b = observe_gains(res.transitions, a, K)
    rel = np.max(np.abs(b - res.gains_drawn) / np.abs(res.gains_drawn))
    assert rel <= RECOVERY_RTOL, f"{name}, a={a}, K={K}: max relative recovery error {rel:.3e}"


def test_recovery_would_fail_with_log_cumsum():
    """The precision problem the representation solves: differencing a cumsum of logs loses ~1e-10."""
    rho = numerics.paper_density("D1")
    a, K = 1.0, -1.0
    res = simulate_closed_loop(rho, a, K, LONG // 4, seed=3)
    f = a * (1.0 + res.gains_drawn * K)
    logs = np.concatenate([[0.0], np.cumsum(np.log(np.abs(f)))])
    sgn = np.concatenate([[1.0], np.cumprod(np.sign(f))])
    b_naive = (np.exp(np.diff(logs)) * sgn[1:] * sgn[:-1] / a - 1.0) / K
    rel_naive = np.max(np.abs(b_naive - res.gains_drawn) / res.gains_drawn)
    rel = np.max(np.abs(observe_gains(res.transitions, a, K) - res.gains_drawn) / res.gains_drawn)
    assert rel_naive > RECOVERY_RTOL > rel


@given(
    a=st.one_of(st.floats(1.0, 4.0), st.floats(-4.0, -1.0)),
    frac=st.floats(0.02, 0.98),
    outside=st.booleans(),
    x0=st.floats(1e-200, 1e200).flatmap(lambda v: st.sampled_from([v, -v])),
)
def test_recovery_and_states_match_plain_floats(a, frac, outside, x0):
    """Short horizon: states equal the sequential float product; recovery from raw floats agrees."""
    rho = numerics.paper_density("D3")
    K = 0.2 + frac if outside else -1.0 / (rho.lo + frac * (rho.hi - rho.lo))
    T = 200
    res = simulate_closed_loop(rho, a, K, T, seed=11, x0=x0)
    x = np.empty(T + 1)
    x[0] = x0
    with np.errstate(over="ignore", under="ignore"):
        for t in range(T):  # the reference: the recursion itself, one step at a time
            x[t + 1] = a * (1.0 + res.gains_drawn[t] * K) * x[t]
    ok = np.isfinite(x) & (np.abs(x) > 1e-290) & (np.abs(x) < 1e290)
    assert np.all(res.sign[ok] == np.sign(x[ok]))
    assert np.allclose(res.log_abs_x[ok], np.log(np.abs(x[ok])), rtol=0, atol=LOG_STATE_ATOL)
    got = res.transitions.to_float()
    assert np.max(np.abs(got[ok] - x[ok]) / np.abs(x[ok])) <= RAW_STATE_RTOL
    both = ok[:-1] & ok[1:]
    b_raw = observe_gains((x[:-1][both], x[1:][both]), a, K)
    assert np.max(np.abs(b_raw - res.gains_drawn[both]) / res.gains_drawn[both]) <= RECOVERY_RTOL
    b = observe_gains(res.transitions, a, K)
    assert np.max(np.abs(b - res.gains_drawn) / res.gains_drawn) <= RECOVERY_RTOL


def test_recovery_near_the_pole_and_for_per_step_gains():
    """|1 + BK| ~ 1e-12 (B right at the pole) and a gain that changes every step."""
    K = -1.0 / 0.97
    b = np.array([0.97 * (1 + 1e-12), 0.97 * (1 - 1e-13), 0.6, 1.4, 0.97 * (1 + 3e-15)] * 50)
    res = closed_loop_from_gains(b, 1.0, K)
    rec = observe_gains(res.transitions, 1.0, K)
    assert np.max(np.abs(rec - b) / b) <= RECOVERY_RTOL
    ks = -1.0 + 0.3 * np.sin(np.arange(b.size))
    res2 = closed_loop_from_gains(b, -2.0, ks)
    assert np.max(np.abs(observe_gains(res2.transitions, -2.0, ks) - b) / b) <= RECOVERY_RTOL


# ------------------------------------------------------------------ growth rate
@pytest.mark.slow
@pytest.mark.parametrize("name, a, K", [("D2", 1.0, -1.0 / 0.93), ("D4", 2.0, -1.0), ("D1", -1.0, 0.4)])
def test_growth_rate_matches_log_a_plus_J(name, a, K):
    rho = numerics.paper_density(name)
    res = simulate_closed_loop(rho, a, K, LONG, seed=777)
    expected, sd = _log_growth_moments(rho, a, K)
    tol = GROWTH_N_SE * sd / math.sqrt(LONG)
    err = abs(float(res.growth_rate) - expected)
    assert err <= tol, f"{name}: growth {float(res.growth_rate):.6f} vs log|a|+J {expected:.6f} (tol {tol:.2e})"
    # the reported standard error estimates the same sd
    assert abs(float(res.growth_rate_se) * math.sqrt(LONG) / sd - 1.0) < 0.05
    if hasattr(numerics, "cost"):
        assert res.predicted_growth_rate == pytest.approx(expected, abs=1e-9)


def test_growth_rate_many_seeds():
    rho = numerics.paper_density("D2")
    a, K, T = 1.5, -1.0 / 1.1, 50_000
    res = simulate_closed_loop(rho, a, K, T, seed=5, n_seeds=6)
    assert res.log_abs_x.shape == (6, T + 1) and res.growth_rate.shape == (6,)
    expected, sd = _log_growth_moments(rho, a, K)
    assert np.all(np.abs(res.growth_rate - expected) <= GROWTH_N_SE * sd / math.sqrt(T))
    run = res.running_growth_rate()
    assert run.shape == (6, T) and np.allclose(run[:, -1], res.growth_rate, rtol=1e-12)


def test_predicted_growth_rate_uses_numerics_cost():
    rho = numerics.paper_density("D1")
    expected, _ = _log_growth_moments(rho, 2.0, -1.0)
    assert predicted_growth_rate(rho, 2.0, -1.0) == pytest.approx(expected, abs=1e-9)


# ------------------------------------------------------------------ seeds and streams
def test_same_seed_same_bits():
    rho = numerics.paper_density("D3")
    r1 = simulate_closed_loop(rho, 2.0, -1.0, 5000, seed=42, n_seeds=3)
    r2 = simulate_closed_loop(rho, 2.0, -1.0, 5000, seed=42, n_seeds=3)
    assert np.array_equal(r1.gains_drawn, r2.gains_drawn)
    assert np.array_equal(r1.transitions.mantissa, r2.transitions.mantissa)
    assert np.array_equal(r1.transitions.exponent, r2.transitions.exponent)
    r3 = simulate_closed_loop(rho, 2.0, -1.0, 5000, seed=43, n_seeds=3)
    assert not np.array_equal(r1.gains_drawn, r3.gains_drawn)
    ss = np.random.SeedSequence(9)
    d1, d2 = DirectStream(rho, ss, n_seeds=2).draw(100), DirectStream(rho, ss, n_seeds=2).draw(100)
    assert np.array_equal(d1, d2)  # a SeedSequence object is not consumed by spawning
    c1 = ClosedLoopStream(rho, 1.3, -1.0, seed=8).draw(300)
    c2 = ClosedLoopStream(rho, 1.3, -1.0, seed=8).draw(300)
    assert np.array_equal(c1, c2)


def test_batched_runs_are_the_spawned_single_runs():
    rho = numerics.paper_density("D4")
    batch = DirectStream(rho, 17, n_seeds=4)
    first, second = batch.draw(50), batch.draw(30)
    children = np.random.SeedSequence(17).spawn(4)
    for i, child in enumerate(children):
        single = DirectStream(rho, child)
        assert np.array_equal(single.draw(50), first[i])
        assert np.array_equal(single.draw(30), second[i])
    assert batch.samples_used == 80
    res = simulate_closed_loop(rho, 2.0, -1.0, 400, seed=17, n_seeds=4)
    one = simulate_closed_loop(rho, 2.0, -1.0, 400, seed=children[2])
    assert np.array_equal(res.gains_drawn[2], one.gains_drawn)
    assert np.array_equal(res.transitions.mantissa[2], one.transitions.mantissa)


def test_closed_loop_stream_recovers_the_direct_draws():
    rho = numerics.paper_density("D2")
    cls = ClosedLoopStream(rho, -1.7, -1.05, seed=4, n_seeds=3)
    direct = DirectStream(rho, 4, n_seeds=3)
    assert isinstance(cls, GainStream) and isinstance(direct, GainStream)
    got = [cls.draw(1000)]
    cls.set_gain(np.array([-0.9, -1.0, -1.2]))  # the learner moves each run's gain
    got.append(cls.draw(2000))
    cls.set_gain(np.array([[-1.1], [-1.1], [-1.1]]))
    got.append(cls.draw(500))
    want = [direct.draw(1000), direct.draw(2000), direct.draw(500)]
    for g, w in zip(got, want):
        assert g.shape == w.shape
        assert np.max(np.abs(g - w) / w) <= RECOVERY_RTOL
    assert cls.samples_used == 3500 and cls.steps == 3500
    assert cls.max_recovery_error <= RECOVERY_RTOL
    assert np.allclose(cls.gain, -1.1)


def test_closed_loop_stream_schedule_and_continuation():
    """A schedule K_of_t; two draws continue the same trajectory as one long simulation."""
    rho = numerics.paper_density("D1")

    def k_of_t(t):
        return -1.0 + 0.2 * np.cos(0.01 * t)

    cls = ClosedLoopStream(rho, 2.0, k_of_t, seed=6, x0=-3.0)
    assert cls.gain is None
    parts = [cls.draw(700), cls.draw(1300)]
    ref_b = DirectStream(rho, 6).draw(2000)
    ref = closed_loop_from_gains(ref_b, 2.0, k_of_t(np.arange(2000)), x0=-3.0)
    assert np.max(np.abs(np.concatenate(parts) - ref_b) / ref_b) <= RECOVERY_RTOL
    last, whole = cls.last_transitions, ref.transitions
    # same trajectory; the product is grouped differently, so equal to rounding, not bitwise
    rel = np.ldexp(last.mantissa[-1] / whole.mantissa[-1], int(last.exponent[-1] - whole.exponent[-1])) - 1.0
    assert abs(rel) <= RAW_STATE_RTOL


def test_transitions_accessors():
    tr = Transitions(np.array([0.5, -0.75, 0.625]), np.array([1, 3, -2], dtype=np.int64))
    assert np.array_equal(tr.to_float(), [1.0, -6.0, 0.15625])
    assert np.array_equal(tr.sign, [1, -1, 1])
    assert np.allclose(tr.log_abs_x, np.log([1.0, 6.0, 0.15625]), rtol=1e-15)
    assert np.array_equal(tr.ratio(), [-6.0, 0.15625 / -6.0])
    assert tr.n_steps == 2


def test_timing_one_million_steps_recorded(record_property):
    import time

    rho = numerics.paper_density("D1")
    t0 = time.perf_counter()
    res = simulate_closed_loop(rho, 1.0, -1.0, LONG, seed=1)
    t1 = time.perf_counter()
    observe_gains(res.transitions, 1.0, -1.0)
    t2 = time.perf_counter()
    record_property("simulate_1e6_s", t1 - t0)
    record_property("observe_1e6_s", t2 - t1)
    assert t1 - t0 < 10.0  # vectorized: ~0.2 s on one core; a Python loop over steps takes ~1 s


# ------------------------------------------------------------------ bad inputs
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(a=0.5), r"a must be a finite real number with \|a\| >= 1"),
        (dict(a=float("nan")), r"a must be a finite real number"),
        (dict(a=-0.99), r"\|a\| >= 1"),
        (dict(K=0.0), r"K = 0 is not allowed"),
        (dict(K=float("inf")), r"K must be finite"),
        (dict(x0=0.0), r"x0 must be nonzero"),
        (dict(n_steps=0), r"n_steps must be an integer >= 1"),
        (dict(seed=-1), r"seed must be a nonnegative integer"),
        (dict(seed=1.5), r"seed must be a nonnegative integer"),
        (dict(n_seeds=0), r"n_seeds must be an integer >= 1"),
    ],
)
def test_bad_inputs(kwargs, match):
    args = dict(rho=numerics.paper_density("D1"), a=1.0, K=-1.0, n_steps=10, seed=0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        simulate_closed_loop(**args)


def test_bad_inputs_streams_and_recovery():
    rho = numerics.paper_density("D1")
    with pytest.raises(ValueError, match="K = 0 is not allowed"):
        ClosedLoopStream(rho, 1.0, -1.0, seed=0).set_gain(0.0)
    with pytest.raises(ValueError, match="one gain per run"):
        ClosedLoopStream(rho, 1.0, -1.0, seed=0, n_seeds=3).set_gain(np.ones(2))
    with pytest.raises(ValueError, match=r"K_of_t\(t\) = 0 is not allowed"):
        ClosedLoopStream(rho, 1.0, lambda t: 0.0 * t, seed=0).draw(3)
    with pytest.raises(ValueError, match="n must be an integer >= 0"):
        DirectStream(rho, 0).draw(-1)
    with pytest.raises(ValueError, match="x_t must be nonzero"):
        observe_gains((np.array([0.0]), np.array([1.0])), 1.0, -1.0)
    with pytest.raises(ValueError, match="gains must be finite"):
        closed_loop_from_gains(np.array([1.0, np.nan]), 1.0, -1.0)
    with pytest.raises(ValueError, match="state hit 0"):
        closed_loop_from_gains(np.array([1.0, 2.0]), 1.0, -1.0)  # 1 + 1*(-1) = 0 exactly
    with pytest.raises(ValueError, match="does not broadcast"):
        closed_loop_from_gains(np.ones((2, 5)), 1.0, -np.ones(3))
    assert make_generators(0, None)[0].random() == make_generators(0, None)[0].random()
