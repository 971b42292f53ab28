"""Exact boundaries and documented behaviour of numerics.algorithms' input checks and parameter rules
(the survivors of tools/mutate.py in numerics/algorithms/checks.py and density_known.py).

Every expected value is a closed form of the docstrings / the paper's parameter rules re-typed here,
or a documented error; the tests use tiny inputs (no long runs).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import numerics
from numerics import basin
from numerics.algorithms import plugin
from numerics.algorithms import algorithm1, algorithm1_parameters, algorithm2, algorithm2_parameters, checks, density_known
from numerics.algorithms.driver import GradientOracle, Projected, SampleGradient, check_tail, run_sgd, tail_average_path, tail_start
from numerics.streams import ClosedLoopStream, DirectStream

D2 = numerics.paper_density("D2")


# ------------------------------------------------------------------ checks.py
def test_sample_support_given_or_rho_or_none():
    """sample_support: the given support (checked), else rho's support, else None."""
    assert checks.sample_support((0.25, 2.0), None) == (0.25, 2.0)
    assert checks.sample_support(None, D2) == D2.support == (0.5, 1.5)
    assert checks.sample_support(None, None) is None


def test_check_k0_interval_is_closed():
    """k0 in the closed N_delta = [lo, hi]: both end points are accepted, the next floats are not."""
    lo, hi = -1.0, -0.8
    assert np.array_equal(checks.check_k0([lo, hi], 2, (lo, hi), None), [lo, hi])
    above = math.nextafter(hi, 0.0)
    with pytest.raises(ValueError, match=rf"k0 must lie in N_delta = \[-1.0, -0.8\], got {above!r}"):
        checks.check_k0(above, 1, (lo, hi), None)
    below = math.nextafter(lo, -2.0)
    with pytest.raises(ValueError, match=rf"got {below!r}"):
        checks.check_k0([below], 1, (lo, hi), None)


def test_check_k0_names_the_first_gain_outside():
    with pytest.raises(ValueError, match=r"got -0.5$"):
        checks.check_k0([-0.9, -0.5, -0.3], 3, (-1.0, -0.8), None)


def test_check_k0_cost_zero_is_outside_K_stab(monkeypatch):
    """K_stab = {J < 0} is open: a gain with J(K) = 0 exactly is refused (def:stab_reg)."""
    monkeypatch.setattr(checks, "cost", lambda rho, k: np.where(np.asarray(k) == -0.5, 0.0, -1.0))
    assert np.array_equal(checks.check_k0([-0.9, -0.7], 2, None, D2), [-0.9, -0.7])
    with pytest.raises(ValueError, match=r"k0 = -0.5 is outside the stabilizing region .* J\(-0.5\) = 0.0 >= 0"):
        checks.check_k0([-0.9, -0.5], 2, None, D2)


def test_check_k0_real_cost_boundary():
    """J(K) > 0 for K far beyond the pole region of D2 (K = -3: |1 + K b| >= 0.5 ... 3.5) is refused."""
    with pytest.raises(ValueError, match=r"k0 = -3.0 is outside the stabilizing region"):
        checks.check_k0(-3.0, 1, None, D2)


def test_block_iterations_default_and_limits():
    """DirectStream: DEFAULT_BLOCK_SAMPLES // batch iterations (at least 1); gain-dependent streams: 1."""
    direct = DirectStream(D2, 0)
    assert checks.DEFAULT_BLOCK_SAMPLES == 4096  # the documented block: 4096 iterations at mini-batch 1
    assert checks.block_iterations(direct, None, 1) == 4096
    assert checks.block_iterations(direct, None, 3) == 4096 // 3
    assert checks.block_iterations(direct, None, 4097) == 1  # batch above the block -> 1, not 0
    loop = ClosedLoopStream(D2, 2.0, -0.9, 0)
    assert checks.block_iterations(loop, None, 1) == 1
    assert checks.block_iterations(loop, 1, 1) == 1  # block = 1 is allowed for a gain-dependent stream
    with pytest.raises(ValueError, match=r"block must be 1 for a gain-dependent stream .* got block = 2"):
        checks.block_iterations(loop, 2, 1)
    assert checks.block_iterations(direct, 7, 5) == 7


