"""Exact endpoint derivatives and cdfs of numerics.channel.families (mutation survivors, issue 17).

Beta(a, b) on [lo, lo + L]: rho'(lo) = (a - 1)/(L^2 B(a, b)) when a = 2, i.e. b (b + 1)/L^2, and
rho'(hi) = -a (a + 1)/L^2 when b = 2 -- the clipping of t that keeps rho' finite at a *singular*
endpoint (0 < a - 1 < 1) must not touch these regular ones, even for a huge other exponent.
"""

from __future__ import annotations

import numpy as np
import pytest

import numerics


def test_beta_regular_endpoint_derivatives_are_exact():
    big = 2.0**30
    left = numerics.beta(2.0, big, 0.5, 1.5)
    assert float(left.dpdf(0.5)) == pytest.approx(big * (big + 1.0), rel=1e-12)
    right = numerics.beta(big, 2.0, 0.5, 1.5)
    assert float(right.dpdf(1.5)) == pytest.approx(-big * (big + 1.0), rel=1e-12)
    # rho = 3 (1 - t)^2 and 3 t^2 on [1/2, 3/2]: rho' = -6 (1 - t) and 6 t at both ends
    assert numerics.beta(1.0, 3.0, 0.5, 1.5).dpdf(np.array([0.5, 1.5])).tolist() == pytest.approx([-6.0, 0.0], abs=1e-13)
    assert numerics.beta(3.0, 1.0, 0.5, 1.5).dpdf(np.array([0.5, 1.5])).tolist() == pytest.approx([0.0, 6.0], abs=1e-13)
    assert numerics.beta(1.0, 3.0, 0.5, 1.5).pdf(np.array([0.5, 1.5])).tolist() == pytest.approx([3.0, 0.0], abs=1e-14)


def test_triangular_cdf_scale_and_degree():
    d4 = numerics.paper_density("D4")
    assert float(d4.cdf(1.0)) == pytest.approx(0.5, rel=1e-15)
    assert (d4.scale, d4.poly_degree, d4.family) == (1.0, 1, "triangular")
    tri = numerics.triangular(0.5, 0.7, 1.5)
    assert float(tri.cdf(0.7)) == pytest.approx(0.2, rel=1e-14)                # (apex - lo)/L
    assert float(tri.cdf(1.1)) == pytest.approx(1.0 - 0.4**2 / 0.8, rel=1e-14)  # 1 - (hi - b)^2/(L (hi - apex))


def test_truncated_normal_refuses_only_a_mass_at_the_underflow_scale():
    """Mass 1.2e-300 (the upper tail beyond 37 sigma) is still a density; only z <= 1e-300 counts as no mass."""
    import scipy.special

    z = float(scipy.special.ndtr(62.958 - 100.0) - scipy.special.ndtr(61.958 - 100.0))
    assert 1.1e-300 < z < 1.3e-300
    far = numerics.truncated_normal(100.0, 1.0, 61.958, 62.958)
    x = np.linspace(61.958, 62.958, 4001)
    pdf = far.pdf(x)
    assert np.all(np.isfinite(pdf)) and float(np.sum((pdf[1:] + pdf[:-1]) * 0.5 * np.diff(x))) == pytest.approx(1.0, rel=1e-5)
    with pytest.raises(ValueError, match="truncated normal has no mass"):
        numerics.truncated_normal(100.0, 1.0, 60.0, 61.0)


def test_truncnorm_sampler_inverts_exactly_down_to_a_mass_of_1e_3():
    """Exact inversion for Z >= 1e-3 (no ppf table), PINV below (sampling module docstring)."""
    import scipy.special

    from numerics.channel.sampling import truncnorm_sampler

    assert 1.1e-3 < float(scipy.special.ndtr(-3.03) - scipy.special.ndtr(-10.0)) < 1.3e-3
    assert not hasattr(truncnorm_sampler(0.0, 1.0, 3.03, 10.0), "ppf")
    assert hasattr(truncnorm_sampler(0.0, 1.0, 3.2, 10.0), "ppf")                # Z = 6.9e-4
