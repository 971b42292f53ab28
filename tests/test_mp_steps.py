"""The second methods of the proof steps (proofs_checks.mp_steps): they agree on the paper densities, and a
disagreement turns a passing check into a failure (each second method can change the verdict)."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import numpy as np
import pytest

from proofs_checks import independent
from proofs_checks.mp_steps import core, kde, refs
from proofs_checks.mp_steps.density import rho
from proofs_checks.result import CheckResult


def test_attach_requires_agreement() -> None:
    r = CheckResult("demo", "ref", 1.0, 1.0, 0.0, 1e-9, True, "float64")
    assert independent.attach(r, "mpmath: x", 1.0, True).passed
    bad = independent.attach(r, "mpmath: x", 2.0, False, "differs")
    assert not bad.passed and "INDEPENDENT METHOD DISAGREES" in bad.detail
    assert independent.where_point("n1=1000, K=-0.9, K'=-1.1, eps=1e-06") == {"n1": 1000.0, "K": -0.9, "K'": -1.1, "eps": 1e-6}


def test_ratio_result_rejects_a_different_ratio_and_the_wrong_side() -> None:
    r = CheckResult("demo", "ref", 1.0, 0.5, 0.5, 1.0 + 1e-9, True, "float64", error_kind="ratio")
    assert core.ratio_result(r, "mpmath: d", 0.5, 1.0).passed
    assert not core.ratio_result(r, "mpmath: d", 0.6, 1.0).passed
    near = CheckResult("demo", "ref", 1.0, 1.0, 0.9999999, 1.0 + 1e-9, True, "float64", error_kind="ratio")
    assert not core.ratio_result(near, "mpmath: d", 1.0000005, 1.0, rtol=1e-3).passed  # close, but the bound fails in mpmath


def test_density_derivatives_match_mpmath_diff() -> None:
    with mpmath.workdps(30):
        for name in ("D1", "D2", "D3", "D4"):
            r = rho(name)
            for b in ("0.73", "1.21"):
                x = mpmath.mpf(b)
                assert abs(r.dpdf(x) - mpmath.diff(r.pdf, x)) < 1e-20
                assert abs(r.d2pdf(x) - mpmath.diff(r.dpdf, x)) < 1e-18
                assert abs(r.d3pdf(x) - mpmath.diff(r.d2pdf, x)) < 1e-15
                assert abs(r.cdf(x) - mpmath.quad(r.pdf, [r.lo, x] if x < 1 else [r.lo, 1, x])) < 1e-20  # D4's apex at 1


def test_exact_kde_matches_the_direct_sum() -> None:
    from numerics.kde import kde as make_kde

    x = np.random.default_rng(3).uniform(0.5, 1.5, 500)
    est = make_kde(x, 0.1, 2)
    ex = kde.ExactKde(est)
    for b in (0.55, 0.9, 1.3):
        assert abs(float(ex.pdf(b)) - est.pdf_exact(b)) <= 1e-14
        assert abs(float(ex.dpdf(b)) - est.dpdf_exact(b)) <= 1e-12
    t = Fraction(1, 4)  # one sample at 1, h = 1/2: rho_hat(1 + 1/8) = 15/16 (1 - 1/16)^2 / (1/2)
    one = kde.ExactKde(make_kde(np.array([1.0]), 0.5, 2))
    assert one.pdf(1.125) == Fraction(15, 16) * (1 - t ** 2) ** 2 / Fraction(1, 2)


def test_a_wrong_mpmath_density_fails_the_paired_closed_form(monkeypatch: pytest.MonkeyPatch) -> None:
    from proofs_checks.pairing import check_closed_form_tildepsi

    assert check_closed_form_tildepsi("D2").passed
    monkeypatch.setattr(core, "rho", lambda name: rho("D3"))  # the second method now evaluates another density
    assert not check_closed_form_tildepsi("D2").passed


def test_a_shifted_mpmath_cost_fails_a_pl_step(monkeypatch: pytest.MonkeyPatch) -> None:
    from proofs_checks.pl_inequality import check_plineq_conclusion

    assert check_plineq_conclusion("D1").passed
    real = refs.cost
    monkeypatch.setattr(refs, "cost", lambda name, K, e: real(name, K, e) * (1 + 1e-4))
    assert not check_plineq_conclusion("D1").passed


def test_a_wrong_exact_kde_fails_a_kde_step(monkeypatch: pytest.MonkeyPatch) -> None:
    from proofs_checks.mp_steps import kde_steps
    from proofs_checks.pointwise_delta import check_delta_conclusion

    assert check_delta_conclusion("D1").passed
    other = kde.exact_kde("D3", 100000)  # the exact KDE of another sample
    monkeypatch.setattr(kde_steps, "exact_kde", lambda name, n1: other)
    assert not check_delta_conclusion("D1").passed


def test_a_wrong_mpmath_reference_fails_a_claim(monkeypatch: pytest.MonkeyPatch) -> None:
    """appA.boundary_bound: its mpmath B_eps must agree with numerics' (a shifted reference fails the claim)."""
    from proofs_checks.references import mp as mpr
    from verify.model import AuditContext
    from verify.selection import all_claims

    claim = next(c for c in all_claims() if c.id == "appA.boundary_bound")
    assert claim.recompute(AuditContext(parallel=False)).passed
    real = mpr.boundary_term
    monkeypatch.setattr(mpr, "boundary_term", lambda *a, **k: real(*a, **k) + 1e-6)
    assert claim.recompute(AuditContext(parallel=False)).passed is False


