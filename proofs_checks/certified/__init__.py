r"""Certified (Arb) enclosures beyond K*, H* and J*: Taylor series in K, interval extremes, basin constants.

* :mod:`~.series`    -- ``arb_series`` of H(K) (eq. hess_Kstar) and C_b(K) for piecewise-polynomial
  densities: coefficient j encloses the j-th derivative / j! over a whole ball of gains;
* :mod:`~.extremes`  -- range enclosures (monotone hull or second-order Taylor form), branch and
  bound for min / max, certified positivity and sign changes;
* :mod:`~.constants` -- the paper's mu0, L0, L0/mu0 on N_delta, tau over N_delta, sup C_b, the sign
  change of mu0(delta) (SM6) and D4's kink values g(1-), g(1+);
* :mod:`~.variance`  -- Var[psi] of the naive estimator in closed form (acb) and its log-log slope
  (fig:variance(a), SM6 'Necessity of Assumption 2'); Var[psi~] of the pairing estimator (closed form
  off the pairing zone, ``acb.integral`` on it; fig:variance(b)).

Nothing here imports :mod:`numerics` (independence of the reference), like
:mod:`proofs_checks.references.arb`, on which it builds.

>>> from proofs_checks.certified import tau_over_basin
>>> t = tau_over_basin("D2", "0.14"); bool(t > 0.23) and bool(t < 0.231)
True
"""

from __future__ import annotations

from proofs_checks.certified.constants import (
    EXTREME_TOL,
    ZeroCrossing,
    basin,
    cbar_at,
    cbar_sup,
    hessian_extremes,
    kink_g,
    mu0_zero_crossing,
    polynomial_density,
    tau_at,
    tau_over_basin,
)
from proofs_checks.certified.extremes import Extreme, extreme, positive_on, range_enclosure, sign_change
from proofs_checks.certified.series import cbar_series, hessian_at, hessian_series
from proofs_checks.certified.variance import loglog_slope, naive_moments, naive_variance, paired_variance

__all__ = [
    "EXTREME_TOL",
    "Extreme",
    "ZeroCrossing",
    "basin",
    "cbar_at",
    "cbar_series",
    "cbar_sup",
    "extreme",
    "hessian_at",
    "hessian_extremes",
    "hessian_series",
    "kink_g",
    "loglog_slope",
    "mu0_zero_crossing",
    "naive_moments",
    "naive_variance",
    "paired_variance",
    "polynomial_density",
    "positive_on",
    "range_enclosure",
    "sign_change",
    "tau_at",
    "tau_over_basin",
]
