"""Survivors of tools/mutate.py in numerics/basin.py and numerics/baselines/cost_oracles.py, each checked
against an independent reference:

* basin: the finite-part Hessian of a polynomial density in closed form (partial fractions in u = 1 + bK,
  evaluated in mpmath at 40 digits; its extremum by mpmath.findroot), the maximum of the bias coefficient
  pi b rho(b) from the roots of a quadratic, the delta range min(K* + 1/b_min, -1/b_max - K*) of
  lem:uniform-PL-constant(a), and sup |h'| in closed form;
* cost oracles: Kolmogorov-Smirnov tests of the fast samplers against scipy.stats' exact CDFs, the
  rejection sampler's batch size against the acceptance probability Phi(b) - Phi(a), and costs
  log|1 + B K| of the B_t that numerics.streams.DirectStream draws from the same seed.

The extrema of the Hessian and of the bias coefficient are placed inside the first (or last) cell of the
161-gain grid over N_delta, where only the Brent refinement between the right grid neighbours finds them.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
import scipy.special
import scipy.stats

import numerics
from numerics import basin
from numerics.baselines import cost_oracles as co
from numerics.streams import ClosedLoopStream, DirectStream

#: basin's mu0, L0, C_b_bar vs the closed forms: numerics.hessian agrees with the closed form to ~1e-15;
#: bounded Brent locates an extremum to sqrt(eps)|K| ~ 2e-8, which moves the value by |f''|/2 (2e-8)^2,
#: < 1e-12 relative here; a grid value instead of the refined extremum is off by > 100 REL (checked).
REL = 1e-10
#: significance of every Kolmogorov-Smirnov test (seeded, so each is deterministic)
ALPHA = 1e-3
#: where an extremum is put inside a grid cell of N_delta: 0.4 of a cell from the end gain
CELL_FRACTION = 0.4

D2 = numerics.paper_density("D2")
D3 = numerics.paper_density("D3")
#: Beta(2, 10) on [1/2, 3/2]: rho = 110 (b - 1/2)(3/2 - b)^9, its optimal pole b* ~ 0.643 is below the harmonic
#: mean 3/4 of the end points, so the left end -1/b_min of the feasible gains binds delta
B210 = numerics.beta(2, 10, 0.5, 1.5)

#: digits of the closed-form references (set locally, mpmath.workdps: never the global mp.dps)
REF_DPS = 40


# ------------------------------------------------------------------ closed forms (independent of numerics)
def _pmul(a: list, b: list) -> list:
    out = [mp.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


@mp.workdps(REF_DPS)
def _rho_d2() -> list:
    """6 (b - 1/2)(3/2 - b), coefficients of b^0, b^1, b^2."""
    return [mp.mpf(6) * c for c in _pmul([mp.mpf(-1) / 2, 1], [mp.mpf(3) / 2, -1])]


@mp.workdps(REF_DPS)
def _rho_b210() -> list:
    r = [mp.mpf(1)]
    for _ in range(9):
        r = _pmul(r, [mp.mpf(3) / 2, -1])
    return [110 * c for c in _pmul([mp.mpf(-1) / 2, 1], r)]


def _hessian_cf(rho_coef: list, lo: float, hi: float, K) -> mp.mpf:
    """J''(K) = -FP int_lo^hi b^2 rho(b)/(1 + bK)^2 db for a polynomial rho: with u = 1 + bK the integrand is
    q(u)/u^2 du/K, q(u) = sum_n q_n u^n, whose antiderivative is -q_0/u + q_1 log|u| + sum_{n>=2} q_n u^(n-1)/(n-1)
    (the Hadamard finite part of int du/u^2 is [-1/u], the PV of int du/u is [log|u|])."""
    with mp.workdps(max(mp.mp.dps, REF_DPS)):  # at least REF_DPS, more inside mp.diff (which raises the precision)
        return _hessian_cf_at(rho_coef, lo, hi, K)


def _hessian_cf_at(rho_coef: list, lo: float, hi: float, K) -> mp.mpf:
    K, lo, hi = mp.mpf(K), mp.mpf(lo), mp.mpf(hi)
    p = _pmul([0, 0, 1], rho_coef)
    q = [mp.mpf(0)] * len(p)
    for k, pk in enumerate(p):
        for j in range(k + 1):
            q[j] += pk * mp.binomial(k, j) * (-1) ** (k - j) / K**k

    def A(u):
        return -q[0] / u + q[1] * mp.log(abs(u)) + sum(q[n] * u ** (n - 1) / (n - 1) for n in range(2, len(q)))

    return -(A(1 + hi * K) - A(1 + lo * K)) / K


@mp.workdps(REF_DPS)
def _hessian_argmax(rho_coef: list, lo: float, hi: float, k0: float) -> float:
    """The local maximum of the closed-form Hessian next to k0: root of its derivative (mpmath)."""
    H = lambda k: _hessian_cf(rho_coef, lo, hi, k)  # noqa: E731
    return float(mp.findroot(lambda k: mp.diff(H, k), mp.mpf(k0)))


def _delta_putting(k_ext: float, k_star: float, side: str) -> float:
    """delta with k_ext inside the grid cell at that end of N_delta, CELL_FRACTION of a cell from the end gain:
    cell = 2 delta/(GRID - 1), k_ext = K* +- delta (1 - 2 CELL_FRACTION/(GRID - 1))."""
    shrink = 1.0 - 2.0 * CELL_FRACTION / (basin.GRID - 1)
    return (k_ext - k_star) / shrink if side == "right" else (k_star - k_ext) / shrink


# ------------------------------------------------------------------ basin.py: mu0, L0 (Brent brackets, signs)
def test_L0_interior_maximum_in_the_last_grid_cell_D2():
    """D2's Hessian has an interior maximum at K* + 0.163; with it inside the last cell of the grid, L0 is the
    closed-form maximum (the grid's last gain alone is off by ~1e-4 relative)."""
    ks = numerics.k_star(D2).k_star
    km = _hessian_argmax(_rho_d2(), 0.5, 1.5, ks + 0.163)
    d = _delta_putting(km, ks, "right")
    hmax = float(_hessian_cf(_rho_d2(), 0.5, 1.5, km))
    assert abs(float(_hessian_cf(_rho_d2(), 0.5, 1.5, ks + d)) - hmax) > 100 * REL * hmax  # the test has power
    c = basin.local_constants(D2, d)
    assert c.L0 == pytest.approx(hmax, rel=REL)
    assert c.L0_at[1] == 0.0 and c.L0_at[0] == pytest.approx(km, abs=1e-6)


def test_L0_interior_maximum_in_the_first_grid_cell_beta_2_10():
    """Beta(2, 10): the Hessian's maximum lies left of K* (K* - 0.033); inside the first grid cell."""
    ks = numerics.k_star(B210).k_star
    km = _hessian_argmax(_rho_b210(), 0.5, 1.5, ks - 0.033)
    assert km < ks
    d = _delta_putting(km, ks, "left")
    hmax = float(_hessian_cf(_rho_b210(), 0.5, 1.5, km))
    assert abs(float(_hessian_cf(_rho_b210(), 0.5, 1.5, ks - d)) - hmax) > 100 * REL * hmax
    c = basin.local_constants(B210, d)
    assert c.L0 == pytest.approx(hmax, rel=REL)
    assert c.L0_at[0] == pytest.approx(km, abs=1e-6)


def test_mu0_negative_on_a_wide_basin_of_D2():
    """delta = 1/4 on D2: the Hessian falls to -23.4 at K* + delta (pole near b_max): mu0 < 0, PL fails there."""
    ks = numerics.k_star(D2).k_star
    c = basin.local_constants(D2, 0.25)
    h_end = float(_hessian_cf(_rho_d2(), 0.5, 1.5, ks + 0.25))
    assert h_end < 0
    assert c.mu0 == pytest.approx(h_end, rel=REL) and c.mu0_at == (ks + 0.25, 0.0)
    assert c.pl_holds is False


def test_pl_holds_with_a_small_positive_mu0():
    """U[0.05, 0.15] (D1 scaled by 1/10: the Hessian scales by 1/100): 0 < mu0 < 1 and the PL conclusion holds."""
    U = numerics.uniform(0.05, 0.15)
    ks = numerics.k_star(U).k_star
    c = basin.local_constants(U, 0.5)
    h_lo = float(_hessian_cf([mp.mpf(10)], 0.05, 0.15, ks - 0.5))  # rho = 1/0.1; the Hessian rises with K here
    assert 0.0 < h_lo < 1.0
    assert c.mu0 == pytest.approx(h_lo, rel=REL) and c.pl_holds is True


# ------------------------------------------------------------------ basin.py: C_b_bar (Brent bracket)
def test_cb_bar_sup_maximum_in_the_last_grid_cell_D2():
    """C_b(K) = pi b rho(b), b = -1/K; on D2 b rho(b) = 6 b (b - 1/2)(3/2 - b) peaks at b = (4 + sqrt 7)/6."""
    bm = (4.0 + math.sqrt(7.0)) / 6.0
    cmax = math.pi * 6.0 * bm * (bm - 0.5) * (1.5 - bm)
    ks = numerics.k_star(D2).k_star
    c = basin.local_constants(D2, _delta_putting(-1.0 / bm, ks, "right"))
    assert c.cb_bar_sup == pytest.approx(cmax, rel=REL)


def test_cb_bar_sup_maximum_in_the_first_grid_cell_beta_2_10():
    """Beta(2, 10): b rho(b) = 110 b (b - 1/2)(3/2 - b)^9 peaks where 11 b^2 - 8 b + 3/4 = 0, b = (8 + sqrt 31)/22
    (K = -1/b left of K*)."""
    bm = (8.0 + math.sqrt(31.0)) / 22.0
    cmax = math.pi * 110.0 * bm * (bm - 0.5) * (1.5 - bm) ** 9
    ks = numerics.k_star(B210).k_star
    assert -1.0 / bm < ks
    c = basin.local_constants(B210, _delta_putting(-1.0 / bm, ks, "left"))
    assert c.cb_bar_sup == pytest.approx(cmax, rel=REL)


# ------------------------------------------------------------------ basin.py: delta range, kinks, h'
def test_delta_range_bound_by_the_left_end_of_the_feasible_gains():
    """N_delta must lie in (-1/b_min, -1/b_max): on Beta(2, 10) the left distance K* + 2 is the smaller one."""
    ks = numerics.k_star(B210).k_star
    dmax = min(ks + 1.0 / 0.5, -1.0 / 1.5 - ks)
    assert dmax == ks + 2.0
    with pytest.raises(ValueError, match=rf"delta must lie in \(0, {dmax:.6g}\) for beta"):
        basin.local_constants(B210, dmax)
    assert basin.local_constants(B210, dmax * (1 - 1e-9)).delta < dmax


def test_grid_gain_whose_pole_is_exactly_on_a_kink():
    """triangular(3/2, 2, 5/2): the pole of K = -1/2 sits exactly on the apex (1 + 2 K = 0 in floating point),
    where the finite-part Hessian does not exist; with N_delta = [-1/2, K* + (K* + 1/2)] that gain is the grid's
    first, and local_constants still returns (L0 = inf there)."""
    tri = numerics.triangular(1.5, 2.0, 2.5)
    with pytest.raises(ValueError, match="kink"):
        numerics.hessian(tri, -0.5)
    ks = numerics.k_star(tri).k_star
    d = ks + 0.5
    assert ks - d == -0.5
    c = basin.local_constants(tri, d)
    assert c.L0 == math.inf and c.L0_at == (-0.5, 0.0)
    assert math.isfinite(c.mu0) and c.pl_holds is (c.mu0 > 0)


def test_h_prime_sup_takes_the_right_limit_at_a_left_continuous_kink():
    """A user density (from_callable) flat at alpha on [1/2, 1] and alpha + beta (1 - exp(-(b - 1)/l)) beyond, its pdf
    and dpdf left-continuous at the kink b = 1: h' = rho + b rho' is alpha on the left and decreases from
    alpha + beta/l (its sup, the right limit at the kink) on the right.  Tolerance: the one-sided values are taken
    1e-12 off the kink, where h' differs from its limit by |h''| 1e-12 ~ 2e-10."""
    be, ell = 0.5, 0.05
    al = 1.0 - be * (0.5 - ell * (1.0 - math.exp(-0.5 / ell)))  # normalization

    def pdf(x):
        x = np.asarray(x, dtype=float)
        return np.where(x <= 1.0, al, al + be * (1.0 - np.exp(-np.maximum(x - 1.0, 0.0) / ell)))

    def dpdf(x):
        x = np.asarray(x, dtype=float)
        return np.where(x <= 1.0, 0.0, be / ell * np.exp(-np.maximum(x - 1.0, 0.0) / ell))

    rho = numerics.from_callable(pdf, 0.5, 1.5, dpdf=dpdf, kinks=(1.0,), name="kinked")
    assert basin._h_prime_sup(rho) == pytest.approx(al + be / ell, rel=1e-9)


# ------------------------------------------------------------------ cost_oracles.py: fast samplers
def _ks_pvalue(x: np.ndarray, cdf) -> float:
    return float(scipy.stats.kstest(x, cdf).pvalue)


def test_fast_sampler_of_a_general_beta_matches_its_cdf():
    """Beta(2, 10) on [1/2, 3/2] (not Beta(2, 2): numpy's Beta sampler, shifted and scaled): KS at 1e5 draws."""
    fill = co.fast_sampler(B210)
    out = np.full(100_000, np.nan)
    fill(np.random.default_rng(11), out)
    assert np.all((out >= 0.5) & (out <= 1.5))
    assert _ks_pvalue(out, scipy.stats.beta(2, 10, loc=0.5, scale=1.0).cdf) > ALPHA


class _CountingGenerator:
    """A numpy Generator that records the size of every standard_normal call."""

    def __init__(self, seed: int) -> None:
        self.g, self.sizes = np.random.default_rng(seed), []

    def standard_normal(self, size):
        self.sizes.append(int(size))
        return self.g.standard_normal(size)


def test_truncnorm_rejection_batch_is_sized_by_the_acceptance_probability():
    """D3 = N(1, 0.3^2) on [1/2, 3/2]: acceptance p = Phi(5/3) - Phi(-5/3) ~ 0.904.  One batch of between n/p
    (fewer accept fewer than n on average) and 1.1 n/p + 64 normals fills the n = 1e5 slots, and the draws
    follow the truncated normal (KS)."""
    p = float(scipy.stats.norm.cdf(5.0 / 3.0) - scipy.stats.norm.cdf(-5.0 / 3.0))
    n = 100_000
    g = _CountingGenerator(5)
    out = np.full(n, np.nan)
    co.fast_sampler(D3)(g, out)
    assert len(g.sizes) == 1 and n / p <= g.sizes[0] <= 1.1 * n / p + 64
    assert np.all((out >= 0.5) & (out <= 1.5))
    exact = scipy.stats.truncnorm(-5.0 / 3.0, 5.0 / 3.0, loc=1.0, scale=0.3)
    assert _ks_pvalue(out, exact.cdf) > ALPHA


def test_truncnorm_rejection_fills_every_slot_at_low_acceptance():
    """N(3, 1/4) on [1/2, 3/2]: acceptance Phi(-3) - Phi(-5) ~ 1.3e-3, so rows of 50 often need several
    batches; every slot is filled with a draw of the truncated law (KS of the 400 x 50 pooled draws)."""
    rho = numerics.truncated_normal(3.0, 0.5, 0.5, 1.5)
    fill = co.fast_sampler(rho)
    g = _CountingGenerator(7)
    out = np.full((400, 50), np.nan)
    passes = []
    for row in out:
        before = len(g.sizes)
        fill(g, row)
        passes.append(len(g.sizes) - before)
    assert max(passes) >= 2  # the refill branch ran
    assert np.all((out >= 0.5) & (out <= 1.5))
    exact = scipy.stats.truncnorm(-5.0, -3.0, loc=3.0, scale=0.5)
    assert _ks_pvalue(out.ravel(), exact.cdf) > ALPHA


# ------------------------------------------------------------------ cost_oracles.py: sizes of one
def test_direct_oracle_single_run_batch_and_single_step():
    """n_seeds = 1 is a batch of one run (shape (1, m)); m = 1 is one transition.  With sampler="density" the B_t
    are DirectStream's draws, so c_t = log|1 + B_t K|."""
    K = -0.9
    o = co.DirectCostOracle(D2, 3, n_seeds=1, sampler="density")
    c = o.costs(K, 4)
    B = DirectStream(D2, 3, n_seeds=1).draw(4)
    assert c.shape == (1, 4) and np.allclose(c, np.log(np.abs(1.0 + B * K)), rtol=0, atol=1e-15)
    one = co.DirectCostOracle(D2, 4, sampler="density")
    assert one.costs(K, 1).shape == (1,) and one.samples_used == 1
    assert one.costs(K, 1)[0] == pytest.approx(math.log(abs(1.0 + DirectStream(D2, 4).draw(2)[1] * K)), abs=1e-15)


def test_closed_loop_oracle_single_step():
    """One transition X_1 = a (1 + B_0 K) X_0: c_0 = log|X_1/X_0| - log|a| = log|1 + B_0 K| (B_0 the first draw of
    DirectStream with the stream's seed).  Tolerance: the transition ratio is exact up to a few roundings."""
    K = -0.95
    o = co.ClosedLoopCostOracle(ClosedLoopStream(D2, 1.7, K, seed=12))
    c = o.costs(K, 1)
    b0 = DirectStream(D2, 12).draw(1)[0]
    assert c.shape == (1,) and c[0] == pytest.approx(math.log(abs(1.0 + b0 * K)), abs=1e-13)
    assert o.samples_used == 1


class _Counter:
    """A cost oracle whose t-th cost (t = 1, 2, ...) is t; records the sizes it was asked for."""

    n_seeds = None

    def __init__(self) -> None:
        self.samples_used, self.calls = 0, []

    def costs(self, K, m):
        self.calls.append(m)
        c = np.arange(self.samples_used + 1, self.samples_used + m + 1, dtype=float)
        self.samples_used += m
        return c


def test_mean_costs_in_chunks_of_one_and_two():
    """(1/m) sum_{t<=m} t = (m + 1)/2 whatever the chunk; chunk = 1 is one oracle call per cost."""
    o = _Counter()
    assert co.mean_costs(o, -1.0, 5, chunk=1) == 3.0 and o.calls == [1, 1, 1, 1, 1]
    o = _Counter()
    assert co.mean_costs(o, -1.0, 5, chunk=2) == 3.0 and o.calls == [2, 2, 1]
