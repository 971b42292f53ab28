"""Exact boundaries and documented behaviour of numerics.algorithms' input checks and parameter rules
(the survivors of tools/mutate.py in numerics/algorithms/checks.py, density_known.py, density_unknown.py).

Every expected value is a closed form of the docstrings / the paper's parameter rules re-typed here,
or a documented error; the tests use tiny inputs (no long runs).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import numerics
from numerics.algorithms import algorithm1, algorithm1_parameters, algorithm2, algorithm2_parameters, checks, density_known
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
    with pytest.raises(ValueError, match=r"needs n1 \+ n\* N = .* above max_samples = 1.000e\+00"):
        algorithm2(0.05, DirectStream(D2, 6, n_seeds=2), ac, k0=-0.9, max_samples=1)  # 1 is a valid guard
    used = DirectStream(D2, 6, n_seeds=2)
    used.draw(7)  # samples drawn before the call are not counted
    assert algorithm2(0.05, used, ac, k0=-0.9).samples_used == p.total_samples
    used.draw(3)
    assert algorithm2(0.05, used, _ac(Delta_bar=1e-3), k0=-0.9).samples_used == p.n1


def test_nonnegative_clips_at_zero():
    from numerics.algorithms.density_unknown import nonnegative

    f = nonnegative(lambda b: np.asarray(b) - 1.0)
    assert np.array_equal(f(np.array([0.0, 1.0, 3.0])), [0.0, 0.0, 2.0])


def test_algorithm2_iteration_phase_is_projected_pg_with_the_kde_plugin_kernel():
    """After the KDE phase: K^{(n+1)} = Pi[K^{(n)} - (1/L0) mean psi~_{rho_hat, R}], psi~ with the pairing on the
    known support [b_min, b_max] and rho_hat = max(KDE, 0) (re-run here from the result's KDEs)."""
    from numerics.algorithms import projected_pg
    from numerics.algorithms.density_unknown import nonnegative
    from numerics.estimators.pairing import PairedKernel, PerRunEstimator

    ac = _ac()
    p = ac.parameters(0.05)
    r = algorithm2(0.05, DirectStream(D2, 6, n_seeds=2), ac, k0=-0.9)
    s2 = DirectStream(D2, 6, n_seeds=2)
    s2.draw(p.n1)
    kernels = [PairedKernel(p.eps, nonnegative(e.pdf), 0.5, 1.5, p.R) for e in r.kdes]
    run = projected_pg(s2, PerRunEstimator(kernels), np.full(2, -0.9), p.step, 0.14, ac.k_center, p.n_star, p.N,
                       support=(0.5, 1.5))
    assert np.array_equal(run.iterates, r.iterates)
    wrong = [PairedKernel(p.eps, nonnegative(e.pdf), 1.5, 1.5, p.R) for e in r.kdes]
    s3 = DirectStream(D2, 6, n_seeds=2)
    s3.draw(p.n1)
    assert not np.array_equal(projected_pg(s3, PerRunEstimator(wrong), np.full(2, -0.9), p.step, 0.14, ac.k_center,
                                           p.n_star, p.N, support=(0.5, 1.5)).iterates, r.iterates)
