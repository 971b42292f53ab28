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
