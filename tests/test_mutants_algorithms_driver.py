"""The projected-SGD driver and the preliminary phase of numerics.algorithms on deterministic oracles
and constant streams (the survivors of tools/mutate.py in driver.py and preliminary.py): every
expected iterate is a re-typed loop of the documented update or a closed form.
"""

from __future__ import annotations

import numpy as np
import pytest

import numerics
from numerics.algorithms.driver import GradientOracle, Projected, SampleGradient, check_tail, run_sgd, tail_average_path, tail_start

#: U[1/2, 5/2]: rho = 1/2 (closed forms)
U = numerics.uniform(0.5, 2.5)


# ------------------------------------------------------------------ driver.py (a deterministic oracle)
class _Linear(GradientOracle):
    """g = K + 1 (J = (K + 1)^2/2), ``block`` iterations per refill; records every refill and counts
    ``per`` samples per iteration; ``nan_at``: the iteration (0-based) whose gradient is NaN."""

    def __init__(self, block=1, per=2, nan_at=None):
        self.block, self.per, self.nan_at = block, per, nan_at
        self.refills, self._used, self._n = [], 5, 0  # 5 samples used before the run

    @property
    def samples_used(self):
        return self._used

    def refill(self, K, nb):
        self.refills.append(nb)
        self._used += self.per * nb

    def gradient(self, K, j):
        self._n += 1
        return np.full_like(K, np.nan) if self._n - 1 == self.nan_at else K + 1.0


def _loop(k0, steps, lo, hi):
    ks = [np.array(k0, dtype=float)]
    for a in steps:
        ks.append(np.clip(ks[-1] - a * (ks[-1] + 1.0), lo, hi))
    return np.array(ks).T


def test_run_sgd_blocks_iterates_and_tail_sums():
    k0, steps = np.array([-0.2, -1.9]), np.array([0.5, 0.25, 0.75, 0.5, 0.1, 0.3, 0.9])
    direct = _loop(k0, steps, -1.5, -0.3)
    for record, running in ((True, False), (True, True), (False, False)):
        o = _Linear(block=3)
        run = run_sgd(o, k0, steps, Projected(-1.5, -0.3), record=record, tail_from=3, running_tail=running)
        assert o.refills == [3, 3, 1] and run.samples_used == 2 * 7 and run.n_run == 7
        assert np.array_equal(run.k_final, direct[:, -1])
        assert np.allclose(run.tail_sum, direct[:, 4:].sum(axis=1), rtol=0, atol=1e-15)  # tail_from < k <= 7
        if record:
            assert np.array_equal(run.iterates, direct)
        else:
            assert run.iterates is None
    assert np.array_equal(k0, [-0.2, -1.9])  # k0 is not modified in place


class _PoisonedNumpy:
    """numpy with ``empty`` returning NaN-filled arrays: a read of an unwritten row of a buffer shows up."""

    def __getattr__(self, name):
        return getattr(np, name)

    @staticmethod
    def empty(shape, *args, **kwargs):
        return np.full(shape, np.nan)


def test_run_sgd_stops_when_the_update_is_done(monkeypatch):
    from numerics.algorithms import driver

    monkeypatch.setattr(driver, "np", _PoisonedNumpy())
    class Stop(Projected):
        def __init__(self):
            super().__init__(-10.0, 10.0)
            self.calls = 0

        @property
        def done(self):
            return self.calls >= 4

        def __call__(self, K, g, alpha):
            self.calls += 1
            return super().__call__(K, g, alpha)

    o = _Linear(block=2)
    run = run_sgd(o, np.array([0.0]), np.full(9, 0.5), Stop(), record=True, tail_from=1)
    assert run.n_run == 4 and run.iterates.shape == (1, 5) and o.refills == [2, 2]
    assert np.allclose(run.tail_sum, run.iterates[0, 2:].sum(), rtol=0, atol=1e-15)
    assert run.iterates[0, -1] == -1.0 + 0.5**4  # K_n + 1 = (1/2)^n


