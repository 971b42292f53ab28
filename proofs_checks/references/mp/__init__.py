"""Independent high-precision (mpmath) reference for the population objects of sections 2-3.

Everything here is computed from the paper's *definitions* with mpmath's tanh-sinh
quadrature at a stated precision, by methods chosen to differ from the float64 code under
test (:mod:`numerics`, which this package never imports).  One concept per module:

* :mod:`~.precision`  -- exact parameters (:data:`Exact`), ``DEFAULT_DPS``, rounding back;
* :mod:`~.densities`  -- :class:`MpDensity` and the paper's densities (sec. 6 Setup; SM5);
* :mod:`~.quadrature` -- split points at the pole and the eps-peak, PV by subtraction::

      PV int f(b)/(1+bK) db = (1/K) [ int (f(b)-f(b_s))/(b-b_s) db
                                      + f(b_s) log((hi-b_s)/(b_s-lo)) ],   b_s = -1/K;

* :mod:`~.cost`       -- J(K) (eq. cost_param), J_eps(K) (eq. reg_cost);
* :mod:`~.gradient`   -- the PV gradient (eq. pv_foc), dJ_eps/dK (Prop 3.2(a)), Prop 2.4(a);
* :mod:`~.hessian`    -- the Hadamard finite part B_0 + I_0 (eq. hess_Kstar), B_eps, I_eps,
  the raw eps-Hessian (eq. hess_raw), and ``mpmath.diff`` of the PV gradient;
* :mod:`~.optimum`    -- K* by bracketing + Anderson-Bjorck, K_eps* by the secant method;
* :mod:`~.variance`   -- E[psi], E[psi^2], Var[psi] (Theorem 4.1);
* :mod:`~.richardson` -- Richardson extrapolation.

Densities are built from exact parameters (decimal strings, ``Fraction``, ints, or floats
taken at their exact binary value), so a float64 :class:`numerics.Density` and an
:class:`MpDensity` built from the same floats describe the same channel bit for bit.

Precision is local: every public function takes ``dps`` (default 40), works inside
``mpmath.workdps(dps + guard)`` and returns an ``mpf`` rounded to ``dps`` digits.

Example
-------
>>> from proofs_checks.references import mp as mpr
>>> d1 = mpr.mp_density("D1")
>>> ks = mpr.k_star(d1, dps=20)
>>> bool(-1 / d1.lo < ks.k_star < -1 / d1.hi)       # its pole -1/K* lies inside the support
True
"""

from __future__ import annotations

from proofs_checks.references.mp.cost import cost, cost_eps
from proofs_checks.references.mp.densities import (
    MpDensity,
    beta,
    mp_density,
    mp_density_from_spec,
    triangular,
    truncated_normal,
    uniform,
)
from proofs_checks.references.mp.gradient import abs_gradient_truncated, grad, grad_eps
from proofs_checks.references.mp.hessian import (
    MpHessianParts,
    boundary_term,
    hessian,
    hessian_by_diff,
    hessian_eps_raw,
    hessian_parts,
    integral_term,
)
from proofs_checks.references.mp.optimum import MpKEpsStar, MpKStar, k_eps_star, k_star
from proofs_checks.references.mp.precision import DEFAULT_DPS, Exact
from proofs_checks.references.mp.quadrature import b_sing
from proofs_checks.references.mp.richardson import richardson
from proofs_checks.references.mp.variance import psi_moments, variance_psi

__all__ = [
    "MpDensity",
    "MpHessianParts",
    "MpKStar",
    "MpKEpsStar",
    "Exact",
    "DEFAULT_DPS",
    "uniform",
    "beta",
    "truncated_normal",
    "triangular",
    "mp_density",
    "mp_density_from_spec",
    "b_sing",
    "cost",
    "cost_eps",
    "grad",
    "grad_eps",
    "hessian",
    "hessian_parts",
    "hessian_eps_raw",
    "boundary_term",
    "integral_term",
    "hessian_by_diff",
    "k_star",
    "k_eps_star",
    "psi_moments",
    "variance_psi",
    "abs_gradient_truncated",
    "richardson",
]
