"""Algorithms of sections 5-6 and SM2: Robbins--Monro, projected PG, Algorithms 1/2, MLE plug-in,
plug-and-solve's input checks, preliminary phase (numerics.algorithms; plug-and-solve and the MLE
plug-in themselves in test_plug_and_solve.py).

References: the library estimators numerics.estimators.paired_psi / plugin_paired_psi / naive_psi
(for the fast estimators), the parameter formulas of the paper re-typed here with math/fractions,
direct loops (tail averages), estimator_moments (variance of the PR average) and K* from numerics.k_star.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import numerics
from numerics.algorithms import (
    algorithm1,
    algorithm1_parameters,
    naive_estimator,
    naive_pg,
    paired_estimator,
    plugin_estimator,
    prelim_constants,
    preliminary_phase,
    projected_pg,
    robbins_monro,
)
from numerics.estimators import estimator_moments, naive_psi, paired_psi, plugin_paired_psi
from numerics.algorithms import (
    SECTION6_ALG2_CONSTANTS,
    Algorithm2Constants,
    algorithm2,
    algorithm2_parameters,
    mle_plugin,
    plug_and_solve,
)
from numerics.streams import ClosedLoopStream, DirectStream

D2 = numerics.paper_density("D2")
KS2 = numerics.k_star(D2)
C2 = numerics.local_constants(D2, 0.14)
DELTA = 0.14

#: ClosedLoopStream recovers B to ~1e-15 relative (numerics.closed_loop); over 500 contracting RM steps
#: the trajectories then agree to far below this.
CLOSED_LOOP_TOL = 1e-12
#: cumulative-sum tail average vs a direct mean: rounding of sums of <= 2e3 terms of size <= delta.
TAIL_TOL = 1e-13
#: MSE of the PR tail average vs its asymptotic value 2 sigma^2/(H^2 n) (last half = n/2 iterates):
#: at n = 2e4 the ratio is O(1); 4x covers the 60-seed chi-square spread (sd ~ 18%) and the transient.
RM_MSE_FACTOR = 4.0


def _gap(K):
    return np.asarray(numerics.cost(D2, K)) - KS2.j_star


# ------------------------------------------------------------------ fast estimators
@given(st.floats(-1.9, -0.7), st.floats(1e-8, 1.0), st.integers(0, 2**31))
def test_fast_estimators_bit_identical_to_library(k, eps, seed):
    rng = np.random.default_rng(seed)
    B = D2.sample(rng, (6, 9))
    K = np.full((6, 1), k) + rng.uniform(-0.05, 0.05, (6, 1))
    assert np.array_equal(paired_estimator(D2, eps)(B, K), paired_psi(B, K, eps, D2))
    assert np.array_equal(naive_estimator(eps)(B, K), naive_psi(B, K, eps))
    R = rng.uniform(0.01, 0.3)
    assert np.array_equal(plugin_estimator(D2.pdf, R, D2, eps)(B, K), plugin_paired_psi(B, K, eps, D2.pdf, R, D2))


# ------------------------------------------------------------------ projection
@given(st.floats(-1.6, -0.6), st.floats(0.01, 0.3), st.floats(0.0, 1.0), st.floats(1e-6, 1e-1))  # N_delta inside K_stab(D1)
def test_projection_keeps_iterates_in_N_delta(kc, delta, u, step):
    d1 = numerics.paper_density("D1")
    lo, hi = kc - delta, kc + delta
    k0 = lo + u * (hi - lo)
    # naive psi at eps = 1e-6 makes steps of size up to step/eps: the projection must catch them
    r = naive_pg(DirectStream(d1, 3, n_seeds=5), 1e-6, k0, step, delta, kc, 40, 3)
    assert np.all(r.iterates >= lo) and np.all(r.iterates <= hi)
    rm = robbins_monro(DirectStream(d1, 4, n_seeds=5), naive_estimator(1e-6), k0, 1e-3, delta, kc, 40)
    assert np.all(rm.iterates >= lo) and np.all(rm.iterates <= hi)


# ------------------------------------------------------------------ tail averages
def test_tail_average_path_matches_direct_mean():
    r = robbins_monro(DirectStream(D2, 11, n_seeds=3), paired_estimator(D2, 1e-5), KS2.k_star + 0.05, C2.mu0, DELTA,
                      KS2.k_star, 2001)
    cps = [1, 2, 3, 10, 11, 999, 2000, 2001]
    path = r.tail_average_path(cps)
    for j, n in enumerate(cps):
        direct = r.iterates[:, n // 2 + 1 : n + 1].mean(axis=1)  # floor(n/2) < k <= n
        np.testing.assert_allclose(path[:, j], direct, rtol=0, atol=TAIL_TOL)
    np.testing.assert_allclose(r.k_tail_average, path[:, -1], rtol=0, atol=TAIL_TOL)
    norec = robbins_monro(DirectStream(D2, 11, n_seeds=3), paired_estimator(D2, 1e-5), KS2.k_star + 0.05, C2.mu0, DELTA,
                          KS2.k_star, 2001, record=False)
    np.testing.assert_allclose(norec.k_tail_average, r.k_tail_average, rtol=0, atol=TAIL_TOL)
    assert np.array_equal(norec.k_final, r.k_final)
    with pytest.raises(ValueError, match="record=True"):
        norec.tail_average_path([10])
    with pytest.raises(ValueError, match="checkpoints"):
        r.tail_average_path([0])


def test_robbins_monro_step_rule_and_counts():
    # one seed, a deterministic "estimator" g = 1: K_n = k0 - sum_{j<n} 2/(mu0 (j + 50)) until projected
    st_ = DirectStream(D2, 0, n_seeds=2)
    r = robbins_monro(st_, lambda B, K: np.ones_like(B), KS2.k_star, 100.0, DELTA, KS2.k_star, 30)
    expect = KS2.k_star - np.concatenate([[0.0], np.cumsum([2.0 / (100.0 * (j + 50)) for j in range(30)])])
    np.testing.assert_allclose(r.iterates[0], np.maximum(expect, KS2.k_star - DELTA), rtol=0, atol=1e-15)
    assert r.samples_used == 30 and st_.samples_used == 30
    rb = robbins_monro(DirectStream(D2, 0, n_seeds=2), lambda B, K: np.ones_like(B), KS2.k_star, 100.0, DELTA,
                       KS2.k_star, 7, batch=4)
    assert rb.samples_used == 28


# ------------------------------------------------------------------ reproducibility
def _runs(seed):
    ks = KS2.k_star
    est = paired_estimator(D2, 1e-5)
    out = [
        robbins_monro(DirectStream(D2, seed, n_seeds=4), est, ks + 0.05, C2.mu0, DELTA, ks, 300).iterates,
        projected_pg(DirectStream(D2, seed, n_seeds=4), est, ks + 0.05, 1 / C2.L0, DELTA, ks, 10, 20).iterates,
        naive_pg(DirectStream(D2, seed, n_seeds=4), 1e-3, ks + 0.05, 1e-3, DELTA, ks, 10, 20).iterates,
        algorithm1(D2, 5e-2, DirectStream(D2, seed, n_seeds=4), delta=DELTA, k0=ks + 0.05, constants=C2,
                   sigma_sq=1.5).iterates,
        algorithm2(5e-2, DirectStream(D2, seed, n_seeds=3), s=2, support=D2.support, delta=DELTA, k_center=ks,
                   k0=ks + 0.05, c_R=0.6, c_1=0.5, c_h=1.0, C_sigma=1.0, mu0=C2.mu0, L0=C2.L0, cb_bar=C2.cb_bar_kstar,
                   tau=C2.tau_kstar).iterates,
        mle_plugin(5e-2, DirectStream(D2, seed, n_seeds=3), support=D2.support, delta=DELTA, k_center=ks, k0=ks + 0.05,
                   c_R=0.2, c_1=5.0, c_N=0.3, c_iter=4.5, L0=C2.L0, cb_bar=C2.cb_bar_kstar, tau=C2.tau_kstar).iterates,
        preliminary_phase(DirectStream(D2, seed, n_seeds=4), -1.3, target=(ks - DELTA, ks + DELTA), step=0.2,
                          batch=5, max_iter=200).iterates,
        plug_and_solve(D2.sample(np.random.default_rng(seed), (2, 500)), 2, D2.support, ks,
                       search_interval=(ks - DELTA, ks + DELTA)).k_hat,
        robbins_monro(ClosedLoopStream(D2, 1.0, ks + 0.05, seed, n_seeds=3), est, ks + 0.05, C2.mu0, DELTA, ks, 50).iterates,
    ]
    return out


def test_same_seed_bit_identical_and_seed_matters():
    a, b, c = _runs(5), _runs(5), _runs(6)
    for x, y, z in zip(a, b, c):
        assert np.array_equal(x, y)
        assert not np.array_equal(x, z)


def test_closed_loop_stream_matches_direct_stream():
    ks = KS2.k_star
    est = paired_estimator(D2, 1e-5)
    cl = robbins_monro(ClosedLoopStream(D2, 1.0, ks + 0.05, 9, n_seeds=3), est, ks + 0.05, C2.mu0, DELTA, ks, 500)
    di = robbins_monro(DirectStream(D2, 9, n_seeds=3), est, ks + 0.05, C2.mu0, DELTA, ks, 500, block=1)
    np.testing.assert_allclose(cl.iterates, di.iterates, rtol=0, atol=CLOSED_LOOP_TOL)
    with pytest.raises(ValueError, match="block must be 1"):
        robbins_monro(ClosedLoopStream(D2, 1.0, ks, 9, n_seeds=3), est, ks, C2.mu0, DELTA, ks, 10, block=8)


# ------------------------------------------------------------------ convergence (section 6)
def test_robbins_monro_converges_to_kstar_on_D2():
    ks, H = KS2.k_star, KS2.hessian
    r = robbins_monro(DirectStream(D2, 21, n_seeds=60), paired_estimator(D2, 1e-5), ks + 0.05, C2.mu0, DELTA, ks, 20000)
    path = r.tail_average_path([200, 2000, 20000])
    mse = np.mean((path - ks) ** 2, axis=0)
    assert mse[1] < mse[0] and mse[2] < mse[1] / 3.0, mse
    sigma2 = float(estimator_moments("paired", D2, ks, 1e-5).variance)
    asym = 2.0 * sigma2 / (H * H * 20000)
    assert mse[2] < RM_MSE_FACTOR * asym, (mse[2], asym)
    gaps = _gap(r.k_tail_average)
    assert np.all(gaps >= 0.0)  # K* is the minimizer: the exact gap is never negative


# ------------------------------------------------------------------ parameter formulas
@pytest.mark.parametrize("eta", [5e-2, 1e-2, 2e-3, 1e-4])
def test_algorithm1_parameters_match_paper(eta):
    mu0, L0, cb, sig, delta = 6.96, 31.3, 4.96, 1.5, 0.14
    p = algorithm1_parameters(eta, mu0=mu0, L0=L0, cb_bar=cb, sigma_sq=sig, delta=delta)
    assert p.eps == eta / (3 * cb)
    assert p.N == math.ceil(3 * sig / (2 * mu0 * eta))
    assert p.n_star == math.ceil(L0 / mu0 * math.log(3 * L0 * delta**2 / (2 * eta)))
    assert p.step == 1 / L0 and p.total_samples == p.N * p.n_star


def test_algorithm1_uses_literal_sigma_and_sup_cb():
    # with the literal sigma_star^2(N_delta) (~7e6 on D2) n* N ~ 1e9: refused with the numbers, not capped
    with pytest.raises(ValueError, match="max_samples"):
        algorithm1(D2, 5e-2, DirectStream(D2, 0, n_seeds=2), delta=DELTA, k0=KS2.k_star, constants=C2)
    r = algorithm1(D2, 5e-2, DirectStream(D2, 0, n_seeds=2), delta=DELTA, k0=KS2.k_star, constants=C2, sigma_sq=1.5)
    assert r.params.cb_bar == C2.cb_bar_sup and r.params.eps == 5e-2 / (3 * C2.cb_bar_sup)
    assert r.samples_used == r.params.N * r.params.n_star and r.iterates.shape == (2, r.params.n_star + 1)
    assert np.array_equal(r.k_hat, r.iterates[:, -1])


@pytest.mark.parametrize("eta", [5e-2, 2e-3, 1e-4])
def test_algorithm2_parameters_match_paper(eta):
    s, cR, c1, Cs, mu0, L0, cb, tau, delta = 2, 0.6, 0.5, 1.0, 6.96, 31.3, 4.96, 0.422, 0.14
    p = algorithm2_parameters(eta, s=s, c_R=cR, c_1=c1, C_sigma=Cs, mu0=mu0, L0=L0, cb_bar=cb, tau=tau, delta=delta)
    R = min(cR * eta ** (1 / (2 * s)), tau / 2)
    assert p.R == R and p.eps == eta / (4 * cb)
    assert p.n1 == math.ceil(c1 * eta ** (-(2 * s + 1) / (2 * s)))
    assert p.N == math.ceil(2 * Cs / (mu0 * R * eta))
    assert p.n_star == math.ceil(L0 / mu0 * math.log(4 * (L0 * delta**2 / 2) / eta))


def test_algorithm2_bandwidth_and_sample_split():
    ks = KS2.k_star
    r = algorithm2(1e-2, DirectStream(D2, 17, n_seeds=3), s=2, support=D2.support, delta=DELTA, k_center=ks, k0=ks + 0.05,
                   c_R=0.6, c_1=0.5, c_h=1.0, C_sigma=1.0, mu0=C2.mu0, L0=C2.L0, cb_bar=C2.cb_bar_kstar, tau=C2.tau_kstar)
    p = r.params
    X = DirectStream(D2, 17, n_seeds=3).draw(p.n1)  # the KDE phase consumes the first n1 samples of each run
    for i in range(3):
        h = 1.0 * np.std(X[i], ddof=1) * (math.log(p.n1) / p.n1) ** (1 / 5)
        assert r.h[i] == pytest.approx(h, rel=1e-14)
        assert np.array_equal(r.kdes[i].sample, np.sort(X[i]))
    assert r.samples_used == p.n1 + p.n_star * p.N
    assert np.array_equal(r.k_hat, r.iterates[:, -1])
    assert np.all(r.iterates >= ks - DELTA) and np.all(r.iterates <= ks + DELTA)


def test_algorithm2_constants_object_equals_the_keyword_call():
    """algorithm2(eta, stream, Algorithm2Constants) runs exactly what the keyword signature runs."""
    ks = KS2.k_star
    ac = Algorithm2Constants.section6(C2, support=D2.support, k_center=ks)
    assert (ac.c_R, ac.c_1, ac.c_h, ac.C_sigma) == SECTION6_ALG2_CONSTANTS
    assert (ac.cb_bar, ac.tau, ac.delta) == (C2.cb_bar_kstar, C2.tau_kstar, DELTA)
    a = algorithm2(2e-2, DirectStream(D2, 5, n_seeds=3), ac, k0=ks + 0.05)
    b = algorithm2(2e-2, DirectStream(D2, 5, n_seeds=3), s=2, support=D2.support, delta=DELTA, k_center=ks, k0=ks + 0.05,
                   c_R=0.6, c_1=0.5, c_h=1.0, C_sigma=1.0, mu0=C2.mu0, L0=C2.L0, cb_bar=C2.cb_bar_kstar, tau=C2.tau_kstar)
    assert np.array_equal(a.iterates, b.iterates) and np.array_equal(a.k_tail_average, b.k_tail_average)
    assert a.params == b.params == ac.parameters(2e-2)
    with pytest.raises(TypeError, match="not both"):
        algorithm2(2e-2, DirectStream(D2, 5, n_seeds=3), ac, k0=ks, c_R=0.6)
    with pytest.raises(TypeError, match="unexpected keyword"):
        algorithm2(2e-2, DirectStream(D2, 5, n_seeds=3), k0=ks, c_radius=0.6)


def test_guarantee_ratios_moved_to_verify_with_a_deprecation_warning():
    from verify.experiments.guarantee_ratios import guarantee_ratios

    with pytest.warns(DeprecationWarning, match="verify.experiments.guarantee_ratios") as caught:
        assert numerics.guarantee_ratios is guarantee_ratios
    assert caught[0].filename == __file__  # the warning points at the caller (stacklevel)
    with pytest.raises(AttributeError, match="no attribute"):
        numerics.no_such_name  # noqa: B018


# ------------------------------------------------------------------ preliminary phase (SM2)
def test_preliminary_phase_enters_target():
    ks = KS2.k_star
    pc = prelim_constants(D2, (-1.3, -0.8))
    assert 0 < pc.mu1 < pc.L1
    assert abs(pc.k1_star - ks) < DELTA  # SGD on J_1 converges to k1_star: it must lie in N_delta for SM2 to work
    r = preliminary_phase(DirectStream(D2, 2, n_seeds=6), np.array([-1.3, -1.25, -0.8, -0.8, -1.3, -1.1]),
                          target=(ks - DELTA, ks + DELTA), step=1.0 / pc.L1, batch=10, max_iter=2000)
    assert np.all(r.entered)
    assert np.all((r.k_entry >= ks - DELTA) & (r.k_entry <= ks + DELTA))
    assert np.array_equal(r.samples_used, r.iterations * 10)
    assert r.iterations[2] == 0 and r.iterations[0] > 0  # -0.8 starts inside N_delta = [-1.068, -0.788], -1.3 outside


# ------------------------------------------------------------------ bad inputs
class _NanStream:
    n_seeds = 2
    samples_used = 0

    def set_gain(self, K):
        pass

    def draw(self, n):
        out = np.full((2, n), 1.0)
        out[0, 0] = np.nan
        return out


def test_bad_inputs_raise_value_errors():
    ks = KS2.k_star
    st_ = lambda: DirectStream(D2, 0, n_seeds=2)  # noqa: E731
    with pytest.raises(ValueError, match="eps"):
        paired_estimator(D2, 0.0)
    with pytest.raises(ValueError, match="eps"):
        naive_estimator(-1.0)
    with pytest.raises(ValueError, match="tau/2"):
        plugin_estimator(D2.pdf, 0.3, D2, 1e-3, tau=0.422)
    with pytest.raises(ValueError, match="R"):
        plugin_estimator(D2.pdf, 0.0, D2, 1e-3)
    with pytest.raises(ValueError, match="tau/2"):
        mle_plugin(1e-2, st_(), support=D2.support, delta=DELTA, k_center=ks, k0=ks, c_R=0.3, c_1=1.0, c_N=1.0,
                   c_iter=1.0, L0=C2.L0, cb_bar=5.0, tau=0.422)
    for eta in (0.0, 1.0, -0.1, float("nan")):
        with pytest.raises(ValueError, match="eta"):
            algorithm1_parameters(eta, mu0=1, L0=2, cb_bar=1, sigma_sq=1, delta=0.1)
        with pytest.raises(ValueError, match="eta"):
            algorithm2_parameters(eta, s=2, c_R=1, c_1=1, C_sigma=1, mu0=1, L0=2, cb_bar=1, tau=0.4, delta=0.1)
    with pytest.raises(ValueError, match="stabilizing region"):  # J(0.5) = E log(1 + 0.5 B) > 0
        robbins_monro(st_(), paired_estimator(D2, 1e-3), 0.5, 1.0, 0.1, 0.5, 10)
    with pytest.raises(ValueError, match="K_stab"):
        preliminary_phase(st_(), 0.5, target=(-1, -0.9), step=0.1, batch=2, max_iter=5)
    with pytest.raises(ValueError, match="N_delta"):
        robbins_monro(st_(), paired_estimator(D2, 1e-3), ks + 0.2, 1.0, DELTA, ks, 10)
    with pytest.raises(ValueError, match="batch"):
        projected_pg(st_(), paired_estimator(D2, 1e-3), ks, 0.01, DELTA, ks, 10, 0)
    with pytest.raises(ValueError, match="batch"):
        robbins_monro(st_(), paired_estimator(D2, 1e-3), ks, 1.0, DELTA, ks, 10, batch=0)
    with pytest.raises(ValueError, match="n_iter"):
        robbins_monro(st_(), paired_estimator(D2, 1e-3), ks, 1.0, DELTA, ks, 0)
    with pytest.raises(ValueError, match="n1"):
        plug_and_solve(np.array([1.0]), 2, D2.support, ks, search_interval=(ks - DELTA, ks + DELTA))
    with pytest.raises(ValueError, match="c_h"):
        plug_and_solve(D2.sample(np.random.default_rng(0), 50), 2, D2.support, ks, search_interval=(ks - DELTA, ks + DELTA),
                       c_h=0.0)
    with pytest.raises(ValueError, match="c_h"):
        algorithm2(1e-2, st_(), s=2, support=D2.support, delta=DELTA, k_center=ks, k0=ks, c_R=0.6, c_1=0.5, c_h=-1.0,
                   C_sigma=1.0, mu0=C2.mu0, L0=C2.L0, cb_bar=5.0, tau=0.422)
    with pytest.raises(ValueError, match="support"):
        plug_and_solve(np.array([0.2, 1.0, 1.2]), 2, D2.support, ks, search_interval=(ks - DELTA, ks + DELTA))
    with pytest.raises(ValueError, match="finite"):
        plug_and_solve(np.array([np.nan, 1.0, 1.2]), 2, D2.support, ks, search_interval=(ks - DELTA, ks + DELTA))
    with pytest.raises(ValueError, match="finite"):
        robbins_monro(_NanStream(), paired_estimator(D2, 1e-3), ks, 1.0, DELTA, ks, 10, support=D2.support)
    with pytest.raises(ValueError, match="L0 = inf"):
        d4 = numerics.paper_density("D4")
        algorithm1(d4, 1e-2, DirectStream(d4, 0, n_seeds=2), delta=DELTA, k0=numerics.k_star(d4).k_star, sigma_sq=1.0)
    with pytest.raises(ValueError, match="max_samples"):
        algorithm2(1e-4, st_(), s=2, support=D2.support, delta=DELTA, k_center=ks, k0=ks, c_R=0.6, c_1=0.5, c_h=1.0,
                   C_sigma=1.0, mu0=C2.mu0, L0=C2.L0, cb_bar=5.0, tau=0.422, max_samples=1000)


#: Newton on D2 from K* + 0.05: res_{k+1}/res_k^2 ~ 0.1-0.16; 1.0 leaves a 6x margin, a linearly
#: convergent iteration violates it by the third step.
NEWTON_C = 1.0


def test_newton_density_known_converges_quadratically():
    from numerics.algorithms import newton_density_known

    r = newton_density_known(D2, KS2.k_star + 0.05)
    assert r.converged and abs(r.k - KS2.k_star) < 1e-12
    res = np.array(r.residuals)
    assert np.all(res[1:5] <= NEWTON_C * res[:4] ** 2), res


def test_sm2_preliminary_phase_stalls_when_argmin_J1_is_outside_N_delta():
    """Finding: SGD on J_1 converges to argmin J_1, not K*.  On D1, argmin J_1 - K* = -0.083, so with
    delta = 0.05 (an admissible basin radius: lem:uniform-PL-constant holds for every smaller delta)
    the phase of prop:preliminary-phase-sample-cost-eta never enters N_delta; its proof assumes it does."""
    d1 = numerics.paper_density("D1")
    ks = numerics.k_star(d1).k_star
    pc = prelim_constants(d1, (-1.3, -0.7))
    assert abs(pc.k1_star - ks) > 0.05
    r = preliminary_phase(DirectStream(d1, 1, n_seeds=8), -1.3, target=(ks - 0.05, ks + 0.05), step=1.0 / pc.L1,
                          batch=1000, max_iter=200)
    assert not np.any(r.entered)
    assert np.all(np.abs(r.k_entry - pc.k1_star) < 0.02)  # it settles at argmin J_1 instead