def test_run_sgd_refuses_a_non_finite_iterate_at_the_end_of_its_block():
    with pytest.raises(ValueError, match=r"non-finite gradient between iterations 3 and 6"):
        run_sgd(_Linear(block=3, nan_at=4), np.array([-0.5]), np.full(8, 0.1), Projected(-2.0, 2.0), record=False, tail_from=0)
    with pytest.raises(ValueError, match=r"between iterations 0 and 1"):
        run_sgd(_Linear(block=1, nan_at=0), np.array([-0.5]), np.full(3, 0.1), Projected(-2.0, 2.0), record=True, tail_from=0)


def test_projected_clips_to_the_closed_interval():
    p = Projected(-1.0, -0.5)
    assert p.done is False
    assert np.array_equal(p(np.array([-0.7, -0.7, -0.7]), np.array([1.0, -1.0, 0.1]), 0.5), [-1.0, -0.5, -0.75])


def test_check_tail_and_tail_start():
    assert check_tail("half") == 0.5 and check_tail(1.0) == 1.0 and check_tail(0.25) == 0.25
    for bad in (0.0, -0.5, 1.5, "last"):
        with pytest.raises(ValueError, match=r"tail must be 'half' or a fraction in \(0, 1\]"):
            check_tail(bad)
    assert np.array_equal(tail_start(np.array([1, 7, 10]), 0.5), [0, 3, 5])
    assert np.array_equal(tail_start(np.array([4, 10]), 0.25), [3, 7])  # floor(n (1 - q))
    assert np.array_equal(tail_start(np.array([7]), 1.0), [0])
    assert np.array_equal(tail_start(np.array([4, 10]), 0.75), [1, 2])


def test_tail_average_path_closed_form_and_range():
    it = np.array([[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]])  # K_k = k
    # tail 'half': mean over floor(n/2) < k <= n; for K_k = k that is (floor(n/2) + 1 + n)/2
    got = tail_average_path(it, [1, 2, 5], 0.5, 0.5)
    assert np.allclose(got, [[1.0, 2.0, 4.0]], rtol=0, atol=1e-15)
    assert np.allclose(tail_average_path(it, [4], 0.25, 0.0), [[4.0]], rtol=0, atol=1e-15)  # 3 < k <= 4
    assert np.allclose(tail_average_path(it, np.array([5.0]), 1.0, 0.0), [[3.0]], rtol=0, atol=1e-15)  # mean of 1..5
    for bad in ([0], [6], [2.5], [], ["a"]):
        with pytest.raises(ValueError, match=r"checkpoints must be integers in \[1, "):
            tail_average_path(it, bad, 0.5, 0.0)
    with pytest.raises(ValueError, match="record=True"):
        tail_average_path(None, [1], 0.5, 0.0)


def test_sample_gradient_batch_mean_and_unbatched_gain():
    class Rec:
        samples_used = 0

        def set_gain(self, K):
            self.K = K

        def draw(self, n):
            self.samples_used += n
            return np.arange(1.0, n + 1.0)

    s = Rec()
    o = SampleGradient(s, lambda B, K: B * K, 3, 2, False, 1, None)
    o.refill(np.array([2.0]), 2)
    assert s.K == 2.0 and o.samples_used == 6
    assert np.array_equal(o.gradient(np.array([2.0]), 0), [4.0]) and np.array_equal(o.gradient(np.array([1.0]), 1), [5.0])
    o2 = SampleGradient(s, lambda B, K: B * K, 2, 1, False, 1, None)
    o2.refill(np.array([1.0]), 1)
    assert np.array_equal(o2.gradient(np.array([1.0]), 0), [1.5])  # mean of B = (1, 2)
    o1 = SampleGradient(s, lambda B, K: B * K, 1, 2, False, 1, None)
    o1.refill(np.array([3.0]), 2)
    assert np.array_equal(o1.gradient(np.array([3.0]), 1), [6.0]) and o1.samples_used == 10


