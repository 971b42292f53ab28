"""The channel samplers (numerics.channel.sampling) against the exact cdfs.

Every family, and a user callable, is held to: Kolmogorov--Smirnov at 1e7 draws against the exact
cdf (scipy.stats' for the families, a closed form for the callable), and -- for the numerical
inversions -- the u-error |F(F^-1(u)) - u| <= 1e-12 on a fine grid of u, F exact.  The speed
targets of the samplers are measured by ``python -m benchmarks.bench_samplers``, not tested here.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.special
import scipy.stats

import numerics
from numerics.channel.from_callable import from_callable
from numerics.channel.sampling import pinv_sampler, truncnorm_sampler

N_KS = 10_000_000


def _ks(x_sorted: np.ndarray, F_sorted: np.ndarray) -> tuple[float, float]:
    """(D, p-value) of the one-sample Kolmogorov--Smirnov test from the sorted draws' exact cdf values."""
    n = x_sorted.size
    gap = np.arange(1, n + 1) / n - F_sorted  # D+ = max(i/n - F), D- = max(F - (i-1)/n) = 1/n - min(i/n - F)
    d = max(float(np.max(gap)), 1.0 / n - float(np.min(gap)))
    return d, float(scipy.stats.kstwo.sf(d, n))


def _tri_cdf(b):
    b = np.asarray(b)
    return np.where(b < 1.0, 2.0 * (b - 0.5) ** 2, 1.0 - 2.0 * (1.5 - b) ** 2)


_Z3 = scipy.special.ndtr(5.0 / 3.0) - scipy.special.ndtr(-5.0 / 3.0)
#: exact cdfs in closed form (scipy.stats' own would take minutes at 1e7 points for the truncated normal)
EXACT_CDF = {
    "D1": lambda b: np.asarray(b) - 0.5,
    "D2": lambda b: 3.0 * (np.asarray(b) - 0.5) ** 2 - 2.0 * (np.asarray(b) - 0.5) ** 3,
    "D3": lambda b: (scipy.special.ndtr((np.asarray(b) - 1.0) / 0.3) - scipy.special.ndtr(-5.0 / 3.0)) / _Z3,
    "D4": _tri_cdf,
    # rho(b) = 1.5 (1 - t^2), t = 2(b - 1), on [0.5, 1.5]: F = (3t - t^3 + 2)/4
    "callable": lambda b: (3.0 * (2.0 * (np.asarray(b) - 1.0)) - (2.0 * (np.asarray(b) - 1.0)) ** 3 + 2.0) / 4.0,
}


def _density(name):
    if name == "callable":
        return from_callable(lambda b: 1.5 * (1.0 - (2.0 * (b - 1.0)) ** 2), 0.5, 1.5, name="quadratic")
    return numerics.paper_density(name)


def test_closed_form_cdfs_are_scipys():
    b = np.linspace(0.5, 1.5, 101)
    ref = {"D1": scipy.stats.uniform(0.5, 1.0).cdf, "D2": scipy.stats.beta(2.0, 2.0, loc=0.5, scale=1.0).cdf,
           "D3": scipy.stats.truncnorm(-5.0 / 3.0, 5.0 / 3.0, loc=1.0, scale=0.3).cdf, "D4": scipy.stats.triang(0.5, loc=0.5, scale=1.0).cdf}
    for name, F in ref.items():
        assert np.max(np.abs(EXACT_CDF[name](b) - F(b))) < 1e-14, name
        rho = numerics.paper_density(name)  # its cdf: the frozen scipy distribution, built on the first call
        first, again = rho.cdf(b), rho.cdf(b)
        assert np.max(np.abs(first - F(b))) < 1e-14 and np.array_equal(first, again), name
    rho = _density("callable")
    assert np.max(np.abs(EXACT_CDF["callable"](b) - rho.cdf(b))) < 1e-8  # its cdf: a 2^14-point table (~3e-9)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4", "callable"])
