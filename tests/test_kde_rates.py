"""Tests of verify.experiments.kde_rates: the measured nu_{n1}, nu'_{n1} of lem:uniform-kde-rates.

Reproducibility (same seeds -> same bits), shapes, the predicted exponents, and input validation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from numerics import paper_density
from verify.experiments.kde_rates import measure_kde_rates

D2 = paper_density("D2")


def test_measure_kde_rates_reproducible_and_shaped() -> None:
    r1 = measure_kde_rates(D2, 2, [200, 2000, 20000], seeds=3, seed=7, n_grid=401)
    r2 = measure_kde_rates(D2, 2, [200, 2000, 20000], seeds=3, seed=7, n_grid=401)
    assert np.array_equal(r1.nu, r2.nu) and np.array_equal(r1.nu_prime, r2.nu_prime)
    assert r1.nu.shape == (3, 3) and r1.nu_quantiles.shape == (3, 3)
    assert r1.predicted_nu == pytest.approx(2 / 5) and r1.predicted_nu_prime == pytest.approx(1 / 5)
    assert np.all(r1.nu_quantiles[:, 0] <= r1.nu_median) and np.all(r1.nu_median <= r1.nu_quantiles[:, 2])
    assert math.isfinite(r1.slope_nu) and math.isfinite(r1.slope_nu_prime)
    r3 = measure_kde_rates(D2, 2, [200, 2000], seeds=[11, 12], n_grid=101, bandwidth="lemma")
    assert r3.n_seeds == 2 and r3.bandwidth == "lemma"
    r4 = measure_kde_rates(D2, 2, [200, 2000], seeds=[11, 12], n_grid=101, bandwidth="lemma")
    assert np.array_equal(r3.nu, r4.nu)


def test_measure_kde_rates_bad_inputs() -> None:
    with pytest.raises(ValueError, match="n1_values"):
        measure_kde_rates(D2, 2, [100], seeds=2)
    with pytest.raises(ValueError, match="seeds"):
        measure_kde_rates(D2, 2, [100, 200], seeds=0)
    with pytest.raises(ValueError, match="interval"):
        measure_kde_rates(D2, 2, [100, 200], seeds=1, interval=(0.2, 1.0))
    with pytest.raises(ValueError, match="bandwidth"):
        measure_kde_rates(D2, 2, [100, 200], seeds=1, bandwidth="silverman")