def test_validated_block_shape_message():
    with pytest.raises(ValueError, match=r"stream.draw\(6\) returned shape \(5,\), expected \(6,\)"):
        checks.validated_block(np.ones(5), 1, 2, 3, False, None)
    with pytest.raises(ValueError, match=r"expected \(2, 6\)"):
        checks.validated_block(np.ones((2, 5)), 2, 3, 2, True, None)
    out = checks.validated_block(np.arange(12.0).reshape(2, 6), 2, 3, 2, True, None)
    assert out.shape == (2, 3, 2) and out[1, 2, 1] == 11.0


def _fake_constants(sigma_sq):
    return SimpleNamespace(delta=0.14, mu0=5.0, L0=30.0, cb_bar_sup=5.0, sigma_star_sq=sigma_sq, k_star=-0.9276935052366928)


def test_default_max_samples_is_1e8():
    """The default guard refuses n* N > 10^8 per run (DEFAULT_MAX_SAMPLES), before any sampling.

    At eta = 0.01, mu0 = 5, L0 = 30, delta = 0.14: n* = ceil(6 log(3 * 30 * 0.14^2 / 0.02)) = 27 and
    N = ceil(3 sigma^2 / (2 * 5 * 0.01)) = ceil(30 sigma^2).
    """
    assert checks.DEFAULT_MAX_SAMPLES == 10**8
    sig = 3703704.0 / 30.0 - 1e-6  # N = 3703704 -> n* N = 100000008 > 1e8
    n = int(math.ceil(3.0 * sig / (2.0 * 5.0 * 0.01)))
    assert n == 3703704 and 27 * n == 100000008
    with pytest.raises(ValueError, match=r"needs n\* N = 27 x 3703704 = 1.000e\+08 samples .* above max_samples = 1.000e\+08"):
        algorithm1(D2, 0.01, object(), delta=0.14, k0=-0.9, constants=_fake_constants(sig))


# ------------------------------------------------------------------ density_known.py
def test_algorithm1_parameters_zero_iterations_and_delta_bar():
    """n* = max(0, ceil((L0/mu0) log(3 L0 delta^2 / (2 eta)))) = 0 when 3 L0 delta^2 / 2 <= eta;
    delta_bar = L0 delta^2 / 2 (exact at delta = 1/4: 30 / 32 = 0.9375)."""
    p = algorithm1_parameters(0.1, mu0=1.0, L0=0.5, cb_bar=1.0, sigma_sq=1.0, delta=0.25)
    assert p.n_star == 0 and p.total_samples == 0 and p.N == 15  # ceil(3 / 0.2)
    assert p.delta_bar == 0.5 * 0.0625 / 2.0
    q = algorithm1_parameters(0.01, mu0=5.0, L0=30.0, cb_bar=5.0, sigma_sq=1.5, delta=0.25)
    assert q.delta_bar == 0.9375 and q.step == 1.0 / 30.0 and q.total_samples == q.N * q.n_star == 45 * q.n_star


def _constants(delta, k_star=-1.0, mu0=1.0, L0=0.01):
    return SimpleNamespace(delta=delta, mu0=mu0, L0=L0, cb_bar_sup=5.0, sigma_star_sq=1.0, k_star=k_star)