def test_kolmogorov_smirnov_1e7(name):
    """KS at 1e7 draws against the exact cdf; the same draws against the cdf moved by 1e-3 are rejected
    (so the test can fail: a sampler off by that much anywhere would be)."""
    rho, F = _density(name), EXACT_CDF[name]
    x = np.sort(rho.sample(np.random.default_rng(np.random.SeedSequence(14)), N_KS))
    assert x.shape == (N_KS,) and x[0] >= rho.lo and x[-1] <= rho.hi
    d, p = _ks(x, F(x))
    assert p > 1e-4, (name, d, p)
    d_wrong, p_wrong = _ks(x, F(np.clip(x - 1e-3, rho.lo, rho.hi)))
    assert p_wrong < 1e-8, (name, d_wrong, p_wrong)


U = np.linspace(0.0, 1.0, 200_001)


@pytest.mark.parametrize("a, b", [(2.0, 2.0), (2.0, 5.0), (1.0, 3.0), (3.5, 1.5)])
def test_pinv_u_error_beta(a, b):
    rho = numerics.beta(a, b, 0.3, 1.8)
    draw = rho._sampler
    err = np.max(np.abs(scipy.stats.beta(a, b, loc=0.3, scale=1.5).cdf(draw.ppf(U)) - U))
    assert err <= 1e-12, err


def test_pinv_u_error_callable():
    rho = _density("callable")
    draw = pinv_sampler(rho.pdf, rho.lo, rho.hi)
    assert np.max(np.abs(EXACT_CDF["callable"](draw.ppf(U)) - U)) <= 1e-12


@pytest.mark.parametrize("mu, sigma, lo, hi", [(1.0, 0.3, 0.5, 1.5), (0.2, 0.5, 0.5, 1.5), (2.0, 0.4, 0.5, 1.5), (1.0, 0.05, 1.2, 1.4)])
def test_truncnorm_inverse_cdf_u_error(mu, sigma, lo, hi):
    """Draw with a fixed stream of uniforms: F(x_i) = u_i within 1e-12 (the last case: PINV, mass < 1e-3)."""
    dist = scipy.stats.truncnorm((lo - mu) / sigma, (hi - mu) / sigma, loc=mu, scale=sigma)
    draw = truncnorm_sampler(mu, sigma, lo, hi)
    x = draw(np.random.default_rng(3), 200_000)
    u = np.random.default_rng(3).random(200_000)
    assert x.min() >= lo and x.max() <= hi
    if hasattr(draw, "ppf"):  # PINV consumes the same uniforms by inversion
        assert np.max(np.abs(dist.cdf(draw.ppf(u)) - u)) <= 1e-12
    else:  # inversion on the side of the mean where Phi is small: x decreases in u when mirrored
        target = 1.0 - u if lo + hi > 2.0 * mu else u
        assert np.max(np.abs(dist.cdf(x) - target)) <= 1e-12


def test_samplers_reproducible_from_seed():
    for name in ("D1", "D2", "D3", "D4"):
        rho = numerics.paper_density(name)
        a = rho.sample(np.random.default_rng(np.random.SeedSequence(5)), 1000)
        b = numerics.paper_density(name).sample(np.random.default_rng(np.random.SeedSequence(5)), 1000)
        assert np.array_equal(a, b)


def test_truncnorm_blocks_are_the_draws_of_one_pass() -> None:
    """The truncated normal is drawn block by block (numerics.channel.sampling._BLOCK); across block
    boundaries the draws are bit for bit those of the one-pass inverse cdf mu + sigma ndtri(pa + (pb - pa) U)."""
    import scipy.special

    from numerics.channel.sampling import _BLOCK, truncnorm_sampler

    for mu, n in ((1.0, 2 * _BLOCK + 3), (0.7, _BLOCK), (1.3, 5)):  # D3; mirrored sides (mass mostly above/below mu)
        sgn = -1.0 if 0.5 + 1.5 > 2.0 * mu else 1.0
        a, b = sorted((sgn * (0.5 - mu) / 0.3, sgn * (1.5 - mu) / 0.3))
        pa = float(scipy.special.ndtr(a))
        pb = pa + (float(scipy.special.ndtr(b)) - pa)
        u = np.random.default_rng(11).uniform(pa, pb, n)
        want = np.clip(mu + sgn * 0.3 * scipy.special.ndtri(u), 0.5, 1.5)
        got = truncnorm_sampler(mu, 0.3, 0.5, 1.5)(np.random.default_rng(11), n)
        assert got.shape == (n,) and np.array_equal(got, want), (mu, n)
