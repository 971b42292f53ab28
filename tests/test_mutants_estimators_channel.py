"""Closed forms and exact boundaries of numerics.channel (Density, families, samplers, from_callable, from_samples).

Written against the survivors of the mutation run (tools/mutate.py): the support is closed, the
cdf is clipped to [0, 1], the moments of the paper densities have closed forms, the assumption
report follows the rules of section 2.1, the Gauss--Legendre pieces integrate polynomials exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import numerics
from numerics.channel.density import check_density, check_support, piecewise_gauss_legendre


# ----------------------------------------------------------------------------- Density
def test_pdf_and_dpdf_on_the_closed_support_and_zero_outside():
    d1 = numerics.paper_density("D1")
    assert d1.pdf(np.array([0.5, 1.0, 1.5])).tolist() == [1.0, 1.0, 1.0]
    assert d1.pdf(np.array([0.5 - 1e-12, 1.5 + 1e-12, 3.0])).tolist() == [0.0, 0.0, 0.0]
    ramp = numerics.triangular(0.5, 1.5, 1.5)                      # rho = 2(b - 1/2), rho' = 2
    assert ramp.dpdf(np.array([0.5, 1.0, 1.5, 0.4, 1.6])).tolist() == [2.0, 2.0, 2.0, 0.0, 0.0]
    assert ramp.pdf_inside(np.array([1.0])).tolist() == [1.0]
    assert ramp.dpdf_inside(np.array([1.0])).tolist() == [2.0]
    assert float(ramp.pdf(1.25)) == 1.5
    assert d1.support == (0.5, 1.5)
    assert numerics.paper_density("D4").breakpoints == (0.5, 1.0, 1.5)


def test_cdf_is_clipped_to_the_support():
    d1 = numerics.paper_density("D1")
    assert d1.cdf(np.array([0.0, 0.5, 1.0, 1.25, 1.5, 9.0])).tolist() == [0.0, 0.0, 0.5, 0.75, 1.0, 1.0]


def test_sample_shape_and_generator_check():
    d1 = numerics.paper_density("D1")
    x = d1.sample(np.random.default_rng(0), (2, 3))
    assert x.shape == (2, 3) and x.dtype == np.float64
    assert np.array_equal(x.ravel(), d1.sample(np.random.default_rng(0), 6))
    with pytest.raises(ValueError, match="rng must be a numpy.random.Generator, got int"):
        d1.sample(0, 3)


def test_mean_and_std_closed_forms():
    d1, d2, ramp = numerics.paper_density("D1"), numerics.paper_density("D2"), numerics.triangular(0.5, 1.5, 1.5)
    assert d1.mean() == pytest.approx(1.0, rel=1e-15)
    assert d1.std() == pytest.approx(1.0 / math.sqrt(12.0), rel=1e-14)
    assert d2.std() == pytest.approx(math.sqrt(1.0 / 20.0), rel=1e-14)           # Beta(2,2): var = 1/20 on width 1
    assert ramp.mean() == pytest.approx(7.0 / 6.0, rel=1e-15)                   # 1/2 + 2/3
    assert ramp.std() == pytest.approx(math.sqrt(1.0 / 18.0), rel=1e-14)


def test_assumption_reports():
    r1 = numerics.paper_density("D1").assumptions()
    assert (r1.a1, r1.positive_on_closed_interval, r1.c2, r1.a2) == (True, True, True, True)
    assert r1.detail == "A1 holds; A2 holds" and r1.min_pdf == 1.0
    r2 = numerics.paper_density("D2").assumptions()
    assert (r2.positive_on_closed_interval, r2.c2, r2.a2, r2.min_pdf) == (False, True, False, 0.0)
    assert r2.argmin_pdf in (0.5, 1.5)
    assert "so rho > 0 on the closed interval fails" in r2.detail and "A2 holds" not in r2.detail
    r4 = numerics.paper_density("D4").assumptions()
    assert (r4.c2, r4.a2) == (False, False) and "rho' jumps at [1.0]" in r4.detail
    r_c2 = numerics.beta(3.5, 3.5, 0.5, 1.5).assumptions()                      # C^2 exactly: smoothness 2
    assert r_c2.smoothness == 2 and r_c2.c2 is True
    r_c1 = numerics.beta(2.5, 3.0, 0.5, 1.5).assumptions()
    assert r_c1.c2 is False and "rho is only C^1 at an endpoint" in r_c1.detail
    pos = numerics.from_callable(lambda b: 0.5 + 0.0 * b, 0.5, 2.5).assumptions()
    assert (pos.c2, pos.a2) == (None, None) and "C^2 not verified" in pos.detail and pos.min_pdf == 0.5
    zero = numerics.from_callable(lambda b: 2.0 * (b - 0.5), 0.5, 1.5).assumptions()
    assert (zero.c2, zero.a2) == (None, False)


def test_piecewise_gauss_legendre_integrates_polynomials_exactly():
    x, w = piecewise_gauss_legendre((0.0, 1.0, 3.0), 3)
    assert x.shape == (6,) and np.all((x[:3] > 0.0) & (x[:3] < 1.0)) and np.all((x[3:] > 1.0) & (x[3:] < 3.0))
    assert float(np.sum(w[:3])) == pytest.approx(1.0, rel=1e-15) and float(np.sum(w[3:])) == pytest.approx(2.0, rel=1e-15)
    assert float(np.sum(w * x)) == pytest.approx(4.5, rel=1e-15)                # int_0^3 x
    assert float(np.sum(w * x**5)) == pytest.approx(3.0**6 / 6.0, rel=1e-14)   # exact up to degree 2m - 1


def test_check_support_and_check_density():
    assert check_support(1e-300, 1.0) == (1e-300, 1.0)
    with pytest.raises(ValueError, match=r"support must lie in \(0, inf\) .* got b_min = 0\.0, which touches or crosses 0"):
        check_support(0.0, 1.0)
    with pytest.raises(ValueError, match=r"got \[1\.0, 1\.0\] \(reversed or empty\)"):
        check_support(1.0, 1.0)
    d1 = numerics.paper_density("D1")
    assert check_density(d1) is d1


# ----------------------------------------------------------------------------- families
def test_beta_endpoint_derivatives_stay_finite_where_singular_and_vanish_where_not():
    import scipy.stats

    lo, hi = 0.5, 1.5
    sing_lo = numerics.beta(1.5, 2.0, lo, hi)               # rho' ~ t^(-1/2) at b_min: clipped, finite
    assert math.isfinite(float(sing_lo.dpdf(lo))) and float(sing_lo.dpdf(lo)) > 1e8
    sing_hi = numerics.beta(2.0, 1.5, lo, hi)
    assert math.isfinite(float(sing_hi.dpdf(hi))) and float(sing_hi.dpdf(hi)) < -1e7
    assert float(numerics.beta(2.5, 2.0, lo, hi).dpdf(lo)) == 0.0          # 1.5 t^(1/2) (1-t) -> 0
    assert float(numerics.beta(2.0, 2.5, lo, hi).dpdf(hi)) == 0.0
    b = np.array([0.5, 0.6, 1.0, 1.4, 1.5])
    for a_, b_ in ((1.0, 3.0), (3.0, 1.0), (1.0, 1.0), (17.0, 2.0), (2.5, 1.5)):
        rho = numerics.beta(a_, b_, lo, hi)
        np.testing.assert_allclose(rho.pdf(b), scipy.stats.beta(a_, b_, loc=lo, scale=1.0).pdf(b), rtol=1e-12, atol=1e-13)
    ref = lambda x: scipy.stats.beta(3.0, 1.0, loc=lo, scale=1.0).pdf(x)  # noqa: E731 - 3 t^2, rho' = 6 t
    assert numerics.beta(3.0, 1.0, lo, hi).dpdf(np.array([1.0])).tolist() == pytest.approx([3.0], rel=1e-14)
    assert ref(1.0) == pytest.approx(0.75, rel=1e-14)
    assert numerics.beta(1.0, 3.0, lo, hi).dpdf(np.array([1.0])).tolist() == pytest.approx([-3.0], rel=1e-14)
    assert numerics.beta(1.0, 1.0, lo, hi).dpdf(np.array([0.7, 1.2])).tolist() == [0.0, 0.0]


def test_beta_metadata():
    assert numerics.beta(17.0, 2.0, 0.5, 1.5).poly_degree == 17                 # integer powers up to 16
    assert numerics.beta(2.0, 3.0, 0.5, 1.5).poly_degree == 3
    assert numerics.beta(2.5, 2.0, 0.5, 1.5).poly_degree is None
    r = numerics.beta(2.5, 2.0, 0.5, 1.5)
    assert r.smoothness == 1 and r.endpoint_singular == (True, False) and r.family == "beta" and r.params == (2.5, 2.0)
    assert numerics.beta(2.0, 3.5, 0.5, 1.5).endpoint_singular == (False, True)
    assert numerics.beta(2.0, 2.0, 0.5, 1.5).smoothness == math.inf
    assert numerics.beta(2.0, 5.0, 0.3, 1.8).name == "beta(2,5)@[0.3,1.8]"
    assert numerics.beta(1.0, 1.0, 0.5, 1.5).pdf(np.array([0.5, 1.0, 1.5])).tolist() == [1.0, 1.0, 1.0]
    for a_, b_ in ((0.99, 2.0), (2.0, 0.99)):
        with pytest.raises(ValueError, match="Beta shapes must satisfy a >= 1 and b >= 1"):
            numerics.beta(a_, b_, 0.5, 1.5)


def test_beta_samplers_invert_the_exact_cdf():
    import scipy.stats

    u = np.linspace(0.0, 1.0, 257)
    for a_, b_ in ((1.0, 2.0), (2.0, 1.0), (1.0, 1.0), (2.5, 1.0)):
        rho = numerics.beta(a_, b_, 0.5, 1.5)
        x = rho._sampler.ppf(u)
        assert np.max(np.abs(scipy.stats.beta(a_, b_, loc=0.5, scale=1.0).cdf(x) - u)) <= 1e-12


def test_uniform_truncnorm_triangular_details():
    import scipy.stats

    u = numerics.uniform(0.5, 2.5)
    assert u.pdf(np.array([1.0])).tolist() == [0.5] and u.dpdf(np.array([1.0])).tolist() == [0.0]
    assert (u.family, u.poly_degree, u.scale, u.name) == ("uniform", 0, 2.0, "uniform@[0.5,2.5]")
    assert float(u.cdf(1.0)) == 0.25
    t = numerics.truncated_normal(1.2, 0.4, 0.5, 1.5)
    b = np.array([0.5, 0.9, 1.2, 1.5])
    n = scipy.stats.norm(1.2, 0.4)
    np.testing.assert_allclose(t.pdf(b), n.pdf(b) / (n.cdf(1.5) - n.cdf(0.5)), rtol=1e-13)
    np.testing.assert_allclose(t.dpdf(b), -(b - 1.2) / 0.16 * t.pdf(b), rtol=1e-15)
    assert t.name == "truncnorm(1.2,0.4)@[0.5,1.5]" and t.params == (1.2, 0.4)
    with pytest.raises(ValueError, match="truncated normal has no mass"):
        numerics.truncated_normal(0.0, 0.01, 5.0, 6.0)
    far = numerics.truncated_normal(2.0, 0.1, 0.9, 1.0)     # mass ~ 8e-24: still a density
    assert far.pdf(np.array([1.0])).tolist()[0] > 0.0
    for apex, kinks in ((0.5, ()), (1.5, ()), (0.7, (0.7,))):
        tri = numerics.triangular(0.5, apex, 1.5)
        ref = scipy.stats.triang((apex - 0.5), loc=0.5, scale=1.0)
        b = np.array([0.5, 0.6, 0.7, 0.71, 1.0, 1.5])
        np.testing.assert_allclose(tri.pdf(b), ref.pdf(b), rtol=1e-13, atol=1e-14) if apex != 0.5 else None
        assert tri.kinks == kinks and tri.smoothness == (0.0 if kinks else math.inf)
    rise = numerics.triangular(0.5, 0.7, 1.5)                # up = 2/0.2, down = 2/0.8
    assert rise.dpdf(np.array([0.6, 0.7, 1.0])).tolist() == pytest.approx([10.0, -2.5, -2.5], rel=1e-14)
    assert rise.pdf(np.array([0.6, 0.7, 1.1])).tolist() == pytest.approx([1.0, 2.0, 1.0], rel=1e-13)
    assert numerics.triangular(0.5, 0.5, 1.5).dpdf(np.array([0.5, 1.0])).tolist() == [-2.0, -2.0]
    assert numerics.triangular(0.5, 1.5, 1.5).dpdf(np.array([1.0, 1.5])).tolist() == [2.0, 2.0]
    assert numerics.triangular(0.5, 1.0, 1.5).name == "triangular(0.5,1,1.5)"
    with pytest.raises(ValueError, match=r"apex must lie in \[lo, hi\]"):
        numerics.triangular(0.5, 0.4, 1.5)


def test_paper_densities_by_name():
    want = {"D1": ("uniform", 0.5, 1.5, ()), "D2": ("beta", 0.5, 1.5, (2.0, 2.0)), "D3": ("truncnorm", 0.5, 1.5, (1.0, 0.3)),
            "D4": ("triangular", 0.5, 1.5, (1.0,)), "SM5": ("uniform", 0.92, 1.08, ())}
    for name, (family, lo, hi, params) in want.items():
        rho = numerics.paper_density(name.lower())
        assert (rho.family, rho.lo, rho.hi, rho.params, rho.name) == (family, lo, hi, params, name)
    with pytest.raises(ValueError, match=r"name must be one of \('D1', 'D2', 'D3', 'D4', 'SM5'\), got 'D5'"):
        numerics.paper_density("D5")


# ----------------------------------------------------------------------------- from_callable
def test_from_callable_derivative_one_sided_at_the_ends():
    """rho = 2(b - 1/2), clipped to the support outside it: only one-sided differences see the slope 2 at the ends."""
    ramp = numerics.from_callable(lambda b: 2.0 * (np.clip(b, 0.5, 1.5) - 0.5), 0.5, 1.5)
    d = ramp.dpdf(np.array([0.5, 0.5 + 1e-4, 1.0, 1.5 - 1e-4, 1.5]))
    np.testing.assert_allclose(d, 2.0, rtol=1e-9)
    quad = numerics.from_callable(lambda b: 3.0 * (np.clip(b, 0.5, 1.5) - 0.5) ** 2, 0.5, 1.5)   # rho' = 6(b - 1/2)
    np.testing.assert_allclose(quad.dpdf(np.array([0.5, 0.75, 1.5])), [0.0, 1.5, 6.0], atol=1e-8)
    cubic = numerics.from_callable(lambda b: 4.0 * (b - 0.5) ** 3, 0.5, 1.5)     # Richardson: exact for cubics
    np.testing.assert_allclose(cubic.dpdf(np.array([0.8, 1.0, 1.3])), 12.0 * (np.array([0.8, 1.0, 1.3]) - 0.5) ** 2, rtol=1e-9)


def test_from_callable_cdf_table_and_fields():
    ramp = numerics.from_callable(lambda b: 2.0 * (b - 0.5), 0.5, 1.5, kinks=(1.2, 0.9), name="ramp")
    b = np.array([0.5, 0.75, 1.0, 1.25, 1.5])                # grid points of the 2^14-cell table
    np.testing.assert_allclose(ramp.cdf(b), (b - 0.5) ** 2, rtol=1e-13, atol=1e-15)
    assert ramp.kinks == (0.9, 1.2) and ramp.name == "ramp" and ramp.family == "callable"
    assert ramp.scale == 1.0 / 16.0 and ramp.endpoint_singular == (True, True) and math.isnan(ramp.smoothness)
    smooth = numerics.from_callable(lambda b: 2.0 * (b - 0.5), 0.5, 1.5, smoothness=3)
    assert smooth.smoothness == 3.0 and smooth.endpoint_singular == (False, False)
    own = numerics.from_callable(lambda b: 2.0 * (b - 0.5), 0.5, 1.5, sampler=lambda rng, n: np.full(n, 1.0),
                                 dpdf=lambda b: np.full_like(b, 7.0))
    assert own.sample(np.random.default_rng(0), 3).tolist() == [1.0, 1.0, 1.0]
    assert own.dpdf(np.array([1.0])).tolist() == [7.0]
    x = ramp.sample(np.random.default_rng(0), 2000)
    assert x.min() >= 0.5 and x.max() <= 1.5 and abs(x.mean() - 7.0 / 6.0) < 0.02
    const = numerics.from_callable(lambda b: 1.0, 0.5, 1.5)                       # a constant broadcasts
    assert const.pdf(np.array([0.6, 0.7])).tolist() == [1.0, 1.0]


def test_from_callable_refusals_name_the_first_bad_point():
    with pytest.raises(ValueError, match=r"pdf must be nonnegative on \[0\.5, 1\.5\] .* at b = (np\.float64\()?0\.5\)?$"):
        numerics.from_callable(lambda b: b - 1.0, 0.5, 1.5)
    with pytest.raises(ValueError, match=r"pdf must be finite on \[0\.5, 1\.5\], got .*inf.* at b = (np\.float64\()?1\.0\)?$"):
        numerics.from_callable(lambda b: np.where(b == 1.0, np.inf, 1.0), 0.5, 1.5)
    for k in (0.5, 1.5, 2.0):
        with pytest.raises(ValueError, match=r"kinks must lie strictly inside \(0\.5, 1\.5\)"):
            numerics.from_callable(lambda b: np.ones_like(b), 0.5, 1.5, kinks=(k,))
    with pytest.raises(ValueError, match="pdf must be callable"):
        numerics.from_callable(1.0, 0.5, 1.5)
    with pytest.raises(ValueError, match=r"within 1e-10; its integral is 1\.00000000012"):
        numerics.from_callable(lambda b: np.full_like(b, 1.0 + 1.2e-10), 0.5, 1.5)
    ok = numerics.from_callable(lambda b: np.full_like(b, 1.0 + 1.2e-10), 0.5, 1.5, norm_tol=1e-9)
    assert ok.lo == 0.5
    assert numerics.from_callable(lambda b: np.full_like(b, 1.0 + 5e-11), 0.5, 1.5).hi == 1.5


# ----------------------------------------------------------------------------- from_samples
def test_from_samples_fields_normalization_and_draws():
    from numerics.channel.from_samples import BANDWIDTH_RULE, from_samples

    data = np.array([0.8, 0.9, 1.0, 1.05, 1.1, 1.2, 1.3])
    rho = from_samples(data, support=(0.5, 1.5), bandwidth=0.2)
    assert rho.h == 0.2 and rho.order == 2 and rho.bandwidth_rule == "given" and rho.support_source == "given"
    assert rho.samples.tolist() == sorted(data.tolist()) and rho.params == (0.2,)
    assert rho.scale == pytest.approx(0.025, rel=1e-15)                           # panels at most h/8
    cuts = np.unique(np.clip(np.concatenate([[0.5, 1.5], data - 0.2, data + 0.2]), 0.5, 1.5))
    x, w = piecewise_gauss_legendre(tuple(cuts), 12)                              # exact: the KDE is a polynomial between cuts
    assert float(np.sum(w * rho.pdf(x))) == pytest.approx(1.0, abs=1e-9)        # renormalised on the support
    assert rho.mass == pytest.approx(float(np.sum(w * rho.estimate.pdf(x))), rel=1e-9)
    assert float(rho.cdf(0.5)) == 0.0 and float(rho.cdf(1.5)) == 1.0
    xm = np.linspace(0.5, 1.0, 4097)
    assert float(rho.cdf(1.0)) == pytest.approx(float(np.trapezoid(rho.pdf(xm), xm)), abs=1e-7)
    h = 1e-6
    assert float(rho.dpdf(np.array([1.02]))[0]) == pytest.approx(float((rho.pdf(1.02 + h) - rho.pdf(1.02 - h)) / (2 * h)), rel=1e-6)
    boot = from_samples(data, support=(0.5, 1.5), bandwidth=0.2, draws="bootstrap").sample(np.random.default_rng(1), 50)
    assert set(boot.tolist()) <= set(data.tolist()) and len(set(boot.tolist())) > 1
    kde_draws = rho.sample(np.random.default_rng(1), 200)
    assert not set(kde_draws.tolist()) <= set(data.tolist()) and kde_draws.min() >= 0.5 and kde_draws.max() <= 1.5
    rule = from_samples(data, support=(0.5, 1.5), c_h=0.5)
    assert rule.bandwidth_rule == BANDWIDTH_RULE.replace("c_h", "c_h = 0.5, c_h", 1)
    assert rule.bandwidth_rule.startswith("h = c_h = 0.5, c_h * stdev(B)")


def test_from_samples_assumptions_and_refusals():
    from numerics.channel.from_samples import from_samples

    data = np.array([0.8, 0.9, 1.0, 1.05, 1.1, 1.2, 1.3])
    own = from_samples(data, bandwidth=0.2)
    assert (own.lo, own.hi, own.support_source) == (0.8, 1.3, "data")
    rep = own.assumptions()
    assert rep.detail.startswith("A1 holds (support = the data's range); the estimate is > 0 on the support")
    assert (rep.c2, rep.a2, rep.a1) == (None, None, True)
    gap = from_samples(np.array([0.6, 0.62, 1.38, 1.4]), support=(0.5, 1.5), bandwidth=0.05).assumptions()
    assert gap.detail.startswith("A1 holds (support given); the estimate vanishes at b = ")
    assert gap.positive_on_closed_interval is False
    assert from_samples([1.0, 1.1], support=(0.5, 1.5), bandwidth=0.3).samples.size == 2
    for kwargs, msg in ((dict(samples=[1.0]), "at least 2 gains"), (dict(draws="both"), "draws must be 'kde' or 'bootstrap'"),
                        (dict(bandwidth="silverman"), "bandwidth must be 'rule' or a positive float"),
                        (dict(bandwidth=0.0), "bandwidth must be 'rule' or a positive float"),
                        (dict(bandwidth=math.inf), "bandwidth must be 'rule' or a positive float")):
        args = dict(samples=data, support=(0.5, 1.5))
        args.update(kwargs)
        with pytest.raises(ValueError, match=msg):
            from_samples(**args)
    with pytest.raises(ValueError, match="order = 4: the order-4 KDE is negative"):
        from_samples(np.array([0.6, 0.62, 1.38, 1.4]), support=(0.5, 1.5), order=4, bandwidth=0.05)


def test_from_callable_falls_back_to_the_cdf_table_when_pinv_fails(monkeypatch):
    """Documented fallback: if PINV cannot be set up, the first draw switches to inverting the cdf table for good."""
    import importlib

    fc = importlib.import_module("numerics.channel.from_callable")        # the module (the package exports the function)

    calls = []

    def broken(*args, **kwargs):
        def draw(rng, n):
            calls.append(n)
            raise RuntimeError("PINV setup failed")
        return draw

    monkeypatch.setattr(fc, "pinv_sampler", broken)
    ramp = fc.from_callable(lambda b: 2.0 * (b - 0.5), 0.5, 1.5)       # F(b) = (b - 1/2)^2, F^-1(u) = 1/2 + sqrt(u)
    x = ramp.sample(np.random.default_rng(4), 500)
    y = ramp.sample(np.random.default_rng(5), 500)
    assert calls == [500]                                                   # tried once, then the table for good
    np.testing.assert_allclose(x, 0.5 + np.sqrt(np.random.default_rng(4).random(500)), atol=1e-4)
    np.testing.assert_allclose(y, 0.5 + np.sqrt(np.random.default_rng(5).random(500)), atol=1e-4)


# ----------------------------------------------------------------------------- samplers
def test_inverse_cdf_samplers_are_the_documented_formulas():
    from numerics.channel.sampling import triangular_sampler, uniform_sampler

    u = np.random.default_rng(7).random(5)
    assert np.array_equal(uniform_sampler(0.5, 2.5)(np.random.default_rng(7), 5), 0.5 + 2.0 * u)
    assert np.array_equal(triangular_sampler(0.5, 0.7, 1.5)(np.random.default_rng(7), 5),
                          np.random.default_rng(7).triangular(0.5, 0.7, 1.5, 5))


def test_truncnorm_sampler_side_and_pinv_switch():
    """Inversion on the side of the mean where Phi is small: x(u) = F^-1(u) for a mean at or right of the
    midpoint, F^-1(1 - u) (mirrored) for a mean left of it; PINV (with a ppf) below a mass of 1e-3."""
    import scipy.stats

    from numerics.channel.sampling import truncnorm_sampler

    u = np.random.default_rng(2).random(64)
    for mu, mirrored in ((1.0, False), (1.3, False), (0.7, True)):
        dist = scipy.stats.truncnorm((0.5 - mu) / 0.3, (1.5 - mu) / 0.3, loc=mu, scale=0.3)
        x = truncnorm_sampler(mu, 0.3, 0.5, 1.5)(np.random.default_rng(2), 64)
        np.testing.assert_allclose(x, dist.ppf(1.0 - u if mirrored else u), rtol=1e-12)
    small = truncnorm_sampler(0.0, 0.1, 0.5, 0.6)             # mass ~ 3e-7: PINV of exp(-(x - mu)^2 / (2 sigma^2))
    assert hasattr(small, "ppf") and small.center == pytest.approx(0.5 + 1e-7, rel=1e-12)
    ref = scipy.stats.truncnorm(5.0, 6.0, loc=0.0, scale=0.1)
    q = np.linspace(0.0, 1.0, 129)
    assert np.max(np.abs(ref.cdf(small.ppf(q)) - q)) <= 1e-11
    big = truncnorm_sampler(1.0, 0.05, 1.2, 1.4)              # mass 3.2e-5 (< 1e-3): PINV too
    assert hasattr(big, "ppf")
    assert not hasattr(truncnorm_sampler(1.0, 0.3, 0.5, 1.5), "ppf")


def test_pinv_sampler_arguments_and_center():
    from numerics.channel.sampling import U_RESOLUTION, pinv_sampler

    f = lambda x: x * (1.0 - x)  # noqa: E731
    s = pinv_sampler(f, 0.0, 1.0)
    assert s.u_resolution == U_RESOLUTION == 1e-12 and s.center == 0.5              # the u-error bound; the midpoint
    assert pinv_sampler(f, 0.0, 1.0, center=0.0).center == pytest.approx(1e-6, rel=1e-12)   # kept inside the domain
    assert pinv_sampler(f, 0.0, 1.0, center=1.0).center == pytest.approx(1.0 - 1e-6, rel=1e-12)
    assert pinv_sampler(f, 0.0, 1.0, center=0.3).center == 0.3
    assert pinv_sampler(f, 0.5, 2.5, center=0.5).center == pytest.approx(0.5 + 2e-6, rel=1e-15)     # 1e-6 of the width
    assert pinv_sampler(f, 0.5, 2.5, center=9.0).center == pytest.approx(2.5 - 2e-6, rel=1e-15)
    for ok in (1e-15, 1e-5):
        assert pinv_sampler(f, 0.0, 1.0, u_resolution=ok).u_resolution == ok
    for bad in (9e-16, 1.1e-5):
        with pytest.raises(ValueError, match=r"u_resolution must lie in \[1e-15, 1e-5\]"):
            pinv_sampler(f, 0.0, 1.0, u_resolution=bad)
    for lo, hi in ((1.0, 1.0), (1.0, 0.0), (0.0, np.inf)):
        with pytest.raises(ValueError, match="need finite lo < hi"):
            pinv_sampler(f, lo, hi)
    vec = pinv_sampler(lambda x: np.asarray(x) * (1.0 - np.asarray(x)), 0.0, 1.0)   # the vectorized pdf, one point at a time
    x = vec(np.random.default_rng(0), 4000)
    assert x.shape == (4000,) and abs(x.mean() - 0.5) < 0.02 and x.min() >= 0.0 and x.max() <= 1.0
    q = np.linspace(0.0, 1.0, 65)
    assert np.max(np.abs(3 * vec.ppf(q) ** 2 - 2 * vec.ppf(q) ** 3 - q)) <= 1e-12


def test_from_samples_defaults_scale_and_reprs():
    import re

    from numerics.channel.from_samples import from_samples
    from numerics.kde import algorithm2_bandwidth

    data = np.array([0.8, 0.9, 1.0, 1.05, 1.1, 1.2, 1.3])
    rule = from_samples(data, support=(0.5, 1.5))
    assert rule.h == algorithm2_bandwidth(data, 2, 1.0) and rule.order == 2 and rule.smoothness == 1.0
    assert rule.bandwidth_rule.startswith("h = c_h = 1, c_h * stdev(B)")
    wide = from_samples(data, support=(0.5, 1.5), bandwidth=2.0)
    assert wide.scale == 1.0 / 16.0                                               # (b_max - b_min)/16 < h/8
    assert repr(wide) == "KDEDensity('KDE[n=7, s=2, h=2]' on [0.5, 1.5], n=7, h=2)"
    assert repr(numerics.paper_density("D1")) == "Density('D1' on [0.5, 1.5])"
    with pytest.raises(ValueError, match=r"the order-4 KDE is negative at b = ") as e:
        from_samples(np.array([0.6, 0.62, 1.38, 1.4]), support=(0.5, 1.5), order=4, bandwidth=0.05)
    b = float(re.search(r"negative at b = ([0-9.e+-]+)", str(e.value)).group(1))
    from numerics.kde import kde

    assert float(kde(np.array([0.6, 0.62, 1.38, 1.4]), 0.05, 4, support=(0.5, 1.5)).pdf(np.array([b]))[0]) < 0.0
