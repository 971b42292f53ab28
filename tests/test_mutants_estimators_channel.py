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