def test_algorithm1_zero_iterations_returns_k0_without_sampling():
    """n* = 0: K_hat = k0 with no sample drawn; max_samples = 1 is a valid guard (>= 1)."""
    stream = DirectStream(D2, 0, n_seeds=2)
    r = algorithm1(D2, 0.1, stream, delta=0.25, k0=[-1.1, -0.9], constants=_constants(0.25), max_samples=1)
    assert r.params.n_star == 0 and r.samples_used == 0 and stream.samples_used == 0
    assert np.array_equal(r.k_hat, [-1.1, -0.9]) and np.array_equal(r.k_tail_average, [-1.1, -0.9])
    assert r.iterates.shape == (2, 1) and np.array_equal(r.iterates[:, 0], [-1.1, -0.9])
    assert r.k_center == -1.0 and r.interval == (-1.25, -0.75)
    r2 = algorithm1(D2, 0.1, DirectStream(D2, 0, n_seeds=2), delta=0.25, k0=-1.0, constants=_constants(0.25), record=False)
    assert r2.iterates is None and np.array_equal(r2.k_hat, [-1.0, -1.0])


def test_algorithm1_constants_delta_tolerance_boundary():
    """constants.delta may differ from delta by at most 1e-12 delta (relative): equal to it is accepted."""
    delta = 0.9094947017729282
    c_delta = 0.9094947017738377
    assert abs(c_delta - delta) == 1e-12 * delta  # = 2^-40 exactly
    r = algorithm1(D2, 0.5, DirectStream(D2, 0), delta=delta, k0=-1.0, constants=_constants(c_delta))
    assert r.params.n_star == 0
    with pytest.raises(ValueError, match=r"constants were computed for delta = 0.1400000000014, but delta = 0.14$"):
        algorithm1(D2, 0.5, DirectStream(D2, 0), delta=0.14, k0=-1.0, constants=_constants(0.14 + 1.4e-12))
    off = 0.14 * (1.0 + 1.2e-12)  # 1.2e-12 relative: just outside the 1e-12 tolerance
    with pytest.raises(ValueError, match=r"constants were computed for delta"):
        algorithm1(D2, 0.5, DirectStream(D2, 0), delta=0.14, k0=-1.0, constants=_constants(off))


def test_algorithm1_max_samples_is_inclusive():
    """n* N == max_samples runs (the guard refuses only n* N > max_samples)."""
    c = SimpleNamespace(delta=0.14, mu0=5.0, L0=30.0, cb_bar_sup=5.0, sigma_star_sq=1.5, k_star=-0.9276935052366928)
    stream = DirectStream(D2, 3, n_seeds=2)
    r = algorithm1(D2, 0.01, stream, delta=0.14, k0=-0.9, constants=c, max_samples=27 * 45)
    assert (r.params.n_star, r.params.N) == (27, 45) and r.samples_used == 27 * 45 == stream.samples_used
    with pytest.raises(ValueError, match=r"27 x 45 = 1.215e\+03 samples .* above max_samples = 1.214e\+03"):
        algorithm1(D2, 0.01, DirectStream(D2, 3, n_seeds=2), delta=0.14, k0=-0.9, constants=c, max_samples=27 * 45 - 1)


def test_newton_density_known_passes_its_documented_defaults(monkeypatch):
    """Default tol = 1e-13 (the docstring: the PV gradient's rounding floor) and max_iter = 50."""
    seen = {}

    def fake(rho, k, **kw):
        seen.update(kw, k=k)
        return "result"

    monkeypatch.setattr(density_known, "newton_pv", fake)
    assert density_known.newton_density_known(D2, -0.9) == "result"
    assert seen == {"tol": 1e-13, "max_iter": 50, "k": -0.9}


# ------------------------------------------------------------------ basin.py (closed forms on a uniform density)
#: U[1/2, 5/2]: rho = 1/2, rho' = 0, so h' = (b rho)' = 1/2 and every constant of the basin has a closed form
U = numerics.uniform(0.5, 2.5)


