"""The independent references of issue 11 point 8 for section 6's experiments, and the agreement rule.

* :mod:`proofs_checks.mp_gap` against the closed form of J for the uniform D1 (its error estimate too);
* :mod:`proofs_checks.naive_variance.subtraction` and :mod:`proofs_checks.mp_paired_variance` against the
  Arb closed forms (another method on the same integrals);
* :func:`verify.experiments.mp_gaps.disagreement`, and once through a claim: an independent value that
  disagrees turns a confirmed verdict inconclusive.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

from proofs_checks.mp_gap import mp_gap
from proofs_checks.mp_paired_variance import paired_variance_mp
from proofs_checks.naive_variance.subtraction import naive_variance_subtracted
from proofs_checks.references import mp as mpr
from verify.experiments.mp_gaps import GAP_HOLDOUT_TOL, disagreement

#: the interpolant on a 0.15-wide range with 10 nodes: ~1e-7 for D1 (singularity 0.08 beyond the end), the
#: held-out error must bound the true error to within a factor 10 (it is measured at the worst places)
GAP_RTOL = 1e-6
#: two exact methods on the same integral at 12 digits
EXACT_RTOL = 1e-10


def _j_uniform(K: mpmath.mpf) -> mpmath.mpf:
    """J(K) of uniform[1/2, 3/2] in closed form: [(u log|u| - u)/K] between u = 1 + K/2 and 1 + 3K/2."""
    f = lambda u: (u * mpmath.log(abs(u)) - u) / K  # noqa: E731
    return f(1 + 3 * K / 2) - f(1 + K / 2)


def test_mp_gap_matches_the_closed_form_and_bounds_its_error() -> None:
    d1 = mpr.mp_density("D1")
    ks = mpr.k_star(d1, dps=25)
    k = float(ks.k_star)
    g = mp_gap(d1, ks.k_star, k - 0.07, k + 0.09, nodes=10)
    K = np.concatenate([np.linspace(k - 0.07, k + 0.09, 41), k + np.array([-1e-4, 1e-5, 3e-4])])
    with mpmath.workdps(30):
        exact = np.array([float(_j_uniform(mpmath.mpf(x)) - _j_uniform(ks.k_star)) for x in K])
    err = np.abs(g(K) / exact - 1)
    assert err.max() < GAP_RTOL, err.max()
    assert err.max() < 10 * g.holdout_error + 1e-12, (err.max(), g.holdout_error)
    assert g.holdout_error < GAP_HOLDOUT_TOL


def test_mp_gap_splits_at_a_kink_crossing_and_validates() -> None:
    d4 = mpr.mp_density("D4")
    ks = mpr.k_star(d4, dps=20).k_star
    g = mp_gap(d4, ks, -1.02, -0.95, nodes=4)  # the pole -1/K crosses the apex b = 1 at K = -1
    assert len(g.pieces) == 2 and g.pieces[0].hi == pytest.approx(-1.0)
    with pytest.raises(ValueError, match="interpolation range"):
        g(np.array([-0.9]))
    with pytest.raises(ValueError, match="nodes"):
        mp_gap(d4, ks, -1.02, -0.95, nodes=2)
    with pytest.raises(ValueError, match="lo < hi"):
        mp_gap(d4, ks, -0.95, -1.02)


@pytest.mark.parametrize("eps", ["1e-2", "1e-5"])
def test_the_mpmath_variances_match_the_arb_closed_forms(eps: str) -> None:
    import flint
    from flint import arb

    from proofs_checks.certified import naive_variance, paired_variance, polynomial_density
    from proofs_checks.references.arb import PREC

    md, K = mpr.mp_density("D2"), "-0.93"
    with flint.ctx.workprec(PREC):
        vn = float(naive_variance(polynomial_density("D2"), arb(K), arb(eps)).mid())
        vp = float(paired_variance(polynomial_density("D2"), arb(K), arb(eps)).mid())
    assert abs(float(naive_variance_subtracted(md, K, eps, dps=12)) / vn - 1) < EXACT_RTOL
    assert abs(float(paired_variance_mp(md, K, eps, dps=12)) / vp - 1) < EXACT_RTOL


def test_the_subtraction_needs_an_analytic_density() -> None:
    with pytest.raises(ValueError, match="triangular"):
        naive_variance_subtracted(mpr.mp_density("D4"), -1, "1e-3")
    with pytest.raises(ValueError, match="pole"):
        paired_variance_mp(mpr.mp_density("D1"), "-0.5", "1e-3")


def test_the_agreement_rule() -> None:
    assert disagreement("slope", "a", -1.0, "b", -1.0 + 1e-4, 1e-3) is None
    assert "disagrees" in disagreement("slope", "a", -1.0, "b", -1.01, 1e-3)
    assert disagreement("ratio", "a", 2.0, "b", 2.001, 1e-3, relative=True) is None
    assert "disagrees" in disagreement("ratio", "a", 2.0, "b", 2.01, 1e-3, relative=True)
    assert "not converged" in disagreement("slope", "a", -1.0, "b", -1.0, 1e-3, holdout=10 * GAP_HOLDOUT_TOL)


def test_a_disagreeing_independent_value_makes_the_claim_inconclusive(monkeypatch: pytest.MonkeyPatch) -> None:
    """fig:variance.leading_constant.D1 is confirmed; with its independent variance off by 1% it must not be."""
    import verify.experiments.variance as variance
    from verify.audit import run_claim
    from verify.model import AuditContext
    from verify.selection import all_claims

    claim = next(c for c in all_claims() if c.id == "fig:variance.leading_constant.D1")
    ctx = AuditContext(parallel=False)
    try:
        assert run_claim(claim, ctx).verdict == "confirmed"
        real = variance.naive_variances
        monkeypatch.setattr(variance, "naive_variances", lambda c, d, e: (real(c, d, e)[0] * 1.01, "perturbed reference"))
        o = run_claim(claim, ctx)
    finally:
        ctx.close()
    assert o.verdict == "inconclusive" and "disagrees" in o.detail
