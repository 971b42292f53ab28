"""Certified enclosures (proofs_checks.certified, verify.certify): rigorous, consistent with numerics, never over-claimed.

* every certifier's enclosure contains the float64 value numerics computes for the same quantity
  (4 ulp at K*; 1e-13 relative over a basin, where the float64 ends K* +- delta are themselves rounded);
* a printed value that the enclosure does not exclude is never reported as a certified discrepancy
  (the claim re-judged with a wrong printed value placed inside the enclosure), and an enclosure
  outside the printed interval never certifies a confirmation;
* the building blocks: Taylor coefficients against finite differences of the Arb Hessian, range
  enclosures against dense sampling, positivity and sign-change certificates that fail when they must.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from fractions import Fraction

import flint
import numpy as np
import pytest
from flint import arb, arb_series
from scipy.optimize import minimize_scalar

import numerics
from proofs_checks.certified import (
    cbar_series,
    extreme,
    hessian_extremes,
    hessian_series,
    mu0_zero_crossing,
    polynomial_density,
    positive_on,
    range_enclosure,
    sign_change,
)
from proofs_checks.references.arb import PREC, ULP_TOLERANCE, arb_density
from verify.certify import CERTIFIERS, Certificate, certify, enclosure_of, printed_set
from verify.model import AuditContext, Outcome, Recomputed
from verify.selection import all_claims

CLAIMS = {c.id: c for c in all_claims()}
CTX = AuditContext(parallel=False)
BASIN_RTOL = 1e-13


# ---------------------------------------------------------------- float64 values from numerics
@functools.lru_cache(maxsize=None)
def _kstar(name: str) -> float:
    return float(numerics.k_star(numerics.paper_density(name)).k_star)


def _extreme64(f, lo: float, hi: float, kind: str) -> float:
    """min / max of a float64 function: a dense grid, then bounded Brent around the best grid point."""
    sgn = 1.0 if kind == "min" else -1.0
    ks = np.linspace(lo, hi, 401)
    vals = sgn * np.asarray(f(ks), dtype=float)
    i = int(vals.argmin())
    best = float(vals[i])
    a, b = ks[max(i - 1, 0)], ks[min(i + 1, len(ks) - 1)]
    if a < b:
        r = minimize_scalar(lambda k: sgn * float(f(k)), bounds=(a, b), method="bounded", options={"xatol": 1e-14})
        best = min(best, float(r.fun))
    return sgn * best


def _h(name: str):
    rho = numerics.paper_density(name)
    return lambda k: np.asarray(numerics.hessian(rho, k), dtype=float) if np.ndim(k) else float(numerics.hessian(rho, k))


def _margin(name: str, k: float) -> float:
    rho = numerics.paper_density(name)
    b = -1.0 / k
    return min(b - rho.lo, rho.hi - b)


def _cbar(k):
    return math.pi * np.asarray(numerics.paper_density("D2").pdf(-1.0 / k), dtype=float) / np.abs(k)


def _basin(delta: float) -> tuple[float, float]:
    k = _kstar("D2")
    return k - delta, k + delta


@functools.lru_cache(maxsize=None)
def float64_value(cid: str) -> tuple[float, float]:
    """(numerics' float64 value of the quantity claim ``cid`` certifies, relative tolerance)."""
    name = cid.rsplit(".", 1)[-1]
    at_k = ULP_TOLERANCE * 2.0 ** -52
    if cid.startswith("sec6.setup.kstar.") or cid == "sm6.basin.kstar.D2":
        return _kstar(cid[-2:]), at_k
    if cid.startswith(("sec6.setup.hessian.", "rem:A3-generic.hessian.")) or cid == "sm6.kink.H4":
        d = "D4" if cid == "sm6.kink.H4" else name
        return _h(d)(_kstar(d)), at_k
    if cid.startswith("def:stab_reg.kstar_stabilizing."):
        return float(numerics.cost(numerics.paper_density(name), _kstar(name))), at_k
    if cid.startswith("lem:strict-cusp-optimum.") or cid in ("sec6.setup.tau.D2", "sm6.basin.tau.D2"):
        d = "D2" if "tau" in cid else name
        return _margin(d, _kstar(d)), at_k
    if cid == "sec6.setup.tau_basin.D2":
        lo, hi = _basin(0.14)
        return min(_margin("D2", lo), _margin("D2", hi)), BASIN_RTOL
    if cid == "sec6.setup.cbar.D2":
        return float(_cbar(_kstar("D2"))), at_k
    if cid == "sec6.setup.cbar_sup.D2":
        return _extreme64(_cbar, *_basin(0.14), "max"), BASIN_RTOL
    if cid in ("sm6.kink.g_left", "sm6.kink.g_right"):
        rho = numerics.paper_density("D4")
        b = 1.0 - 1e-9 if cid.endswith("left") else 1.0 + 1e-9
        return float(2 * b * rho.pdf(b) + b * b * rho.dpdf(b)), 1e-7  # one-sided: O(1e-9) from the offset
    basin = {"sec6.setup.mu0.D2": (0.14, "min"), "sec6.setup.L0.D2": (0.14, "max"), "sm6.basin.mu0_positive": (0.25, "min")}
    if cid in basin:
        delta, kind = basin[cid]
        return _extreme64(_h("D2"), *_basin(delta), kind), BASIN_RTOL
    if cid.startswith("sm6.basin.ratio.delta"):
        delta = float(cid.rsplit("delta", 1)[-1])
        lo, hi = _basin(delta)
        return _extreme64(_h("D2"), lo, hi, "max") / _extreme64(_h("D2"), lo, hi, "min"), 2 * BASIN_RTOL
    if cid in ("fig:variance.naive_slope.D4", "sm6.d4.variance_slope"):
        from verify.experiments.stats import loglog_slope
        from verify.experiments.variance import FIT_RANGE, variance_settings

        rho, k = numerics.paper_density("D4"), _kstar("D4")
        eps = np.array(variance_settings(CTX.mode).eps)
        var = np.array([float(numerics.estimator_moments("naive", rho, k, e).variance) for e in eps])
        return loglog_slope(eps, var, FIT_RANGE).slope, 1e-12  # the float64 moments are within ~4e-14
    if cid.startswith("fig:variance.leading_constant."):
        rho, k, e = numerics.paper_density(name), _kstar(name), 1e-5
        c = math.pi * float(rho.pdf(-1.0 / k)) / (2 * abs(k) ** 3)
        v = float(numerics.estimator_moments("naive", rho, k, e).variance)
        return abs(e * v / c - 1.0), 1e-13  # absolute: eps Var/C - 1 cancels to ~4e-5
    if cid.startswith(("fig:variance.paired_plateau.", "fig:variance.reduction.")):
        rho, k, e = numerics.paper_density(name), _kstar(name), 1e-5
        vp = float(numerics.estimator_moments("paired", rho, k, e).variance)
        if "plateau" in cid:
            return vp, 1e-13
        return float(numerics.estimator_moments("naive", rho, k, e).variance) / vp, 1e-12
    raise KeyError(cid)


def _cert(cid: str):
    return CERTIFIERS[cid](CTX)


@pytest.mark.parametrize("cid", sorted(CERTIFIERS))
def test_enclosure_contains_the_numerics_float64_value(cid):
    value, rtol = float64_value(cid)
    ball = _cert(cid).ball
    lo, hi = enclosure_of(ball)
    slack = rtol * max(abs(value), 1.0)  # relative, absolute near 0 (g(1+) = 0)
    assert lo - slack <= value <= hi + slack, (cid, value, lo, hi)


@pytest.mark.parametrize("cid", sorted(CERTIFIERS))
def test_every_certifier_names_a_registered_claim(cid):
    assert cid in CLAIMS


def _outcome(cid: str, verdict: str, claim=None) -> Outcome:
    c = claim or CLAIMS[cid]
    v, _ = float64_value(cid)
    return Outcome(c, verdict, "", Recomputed(value=v, methods={"numerics": v}), severity="value" if verdict == "discrepancy" else None)


VALUE_CERTIFIERS = sorted(cid for cid in CERTIFIERS if CLAIMS[cid].rule == "value")


@pytest.mark.parametrize("cid", VALUE_CERTIFIERS)
def test_a_wrong_printed_value_inside_the_enclosure_is_never_certified(cid):
    """Re-judge with a printed value whose interval contains the enclosure: never a certified discrepancy."""
    ball = _cert(cid).ball
    for digits in (3, 6):
        printed = f"{float(ball.mid()):.{digits}f}"
        s = printed_set(dataclasses.replace(CLAIMS[cid], paper_value=float(printed), printed=printed))
        lo, hi = enclosure_of(ball)
        if not (s[0] <= Fraction(lo) and Fraction(hi) <= s[1]):
            continue  # the rounding of the midpoint put an end of the enclosure outside: not this case
        wrong = dataclasses.replace(CLAIMS[cid], paper_value=float(printed), printed=printed)
        as_discrepancy = certify(_outcome(cid, "discrepancy", wrong), CTX)
        assert as_discrepancy.certified is False and "CONTRADICTS" in as_discrepancy.certified_reason
        assert certify(_outcome(cid, "confirmed", wrong), CTX).certified is True
    # a printed value far outside the enclosure: certifies a discrepancy, never a confirmation
    far = f"{float(ball.mid()) + 1.0:.3f}"
    wrong = dataclasses.replace(CLAIMS[cid], paper_value=float(far), printed=far)
    assert certify(_outcome(cid, "confirmed", wrong), CTX).certified is False
    assert certify(_outcome(cid, "discrepancy", wrong), CTX).certified is True


def test_an_enclosure_straddling_an_end_of_the_printed_interval_is_not_certified(monkeypatch):
    """A ball across the end 25.915 of the printed 25.91: neither a certified discrepancy nor a certified confirmation."""
    cid = "sec6.setup.hessian.D4"
    with flint.ctx.workprec(PREC):
        wide = arb("25.915") + arb(0, 1e-3)
    monkeypatch.setitem(CERTIFIERS, cid, lambda ctx: Certificate(wide, "a deliberately wide test ball"))
    claim = dataclasses.replace(CLAIMS[cid], paper_value=25.91, printed="25.91")
    for verdict in ("discrepancy", "confirmed"):
        o = certify(_outcome(cid, verdict, claim), AuditContext(parallel=False))
        assert o.certified is False and "straddling" in o.certified_reason


@pytest.mark.parametrize("cid", ["sec6.setup.hessian.D4", "rem:A3-generic.hessian.D4", "sm6.kink.H4", "sm6.kink.g_left",
                                 "sec6.setup.tau_basin.D2", "sec6.setup.cbar_sup.D2", "sm6.basin.ratio.delta0.05",
                                 "sm6.basin.ratio.delta0.20", "fig:variance.naive_slope.D4", "sm6.d4.variance_slope"])
def test_the_value_discrepancies_are_certified(cid):
    o = certify(_outcome(cid, "discrepancy"), CTX)
    assert o.certified is True and "disjoint" in o.certified_reason
    lo, hi = o.enclosure
    assert lo <= hi and hi - lo < 1e-12 * max(1.0, abs(lo))


def test_the_exact_variance_slope_never_contradicts_a_monte_carlo_verdict_by_name():
    """A Monte-Carlo 'confirmed' with an exact slope outside the printed interval: not certified, and said so."""
    o = certify(_outcome("sm6.d4.variance_slope", "confirmed"), CTX)
    assert o.certified is False and "Monte-Carlo verdict" in o.certified_reason and "exact-variance slope" in o.certified_reason


@pytest.mark.parametrize("name", ["D1", "D2", "D4"])
def test_an_inconclusive_monte_carlo_verdict_gets_the_exact_enclosure_but_no_certificate(name):
    cid = f"fig:variance.leading_constant.{name}"
    o = certify(_outcome(cid, "inconclusive"), CTX)
    assert o.certified is None and o.enclosure is not None
    assert "inconclusive, not certified" in o.certified_reason and "inside the printed set" in o.certified_reason


def test_exact_naive_variance_matches_numerics_moments():
    from proofs_checks.certified.variance import naive_variance
    from proofs_checks.references.arb import enclosures

    for name in ("D1", "D2", "D4"):
        rho, k = numerics.paper_density(name), _kstar(name)
        with flint.ctx.workprec(PREC):
            ks = enclosures(name).k_star
            for e in (1e-1, 1e-4, 1e-7):
                v = naive_variance(arb_density(name), ks, arb(e))
                ref = float(numerics.estimator_moments("naive", rho, k, e).variance)
                assert abs(float(v.mid()) / ref - 1) < 1e-13 and float(v.rad()) < 1e-20 * ref


def test_an_uncertifiable_value_discrepancy_says_why():
    c = CLAIMS["sm5.sweep.parity_shell"]
    o = certify(Outcome(c, "discrepancy", "", Recomputed(6e-15, {"a": 6e-15}), severity="value"), CTX)
    assert o.certified is False and "round-off" in o.certified_reason and o.enclosure is None


def test_printed_sets_are_exact_decimals():
    c = CLAIMS["sm6.basin.ratio.delta0.20"]
    assert printed_set(c)[:2] == (Fraction(735, 100), Fraction(745, 100))
    j = CLAIMS["def:stab_reg.kstar_stabilizing.D1"]
    assert printed_set(j)[1] == 0 and printed_set(j)[3] is True  # J* < 0: open at 0


# ---------------------------------------------------------------- building blocks
def test_taylor_coefficients_match_finite_differences_of_the_arb_hessian():
    d2 = arb_density("D2")
    with flint.ctx.workprec(PREC):
        k0 = arb("-0.95")
        c = hessian_series(d2, k0, 3).coeffs()
        e = arb("1e-25")
        fd1 = (d2.hessian(k0 + e) - d2.hessian(k0 - e)) / (2 * e)
        fd2 = (d2.hessian(k0 + e) - 2 * d2.hessian(k0) + d2.hessian(k0 - e)) / (e * e) / 2
        assert abs(float((c[1] - fd1).mid())) < 1e-20 * abs(float(fd1.mid()))
        assert abs(float((c[2] - fd2).mid())) < 1e-10 * abs(float(fd2.mid()))


@pytest.mark.parametrize("lo,hi", [("-1.05", "-1.0"), ("-0.95", "-0.80"), ("-0.80", "-0.70")])
def test_range_enclosures_contain_dense_samples(lo, hi):
    d2 = polynomial_density("D2")
    f = lambda x, n: hessian_series(d2, x, n)
    with flint.ctx.workprec(PREC):
        enc = range_enclosure(f, arb(lo), arb(hi))
    h = _h("D2")
    for k in np.linspace(float(lo), float(hi), 101):
        assert float(enc.lower()) - 1e-12 <= h(k) <= float(enc.upper()) + 1e-12


def test_extreme_is_an_enclosure_not_a_sample():
    """A function with a sharp interior minimum between grid points: the enclosure holds the true minimum."""
    with flint.ctx.workprec(PREC):
        x0 = arb(1) / 7  # at PREC bits: the enclosure cannot be narrower than the function's own balls
        f = lambda x, n: ((arb_series([x, 1], prec=n) - x0) ** 2) * 1000 - 1
        e = extreme(f, arb(0), arb(1), "min", tol=1e-20).value
        m = extreme(f, arb(0), arb(1), "max", tol=1e-20).value
        assert e.contains(-1) and float(e.rad()) < 1e-20
        assert m.overlaps((1 - x0) ** 2 * 1000 - 1) and float(m.rad()) < 1e-20


def test_positivity_and_sign_change_fail_when_they_must():
    f = lambda x, n: arb_series([x, 1], prec=n) - arb("0.3")
    with flint.ctx.workprec(PREC):
        assert positive_on(f, arb("0.31"), arb(1)) >= 1
        with pytest.raises(ArithmeticError):
            positive_on(f, arb("0.2"), arb(1))
        a, b = sign_change(f, arb(0), arb(1), width=1e-20)
        assert a < arb("0.3") + 1e-30 and b > arb("0.3") - 1e-30 and float((b - a).upper()) <= 1e-20
        with pytest.raises(ArithmeticError):
            sign_change(f, arb("0.5"), arb(1))


def test_cbar_series_rejects_positive_gains_and_d3():
    with pytest.raises(ValueError, match="negative"):
        cbar_series(polynomial_density("D2"), arb("0.5"), 1)
    with pytest.raises(ValueError, match="piecewise-polynomial"):
        polynomial_density("D3")


def test_basin_constants_and_the_sign_change_of_mu0():
    mu0, L0, ratio = hessian_extremes("D2", "0.14")
    assert mu0 > 6.955 and mu0 < 6.965 and L0 > 31.295 and L0 < 31.305
    z = mu0_zero_crossing("D2", "0.25")
    assert z.delta_lo <= z.delta_hi and float((z.delta_hi - z.delta_lo).upper()) < 1e-20
    k = _kstar("D2")
    h = _h("D2")
    d0 = float(z.delta_lo.mid())
    assert h(k + d0 - 1e-9) > 0 > h(k + d0 + 1e-9)


@pytest.mark.parametrize("cid", ["fig:variance.paired_plateau.D1", "fig:variance.paired_plateau.D2",
                                 "fig:variance.paired_plateau.D4", "fig:variance.reduction.D1"])
def test_printed_monte_carlo_figures_with_an_exact_counterpart_are_certified_confirmations(cid):
    o = certify(_outcome(cid, "confirmed"), CTX)
    assert o.certified is True and "exact Var" in o.certified_reason and "inside the printed set" in o.certified_reason


def test_paired_variance_across_the_kink_of_d4_is_continuous_in_the_gain():
    """The kink sliver of D4 is handled by a bound, not by a guess: nearby gains give nearby balls."""
    from proofs_checks.certified.variance import paired_variance
    from proofs_checks.references.arb import enclosures

    d4 = arb_density("D4")
    with flint.ctx.workprec(PREC):
        k = enclosures("D4").k_star
        v0 = paired_variance(d4, k, arb("1e-3"))
        v1 = paired_variance(d4, k + arb("1e-9"), arb("1e-3"))
    assert abs(float((v1 - v0).mid())) < 1e-5 and float(v0.rad()) < 1e-12
