"""The independent (mpmath) gap of a run's iterates, and the agreement rule of a second method (issue 11 point 8).

The Monte-Carlo experiments of section 6 (fig:sgd-rate, fig:plugin, SM6 tail averaging, the sec. 5.1
comparison) measure J(K) - J* at the gains their runs end at, with numerics.cost and numerics.k_star --
the code under test.  :func:`mp_gap_at` recomputes the same gaps of the same iterates with the mpmath
reference instead: K* and J from :mod:`proofs_checks.references.mp` (through
:func:`proofs_checks.mp_gap.mp_gap`, a Chebyshev interpolant of mpmath J over the iterates' range,
with its held-out error).  The slope, ratio or mean fitted from those gaps is the claim's independent
method; :func:`disagreement` is the rule that makes the verdict depend on it: when the judged value
and the independent one differ by more than a stated tolerance, the claim is inconclusive and says why.

Example
-------
>>> disagreement("slope", "numerics", -1.0, "mpmath", -1.0 + 1e-6, 1e-3) is None
True
>>> disagreement("slope", "numerics", -1.0, "mpmath", -0.9, 1e-3).split(";")[0]
'the independent method disagrees: slope numerics -1 vs mpmath -0.9 (difference 0.1 > 0.001)'
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Optional

import numpy as np

__all__ = ["reference_density", "reference_kstar", "reference_arb", "GAP_NODES", "GAP_HOLDOUT_TOL", "SLOPE_AGREEMENT", "RATIO_AGREEMENT", "mp_gap_at", "mp_gap_reference", "mp_gaps_of", "disagreement"]

#: Chebyshev nodes per piece of the mpmath gap interpolant (~20 ms per node at 18 digits): 8 on a range of
#: width <= 0.1 (held-out error <= 3e-6 on the paper's densities), 12 on a wider one (up to all of N_0.14:
#: <= 2e-5, D1, whose J is singular 0.03 beyond its end)
GAP_NODES = (8, 12)
#: the half-width of N_delta of section 6, onto which every run of these experiments is projected
BASIN_DELTA = 0.14
#: the interpolant is trusted when its held-out relative error is below this: a relative gap error e
#: moves a log-log slope by ~e, far below the 1e-3 agreement asked of a slope
GAP_HOLDOUT_TOL = 1e-4
#: two evaluations of the SAME exact gap of the SAME iterates (float64 quadrature ~1e-8 relative,
#: the mpmath interpolant <= GAP_HOLDOUT_TOL) give slopes within ~1e-4; 1e-3 is 1/20 of the smallest
#: 95% half-width of these slopes, so a disagreement is a defect of one of them, not noise
SLOPE_AGREEMENT = 1e-3
#: the same for ratios and means of gaps (relative): 1e-3
RATIO_AGREEMENT = 1e-3


# The accessors of verify.claims._sources, with the same cache keys (one computation per audit): verify.experiments
# cannot import verify.claims (which imports it).
def reference_density(ctx: Any, name: str) -> Any:
    """proofs_checks.references.mp.mp_density(name), cached."""
    from proofs_checks.references import mp as mpr

    return ctx.cached(("mp_density", name), lambda: mpr.mp_density(name))


def reference_kstar(ctx: Any, name: str) -> Any:
    """proofs_checks.references.mp.k_star at ctx.mp_dps (K*, J*, H* in mpmath), cached."""
    from proofs_checks.references import mp as mpr

    return ctx.cached(("mp_kstar", name, ctx.mp_dps), lambda: mpr.k_star(reference_density(ctx, name), dps=ctx.mp_dps))


def reference_arb(ctx: Any, name: str) -> Any:
    """proofs_checks.references.arb.enclosures(name): certified balls of K*, H*, J*, cached."""
    from proofs_checks.references.arb import enclosures

    return ctx.cached(("arb", name), lambda: enclosures(name))


def mp_gap_reference(ctx: Any, density: str, K: np.ndarray) -> Any:
    """The :class:`proofs_checks.mp_gap.MpGap` of ``density`` over the range of ``K`` (cached per range)."""
    from proofs_checks.mp_gap import mp_gap

    k = np.asarray(K, dtype=float)
    lo, hi = float(np.min(k)), float(np.max(k))
    pad = max(1e-9, 1e-6 * (hi - lo))
    lo, hi = lo - pad, hi + pad
    ks = reference_kstar(ctx, density).k_star
    c_lo, c_hi = float(ks) - BASIN_DELTA - 1e-6, float(ks) + BASIN_DELTA + 1e-6
    if hi - lo > 0.1 and c_lo <= lo and hi <= c_hi:  # a wide range inside N_0.14 (every run is projected onto it): all
        lo, hi = c_lo, c_hi                           # of N_0.14, one interpolant shared by every experiment
    n = GAP_NODES[0] if hi - lo <= 0.1 else GAP_NODES[1]
    return ctx.cached(("mp_gap", density, lo, hi, n), lambda: mp_gap(reference_density(ctx, density), ks, lo, hi, nodes=n))


def mp_gap_at(ctx: Any, density: str, K: np.ndarray) -> tuple[np.ndarray, Any]:
    """(J(K) - J* at every gain of ``K`` by the mpmath reference, the interpolant) -- same shape as ``K``."""
    k = np.asarray(K, dtype=float)
    ref = mp_gap_reference(ctx, density, k)
    return ref(k.ravel()).reshape(k.shape), ref


def mp_gaps_of(ctx: Any, density: str, gains: Mapping[str, np.ndarray]) -> tuple[dict[str, np.ndarray], float]:
    """{key: mpmath J(K) - J* at every gain of gains[key]} (one interpolant over all of them) and its held-out error."""
    names = list(gains)
    g, ref = mp_gap_at(ctx, density, np.concatenate([np.asarray(gains[n], dtype=float).ravel() for n in names]))
    out, at = {}, 0
    for n in names:
        size = np.asarray(gains[n]).size
        out[n] = g[at:at + size].reshape(np.shape(gains[n]))
        at += size
    return out, float(ref.holdout_error)


def disagreement(what: str, judged_label: str, judged: float, ref_label: str, ref: float, tol: float,
                 relative: bool = False, holdout: Optional[float] = None) -> Optional[str]:
    """None when ``judged`` and the independent ``ref`` agree within ``tol`` (absolute, or relative to |judged|),
    else the inconclusive reason naming both; an mpmath interpolant whose ``holdout`` error exceeds
    :data:`GAP_HOLDOUT_TOL` is itself a reason (the reference is not converged)."""
    if holdout is not None and not holdout <= GAP_HOLDOUT_TOL:
        return f"the independent mpmath gap reference is not converged (held-out relative error {holdout:.2g} > {GAP_HOLDOUT_TOL:g})"
    a, b = float(judged), float(ref)
    if math.isnan(a) and math.isnan(b):
        return None
    diff = abs(a - b) / (abs(a) if relative and a != 0 else 1.0)
    if diff <= tol:
        return None
    unit = "relative " if relative else ""
    return (f"the independent method disagrees: {what} {judged_label} {a:.6g} vs {ref_label} {b:.6g} "
            f"({unit}difference {diff:.2g} > {tol:g}); one of the two computations is wrong")
