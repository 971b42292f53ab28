"""Single-sample gradient estimators of dJ_eps/dK (section 4) and their population moments.

* :mod:`numerics.estimators.naive` -- psi(B; K, eps) = B (1+BK) / ((1+BK)^2 + eps^2) (section 4.1);
* :mod:`numerics.estimators.pairing` -- the symmetric-pairing estimator psi~
  (def:symmetric-pairing-estimator), its plug-in form psi~_{rho_hat, R}
  (def:plug-in-symmetric-pairing-estimator), the pairing weights of section 4.5, and the in-loop
  kernels (validated once) the algorithms call;
* :mod:`numerics.estimators.bounds` -- the constants of prop:unbiased-variance-psi-tilde(c),(d);
* :mod:`numerics.estimators.moments` -- E, E[.^2], Var by quadrature, and the sup of the variance
  over a grid of N_delta;
* :mod:`numerics.estimators.checks` -- the input checks they share.

>>> import numerics
>>> from numerics.estimators import estimator_moments
>>> m = estimator_moments("paired", numerics.paper_density("D1"), -1.0, 1e-6)
>>> bool(m.variance < 10.0)          # bounded as eps -> 0, where Var[psi] ~ pi/(2 eps)
True
"""

from numerics.estimators.bounds import PairedBounds, paired_bounds
from numerics.estimators.checks import SUPPORT_SLACK
from numerics.estimators.moments import EstimatorMoments, SupVariance, estimator_moments, sup_paired_variance
from numerics.estimators.naive import Estimator, naive_estimator, naive_psi
from numerics.estimators.pairing import (
    PairedKernel,
    PerRunEstimator,
    paired_estimator,
    paired_psi,
    pairing_weight,
    pairing_zone,
    plugin_estimator,
    plugin_paired_psi,
    weight_discrepancy,
)

__all__ = [
    "SUPPORT_SLACK",
    "Estimator",
    "naive_psi",
    "naive_estimator",
    "paired_psi",
    "plugin_paired_psi",
    "pairing_zone",
    "pairing_weight",
    "weight_discrepancy",
    "PairedKernel",
    "PerRunEstimator",
    "paired_estimator",
    "plugin_estimator",
    "PairedBounds",
    "paired_bounds",
    "EstimatorMoments",
    "estimator_moments",
    "SupVariance",
    "sup_paired_variance",
]