def test_gradient_oracle_defaults_one_iteration_per_refill():
    """GradientOracle's defaults: block = 1 (a refill per iteration), no samples, refill prepares nothing."""

    class Exact(GradientOracle):
        def __init__(self):
            self.nbs = []

        def refill(self, K, nb):
            super().refill(K, nb)
            self.nbs.append(nb)

        def gradient(self, K, j):
            return K + 1.0

    o = Exact()
    run = run_sgd(o, np.array([-0.5]), np.full(3, 0.5), Projected(-2.0, -0.1), record=True, tail_from=0)
    assert o.nbs == [1, 1, 1] and run.samples_used == 0 == o.samples_used
    assert np.array_equal(run.iterates[0], [-0.5, -0.75, -0.875, -0.9375])
    with pytest.raises(NotImplementedError):
        GradientOracle().gradient(np.array([1.0]), 0)

# ------------------------------------------------------------------ preliminary.py
class _ConstStream:
    """A batched stream whose samples are all ``b`` (so the naive psi at eps = 1 is a known function of K)."""

    def __init__(self, b, m):
        self.b, self.n_seeds, self.samples_used = b, m, 0

    def set_gain(self, K):
        self.K = np.array(K)

    def draw(self, n):
        self.samples_used += n
        return np.full((self.n_seeds, n), self.b)


def test_preliminary_phase_freezes_each_run_at_entry():
    """psi(b; K, 1) at B = 1 is d/dK 1/2 log((1 + K)^2 + 1) = (1 + K)/((1 + K)^2 + 1): SGD moves toward K = -1;
    a run starting inside the (closed) target has iterations 0; one that never enters has max_iter."""
    from numerics.algorithms import preliminary_phase

    stream = _ConstStream(1.0, 4)
    k0 = np.array([-0.5, -0.9, -0.8, 2.0])  # -0.9 and -0.8 are the target's end points
    r = preliminary_phase(stream, k0, target=(-0.9, -0.8), step=0.5, batch=3, max_iter=4)
    # direct loop of the same update for the runs outside
    K = k0.copy()
    entered_at = {1: 0, 2: 0}
    for t in range(1, 5):
        g = (1 + K) / ((1 + K) ** 2 + 1)
        for i in (0, 3):
            if i not in entered_at:
                K[i] = K[i] - 0.5 * g[i]
                if -0.9 <= K[i] <= -0.8:
                    entered_at[i] = t
    assert np.array_equal(r.entered, [i in entered_at for i in range(4)])
    assert np.array_equal(r.iterations, [entered_at.get(i, 4) for i in range(4)])
    assert np.allclose(r.k_entry, K, rtol=0, atol=1e-15)
    assert np.array_equal(r.samples_used, r.iterations * 3)
    assert r.samples_drawn == 3 * r.iterates.shape[1] - 3 == stream.samples_used
    assert r.target == (-0.9, -0.8) and r.step == 0.5 and r.batch == 3 and r.max_iter == 4
    assert np.array_equal(r.k0, k0)
    assert not r.entered[3] and r.iterations[3] == 4  # from 2.0 a step moves K by <= 0.25: never in 4 steps


def test_preliminary_phase_stops_when_every_run_is_inside():
    from numerics.algorithms import preliminary_phase

    stream = _ConstStream(1.0, 2)
    r = preliminary_phase(stream, [-0.85, -0.9], target=(-0.9, -0.8), step=0.5, batch=2, max_iter=10)
    assert r.entered.all() and np.array_equal(r.iterations, [0, 0]) and r.samples_drawn == 0 == stream.samples_used
    assert r.iterates.shape == (2, 1)


def test_preliminary_phase_non_finite_iterate():
    from numerics.algorithms import preliminary_phase

    with pytest.raises(ValueError, match=r"left the finite reals at t = 1 \(reduce step"):
        # B = 1e300, K = -2e-300: 1 + BK = -1, psi = B (1 + BK)/((1 + BK)^2 + 1) = -5e299; a step of 1e10 overflows
        with np.errstate(over="ignore", invalid="ignore"):
            preliminary_phase(_ConstStream(1e300, 1), -2e-300, target=(-0.9, -0.8), step=1e10, batch=1, max_iter=3)


