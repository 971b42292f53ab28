r"""mpmath references for the preliminary phase of SM2 (prop:preliminary-phase-sample-cost-eta).

J_1(K) = E[1/2 log((1+BK)^2 + 1)] (eps = 1).  Its Hessian is the raw eps-Hessian of eq. (hess_raw),

    d^2 J_1/dK^2 = int rho(b) b^2 (1 - v^2)/(v^2 + 1)^2 db,   v = 1 + bK,

which :func:`hessian_j1` integrates with mpmath (no pole: eps = 1 keeps the integrand smooth);
:func:`argmin_j1` is the root of dJ_1/dK = int rho b v/(v^2 + 1) db by the secant method.

Example
-------
>>> from proofs_checks.references import mp as mpr
>>> d1 = mpr.mp_density("D1")
>>> h = hessian_j1(d1, -1.0, dps=15)
>>> 0.85 < float(h) < 0.86
True
>>> -0.95 < float(argmin_j1(d1, -0.9, dps=15)) < -0.9
True
"""

from __future__ import annotations

from typing import Any

import mpmath

from proofs_checks.references import mp as mpr

__all__ = ["hessian_j1", "argmin_j1"]


def hessian_j1(rho: Any, K: Any, dps: int = 20) -> Any:
    """d^2 J_1/dK^2 at K by mpmath (eq. hess_raw at eps = 1)."""
    return mpr.hessian_eps_raw(rho, K, 1, dps=dps)


def argmin_j1(rho: Any, k_start: Any, dps: int = 20) -> Any:
    """argmin J_1 near ``k_start``: the root of dJ_1/dK (secant method, ``dps`` digits)."""
    with mpmath.workdps(dps + 5):
        k0 = mpmath.mpf(float(k_start))
        root = mpmath.findroot(lambda k: mpr.grad_eps(rho, k, 1, dps=dps + 5), (k0, k0 - mpmath.mpf("0.01")), solver="secant")
    with mpmath.workdps(dps):
        return +root
