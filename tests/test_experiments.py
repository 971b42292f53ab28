"""Tests of the section-6 / SM5 / SM6 experiments (quick modes only; <= 60 s on 2 cores).

Each experiment runs once per session in quick mode (module fixtures); the determinism and
vectorization checks use even smaller runs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from verify.experiments import plugin_rates, sgd_rate, sgd_rate_claims, sm5_quadrature, sm6_auxiliary, stats, variance
from verify.model import AuditContext, Recomputed

#: a least-squares slope from noiseless power-law data is exact up to float64 rounding of log10
SLOPE_RTOL = 1e-10
#: synthetic noisy curves: 5% log-normal noise per point over 3 decades; the 95% interval of the
#: slope is ~ +-0.03 wide, so a slope 0.2 off the truth must fall outside it
WRONG_SLOPE_OFFSET = 0.2


@pytest.fixture(scope="module")
def var_result(shared_results):
    return shared_results.experiment("variance")  # variance.run_variance("quick", seed=0), once per session


@pytest.fixture(scope="module")
def sgd_result(shared_results):
    return shared_results.experiment("sgd")  # sgd_rate.run_sgd("quick", seed=0), once per session


@pytest.fixture(scope="module")
def plugin_result(shared_results):
    return shared_results.experiment("plugin")  # plugin_rates.run_plugin("quick", seed=0), once per session


@pytest.fixture(scope="module")
def sm5_result(shared_results):
    return shared_results.experiment("sm5")  # sm5_quadrature.run_sm5("quick"), once per session


@pytest.fixture(scope="module")
def sm6_result(shared_results):
    return shared_results.experiment("sm6")  # sm6_auxiliary.run_sm6("quick"), once per session


# ------------------------------------------------------------------ stats helpers
def test_loglog_slope_exact():
    x = np.geomspace(1e-5, 1e-1, 9)
    fit = stats.loglog_slope(x, 7.0 * x ** -1.25)
    assert math.isclose(fit.slope, -1.25, rel_tol=SLOPE_RTOL)
    assert fit.n_points == 9
    sub = stats.loglog_slope(x, 7.0 * x ** -1.25, (1e-4, 1e-2))
    assert sub.n_points == 5 and sub.x_range == pytest.approx((1e-4, 1e-2))


def test_bootstrap_slope_covers_truth_and_excludes_wrong():
    rng = np.random.default_rng(11)
    x = np.geomspace(1.0, 1e3, 12)
    truth = -0.9
    Y = 3.0 * x**truth * np.exp(0.05 * rng.standard_normal((30, x.size)))
    est = stats.bootstrap_slope(x, Y, aggregate="median", seed=np.random.SeedSequence(3))
    assert est.ci[0] <= truth <= est.ci[1]
    assert not (est.ci[0] <= truth + WRONG_SLOPE_OFFSET <= est.ci[1])
    again = stats.bootstrap_slope(x, Y, aggregate="median", seed=np.random.SeedSequence(3))
    assert again == est  # seeded -> identical interval


def test_stats_validation():
    with pytest.raises(ValueError, match="x_range"):
        stats.loglog_slope([1.0, 2.0], [1.0, 2.0], (2.0, 1.0))
    with pytest.raises(ValueError, match="positive"):
        stats.loglog_slope([1.0, 2.0], [1.0, -2.0])
    with pytest.raises(ValueError, match="aggregate"):
        stats.bootstrap_slope([1.0, 2.0], np.ones((3, 2)), aggregate="mode")
    lo, med, hi = stats.iqr_band(np.arange(12.0).reshape(4, 3))
    assert np.all(lo <= med) and np.all(med <= hi)


# ------------------------------------------------------------------ shapes and finiteness
def test_variance_shapes(var_result):
    r = var_result
    nd, ns = len(r.densities), r.n_seeds
    assert r.mc_naive.shape == (nd, ns, r.eps.size)
    assert r.mc_paired.shape == (nd, ns, r.eps_paired.size)
    for a in (r.mc_naive, r.mc_paired, r.quad_naive, r.quad_paired, r.leading):
        assert np.all(np.isfinite(a)) and np.all(a > 0)
    for d in r.densities:
        s = variance.naive_slope(r, d)
        assert math.isfinite(s.slope) and s.ci[0] <= s.slope <= s.ci[1]
        u = variance.paired_unbiasedness(r, d)
        assert abs(u["z"]) < 5.0  # prop:unbiased-variance-psi-tilde(a): E[psi~] = dJ_eps/dK


def test_sgd_shapes(sgd_result):
    r = sgd_result
    assert r.k_tail.shape == (len(r.densities), r.n_seeds, r.checkpoints.size)
    assert r.tail_dense.shape[:2] == (len(r.densities), r.n_seeds)
    for a in (r.gap_tail, r.gap_raw, r.gap_tail_exact):
        assert np.all(np.isfinite(a)) and np.all(a >= -1e-15)
    for d in r.densities:
        e, N = sgd_rate.n_of_eta(r, d)
        assert np.all(np.isfinite(N)) and np.all(np.diff(N) <= 0)  # N(eta) is nonincreasing in eta
        assert math.isfinite(sgd_rate.gap_slope(r, d).slope)


def test_plugin_shapes(plugin_result):
    r = plugin_result
    for s in plugin_rates.SCHEMES:
        assert r.gap[s].shape == (r.budget[s].size, r.n_seeds)
        assert np.all(np.isfinite(r.gap[s])) and np.all(r.gap[s] >= -1e-15)
    assert np.all(np.diff(r.budget["alg2"]) > 0)


def test_sm5_shapes(sm5_result):
    r = sm5_result
    assert set(r.sweep.errors) == set(sm5_quadrature.SCHEMES)
    assert np.all(np.isfinite(r.sweep.reference))
    # the parity shell agrees with both mpmath references to float64 round-off, the black box does not
    assert r.sweep.max_error("parity_shell") < 1e-12 < r.sweep.max_error("quadpack")
    ps = r.run("parity_shell")
    assert ps.residuals_own[-1] < 1e-12


def test_sm6_values(sm6_result):
    r = sm6_result
    assert r.deltas.size == r.mu0.size == r.L0.size
    assert math.isfinite(r.hessian_kink_aware) and math.isfinite(r.hessian_central_difference)
    assert 0.0 < r.delta_mu0_zero < 0.3


# ------------------------------------------------------------------ determinism / vectorization
def test_variance_deterministic_and_vectorization_invariant():
    a = variance.run_variance("quick", seed=5, n_seeds=2, M=2000, densities=("D2",))
    b = variance.run_variance("quick", seed=5, n_seeds=2, M=2000, densities=("D2",))
    c = variance.run_variance("quick", seed=5, n_seeds=2, M=2000, densities=("D2",), vectorized=False)
    d = variance.run_variance("quick", seed=6, n_seeds=2, M=2000, densities=("D2",))
    assert np.array_equal(a.mc_naive, b.mc_naive) and np.array_equal(a.mc_paired, b.mc_paired)
    assert np.array_equal(a.mc_naive, c.mc_naive)
    assert not np.array_equal(a.mc_naive, d.mc_naive)


def test_sgd_deterministic_and_vectorization_invariant():
    kw = dict(densities=("D2",), n_seeds=2, n_iter=300)
    a = sgd_rate.run_sgd("quick", seed=4, **kw)
    b = sgd_rate.run_sgd("quick", seed=4, **kw)
    c = sgd_rate.run_sgd("quick", seed=4, vectorized=False, **kw)
    assert np.array_equal(a.k_tail, b.k_tail)
    assert np.array_equal(a.k_raw, c.k_raw)


def test_plugin_deterministic():
    kw = dict(n_seeds=2, schemes=("oracle", "plug_and_solve"))
    a = plugin_rates.run_plugin("quick", seed=2, **kw)
    b = plugin_rates.run_plugin("quick", seed=2, **kw)
    for s in kw["schemes"]:
        assert np.array_equal(a.gap[s], b.gap[s])


def test_bad_mode():
    with pytest.raises(ValueError, match="mode"):
        variance.variance_settings("medium")
    with pytest.raises(ValueError, match="mode"):
        sgd_rate.sgd_settings("slow")


# ------------------------------------------------------------------ hooks and figures
@pytest.fixture(scope="module")
def ctx(var_result, sgd_result, plugin_result, sm5_result, sm6_result):
    c = AuditContext("quick", seed=0)
    for name, res in (("variance", var_result), ("sgd", sgd_result), ("plugin", plugin_result), ("sm5", sm5_result), ("sm6", sm6_result)):
        c.cache[("verify.experiments", name, "quick", 0)] = ("ok", res)
    return c


@pytest.mark.slow
def test_hooks_return_recomputed(ctx):
    calls = [(variance.hook_naive_slope, "D1"), (variance.hook_leading_constant, "D2"), (variance.hook_plateau, "D3"),
             (variance.hook_reduction, "D1"), (sgd_rate_claims.hook_gap_slope, "D2", "tail"), (sgd_rate_claims.hook_gap_slope, "D2", "raw"),
             (sgd_rate_claims.hook_gap_slope_median,), (sgd_rate_claims.hook_sample_complexity_slope, "D4"), (sgd_rate_claims.hook_sample_complexity_slope_median,),
             (sgd_rate_claims.hook_tail_vs_raw, "D2"), (plugin_rates.hook_plugin_slope, "alg2"), (plugin_rates.hook_plugin_slope, "oracle"),
             (plugin_rates.hook_gap_ratio, "max"), (plugin_rates.hook_budget_offset,), (sm5_quadrature.hook_sweep_max_error, "cutoff"),
             (sm5_quadrature.hook_newton_residual, "naive"), (sm5_quadrature.hook_newton_residual, "parity_shell"),
             (sm6_auxiliary.hook_kink_unaware_hessian,)]
    for fn, *args in calls:
        name = fn.__name__
        rec = fn(ctx, *args)
        assert isinstance(rec, Recomputed), name
        assert isinstance(rec.value, float) and math.isfinite(rec.value), (name, rec.value)
        assert len(rec.methods) >= 2, name


def test_figures_written(ctx, tmp_path):
    from verify.experiments import figures

    paths = figures.write_all(ctx, tmp_path)
    assert [p.name for p in paths] == list(figures.FIGURE_NAMES)
    for p in paths:
        head = p.read_bytes()[:8]
        assert head == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000


# ------------------------------------------------------------------ prefetch (the full audit's background runs)
def _fake_experiment(mode, seed=None):
    import os

    return (mode, os.getpid())


def test_prefetch_runs_in_a_worker_and_cached_run_waits_for_it(monkeypatch):
    import os

    import verify.experiments as ex
    from verify.model import AuditContext

    monkeypatch.setitem(ex.EXPERIMENTS, "sm6", (__name__, "_fake_experiment"))
    monkeypatch.setattr(ex, "run_all", lambda *a, **k: pytest.fail("run_all: the prefetched run was not used"))
    ctx = AuditContext("full", seed=3)
    try:
        ex.prefetch(ctx, ("sm6",))
        assert ctx.started(("verify.experiments", "sm6", "full", 3))
        mode, pid = ex.cached_run(ctx, "sm6")
        assert mode == "full" and pid != os.getpid()
        assert ex.cached_run(ctx, "sm6") == (mode, pid)  # cached: one run
    finally:
        ctx.close()
    with pytest.raises(ValueError, match="names must be drawn from"):
        ex.prefetch(AuditContext("full"), ("nope",))


# ------------------------------------------------------------------ the vectorized bootstrap statistics
def test_batch_statistics_equal_their_one_row_definitions():
    """batch_slopes = np.polyfit row by row (NaN points dropped; < 2 points -> NaN); resampled_median =
    np.median over the resampled seeds (the same bits, odd and even n); _envelope_n of a batch of curves
    = the curves one by one (both definitions of N(eta))."""
    from verify.experiments.stats import batch_slopes, resampled_median

    rng = np.random.default_rng(11)
    lx = np.log10(np.geomspace(1, 1e3, 9))
    ly = 0.7 * lx + rng.standard_normal((40, 9))
    ly[rng.random(ly.shape) < 0.3] = np.nan
    ly[0, 1:] = np.nan  # one point only
    got = batch_slopes(lx, ly)
    for row, g in zip(ly, got):
        ok = np.isfinite(row)
        if ok.sum() < 2:
            assert np.isnan(g)
        else:  # polyfit's scaled lstsq and the centred sums agree to rounding
            assert g == pytest.approx(np.polyfit(lx[ok], row[ok], 1)[0], rel=1e-12, abs=1e-12)
    for n in (7, 12):
        Y = rng.random((n, 5))
        idx = rng.integers(0, n, (30, n))
        assert np.array_equal(resampled_median(Y, idx), np.median(Y[idx], axis=-2))
    G = np.abs(rng.standard_normal((6, 50))) * np.geomspace(1, 1e-3, 50)
    etas = np.geomspace(1e-3, 1.0, 7)
    ns = np.arange(1, 51)
    for env in (True, False):
        batch = sgd_rate._envelope_n(G, etas, ns, env)
        for g, b in zip(G, batch):
            one = sgd_rate._envelope_n(g, etas, ns, env)
            assert np.array_equal(one, b, equal_nan=True)
            gs = np.maximum.accumulate(g[::-1])[::-1] if env else g
            for e, v in zip(etas, one):  # the definition, directly
                hit = np.nonzero(gs <= e)[0]
                assert (np.isnan(v) and hit.size == 0) or v == ns[hit[0]]
