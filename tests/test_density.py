"""Channel densities: pdfs against scipy.stats, normalization, derivatives, samplers, assumptions."""

import math

import numpy as np
import pytest
import scipy.stats
from hypothesis import given

import numerics
from strategies import channels

#: float64 closed forms against scipy.stats' own pdfs
PDF_RTOL = 1e-12
#: central difference of the pdf with step h = 1e-4 of the support: error h^2 |rho'''|/6,
#: below 1e-5 of max|rho'| for the channels drawn (sigma >= 0.1)
DERIV_RTOL = 1e-5


def scipy_frozen(rho):
    L = rho.hi - rho.lo
    if rho.family == "uniform":
        return scipy.stats.uniform(loc=rho.lo, scale=L)
    if rho.family == "beta":
        return scipy.stats.beta(*rho.params, loc=rho.lo, scale=L)
    if rho.family == "truncnorm":
        mu, s = rho.params
        return scipy.stats.truncnorm((rho.lo - mu) / s, (rho.hi - mu) / s, loc=mu, scale=s)
    if rho.family == "triangular":
        return scipy.stats.triang((rho.params[0] - rho.lo) / L, loc=rho.lo, scale=L)
    raise AssertionError(rho.family)


@given(channels())
def test_pdf_matches_scipy_stats(rho):
    b = np.linspace(rho.lo, rho.hi, 301)[1:-1]
    ref = scipy_frozen(rho).pdf(b)
    np.testing.assert_allclose(rho.pdf(b), ref, rtol=PDF_RTOL, atol=1e-13)
    assert rho.pdf(np.array([rho.lo - 1e-3, rho.hi + 1e-3])).tolist() == [0.0, 0.0]


@given(channels())
def test_dpdf_is_derivative_of_pdf(rho):
    L = rho.hi - rho.lo
    h = 1e-4 * L
    b = np.linspace(rho.lo + 0.01 * L, rho.hi - 0.01 * L, 97)
    b = b[np.all(np.abs(b[:, None] - np.asarray(rho.kinks + (1e9,))[None, :]) > 3 * h, axis=1)]
    cd = (rho.pdf(b + h) - rho.pdf(b - h)) / (2 * h)
    scale = max(1.0, float(np.max(np.abs(cd))))
    np.testing.assert_allclose(rho.dpdf(b), cd, atol=DERIV_RTOL * scale)


@pytest.mark.parametrize("name", numerics.PAPER_DENSITY_NAMES)
def test_paper_densities_normalized_and_sampled(name, rng):
    rho = numerics.paper_density(name)
    x, w = np.polynomial.legendre.leggauss(80)
    total = 0.0
    for a, b in zip(rho.breakpoints[:-1], rho.breakpoints[1:]):
        total += 0.5 * (b - a) * np.sum(w * rho.pdf(0.5 * (b - a) * x + 0.5 * (a + b)))
    assert abs(total - 1.0) < 1e-13
    s = rho.sample(rng, 200_000)
    assert np.all((s >= rho.lo) & (s <= rho.hi))
    # 5 standard errors of the sample mean
    assert abs(s.mean() - rho.mean()) < 5 * rho.std() / math.sqrt(s.size)


def test_paper_density_definitions():
    """Section 6 setup and SM5: supports and shapes as the paper defines them."""
    assert numerics.paper_density("D1").support == (0.5, 1.5)
    d2 = numerics.paper_density("D2")
    assert (d2.family, d2.params) == ("beta", (2.0, 2.0))
    d3 = numerics.paper_density("D3")
    assert (d3.family, d3.params) == ("truncnorm", (1.0, 0.3))
    d4 = numerics.paper_density("D4")
    assert d4.kinks == (1.0,) and float(d4.pdf(1.0)) == 2.0
    assert numerics.paper_density("SM5").support == (0.92, 1.08)


def test_assumptions_are_reported_not_assumed():
    rep = {n: numerics.paper_density(n).assumptions() for n in ("D1", "D2", "D3", "D4")}
    assert rep["D1"].a2 and rep["D3"].a2
    # Beta(2,2) vanishes at both endpoints: rho > 0 on the closed interval fails
    assert rep["D2"].c2 is True and rep["D2"].positive_on_closed_interval is False and rep["D2"].a2 is False
    assert rep["D4"].c2 is False and rep["D4"].a2 is False
    assert all(r.a1 for r in rep.values())
    cal = numerics.from_callable(lambda b: np.full_like(b, 0.5), 1.0, 3.0)
    assert cal.assumptions().c2 is None and cal.assumptions().a2 is None


def test_from_callable_matches_builtin():
    tri = numerics.triangular(0.5, 1.0, 1.5)
    user = numerics.from_callable(tri.pdf, 0.5, 1.5, kinks=(1.0,), smoothness=0)
    b = np.linspace(0.55, 1.45, 50)
    np.testing.assert_allclose(user.pdf(b), tri.pdf(b), rtol=1e-15)
    np.testing.assert_allclose(user.dpdf(b[np.abs(b - 1) > 1e-2]), tri.dpdf(b[np.abs(b - 1) > 1e-2]), atol=1e-8)


@pytest.mark.parametrize(
    "build, match",
    [
        (lambda: numerics.uniform(0.0, 1.0), "touches or crosses 0"),
        (lambda: numerics.uniform(-0.5, 1.0), "touches or crosses 0"),
        (lambda: numerics.uniform(1.5, 0.5), "reversed"),
        (lambda: numerics.uniform(0.5, float("nan")), "finite"),
        (lambda: numerics.beta(0.5, 2, 0.5, 1.5), "a >= 1"),
        (lambda: numerics.truncated_normal(1.0, -0.3, 0.5, 1.5), "sigma"),
        (lambda: numerics.triangular(0.5, 2.0, 1.5), "apex"),
        (lambda: numerics.from_callable(lambda b: b - 1.0, 0.5, 1.5), "nonnegative"),
        (lambda: numerics.from_callable(lambda b: np.full_like(b, 2.0), 0.5, 1.5), "integrate to 1"),
        (lambda: numerics.from_callable(lambda b: np.full_like(b, 1.0 + 1e-9), 0.5, 1.5), "integrate to 1"),
        (lambda: numerics.from_callable(lambda b: np.where(b > 1, np.inf, 1.0), 0.5, 1.5), "finite"),
        (lambda: numerics.paper_density("D9"), "must be one of"),
    ],
)
def test_bad_density_input(build, match):
    with pytest.raises(ValueError, match=match):
        build()


def test_triangular_with_apex_on_an_endpoint():
    """Found by tests/test_accuracy.py: the apex on b_max must carry rho(b_max) = 2/L, not 0."""
    up = numerics.triangular(0.5, 1.5, 1.5)
    down = numerics.triangular(0.5, 0.5, 1.5)
    np.testing.assert_allclose(up.pdf(np.array([0.5, 1.0, 1.5])), [0.0, 1.0, 2.0])
    np.testing.assert_allclose(down.pdf(np.array([0.5, 1.0, 1.5])), [2.0, 1.0, 0.0])
    assert up.kinks == () and down.kinks == ()
