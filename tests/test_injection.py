"""Every check can fail, measured: re-judge claims with their printed value moved just outside the
tolerance (must be a discrepancy) and with the recomputed value in its place (must not be).

Two passes, both through :func:`verify.judges.judge` with a modified claim
(``dataclasses.replace(claim, paper_value=..., printed=...)``):

* the REAL pass: the actual :class:`~verify.model.Recomputed` of every claim in :data:`REAL` (the
  printed-value claims whose recompute is cheap and needs no Monte-Carlo experiment or Arb ball;
  about 3 s together), so the recomputed methods, intervals and ``passed`` flags themselves are
  shown to let a wrong printed value fail;
* the SYNTHETIC pass: every claim of the registry with a numeric paper value, judged with a
  fabricated Recomputed that reproduces the paper's value (two agreeing methods; with and without
  a 95% interval), so every claim's rule, relation and printed digits are shown to decide.

"Just outside" is the neighbouring printed number (one unit of the last printed digit away from the
recomputed value's rounding) for a printed value, a factor APPROX_FACTOR x 1.01 for "~" numbers,
the far side of the interval (plus two printed units) for intervals, and 2 x IDENTITY_RTOL for
exact values and inequalities.  :data:`EXEMPT` lists the claims of the REAL pass that cannot be a
discrepancy whatever the paper says, with the reason.

A last group injects errors into the IMPLEMENTATION (numerics' parameter rules) and requires the
claims that compare with it to fail.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import math
import re
from typing import Any, Optional

import pytest

from verify.selection import all_claims
from verify.judges import judge
from verify.model import AuditContext, Claim, Recomputed
from verify.tolerances import APPROX_FACTOR, IDENTITY_RTOL, printed_half_unit

#: printed-value claims with a cheap recompute (no Monte-Carlo experiment, no Arb ball)
REAL = (
    "tab:complexity.row1", "def:stab_reg.kstar_stabilizing.D*", "lem:strict-cusp-optimum.D*", "prop:properties-J-epsilon.b",
    "thm:uniform-epsilon-pl-inequality.eps*", "lem:uniform-kde-rates.*", "lem:pointwise-bound-delta.ratio",
    "thm:variance-scaling-naive-estimator.batch", "prop:uniform-variance-bound.R_exponent", "thm:total-sample-complexity-pl-basin.step6_*",
    "thm:total-sample-complexity-pl-basin.n1_at_Rstar", "thm:total-sample-complexity-pl-basin.eps_over_R", "cor:parametric-special-case.n1",
    "alg:*.batch_rule", "alg:*.iteration_rule", "alg:density-known-pg.delta_init_bound", "sec6.setup.mu0.D2", "sec6.setup.L0.D2", "sec6.setup.tau.D2",
    "sec6.setup.tau_basin.D2", "sec6.setup.cbar*.D2", "fig:sgd-rate.regularization_bias", "appA.boundary_bound",
    "prop:preliminary-phase-sample-cost-eta.*", "sm6.kink.g_*", "sm6.kink.H4", "sm6.kink.factor_two", "sm6.kink.central_difference",
    "sm6.basin.tau.D2", "sm6.basin.ratio.*", "sm6.basin.mu0_positive", "fig:plugin.theory_slope",
)

#: claims of the REAL pass that cannot become a discrepancy, and why
EXEMPT: dict[str, str] = {
    "lem:uniform-kde-rates.empirical.nu.s2.D2": "a Monte-Carlo rate, inconclusive in quick mode by design (under-resolved; "
    "--full decides it): the real pass cannot judge it, the synthetic pass covers its rule",
    "lem:uniform-kde-rates.empirical.nu_prime.s2.D2": "the same: a Monte-Carlo rate, inconclusive in quick mode by design",
}

_CLAIMS = all_claims()  # printed values resolved from their quotes (verify.anchors)
_BY_ID = {c.id: c for c in _CLAIMS}


def _numeric(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(float(x))


def _printed_digits(printed: str) -> tuple[int, int]:
    """(decimals, exponent) of a printed literal such as '-0.928', '4.3e2', '5e-5'."""
    m = re.fullmatch(r"[-+]?\d*(?:\.(\d*))?(?:e([-+]?\d+))?%?", printed.strip().lower())
    assert m, printed
    return len(m.group(1) or ""), int(m.group(2) or 0)


def _print_like(printed: str, value: float) -> str:
    """``value`` rounded and printed with the digits of ``printed``."""
    d, e = _printed_digits(printed)
    if "e" in printed.lower():
        return f"{value / 10.0 ** e:.{d}f}e{e}"
    return f"{value:.{d}f}"


def _unit(printed: str) -> float:
    return 2 * printed_half_unit(printed)


def _variant(claim: Claim, rec: Recomputed, wrong: bool) -> Claim:
    """``claim`` with its paper value replaced: the recomputed value in its place (``wrong=False``) or moved
    just outside the tolerance (``wrong=True``)."""
    x = float(rec.value)
    rule, printed = claim.rule, claim.printed
    delta = 2 * IDENTITY_RTOL * max(1.0, abs(x))
    if rec.interval is not None and rule != "inequality":
        lo, hi = (float(v) for v in rec.interval)
        if printed is None or rule != "value.monte_carlo":
            return dataclasses.replace(claim, paper_value=(hi + delta + 1e-3 * (hi - lo) if wrong else x), printed=None)
        p = _print_like(printed, hi) if wrong else _print_like(printed, x)
        return dataclasses.replace(claim, paper_value=float(p) + (2 * _unit(printed) if wrong else 0.0),
                                   printed=_print_like(printed, float(p) + (2 * _unit(printed) if wrong else 0.0)))
    if rule == "value":
        r = float(_print_like(printed, x))
        p = (r - _unit(printed) if x >= r else r + _unit(printed)) if wrong else r
        return dataclasses.replace(claim, paper_value=p, printed=_print_like(printed, p))
    if rule == "value.approx":
        p = x * APPROX_FACTOR * 1.01 if wrong else x
        return dataclasses.replace(claim, paper_value=p, printed=f"{p:.6g}")
    if rule == "inequality":
        rel = claim.relation
        upper = rel in ("<", "<=")  # the claim says x is below the bound
        strict = rel in ("<", ">")
        lo, hi = (float(v) for v in rec.interval) if rec.interval is not None else (x, x)
        if wrong:
            p = (lo - delta) if upper else (hi + delta)
        else:
            p = (hi + (delta if strict else 0.0)) if upper else (lo - (delta if strict else 0.0))
        return dataclasses.replace(claim, paper_value=p, printed=None)
    # identity / algorithm / rate with an exact number
    return dataclasses.replace(claim, paper_value=(x + delta if wrong else x), printed=None)


def _real_claims() -> list[Claim]:
    out = [c for c in _CLAIMS if any(fnmatch.fnmatchcase(c.id, p) for p in REAL)]
    assert all(_numeric(c.paper_value) for c in out), [c.id for c in out if not _numeric(c.paper_value)]
    return out


@pytest.fixture(scope="module")
def real_recomputed() -> dict[str, Recomputed]:
    ctx = AuditContext(parallel=False)
    try:
        return {c.id: c.recompute(ctx) for c in _real_claims()}
    finally:
        ctx.close()


def test_the_real_pass_covers_the_cheap_printed_values() -> None:
    ids = {c.id for c in _real_claims()}
    assert len(ids) >= 40, len(ids)
    assert set(EXEMPT) <= ids


@pytest.mark.parametrize("cid", [c.id for c in _real_claims()])
def test_real_recompute_fails_a_wrong_printed_value(cid: str, real_recomputed: dict[str, Recomputed]) -> None:
    claim, rec = _BY_ID[cid], real_recomputed[cid]
    if cid in EXEMPT:
        pytest.skip(EXEMPT[cid])
    assert rec.inconclusive_reason is None, f"{cid} is inconclusive by its own recompute: add it to EXEMPT with the reason"
    right = judge(_variant(claim, rec, wrong=False), rec)
    wrong = judge(_variant(claim, rec, wrong=True), rec)
    assert right.verdict == "confirmed", (cid, right.detail)
    assert wrong.verdict == "discrepancy", (cid, wrong.detail)


def _fabricated(claim: Claim, with_interval: bool) -> Recomputed:
    x = float(claim.paper_value)
    w = max(abs(x), 1.0) * 1e-2
    return Recomputed(value=x, methods={"method a": x, "method b": x}, interval=(x - w, x + w) if with_interval else None, passed=True)


_SYNTHETIC = [c for c in _CLAIMS if _numeric(c.paper_value)]


@pytest.mark.parametrize("with_interval", [False, True])
def test_every_printed_value_claim_can_fail(with_interval: bool) -> None:
    """Synthetic pass: for every claim with a numeric paper value, the neighbouring printed number is a
    discrepancy and the reproduced one is not."""
    assert len(_SYNTHETIC) >= 140, len(_SYNTHETIC)
    bad = []
    for claim in _SYNTHETIC:
        if with_interval and claim.rule in ("value", "value.approx", "identity", "algorithm"):
            continue  # these rules judge a point value
        if not with_interval and claim.rule == "value.monte_carlo":
            continue  # a Monte-Carlo figure is judged by its interval
        rec = _fabricated(claim, with_interval)
        right = judge(_variant(claim, rec, wrong=False), rec).verdict
        wrong = judge(_variant(claim, rec, wrong=True), rec).verdict
        if right != "confirmed" or wrong != "discrepancy":
            bad.append((claim.id, claim.rule, right, wrong))
    assert not bad, bad


def test_every_yes_no_claim_can_fail() -> None:
    """Claims without a number (assumptions, identities and algorithms decided by their check): a failed
    check or the opposite property is a discrepancy."""
    bad = []
    for claim in _CLAIMS:
        if _numeric(claim.paper_value):
            continue
        if claim.kind == "assumption":
            says = claim.paper_value == "holds"
            rec = Recomputed(value=not says)
        elif isinstance(claim.paper_value, float) and math.isinf(claim.paper_value):  # "x < inf": x infinite violates it
            rec = Recomputed(value=claim.paper_value)
        else:
            rec = Recomputed(value=False, passed=False)
        if judge(claim, rec).verdict != "discrepancy":
            bad.append(claim.id)
    assert not bad, bad


# ------------------------------------------------------------------ injected implementation errors
def _run(cid: str) -> str:
    claim = _BY_ID[cid]
    return judge(claim, claim.recompute(AuditContext(parallel=False))).verdict


def test_a_changed_algorithm2_rule_fails_the_rate_and_budget_claims(monkeypatch: pytest.MonkeyPatch) -> None:
    import numerics.algorithms as alg

    real = alg.algorithm2_parameters

    def wrong_R(eta: float, **kw: Any) -> Any:  # R = c_R eta^(1/(2s+1)) instead of eta^(1/(2s))
        p = real(eta, **kw)
        R = kw["c_R"] * eta ** (1.0 / (2 * kw["s"] + 1))
        return dataclasses.replace(p, R=R, N=int(math.ceil(2.0 * kw["C_sigma"] / (kw["mu0"] * R * eta))))

    monkeypatch.setattr(alg, "algorithm2_parameters", wrong_R)
    assert _run("thm:total-sample-complexity-pl-basin.R_star") == "discrepancy"
    assert _run("thm:total-sample-complexity-pl-basin.eps_over_R") == "discrepancy"
    assert _run("alg:density-unknown-pg.batch_rule") == "discrepancy"


def test_a_changed_algorithm1_rule_fails_the_eps_and_batch_claims(monkeypatch: pytest.MonkeyPatch) -> None:
    import numerics.algorithms as alg

    real = alg.algorithm1_parameters
    monkeypatch.setattr(alg, "algorithm1_parameters", lambda eta, **kw: dataclasses.replace(real(eta, **kw), eps=eta / (2.0 * kw["cb_bar"])))
    assert _run("alg:density-known-pg.eps_rule") == "discrepancy"
    monkeypatch.setattr(alg, "algorithm1_parameters", lambda eta, **kw: dataclasses.replace(real(eta, **kw), N=real(eta, **kw).N // 2 + 1))
    assert _run("alg:density-known-pg.batch_rule") == "discrepancy"
    monkeypatch.setattr(alg, "algorithm1_parameters", lambda eta, **kw: dataclasses.replace(real(eta, **kw), total_samples=real(eta, **kw).N ** 2))
    assert _run("tab:complexity.row1") == "discrepancy"


def test_a_changed_bandwidth_rule_fails_the_kde_rates(monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib

    bw = importlib.import_module("numerics.kde.bandwidth")  # numerics.kde is also the name of a function

    monkeypatch.setattr(bw, "lemma_bandwidth", lambda n1, s, c_h=1.0: c_h * (math.log(n1) / n1) ** (1.0 / (2 * s)))
    assert _run("lem:uniform-kde-rates.s2.nu") == "discrepancy"
    assert _run("tab:complexity.row4") == "discrepancy"


def test_neighbouring_printed_number_helpers() -> None:
    assert _print_like("-0.928", -0.92769) == "-0.928"
    assert _print_like("4.3e2", 8.98) == "0.1e2"
    assert _unit("31.30") == pytest.approx(0.01)
    c = Claim(id="demo", ref="r", statement="s", kind="value", paper_value=-0.928, printed="-0.928",
              recompute=lambda ctx: Recomputed(-0.92769, {"a": -0.92769, "b": -0.92769}))
    rec = c.recompute(AuditContext())
    w: Optional[Claim] = _variant(c, rec, wrong=True)
    assert w is not None and w.printed == "-0.929" and judge(w, rec).verdict == "discrepancy"


@pytest.mark.slow
def test_the_quadpack_sweep_claim_decides_in_full_mode() -> None:
    """sm5.sweep.quadpack: discrepancy when no sweep of the family reproduces the printed maximum and the
    family does not bracket it, inconclusive when only a non-natural one does or when it brackets it
    (full mode; quick mode lacks the family)."""
    from verify.experiments import _key
    from verify.experiments.sm5_quadrature import run_sm5

    run = run_sm5("quick")
    claim = _BY_ID["sm5.sweep.quadpack"]
    got = []
    fams = ({12: 8.98, 60: 6.18, 240: 31.9, 1000: 71.1},     # every maximum far below the printed one: refuted
            {12: 8.98, 60: 6.18, 240: 431.0, 1000: 7114.0},  # only a non-natural sweep reproduces it
            {12: 8.98, 60: 6.18, 240: 31.9, 1000: 7114.0})   # the family brackets it: a sweep in between reproduces it
    for fam in fams:
        ctx = AuditContext(mode="full", parallel=False)
        ctx.cache[_key("sm5", "full", 0)] = ("ok", dataclasses.replace(run, quadpack_max_by_size=fam))
        got.append(judge(claim, claim.recompute(ctx)).verdict)
    assert got == ["discrepancy", "inconclusive", "inconclusive"]