def test_pole_margin_and_bias_coefficient_closed_forms():
    """tau(K) = min(b_sing - b_min, b_max - b_sing) (negative outside); C_b(K) = pi rho(b_sing)/|K|."""
    assert basin.pole_margin(U, -1.0 / 0.8) == pytest.approx(0.3, abs=1e-15)  # near the left edge
    assert basin.pole_margin(U, -1.0 / 2.0) == pytest.approx(0.5, abs=1e-15)  # near the right edge
    assert basin.pole_margin(U, -1.0 / 3.0) == pytest.approx(-0.5, abs=1e-15)  # pole outside
    assert basin.bias_coefficient(U, -1.25) == pytest.approx(math.pi * 0.5 / 1.25, rel=1e-15)


def _sigma_bound_uniform(K):
    """eq. (sigma2_bound) on U[1/2, 5/2]: M_S = (1/2)/(|K| 1/2) = 1/|K|, Pr(S_K) = 2 tau/2 = tau,
    sup_{A_K} |b/(1 + bK)| = |edge|/(|K| tau) at the inner edge of A_K (on the far side)."""
    bs = -1.0 / K
    tau = min(bs - 0.5, 2.5 - bs)
    edge = bs - tau if (bs - 0.5) > (2.5 - bs) else bs + tau
    return tau / K**2 + (edge / (abs(K) * tau)) ** 2


@pytest.mark.parametrize("bs", [0.8, 1.2, 2.0, 2.3])
def test_sigma_star_sq_bound_closed_form(bs):
    K = -1.0 / bs
    assert basin.sigma_star_sq_bound(U, K)[0] == pytest.approx(_sigma_bound_uniform(K), rel=1e-12)


def test_sigma_star_sq_bound_symmetric_pole_and_edges():
    """Pole at the midpoint: A_K is empty (sup term 0), S_K is the whole support (Pr = 1)."""
    assert basin.sigma_star_sq_bound(U, -1.0 / 1.5)[0] == pytest.approx(1.5**2 * 1.0, rel=1e-12)
    for bs in (0.5, 2.5, 3.0):  # pole on an edge or outside: not Case 1
        with pytest.raises(ValueError, match="strictly inside the support"):
            basin.sigma_star_sq_bound(U, -1.0 / bs)


def test_local_constants_closed_forms_on_uniform():
    """On U[1/2, 5/2] the Hessian is monotone on N_delta (mu0 at K* - delta, L0 at K* + delta);
    C_b_bar = pi (1/2)/|K* + delta|; tau_basin at K* + delta; sigma_star^2 at K* + delta."""
    d = 0.05
    c = basin.local_constants(U, d)
    ks = numerics.k_star(U).k_star
    lo, hi = ks - d, ks + d
    assert c.k_star == ks and c.delta == d and c.eps0 == 0.0 and c.rho_name == U.name
    assert c.mu0 == pytest.approx(float(numerics.hessian(U, lo)), rel=1e-12) and c.mu0_at == (lo, 0.0)
    assert c.L0 == pytest.approx(float(numerics.hessian(U, hi)), rel=1e-12) and c.L0_at == (hi, 0.0)
    assert c.condition_number == c.L0 / c.mu0
    assert c.tau_kstar == pytest.approx(min(-1.0 / ks - 0.5, 2.5 + 1.0 / ks), rel=1e-14)
    assert c.tau_basin == pytest.approx(2.5 + 1.0 / hi, rel=1e-14)
    assert c.cb_bar_sup == pytest.approx(math.pi * 0.5 / abs(hi), rel=1e-14)
    assert c.cb_bar_kstar == pytest.approx(math.pi * 0.5 / abs(ks), rel=1e-14)
    assert c.sigma_star_sq == pytest.approx(_sigma_bound_uniform(hi), rel=1e-12)
    assert c.sigma_star_sq_kstar == pytest.approx(_sigma_bound_uniform(ks), rel=1e-12)
    assert c.pl_holds is True


def test_local_constants_delta_range_is_open():
    """delta < d_max = min(K* + 1/b_min, -1/b_max - K*): d_max itself is refused."""
    ks = numerics.k_star(U).k_star
    dmax = min(ks + 1.0 / 0.5, -1.0 / 2.5 - ks)
    with pytest.raises(ValueError, match=r"delta must lie in \(0, 0.108025\) for uniform"):
        basin.local_constants(U, dmax)
    assert basin.local_constants(U, dmax * (1 - 1e-9)).delta < dmax