def test_prelim_constants_grid_and_ranges():
    from scipy import integrate, optimize

    from numerics.algorithms import prelim_constants

    pc = prelim_constants(U, (-1.0, -0.6), n_grid=3)
    H = [float(numerics.hessian(U, k, 1.0)) for k in (-1.0, -0.8, -0.6)]
    assert pc.n_grid == 3 and pc.interval == (-1.0, -0.6)
    assert pc.mu1 == pytest.approx(min(H), rel=1e-13) and pc.L1 == pytest.approx(max(H), rel=1e-13)

    # k1_star = argmin J_1: the root of E[B (1 + BK)/((1 + BK)^2 + 1)] (rho = 1/2 on [1/2, 5/2]), by quad
    def dj1(k):
        return integrate.quad(lambda b: 0.5 * b * (1 + b * k) / ((1 + b * k) ** 2 + 1), 0.5, 2.5, epsabs=1e-14, epsrel=1e-13)[0]

    k1 = optimize.brentq(dj1, -1.0, -0.3, xtol=1e-14)
    assert abs(prelim_constants(U, (-1.0, -0.3)).k1_star - k1) < 1e-7
    for bad in ((-1.0, 0.0), (-1.0, 0.5)):
        with pytest.raises(ValueError, match="must not contain K = 0"):
            prelim_constants(U, bad)
    with pytest.raises(ValueError, match="n_grid"):
        prelim_constants(U, (-1.0, -0.6), n_grid=2)
    with pytest.raises(ValueError, match=r"K0_interval must lie in K_stab .* J\(-5.0\) >= 0"):
        prelim_constants(U, (-5.0, -0.6))
    with pytest.raises(ValueError, match="rho must be a numerics.Density"):
        prelim_constants("U", (-1.0, -0.6))


def test_prelim_constants_default_grid_and_open_K_stab(monkeypatch):
    """n_grid defaults to 257 gains; K_stab = {J < 0} is open: a grid gain with J = 0 exactly is refused."""
    from numerics.algorithms import preliminary, prelim_constants

    pc = prelim_constants(U, (-1.0, -0.6))
    assert pc.n_grid == 257
    H = np.asarray(numerics.hessian(U, np.linspace(-1.0, -0.6, 257), 1.0))
    assert pc.mu1 == float(H.min()) and pc.L1 == float(H.max())
    real = preliminary.cost

    def cost(rho, K, *eps):
        j = np.asarray(real(rho, K, *eps))
        return np.where(np.asarray(K) == -0.8, 0.0, j) if not eps else j

    monkeypatch.setattr(preliminary, "cost", cost)
    with pytest.raises(ValueError, match=r"K0_interval must lie in K_stab .* J\(-0.8\) >= 0"):
        prelim_constants(U, (-1.0, -0.6), n_grid=3)
    assert prelim_constants(U, (-1.0, -0.6), n_grid=4).n_grid == 4  # -0.8 is not on that grid


def test_preliminary_phase_single_iteration():
    """max_iter = 1 is valid: one SGD step, then the run is reported (entered or not)."""
    from numerics.algorithms import preliminary_phase

    r = preliminary_phase(_ConstStream(1.0, 1), -0.5, target=(-0.9, -0.8), step=0.5, batch=2, max_iter=1)
    assert r.max_iter == 1 and r.iterates.shape == (1, 2) and r.samples_drawn == 2
    assert r.k_entry[0] == pytest.approx(-0.5 - 0.5 * 0.5 / 1.25, abs=1e-15) and not r.entered[0] and r.iterations[0] == 1


def test_preliminary_phase_entry_on_the_target_end_points():
    """An iterate equal to an end point of the (closed) target has entered: the first iterate x1 from
    k0 = 1 (B = 1) is used as t_lo of one target and as t_hi of another."""
    from numerics.algorithms import preliminary_phase

    x1 = preliminary_phase(_ConstStream(1.0, 1), 1.0, target=(-0.9, -0.8), step=0.5, batch=1, max_iter=1).k_entry[0]
    for target in ((x1, x1 + 0.1), (x1 - 0.1, x1)):
        r = preliminary_phase(_ConstStream(1.0, 1), 1.0, target=target, step=0.5, batch=1, max_iter=3)
        assert r.entered[0] and r.iterations[0] == 1 and r.k_entry[0] == x1
