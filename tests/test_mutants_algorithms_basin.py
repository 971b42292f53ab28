"""Closed forms of numerics.basin on a uniform density and of numerics.algorithms.plugin on flat
densities and monkeypatched PV gradients (the survivors of tools/mutate.py in basin.py and plugin.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import numerics
from numerics import basin
from numerics.algorithms import plugin
from numerics.streams import DirectStream

D2 = numerics.paper_density("D2")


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


def test_safe_hessian_nudges_a_pole_off_a_kink():
    """D4's kink at b = 1: the finite-part Hessian does not exist at K = -1, so the scan uses K one ulp toward 0."""
    d4 = numerics.paper_density("D4")
    with pytest.raises(ValueError, match="kink"):
        numerics.hessian(d4, -1.0)
    assert basin._safe_hessian(d4, -1.0, 0.0) == float(numerics.hessian(d4, np.nextafter(-1.0, 0.0)))
    assert basin._safe_hessian(d4, -0.9, 0.0) == float(numerics.hessian(d4, -0.9))


def test_h_prime_sup_takes_the_one_sided_limits_at_a_kink():
    """triangular(1/2, 3/5, 3/2): h' = (b rho)' = rho + b rho' has the one-sided limit 2 + 0.6 * 20 = 14 at the
    apex from the left (rho' = 20 there; the pdf/dpdf at the apex itself use the right slope -20/9)."""
    t = numerics.triangular(0.5, 0.6, 1.5)
    assert basin._h_prime_sup(t) == pytest.approx(14.0, rel=1e-9)


def test_local_constants_L0_infinite_when_a_pole_crosses_a_kink():
    """triangular(1/2, 4/5, 3/2): the pole b_sing(K) = -1/K sits on the apex at K = -5/4, inside N_delta =
    [K* - 0.2, K* + 0.2] (K* ~ -1.07): L0 = inf there (the finite-part Hessian diverges)."""
    t = numerics.triangular(0.5, 0.8, 1.5)
    c = basin.local_constants(t, 0.2)
    assert c.k_star - 0.2 < -1.25 < c.k_star + 0.2
    assert c.L0 == math.inf and c.L0_at == (-1.25, 0.0)
    assert math.isfinite(basin.local_constants(t, 0.1).L0)  # N_delta without K = -5/4


def test_mle_plugin_iteration_phase_is_projected_pg_with_the_beta_kernel():
    """After the fit: projected PG with step 1/L0 and psi~ paired with rho_hat = Beta(a_hat, b_hat) on [b_min, b_max]."""
    import scipy.stats

    from numerics.algorithms import projected_pg
    from numerics.estimators.pairing import PairedKernel, PerRunEstimator

    r = plugin.mle_plugin(0.05, DirectStream(D2, 8, n_seeds=2), support=D2.support, delta=0.14,
                          k_center=-0.9276935052366928, k0=-0.9, c_R=0.2, c_1=1.0, c_N=0.2, c_iter=1.0, L0=31.3,
                          cb_bar=5.0, tau=0.4)
    s2 = DirectStream(D2, 8, n_seeds=2)
    s2.draw(r.n1)
    kernels = [PairedKernel(r.eps, scipy.stats.beta(a, b, loc=0.5, scale=1.0).pdf, 0.5, 1.5, r.R)
               for a, b in zip(r.a_hat, r.b_hat)]
    run = projected_pg(s2, PerRunEstimator(kernels), np.full(2, -0.9), 1.0 / 31.3, 0.14, -0.9276935052366928, r.n_star, r.N,
                       support=(0.5, 1.5))
    assert r.N == 20 and np.array_equal(run.iterates, r.iterates)


def test_plug_and_solve_accepts_two_samples():
    r = plugin.plug_and_solve(np.array([0.9, 1.1]), 2, D2.support, -0.92, search_interval=(-1.0, -0.75), n_scan=2)
    assert r.n1 == 2
    with pytest.raises(ValueError, match="n1"):
        plugin.plug_and_solve(np.array([0.9]), 2, D2.support, -0.92, search_interval=(-1.0, -0.75), n_scan=2)