# ------------------------------------------------------------------ density_unknown.py
def _a2(eta=1 / 16, **kw):
    args = dict(s=2, c_R=1.0, c_1=1.0, C_sigma=1.0, mu0=1.0, L0=2.0, cb_bar=1.0, tau=2.0, delta=0.5, k_center=-1.0)
    args.update(kw)
    return algorithm2_parameters(eta, **args)


def test_algorithm2_parameters_exact_at_eta_one_sixteenth():
    """eta = 2^-4, s = 2: R = eta^(1/4) = 1/2, eps = eta/4, n1 = ceil(eta^(-5/4)) = 32,
    N = ceil(2/(R eta)) = 64, Delta_bar = L0 delta^2/2 = 1/4, n* = ceil(2 log 16) = 6, n1 + n* N = 416."""
    p = _a2()
    assert (p.R, p.eps, p.n1, p.N, p.n_star, p.step, p.Delta_bar) == (0.5, 1 / 64, 32, 64, 6, 0.5, 0.25)
    assert p.total_samples == 32 + 6 * 64 and p.eps_le_KR is True
    assert (p.eta, p.s, p.c_R, p.c_1, p.C_sigma, p.mu0, p.L0, p.cb_bar, p.tau, p.delta) == (
        1 / 16, 2, 1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 2.0, 0.5)
    assert _a2(k_center=None).eps_le_KR is None


def test_algorithm2_parameters_branches():
    assert _a2(tau=0.6).R == 0.3  # R = min(c_R eta^(1/(2s)), tau/2): the tau/2 branch
    assert _a2(c_R=3.0, C_sigma=0.75, mu0=4.0).R == 1.0 and _a2(c_R=3.0, C_sigma=0.75, mu0=4.0).N == 6  # 1.5/(4 * 1/16)
    assert _a2(Delta_bar=1.0).n_star == math.ceil(2.0 * math.log(64.0)) and _a2(Delta_bar=1.0).Delta_bar == 1.0
    z = _a2(Delta_bar=0.01)  # 4 Delta_bar <= eta: the initial gap already meets eta/4 -> n* = 0
    assert z.n_star == 0 and z.total_samples == z.n1 == 32
    # eps <= (|k_center| - delta) R with equality: eps = 1/64 = (1/32)(1/2)
    assert _a2(k_center=-(0.5 + 1 / 32)).eps_le_KR is True
    assert _a2(k_center=-(0.5 + 1 / 64)).eps_le_KR is False
    p3 = _a2(s=3, eta=2.0**-6)  # odd s: R = c_R eta^(1/6) = 1/2, n1 = ceil(eta^(-7/6)) ~ 2^7
    assert p3.R == pytest.approx(0.5, rel=1e-15) and p3.n1 == math.ceil((2.0**-6) ** (-7 / 6)) in (128, 129)


def test_algorithm2_parameters_refuse_bad_constants():
    with pytest.raises(ValueError, match="s"):
        _a2(s=1)
    for name in ("c_R", "c_1", "C_sigma", "mu0", "cb_bar", "tau", "delta", "Delta_bar"):
        with pytest.raises(ValueError, match=name.split("_")[0]):
            _a2(**{name: 0.0})


def _ac(**kw):
    from numerics.algorithms import Algorithm2Constants

    args = dict(s=2, support=D2.support, delta=0.14, k_center=-0.9276935052366928, c_R=0.6, c_1=0.5, c_h=1.0,
                C_sigma=1.0, mu0=6.96, L0=31.3, cb_bar=4.96, tau=0.422)
    args.update(kw)
    return Algorithm2Constants(**args)