def test_the_plugin_pv_closed_form_matches_mpmath() -> None:
    from numerics.kde import kde as make_kde
    from proofs_checks.mp_steps import plugin_pv

    x, h, K = np.array([0.9, 1.0, 1.05, 1.3]), 0.25, -0.95
    with mpmath.workdps(30):
        kap = lambda t: mpmath.mpf(15) / 16 * (1 - t * t) ** 2  # noqa: E731
        g = lambda b: b * sum(kap((b - xi) / h) for xi in x if abs(b - xi) < h) / (len(x) * h)  # noqa: E731
        lo, hi = mpmath.mpf(x[0] - h), mpmath.mpf(x[-1] + h)
        pts = sorted({float(xi + d) for xi in x for d in (-h, h)})

        def F(k):  # PV by subtracting g(b_s) at the pole
            bs = -1 / k
            return mpmath.quad(lambda b: (g(b) - g(bs)) / (1 + b * k), sorted(pts + [bs])) + g(bs) * mpmath.log(abs((1 + hi * k) / (1 + lo * k))) / k

        assert abs(plugin_pv.plugin_F(x, h, K) - float(F(mpmath.mpf(K)))) < 1e-13
        assert abs(plugin_pv.plugin_dF(x, h, K) - float(mpmath.diff(F, mpmath.mpf(K)))) < 1e-10
    z = np.array([-2.5, -2.0, -1.0, 0.3, 1.7, 2.0000001, 4.0])
    d = 1e-6
    assert np.allclose((plugin_pv.hilbert(z + d) - plugin_pv.hilbert(z - d)) / (2 * d), plugin_pv.hilbert_prime(z), atol=1e-8)
    est = make_kde(x, h, 2)
    assert abs(plugin_pv.plugin_F(x, h, K) - plugin_pv.plugin_F(est.sample, est.h, K)) == 0


def test_a_wrong_closed_form_fails_the_plugin_steps(monkeypatch: pytest.MonkeyPatch) -> None:
    from proofs_checks.mp_steps import plugin_pv
    from proofs_checks.plug_and_solve import check_pas_derivative_floor, check_pas_ift

    assert check_pas_ift("D2").passed and check_pas_derivative_floor("D2").passed
    real = plugin_pv.plugin_dF
    monkeypatch.setattr(plugin_pv, "plugin_dF", lambda x, h, K: real(x, h, K) * 1.05)  # a 5% wrong plug-in Hessian
    assert not check_pas_ift("D2").passed and not check_pas_derivative_floor("D2").passed


def test_the_zone_integrals_match_mpmath_quad_on_the_exact_kde() -> None:
    from proofs_checks.basin import setup
    from proofs_checks.mp_steps import kde_integrals

    st, K, e = setup("D1"), -0.8351177305313562, 0.1
    z = kde_integrals.zone_integrals("D1", 1000, K, e, st.R)
    ex, rr, bs = kde.exact_kde("D1", 1000), rho("D1"), -1.0 / K
    kinks = sorted({abs(float(x) + d - bs) for x in ex.x for d in (-float(ex.h), float(ex.h)) if abs(float(x) + d - bs) < z.radius})
    with mpmath.workdps(15):
        def tilde_rt(s):  # psi~ rho_tilde at b_s + s, rho_hat summed exactly (float nodes)
            bp, bm = bs + float(s), bs - float(s)
            hp, hm = float(ex.pdf(bp)), float(ex.pdf(bm))
            return (hp * core.psi(bp, K, e) + hm * core.psi(bm, K, e)) / (hp + hm) * (rr.pdf(bp) + rr.pdf(bm))

        q = mpmath.quad(tilde_rt, [0, *kinks, z.radius])
    assert abs(q - z.first) <= 1e-9 * abs(q)


def test_a_wrong_mpmath_reference_fails_the_kde_integral_steps(monkeypatch: pytest.MonkeyPatch) -> None:
    from proofs_checks.budgets.steps import check_budget_floors
    from proofs_checks.mp_steps import kde_integral_steps
    from proofs_checks.plugin_bias.steps import check_bias_representation
    from proofs_checks.plugin_variance import check_pvar_conclusion, check_pvar_second_moment_split

    assert check_bias_representation("D1").passed and check_pvar_second_moment_split("D1").passed and check_pvar_conclusion("D1").passed
    floors = check_budget_floors("D1")
    assert floors.undecided and "DISAGREES" not in floors.detail
    real_grad, real_mom, real_norms = refs.grad, kde_integral_steps.moments, kde_integral_steps.norms
    monkeypatch.setattr(refs, "grad", lambda name, K, e: real_grad(name, K, e) + 1e-7)  # mp_reference J' off by 1e-7
    assert not check_bias_representation("D1").passed
    monkeypatch.setattr(kde_integral_steps, "moments", lambda *a: tuple(v * (1 + 1e-4) for v in real_mom(*a)))
    assert not check_pvar_second_moment_split("D1").passed and not check_pvar_conclusion("D1").passed
    monkeypatch.setattr(kde_integral_steps, "norms", lambda name: {**real_norms(name), "rho_max": real_norms(name)["rho_max"] * 1.01})
    bad = check_budget_floors("D1")
    assert not bad.passed and not bad.undecided and "DISAGREES" in bad.detail
