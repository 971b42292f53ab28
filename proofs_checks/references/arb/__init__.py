r"""Certified Arb enclosures of :math:`K^*`, the Hadamard Hessian at :math:`K^*` and :math:`J^*`.

For the four test densities of section 6 ("Setup") -- D1 uniform, D2 Beta(2, 2), D3
:math:`\mathcal N(1, 0.3^2)` truncated, D4 triangular with apex 1, all on
:math:`[b_{\min}, b_{\max}] = [1/2, 3/2]` -- python-flint Arb balls (radius
:math:`\le 10^{-20}`, working precision :data:`PREC` bits) of

* :math:`K^*`, the root of the principal-value first-order condition (eq. ``pv_foc``,
  sec. 2.2, lem:strict-cusp-optimum)

  .. math:: G(K) = \mathrm{PV}\!\int_{b_{\min}}^{b_{\max}} \frac{b\rho(b)}{1+bK}\,db = 0,

* the Hadamard finite-part Hessian (eq. ``hess_Kstar``, thm:hessian-decomposition)

  .. math:: H(K) = \frac1K\Big[\frac{\rho(b)b^2}{1+bK}\Big]_{b_{\min}}^{b_{\max}}
            - \frac1K\,\mathrm{PV}\!\int \frac{g(b)}{1+bK}\,db, \qquad g = (b^2\rho)' = 2b\rho + b^2\rho',

* :math:`J^* = J(K^*) = \int \rho(b)\log|1+bK^*|\,db` (eq. ``cost_param``).

One concept per module:

* :mod:`~.balls`       -- PREC, TARGET_RADIUS, ULP_TOLERANCE, signs, midpoints, ulp distance;
* :mod:`~.polynomials` -- exact division by b - s and Taylor shift: closed-form PV and log integrals;
* :mod:`~.densities`   -- the :class:`ArbDensity` interface (G, H, J from the primitives) and
  piecewise polynomials (D1, D2, D4);
* :mod:`~.contour`     -- the truncated normal (D3): ``acb.integral`` on a contour below the pole;
* :mod:`~.families`    -- the paper's D1-D4 (:func:`arb_density`) and any uniform / integer Beta /
  triangular / truncated normal channel from exact rationals;
* :mod:`~.root`        -- certified bracket of the sign change of G, Newton on midpoints;
* :mod:`~.enclosure`   -- the certificate and the :class:`Enclosure` record.

Independence: nothing here imports :mod:`numerics`; the densities are re-encoded from the
paper's text (exact rationals, or :math:`\sigma = 3/10` for D3).  The comparison of numerics'
float64 output with the balls is :mod:`proofs_checks.certificates`.

Example
-------
>>> from proofs_checks.references.arb import enclosures
>>> e = enclosures("D1")
>>> e.k_star_rad <= 1e-20, bool(e.grad_lo < 0), bool(e.grad_hi > 0), bool(e.hessian > 0)
(True, True, True, True)
"""

from __future__ import annotations

from proofs_checks.references.arb.balls import PREC, TARGET_RADIUS, ULP_TOLERANCE, ball_distance_ulp
from proofs_checks.references.arb.contour import CONTOUR_DEPTH, TruncatedNormalDensity
from proofs_checks.references.arb.densities import ArbDensity, PiecewisePolynomialDensity
from proofs_checks.references.arb.enclosure import Enclosure, enclosures, enclosures_for
from proofs_checks.references.arb.families import (
    DENSITY_NAMES,
    arb_density,
    beta_arb,
    pv_contour_residue,
    rational,
    triangular_arb,
    truncnorm_arb,
    uniform_arb,
)
from proofs_checks.references.arb.root import KSTAR_HALF_WIDTH

__all__ = [
    "ArbDensity",
    "CONTOUR_DEPTH",
    "DENSITY_NAMES",
    "Enclosure",
    "KSTAR_HALF_WIDTH",
    "PREC",
    "PiecewisePolynomialDensity",
    "TARGET_RADIUS",
    "TruncatedNormalDensity",
    "ULP_TOLERANCE",
    "arb_density",
    "ball_distance_ulp",
    "beta_arb",
    "enclosures",
    "enclosures_for",
    "pv_contour_residue",
    "rational",
    "triangular_arb",
    "truncnorm_arb",
    "uniform_arb",
]