def test_algorithm2_zero_iterations_returns_k0_after_the_kde_phase():
    """n* = 0 (4 Delta_bar <= eta): K_hat = k0; only the n1 KDE-phase samples are drawn; the KDE has
    h = c_h sd (log n1/n1)^(1/(2s+1)) and order s (s + 1 for odd s)."""
    from numerics.kde import algorithm2_bandwidth

    for s, order in ((2, 2), (3, 4)):
        ac = _ac(s=s, Delta_bar=1e-3)
        stream = DirectStream(D2, 4, n_seeds=2)
        r = algorithm2(0.05, stream, ac, k0=[-0.95, -0.9])
        p = r.params
        assert p.n_star == 0 and r.samples_used == p.n1 == stream.samples_used == p.total_samples
        assert np.array_equal(r.k_hat, [-0.95, -0.9]) and np.array_equal(r.k_tail_average, [-0.95, -0.9])
        assert r.iterates.shape == (2, 1) and np.array_equal(r.k0, [-0.95, -0.9])
        X = DirectStream(D2, 4, n_seeds=2).draw(p.n1)
        assert np.array_equal(r.h, [algorithm2_bandwidth(X[i], s, 1.0) for i in range(2)])
        assert all(e.s == order for e in r.kdes) and r.kde_meets_rtol == all(e.meets_rtol for e in r.kdes)
        assert r.k_center == ac.k_center and r.interval == (ac.k_center - 0.14, ac.k_center + 0.14)
    r = algorithm2(0.05, DirectStream(D2, 4, n_seeds=2), _ac(Delta_bar=1e-3), k0=-0.9, record=False)
    assert r.iterates is None


def test_algorithm2_max_samples_is_inclusive_and_counts_the_kde_phase():
    ac = _ac()
    p = ac.parameters(0.05)
    stream = DirectStream(D2, 6, n_seeds=2)
    r = algorithm2(0.05, stream, ac, k0=-0.9, max_samples=p.total_samples)
    assert r.samples_used == p.n1 + p.n_star * p.N == stream.samples_used
    assert r.iterates.shape == (2, p.n_star + 1) and np.array_equal(r.k_hat, r.iterates[:, -1])
    with pytest.raises(ValueError, match=rf"needs n1 \+ n\* N = {p.n1} \+ {p.n_star} x {p.N} = "):
        algorithm2(0.05, DirectStream(D2, 6, n_seeds=2), ac, k0=-0.9, max_samples=p.total_samples - 1)
    algorithm2(0.05, DirectStream(D2, 6, n_seeds=2), _ac(Delta_bar=1e-3), k0=-0.9, max_samples=p.n1)


def test_nonnegative_clips_at_zero():
    from numerics.algorithms.density_unknown import nonnegative

    f = nonnegative(lambda b: np.asarray(b) - 1.0)
    assert np.array_equal(f(np.array([0.0, 1.0, 3.0])), [0.0, 0.0, 2.0])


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


def test_run_sgd_stops_when_the_update_is_done():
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


# ------------------------------------------------------------------ plugin.py
def test_mle_plugin_schedule_floor_of_one_iteration():
    """n* = max(1, ceil(c_iter log(1/eta))): at eta near 1 the log term is < 1 and n* = 1."""
    assert plugin.mle_plugin_schedule(0.999, c_1=0.999, c_N=0.4995, c_iter=1.0, R=0.5) == (1, 1, 1)
    assert plugin.mle_plugin_schedule(0.5, c_1=3.0, c_N=0.25, c_iter=2.0, R=0.25) == (6, 2, 2)  # ceil(2 log 2) = 2


def _mle(**kw):
    args = dict(support=D2.support, delta=0.14, k_center=-0.9276935052366928, k0=-0.9, c_R=0.2, c_1=1.0, c_N=0.01,
                c_iter=1.0, L0=31.3, cb_bar=5.0, tau=0.4)
    args.update(kw)
    return plugin.mle_plugin(0.05, DirectStream(D2, 8, n_seeds=2), **args)


