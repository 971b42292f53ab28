"""Exact boundaries and documented messages of numerics.validation, numerics.streams and numerics.closed_loop.

Written against the survivors of the mutation run (tools/mutate.py): each test pins a behaviour the
docstrings state -- a range boundary, the value a message names, a seeding rule, a closed form of the
plant -- so that a flipped comparison, a changed constant or a dropped return fails it.  Tiny inputs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from numerics.validation import (
    check_eps,
    check_finite_array,
    check_gain,
    check_int_at_least,
    check_interval,
    check_open_unit,
    check_positive,
    flat_gains,
    reshape_gains,
)


# ----------------------------------------------------------------------------- numerics.validation
def test_messages_show_a_scalar_as_its_repr_and_an_array_by_shape_and_first_four():
    with pytest.raises(ValueError, match=r"got 0\.0$"):
        check_gain(0.0)
    with pytest.raises(ValueError, match=r"got array of shape \(6,\) \(first values \[1\.0, 0\.0, 3\.0, 4\.0\]\)$"):
        check_gain([1.0, 0.0, 3.0, 4.0, 5.0, 6.0])
    with pytest.raises(ValueError, match=r"got array of shape \(1,\) \(first values \[0\.0\]\)$"):
        check_gain([0.0])


def test_finite_array_names_the_first_bad_entry():
    with pytest.raises(ValueError, match=r"x must be finite \(valid range: finite reals\), got (np\.float64\()?nan\)? in"):
        check_finite_array("x", [1.0, math.nan, math.inf])
    with pytest.raises(ValueError, match=r"got (np\.float64\()?inf\)? in array of shape \(2,\)"):
        check_finite_array("x", [math.inf, math.nan])
    out = check_finite_array("x", [1, 2])
    assert out.dtype == np.float64 and out.tolist() == [1.0, 2.0]


def test_gain_accepts_every_nonzero_value_and_returns_it():
    assert check_gain(1.0).tolist() == 1.0
    assert check_gain([-1.0, 2.0]).tolist() == [-1.0, 2.0]
    with pytest.raises(ValueError, match="K = 0 is not allowed"):
        check_gain([-1.0, 0.0])


def test_eps_boundaries():
    assert check_eps(0.0) == 0.0
    assert check_eps(0.25, allow_zero=False) == 0.25
    assert check_eps(1.0, allow_zero=False) == 1.0
    with pytest.raises(ValueError, match=r"eps must lie in \(0, inf\), got 0\.0"):
        check_eps(0.0, allow_zero=False)
    with pytest.raises(ValueError, match=r"eps must lie in \[0, inf\), got -1e-300"):
        check_eps(-1e-300)
    with pytest.raises(ValueError, match=r"eps must be finite \(valid range: \(0, inf\)\), got inf"):
        check_eps(math.inf, allow_zero=False)
    with pytest.raises(ValueError, match=r"eps must be finite \(valid range: \[0, inf\)\)"):
        check_eps(math.nan)
    with pytest.raises(ValueError, match="eps must be a real number"):
        check_eps("x")


def test_positive_and_open_unit_boundaries():
    assert check_positive("x", 0.5) == 0.5
    assert check_positive("x", 1e-300) == 1e-300
    for bad in (0.0, -0.5, math.inf, math.nan):
        with pytest.raises(ValueError, match=r"x must be a finite positive number \(valid range: \(0, inf\)\)"):
            check_positive("x", bad)
    assert check_open_unit("y", 0.5) == 0.5
    assert check_open_unit("y", 1e-300) == 1e-300
    assert check_open_unit("y", 1.0 - 2.0**-53) == 1.0 - 2.0**-53
    for bad in (0.0, 1.0, 1.2, -0.1, math.nan):
        with pytest.raises(ValueError, match=r"y must lie in the open interval \(0, 1\)"):
            check_open_unit("y", bad)


def test_int_at_least_boundaries_and_types():
    assert check_int_at_least("n", 1) == 1                      # the default minimum is 1
    assert check_int_at_least("n", 5, 5) == 5
    assert check_int_at_least("n", 0, 0) == 0
    v = check_int_at_least("n", np.int64(3))
    assert v == 3 and type(v) is int
    w = check_int_at_least("n", 4.0)
    assert w == 4 and type(w) is int
    with pytest.raises(ValueError, match=r"n must be an integer >= 1 \(valid range: \[1, inf\)\), got 0"):
        check_int_at_least("n", 0)
    with pytest.raises(ValueError, match=r"n must be an integer >= 6 \(valid range: \[6, inf\)\), got 5"):
        check_int_at_least("n", 5, 6)
    for bad in (True, 2.5, "3", None):
        with pytest.raises(ValueError, match=r"n must be an integer >= 1, got"):
            check_int_at_least("n", bad)


def test_interval_boundaries():
    assert check_interval((0, 1)) == (0.0, 1.0)
    assert check_interval([-1.0, -0.5]) == (-1.0, -0.5)
    for bad in ((1.0, 1.0), (2.0, 1.0), (0.0, math.inf)):
        with pytest.raises(ValueError, match="interval must satisfy finite lo < hi"):
            check_interval(bad)
    with pytest.raises(ValueError, match=r"interval must be a pair \(lo, hi\) of reals"):
        check_interval((1.0, 2.0, 3.0))


def test_flat_and_reshape_gains_roundtrip():
    x, shape, scalar = flat_gains(-2.0)
    assert x.tolist() == [-2.0] and shape == () and scalar is True
    x, shape, scalar = flat_gains([-2.0])
    assert x.tolist() == [-2.0] and shape == (1,) and scalar is False
    x, shape, scalar = flat_gains([[-1.0, -0.5], [1.0, 2.0]])
    assert x.tolist() == [-1.0, -0.5, 1.0, 2.0] and shape == (2, 2) and scalar is False
    assert reshape_gains(np.array([3.5]), (), True) == 3.5
    assert type(reshape_gains(np.array([3.5]), (), True)) is float
    assert reshape_gains(x, shape, False).tolist() == [[-1.0, -0.5], [1.0, 2.0]]


# ----------------------------------------------------------------------------- numerics.streams
def _d1():
    import numerics

    return numerics.paper_density("D1")


def test_seed_rules():
    from numerics.streams import DirectStream, make_generators

    rho = _d1()
    want = rho.sample(np.random.Generator(np.random.PCG64(np.random.SeedSequence(0))), 4)
    assert np.array_equal(DirectStream(rho, 0).draw(4), want)                    # seed 0 is allowed
    assert np.array_equal(DirectStream(rho, np.int64(0)).draw(4), want)
    ss = np.random.SeedSequence(0)
    assert np.array_equal(DirectStream(rho, ss).draw(4), want)                   # a SeedSequence is the same seed
    assert np.array_equal(DirectStream(rho, ss).draw(4), want)                   # ... and is not consumed
    for bad in (-1, True, np.bool_(False), 1.0, "0"):
        with pytest.raises(ValueError, match="seed must be a nonnegative integer or a numpy SeedSequence"):
            make_generators(bad, None)
    one = make_generators(5, 1)
    assert len(one) == 1 and len(make_generators(5, None)) == 1 and len(make_generators(5, 3)) == 3
    child = np.random.SeedSequence(5).spawn(1)[0]
    assert one[0].random() == np.random.Generator(np.random.PCG64(child)).random()
    with pytest.raises(ValueError, match="n_seeds must be an integer >= 1"):
        make_generators(5, 0)


def test_direct_stream_counts_and_shapes():
    from numerics.streams import DirectStream

    rho = _d1()
    s = DirectStream(rho, 3)
    assert s.samples_used == 0 and s.batched is False and s.n_seeds is None
    assert s.draw(0).shape == (0,)
    assert s.draw(3).shape == (3,) and s.samples_used == 3
    b = DirectStream(rho, 3, n_seeds=1)
    assert b.batched is True and b.n_seeds == 1
    assert b.draw(2).shape == (1, 2) and b.samples_used == 2
    with pytest.raises(ValueError, match="rho must be a numerics Density"):
        DirectStream(object(), 0)
    s.set_gain(-1.0)
    with pytest.raises(ValueError, match="K = 0 is not allowed"):
        s.set_gain(0.0)


def test_closed_loop_stream_state_counters_and_defaults():
    from numerics.streams import ClosedLoopStream, DirectStream

    rho = _d1()
    s = ClosedLoopStream(rho, 2.0, -0.7, seed=1)
    assert s.steps == 0 and s.samples_used == 0 and s.max_recovery_error == 0.0 and s.last_transitions is None
    assert s.batched is False and s.gain.tolist() == -0.7
    assert s.draw(0).shape == (0,) and s.steps == 0 and s.last_transitions is None
    got = s.draw(5)
    b = DirectStream(rho, 1).draw(5)
    assert s.steps == 5 and s.samples_used == 5
    tr = s.last_transitions
    assert tr.to_float()[0] == 1.0                                               # the default X_0 = 1
    # the states are X_{t+1} = a(1 + B_t K) X_t, and the tracked error is max |B_hat - B| / |B|
    x = np.cumprod(np.concatenate([[1.0], 2.0 * (1.0 + b * -0.7)]))
    assert np.allclose(tr.to_float(), x, rtol=1e-14, atol=0.0)
    assert s.max_recovery_error == float(np.max(np.abs(got - b) / np.abs(b)))
    assert s.max_recovery_error <= 1e-12


def test_closed_loop_stream_continues_from_the_last_state():
    from numerics.streams import ClosedLoopStream, DirectStream

    rho = _d1()
    s = ClosedLoopStream(rho, 2.0, -0.7, seed=2, x0=3.0)
    s.draw(3)
    s.draw(2)
    b = DirectStream(rho, 2).draw(5)
    x = 3.0 * np.cumprod(2.0 * (1.0 + b * -0.7))
    assert np.allclose(s.last_transitions.to_float(), np.concatenate([[x[2]], x[3:]]), rtol=1e-14, atol=0.0)


def test_closed_loop_stream_schedule_sees_absolute_steps_and_gain_shapes():
    from numerics.streams import ClosedLoopStream

    rho = _d1()
    seen = []

    def k_of_t(t):
        seen.append(t.tolist())
        return -1.0 + 0.0 * t

    s = ClosedLoopStream(rho, 1.0, k_of_t, seed=0)
    s.draw(3)
    s.draw(2)
    assert seen == [[0, 1, 2], [3, 4]]
    with pytest.raises(ValueError, match=r"K_of_t\(t\) must broadcast to \(2,\), got shape \(3,\)"):
        ClosedLoopStream(rho, 1.0, lambda t: -np.ones(3), seed=0).draw(2)
    m = ClosedLoopStream(rho, 1.0, -1.0, seed=0, n_seeds=2)
    m.set_gain(np.array([[-1.0], [-0.5]]))                                        # (n_seeds, 1) is squeezed
    assert m.gain.tolist() == [-1.0, -0.5] and m.batched is True
    m.set_gain(-0.25)
    assert m.gain.tolist() == [-0.25, -0.25]
    with pytest.raises(ValueError, match=r"K must be a scalar or have shape \(2,\) \(one gain per run\), got shape \(2, 2\)"):
        m.set_gain(-np.ones((2, 2)))


def test_simulate_closed_loop_defaults_and_prediction():
    from numerics.streams import simulate_closed_loop

    rho = _d1()
    r = simulate_closed_loop(rho, 2.0, -1.0, 1, seed=0)
    assert r.n_steps == 1 and r.log_abs_x[0] == 0.0                               # X_0 = 1 by default
    assert r.predicted_growth_rate is not None and math.isfinite(r.predicted_growth_rate)
    per_run = simulate_closed_loop(rho, 2.0, np.array([[-1.0], [-0.9]]), 2, seed=0, n_seeds=2)
    assert per_run.predicted_growth_rate is None
    with pytest.raises(ValueError, match="n_steps must be an integer >= 1"):
        simulate_closed_loop(rho, 2.0, -1.0, 0, seed=0)


# ----------------------------------------------------------------------------- numerics.closed_loop
# B = (1, 1/2, 3), K = -1/2, a = 2: the factors a(1 + BK) = (1, 3/2, -1) and X = (1, 1, 3/2, -3/2), all exact
_B3 = np.array([1.0, 0.5, 3.0])
_X3 = np.array([1.0, 1.0, 1.5, -1.5])


def test_closed_loop_exact_small_trajectory():
    from numerics.closed_loop import closed_loop_from_gains, observe_gains

    r = closed_loop_from_gains(_B3, 2.0, -0.5)
    tr = r.transitions
    assert r.n_steps == tr.n_steps == 3
    assert tr.to_float().tolist() == _X3.tolist()
    assert tr.ratio().tolist() == [1.0, 1.5, -1.0]
    assert tr.sign.tolist() == [1, 1, 1, -1] and r.sign.tolist() == [1, 1, 1, -1]
    l15 = math.log(1.5)
    np.testing.assert_allclose(r.log_abs_x, [0.0, 0.0, l15, l15], rtol=1e-15, atol=1e-16)
    np.testing.assert_allclose(tr.log_abs_x, [0.0, 0.0, l15, l15], rtol=1e-15, atol=1e-16)
    assert float(r.growth_rate) == pytest.approx(l15 / 3.0, rel=1e-15)
    np.testing.assert_allclose(r.running_growth_rate(), [0.0, l15 / 2.0, l15 / 3.0], rtol=1e-15, atol=1e-16)
    inc = np.array([0.0, l15, 0.0])                                              # log|a(1 + B_t K)|
    assert float(r.growth_rate_se) == pytest.approx(float(np.std(inc, ddof=1)) / math.sqrt(3.0), rel=1e-14)
    assert r.a == 2.0 and r.K.tolist() == -0.5 and r.predicted_growth_rate is None
    assert np.array_equal(r.gains_drawn, _B3)
    assert observe_gains(tr, 2.0, -0.5).tolist() == _B3.tolist()
    assert observe_gains((_X3[:-1], _X3[1:]), 2.0, -0.5).tolist() == _B3.tolist()
    # from X_0 = -3 (and X_0 = 2**40): the same ratios, states scaled
    neg = closed_loop_from_gains(_B3, 2.0, -0.5, x0=-3.0)
    assert neg.transitions.to_float().tolist() == (-3.0 * _X3).tolist()
    big = closed_loop_from_gains(_B3, 2.0, -0.5, x0=2.0**40)
    assert big.transitions.to_float().tolist() == (2.0**40 * _X3).tolist()
    assert float(big.growth_rate) == pytest.approx(l15 / 3.0, rel=1e-15)
    np.testing.assert_allclose(big.running_growth_rate(), [0.0, l15 / 2.0, l15 / 3.0], rtol=1e-15, atol=1e-14)   # relative to X_0


def test_closed_loop_standard_error_needs_two_steps():
    from numerics.closed_loop import closed_loop_from_gains

    one = closed_loop_from_gains(np.array([1.0]), 2.0, -0.5)
    assert one.n_steps == 1 and math.isnan(float(one.growth_rate_se)) and float(one.growth_rate) == 0.0
    two = closed_loop_from_gains(np.array([1.0, 0.5]), 2.0, -0.5)
    want = float(np.std([0.0, math.log(1.5)], ddof=1)) / math.sqrt(2.0)
    assert float(two.growth_rate_se) == pytest.approx(want, rel=1e-14)


def test_transitions_to_float_saturates_and_exponents_difference():
    from numerics.closed_loop import Transitions

    tr = Transitions(np.array([0.5, -0.5, 0.75]), np.array([3000, -3000, 1], dtype=np.int64))
    with np.errstate(over="ignore", under="ignore"):
        assert tr.to_float().tolist() == [math.inf, -0.0, 1.5]
    assert tr.n_steps == 2
    t2 = Transitions(np.array([0.5, 0.75, 0.5]), np.array([2, 5, 1], dtype=np.int64))
    assert t2.ratio().tolist() == [12.0, 1.0 / 24.0]                            # (0.75/0.5) 2^3, (0.5/0.75) 2^-4


def test_growth_factor_and_initial_state_ranges():
    from numerics.closed_loop import check_growth_factor, check_initial_state

    assert check_growth_factor(1.0) == 1.0 and check_growth_factor(-1.0) == -1.0 and check_growth_factor(3) == 3.0
    for bad in (0.999, -0.5, 0.0, math.inf, math.nan):
        with pytest.raises(ValueError, match=r"a must be a finite real number with \|a\| >= 1 \(valid range: \(-inf, -1\] U \[1, inf\)\)"):
            check_growth_factor(bad)
    with pytest.raises(ValueError, match=r"a must be a real number with \|a\| >= 1, got 'x'"):
        check_growth_factor("x")
    assert check_initial_state([2.0, -1.0]).tolist() == [2.0, -1.0]
    with pytest.raises(ValueError, match="x0 must be nonzero"):
        check_initial_state([1.0, 0.0])


def test_propagate_names_the_first_step_that_hits_zero_and_takes_unnormalized_mantissas():
    from numerics.closed_loop import propagate

    with pytest.raises(ValueError, match=r"the state hit 0 at step t = 1 \(1 \+ B_t K == 0"):
        propagate(0.5, 1, np.array([[1.0, 1.0, 0.0], [1.0, 0.0, 1.0]]))
    with pytest.raises(ValueError, match="must be finite"):
        propagate(0.5, 1, np.array([1.0, math.inf]))
    tr = propagate(3.0, 0, np.array([1.0, 1.5, -1.0]))                          # X_0 = 3 * 2**0
    assert tr.to_float().tolist() == (3.0 * _X3).tolist()
    tr2 = propagate(np.array([0.5, 0.5]), np.array([1, 2]), np.array([[2.0], [3.0]]))
    assert tr2.to_float().tolist() == [[1.0, 2.0], [2.0, 6.0]]


def test_blocked_product_matches_the_sequential_product_past_one_block():
    """1300 factors (3 blocks of 512, the last padded): the states are the sequential float products.

    Their mantissas (0.515, 0.52) multiply to ~1e-371: one unblocked np.cumprod would underflow."""
    from numerics.closed_loop import propagate

    f = np.where(np.arange(1300) % 3 == 0, -1.03, 0.52)                         # sign flips, X_T ~ 1e-241
    x = np.cumprod(np.concatenate([[1.0], f]))
    tr = propagate(0.5, 1, f)
    np.testing.assert_allclose(tr.to_float(), x, rtol=1e-12, atol=0.0)
    assert tr.mantissa.shape == (1301,) and tr.exponent.dtype == np.int64
    assert np.all((np.abs(tr.mantissa) >= 0.5) & (np.abs(tr.mantissa) < 1.0))
    two = propagate(np.array([0.5, 0.5]), np.array([1, 2]), np.stack([f, f]))   # a leading axis, X_0 = 1 and 2
    np.testing.assert_allclose(two.to_float(), np.stack([x, 2.0 * x]), rtol=1e-12, atol=0.0)


def test_closed_loop_inputs_and_prediction():
    import numerics
    from numerics.closed_loop import closed_loop_from_gains, predicted_growth_rate

    d1 = numerics.paper_density("D1")
    # J(-1) on U[1/2, 3/2] = int log|1 - b| db = log(1/2) - 1, so log 2 + J(-1) = -1
    assert predicted_growth_rate(d1, 2.0, -1.0) == pytest.approx(-1.0, abs=1e-12)
    assert predicted_growth_rate(d1, -2.0, -1.0) == pytest.approx(-1.0, abs=1e-12)
    with pytest.raises(ValueError, match="gains must have at least one step"):
        closed_loop_from_gains(np.zeros((2, 0)), 2.0, -1.0)
    with pytest.raises(ValueError, match="gains must have at least one step"):
        closed_loop_from_gains(1.0, 2.0, -1.0)
    r = closed_loop_from_gains(np.stack([_B3, _B3]), 2.0, np.array([[-0.5], [-0.5]]))
    assert r.transitions.to_float().tolist() == [_X3.tolist()] * 2
    with pytest.raises(ValueError, match="transitions must be a Transitions or a pair"):
        from numerics.closed_loop import observe_gains

        observe_gains(3.0, 2.0, -1.0)
