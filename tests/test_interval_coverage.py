"""Coverage of the interval method of verify.experiments.stats on a case with an exact answer.

The design is fig:variance's naive-variance slope in quick mode: 7 eps values on [1e-5, 1e-2]
(half decades), 8 seeds, M = 5e4 draws per seed.  Per seed and eps, the sample variance of psi is
simulated as Var_exact(eps) * Gamma(a, 1/a) with a = eps M (mean Var_exact, relative standard error
(eps M)^(-1/2), the heavy skew of a variance estimated from ~eps M window hits), Var_exact the
exact D2 variance by quadrature (numerics.estimators.estimator_moments).  The exact answer is the
OLS slope of log10 Var_exact on the same eps.  Over 400 replications the 95% interval of
``bootstrap_slope(..., aggregate="mean")`` must cover it at least 90% of the time.

Measured (seed 20261215, 400 replications): jackknife t-interval 0.93; the 8-seed percentile bootstrap it
replaced 0.78.
"""

from __future__ import annotations

import numpy as np
import pytest

import numerics
from numerics.estimators import estimator_moments
from verify.experiments.stats import _bootstrap_ci, bootstrap_slope, loglog_slope

EPS = np.geomspace(1e-5, 1e-2, 7)
N_SEEDS, M, REPS = 8, 50_000, 400


@pytest.fixture(scope="module")
def design():
    rho = numerics.paper_density("D2")
    k = numerics.k_star(rho).k_star
    v = np.array([float(estimator_moments("naive", rho, k, float(e)).variance) for e in EPS])
    truth = loglog_slope(EPS, v).slope
    rng = np.random.default_rng(20261215)
    a = EPS * M
    Y = v * rng.gamma(a, 1.0 / a, size=(REPS, N_SEEDS, EPS.size))
    return truth, Y


def _coverage(truth: float, Y: np.ndarray, method: str) -> float:
    hits = 0
    for r in range(Y.shape[0]):
        if method == "jackknife-t":
            lo, hi = bootstrap_slope(EPS, Y[r], aggregate="mean").ci
        else:  # the interval before issue 11: percentile bootstrap over seeds
            lx = np.log10(EPS)
            stat = lambda idx, y=Y[r]: float(np.polyfit(lx, np.log10(y[idx].mean(axis=0)), 1)[0])  # noqa: E731
            lo, hi = _bootstrap_ci(N_SEEDS, stat, np.random.SeedSequence(r), 200)
        hits += lo <= truth <= hi
    return hits / Y.shape[0]


def test_jackknife_t_interval_covers_the_exact_slope(design):
    truth, Y = design
    cov = _coverage(truth, Y, "jackknife-t")
    assert cov >= 0.90, f"coverage {cov:.3f} of the nominal 95% interval (exact slope {truth:.5f})"


def test_the_replaced_percentile_bootstrap_undercovers(design):
    """The method this replaced fails the same requirement: the coverage test can fail."""
    truth, Y = design
    cov = _coverage(truth, Y[:100], "percentile")
    assert cov < 0.90, f"percentile bootstrap coverage {cov:.3f}"