def test_mle_plugin_small_run_fields():
    """n1 = ceil(c_1/eta) = 20 samples -> Beta MLE per run; then n* = ceil(log 20) = 3 iterations of
    N = ceil(c_N/(R eta)) = 1 sample; R = c_R = tau/2 is allowed; eps = eta/(4 C_b_bar), step 1/L0."""
    import scipy.stats

    r = _mle()
    assert (r.n1, r.N, r.n_star) == (20, 1, 3) and r.R == 0.2 and r.eps == 0.05 / 20.0 and r.step == 1.0 / 31.3
    assert r.samples_used == 20 + 3 and r.iterates.shape == (2, 4) and np.array_equal(r.k_hat, r.iterates[:, -1])
    X = DirectStream(D2, 8, n_seeds=2).draw(20)
    for i in range(2):
        a, b, _, _ = scipy.stats.beta.fit(X[i], floc=0.5, fscale=1.0)
        assert (r.a_hat[i], r.b_hat[i]) == (a, b)
    assert r.eta == 0.05 and r.k_center == -0.9276935052366928 and r.interval == (r.k_center - 0.14, r.k_center + 0.14)
    with pytest.raises(ValueError, match=r"R = c_R must lie in \(0, tau/2\] = \(0, 0.2\], got 0.20000000000000004"):
        _mle(c_R=math.nextafter(0.2, 1.0))
    with pytest.raises(ValueError, match="n1"):
        _mle(c_1=0.05)  # n1 = 1: no fit from one sample


def test_plugin_pv_gradient_and_hessian_of_a_uniform_kde_like_density():
    """On the known support with rho_hat = 1/2 on [1/2, 5/2] (the uniform), F(K) = PV int b/2 /(1 + bK) db
    = (1/(2K)) [b - log|1 + bK|/K]_{1/2}^{5/2} and dF/dK its derivative (closed forms)."""

    class Flat:
        h = 0.05

        @staticmethod
        def pdf(b):
            return np.where((np.asarray(b) >= 0.5) & (np.asarray(b) <= 2.5), 0.5, 0.0)

        @staticmethod
        def dpdf(b):
            return np.zeros_like(np.asarray(b, dtype=float))

    def F(k):
        prim = lambda b: b / k - math.log(abs(1 + b * k)) / k**2  # noqa: E731
        return 0.5 * (prim(2.5) - prim(0.5))

    for k in (-1.0, -0.6):
        assert float(plugin.plugin_pv_gradient(Flat, k, (0.5, 2.5))[0]) == pytest.approx(F(k), abs=1e-9)
        d = 1e-5
        fd = (F(k + d) - F(k - d)) / (2 * d)
        assert float(plugin.plugin_pv_hessian(Flat, k, (0.5, 2.5))[0]) == pytest.approx(fd, rel=1e-6)


def test_plug_and_solve_root_selection(monkeypatch):
    """Roots: exact zeros on the scan grid and Brent on every sign change; k_hat = the root closest to k_warm;
    no root -> found False and k_hat = the scan point of smallest |F|."""
    x = D2.sample(np.random.default_rng(1), 200)
    roots = {"r": (-0.95, -0.85)}
    monkeypatch.setattr(plugin, "plugin_pv_gradient",
                        lambda est, K, dom: np.prod([np.atleast_1d(np.asarray(K, float)) - r for r in roots["r"]], axis=0))
    monkeypatch.setattr(plugin, "plugin_pv_hessian", lambda est, K, dom: np.atleast_1d(np.asarray(K, float)) * 0 + 7.0)
    si = (-1.0, -0.8)
    r = plugin.plug_and_solve(x, 2, D2.support, -0.86, search_interval=si, n_scan=4)  # grid -1, -0.933, -0.867, -0.8
    assert r.found[0] and r.n_roots[0] == 2 and r.k_hat[0] == pytest.approx(-0.85, abs=1e-13)
    assert r.hessian[0] == 7.0 and r.residual[0] < 1e-13
    r = plugin.plug_and_solve(x, 2, D2.support, -0.99, search_interval=si, n_scan=4)
    assert r.k_hat[0] == pytest.approx(-0.95, abs=1e-13)
    roots["r"] = (-0.9,)  # an exact zero on the grid -1, -0.9, -0.8 (and no sign change next to it is double-counted)
    r = plugin.plug_and_solve(x, 2, D2.support, -0.8, search_interval=si, n_scan=3)
    assert r.found[0] and r.n_roots[0] == 1 and r.k_hat[0] == -0.9 and r.residual[0] == 0.0
    roots["r"] = (-0.5, -0.4)  # F > 0 on the interval, smallest at its right end
    r = plugin.plug_and_solve(x, 2, D2.support, -0.9, search_interval=si, n_scan=5)
    assert not r.found[0] and r.n_roots[0] == 0 and r.k_hat[0] == -0.8
    assert r.residual[0] == pytest.approx(0.3 * 0.4, rel=1e-14)


