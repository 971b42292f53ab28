"""The independent exact Var[psi] of fig:variance(a) (issue 11 point 8): Arb closed forms or mpmath, never numerics.

The hooks of :mod:`verify.experiments.variance` judge the exact variance from numerics' graded
Gauss-Legendre quadrature (numerics.estimators.estimator_moments).  Here the same integrals come from
the independent references, at the reference K*:

* D1, D2, D4 (piecewise polynomials): the Arb closed form (:func:`proofs_checks.certified.variance.naive_variance`)
  at the certified K* ball (milliseconds);
* D3 (truncated normal): mpmath complex pole subtraction
  (:func:`proofs_checks.naive_variance.subtraction.naive_variance_subtracted`) at mpmath's K* (~25 ms per eps).

:func:`naive_variances` returns the midpoints/values as floats with the method label; a hook compares
them with its judged value through :func:`verify.experiments.mp_gaps.disagreement` at
:data:`EXACT_AGREEMENT`.

>>> EXACT_AGREEMENT
1e-06
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

__all__ = ["EXACT_AGREEMENT", "naive_variances", "paired_variances", "leading_constant"]

#: two exact computations of the same integral (float64 graded Gauss-Legendre ~1e-10 relative, Arb/mpmath
#: far better) agree to ~1e-10; 1e-6 leaves room for the float64 side, and is far below every tolerance judged
EXACT_AGREEMENT = 1e-6
_MP_DIGITS = 12  # mpmath digits for D3: 12 are ~1e-13 against the Arb/float64 values, and cheap


def _variances(ctx: Any, which: str, density: str, eps: Sequence[float]) -> tuple[np.ndarray, str]:
    """The shared body of :func:`naive_variances` (``which="naive"``) and :func:`paired_variances` ("paired")."""
    from verify.experiments import mp_gaps as src  # the cached reference accessors

    eps = tuple(float(e) for e in eps)

    def build() -> tuple[np.ndarray, str]:
        if density == "D3":
            if which == "naive":
                from proofs_checks.naive_variance.subtraction import naive_variance_subtracted as mp_fn

                label = "mpmath complex pole subtraction (proofs_checks.naive_variance.subtraction) at the mpmath K*"
            else:
                from proofs_checks.mp_paired_variance import paired_variance_mp as mp_fn

                label = "mpmath (proofs_checks.mp_paired_variance) at the mpmath K*"
            md, ks = src.reference_density(ctx, density), src.reference_kstar(ctx, density).k_star
            return np.array([float(mp_fn(md, ks, e, dps=_MP_DIGITS)) for e in eps]), label
        import flint
        from flint import arb

        from proofs_checks.certified import naive_variance, paired_variance, polynomial_density
        from proofs_checks.references.arb import PREC

        arb_fn = naive_variance if which == "naive" else paired_variance
        dens, ks = polynomial_density(density), src.reference_arb(ctx, density).k_star
        with flint.ctx.workprec(PREC):
            vals = [float(arb_fn(dens, ks, arb(e)).mid()) for e in eps]
        label = "Arb closed form (proofs_checks.certified.variance)" if which == "naive" else "Arb (proofs_checks.certified.variance)"
        return np.array(vals), f"{label} at the certified K*"

    return ctx.cached((f"independent {which} variance", density, eps), build)


def naive_variances(ctx: Any, density: str, eps: Sequence[float]) -> tuple[np.ndarray, str]:
    """(Var[psi](K*, eps) for each eps by an independent reference, the method label); cached per (density, eps)."""
    return _variances(ctx, "naive", density, eps)


def paired_variances(ctx: Any, density: str, eps: Sequence[float]) -> tuple[np.ndarray, str]:
    """(Var[psi~](K*, eps) for each eps, the label): the Arb closed form off S_K + acb.integral on it
    (:func:`proofs_checks.certified.variance.paired_variance`) at the certified K* for D1, D2, D4; mpmath
    (:func:`proofs_checks.mp_paired_variance.paired_variance_mp`, ~0.14 s per eps) at mpmath's K* for D3."""
    return _variances(ctx, "paired", density, eps)


def leading_constant(ctx: Any, density: str) -> float:
    """C = pi rho(b_sing(K*))/(2|K*|^3) from the mpmath density at mpmath's K* (thm:variance-scaling-naive-estimator)."""
    import mpmath

    from verify.experiments import mp_gaps as src  # the cached reference accessors

    md, ks = src.reference_density(ctx, density), src.reference_kstar(ctx, density).k_star
    with mpmath.workdps(20):
        return float(mpmath.pi * md.pdf(-1 / ks) / (2 * abs(ks) ** 3))