def test_plug_and_solve_inputs_and_fields():
    x = D2.sample(np.random.default_rng(3), (2, 300))
    si = (-1.0, -0.75)
    r = plugin.plug_and_solve(x, 3, D2.support, -0.92, search_interval=si, domain="support", n_scan=2)
    assert r.n1 == 300 and r.s == 3 and r.domain == "support" and r.search_interval == si
    assert all(e.s == 4 for e in r.kdes) and r.k_hat.shape == (2,) and r.h.shape == (2,)
    one = plugin.plug_and_solve(x[0], 3, D2.support, -0.92, search_interval=si, domain="support", n_scan=2)
    assert one.k_hat.shape == (1,) and one.k_hat[0] == r.k_hat[0]
    with pytest.raises(ValueError, match=r"sample must have shape \(n1,\) or \(n_runs, n1\), got \(1, 2, 300\)"):
        plugin.plug_and_solve(x[None], 2, D2.support, -0.92, search_interval=si)
    with pytest.raises(ValueError, match=r"sample must lie in the support \[0.5, 1.5\], got 1.75"):
        plugin.plug_and_solve(np.array([1.0, 1.75, 0.25]), 2, D2.support, -0.92, search_interval=si)
    with pytest.raises(ValueError, match="n_scan"):
        plugin.plug_and_solve(x, 2, D2.support, -0.92, search_interval=si, n_scan=1)
    with pytest.raises(ValueError, match=r"domain must be 'kde' or 'support', got 'both'"):
        plugin.plug_and_solve(x, 2, D2.support, -0.92, search_interval=si, domain="both")
    edge = plugin.plug_and_solve(np.array([0.5, 1.5, 1.0]), 2, D2.support, -0.92, search_interval=si, n_scan=2)
    assert edge.n1 == 3  # samples on the support's end points are inside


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


def test_local_constants_scan_grids():
    """The scans behind the constants: sigma_star^2 is the max of eq. (sigma2_bound) over the GRID = 161
    gains of N_delta (not refined -- on D2 the bound diverges where the pole reaches the support's
    midpoint b = 1, K = -1 in N_delta, so the reported sup depends on that grid); mu0, L0 scan eps over
    0 and EPS_GRID = 24 geometric values in [1e-6 eps0, eps0]."""
    assert (basin.GRID, basin.EPS_GRID) == (161, 24)
    c = numerics.local_constants(D2, 0.14)
    Kg = np.linspace(c.k_star - 0.14, c.k_star + 0.14, 161)
    assert c.sigma_star_sq == float(np.max(basin.sigma_star_sq_bound(D2, Kg)))
    ce = basin.local_constants(U, 0.05, eps0=1e-2)
    grid = np.concatenate([[0.0], np.geomspace(1e-8, 1e-2, 24)])
    assert ce.L0_at[1] in grid and ce.mu0_at[1] in grid and 0.0 < ce.L0_at[1] < 1e-2
