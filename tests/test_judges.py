"""The judges at their boundaries (verify/judges.py, verify/tolerances.py): each rule's verdict on
either side of every threshold, the difference it reports and the errors it raises.

These are the verdict logic's own tests: a judge whose comparison, tolerance or branch is changed
must change some verdict here (issue 17 measures this by mutation).
"""

from __future__ import annotations

import math

import pytest

from verify.judges import JUDGES, judge
from verify.model import Claim, Outcome, Recomputed
from verify.tolerances import IDENTITY_RTOL, METHOD_SPREAD_FRACTION, TOLERANCES, printed_half_unit


def _claim(kind: str = "value", rule: str = "", **kw) -> Claim:
    return Claim(id="t", ref="test", statement="s", kind=kind, rule=rule, recompute=lambda ctx: Recomputed(), **kw)


def _value(x: float, pv: float = 0.5, printed: str = "0.5", methods=None) -> Outcome:
    rec = Recomputed(x, methods if methods is not None else {"a": x, "mpmath": x})
    return judge(_claim(paper_value=pv, printed=printed), rec)


# ----------------------------------------------------------------------------- rule "value"
@pytest.mark.parametrize(
    ("x", "verdict"),
    [
        (0.5, "confirmed"),
        (0.55, "confirmed"),  # exactly half a unit of "0.5" away (0.05 in float: 0.05000000000000004)
        (0.45, "confirmed"),
        (0.5 + 0.05 * (1 + 0.5e-9), "confirmed"),  # inside the 1e-9 relative slack on the half-unit
        (0.5 + 0.05 * (1 + 1.2e-9), "discrepancy"),  # just outside it
        (0.5 - 0.05 * (1 + 1.2e-9), "discrepancy"),
        (0.56, "discrepancy"),
        (-0.5, "discrepancy"),
    ],
)
def test_printed_value_rounds_to_the_printed_digits(x: float, verdict: str) -> None:
    out = _value(x)
    assert out.verdict == verdict
    assert out.difference == x - 0.5


def test_printed_value_detail_names_the_difference() -> None:
    out = _value(0.62)
    assert "recomputed 0.62" in out.detail and "+0.12" in out.detail and "2.4 half-units" in out.detail
    assert "difference +0.03" in _value(0.53).detail


def test_printed_value_methods_must_agree_to_a_tenth_of_the_half_unit() -> None:
    half = printed_half_unit("0.5")
    limit = METHOD_SPREAD_FRACTION * half
    assert _value(0.5, methods={"a": 0.5, "mpmath": 0.5 + 0.9 * limit}).verdict == "confirmed"
    out = _value(0.5, methods={"a": 0.5, "mpmath": 0.5 + 1.1 * limit})
    assert out.verdict == "error" and "disagree" in out.detail
    assert _value(0.5, methods={"a": 0.5 - 0.6 * limit, "mpmath": 0.5 + 0.6 * limit}).verdict == "error"


@pytest.mark.parametrize(
    ("x", "pv", "methods", "fragment"),
    [
        (0.5, 0.5, {"a": 0.5}, "only 1 independent method"),
        (math.inf, 0.5, {"a": 1.0, "b": 1.0}, "not a finite number"),
        (None, 0.5, {"a": 1.0, "b": 1.0}, "not a finite number"),
        (0.5, None, {"a": 0.5, "b": 0.5}, "no numeric paper_value"),
    ],
)
def test_printed_value_errors(x, pv, methods, fragment: str) -> None:
    c = _claim(paper_value=0.5, printed="0.5")
    object.__setattr__(c, "paper_value", pv)  # a Claim refuses it; the judge must too
    out = judge(c, Recomputed(x, methods))
    assert out.verdict == "error" and fragment in out.detail


def test_two_methods_suffice_and_strings_are_not_methods() -> None:
    assert _value(0.5, methods={"a": 0.5, "mpmath": 0.5}).verdict == "confirmed"
    assert _value(0.5, methods={"a": 0.5, "note": "text", "flag": True}).verdict == "error"


def test_printed_half_units() -> None:
    assert printed_half_unit("-0.928") == 0.0005
    assert printed_half_unit("0.5") == 0.05
    assert printed_half_unit("12") == 0.5
    assert printed_half_unit("1.1e5") == 5000.0
    assert printed_half_unit("2e-3") == 0.0005
    assert printed_half_unit("\u22121.25") == 0.005
    for bad in ("", ".", "abc", "1.2.3", "e5", ".e3"):
        with pytest.raises(ValueError, match="printed must be"):
            printed_half_unit(bad)


# ----------------------------------------------------------------------------- rule "value.approx"
def _approx(x: float, pv: float = 10.0, methods=None) -> Outcome:
    rec = Recomputed(x, methods if methods is not None else {"a": x, "mpmath": x})
    return judge(_claim(rule="value.approx", paper_value=pv, printed=str(pv)), rec)


@pytest.mark.parametrize(
    ("x", "verdict"),
    [(10.0, "confirmed"), (20.0, "confirmed"), (5.0, "confirmed"), (20.01, "discrepancy"), (4.99, "discrepancy"),
     (-10.0, "discrepancy"), (0.0, "discrepancy"), (25.0, "discrepancy"), (4.2, "discrepancy")],
)
def test_approximately_is_a_factor_of_two(x: float, verdict: str) -> None:
    out = _approx(x, methods={"a": x, "mpmath": x})
    assert out.verdict == verdict
    assert out.difference == x - 10.0


def test_approximately_zero_sign_and_spread() -> None:
    assert _approx(0.0, pv=0.0).verdict == "confirmed"
    assert _approx(0.0, pv=0.0, methods={"a": 0.0, "mpmath": 1.0}).verdict == "discrepancy"
    assert _approx(1.0, pv=0.0).verdict == "discrepancy"
    assert _approx(-3.0, pv=-3.0).verdict == "confirmed"
    assert _approx(10.0, methods={"a": 10.0, "mpmath": -10.0}).verdict == "discrepancy"  # one method's sign
    assert _approx(10.0, methods={"a": 6.0, "mpmath": 12.0}).verdict == "confirmed"  # spread exactly 2
    out = _approx(10.0, methods={"a": 5.0, "mpmath": 10.5})
    assert out.verdict == "error" and "factor" in out.detail
    assert "2 x the paper" in _approx(20.0).detail and "2.5 x it" in _approx(25.0).detail


# ----------------------------------------------------------------------------- intervals
def _mc(interval, pv: float = 1.0, printed: str | None = "1.0", x: float | None = 1.0, rule: str = "value.monte_carlo") -> Outcome:
    c = _claim(kind="rate" if rule == "rate" else "value", rule=rule, paper_value=1.0, printed=printed)
    object.__setattr__(c, "paper_value", pv)
    return judge(c, Recomputed(x, {}, interval=interval))


@pytest.mark.parametrize(
    ("interval", "verdict"),
    [((0.9, 1.1), "confirmed"), ((1.0, 1.2), "confirmed"), ((0.8, 1.0), "confirmed"),
     ((1.05, 1.2), "confirmed"),  # values in [1.05, 1.2] round to the printed "1.0"? 1.05 does
     ((1.0501, 1.2), "discrepancy"), ((0.8, 0.9499), "discrepancy"), ((0.8, 0.95), "confirmed")],
)
def test_monte_carlo_interval_and_printed_rounding(interval, verdict: str) -> None:
    assert _mc(interval).verdict == verdict


def test_interval_without_rounding_for_an_unprinted_or_rate_claim() -> None:
    assert _mc((1.01, 1.2), printed=None).verdict == "discrepancy"
    assert _mc((1.01, 1.2), rule="rate").verdict == "discrepancy"
    out = _mc((1.25, 1.5), x=1.3)
    assert out.verdict == "discrepancy" and out.difference == pytest.approx(0.3) and "by 0.25" in out.detail
    out = _mc((0.5, 0.75), x=None)
    assert out.difference == pytest.approx(0.25) and "by 0.25" in out.detail
    assert _mc((0.9, 1.1), x=1.04).difference == pytest.approx(0.04)


@pytest.mark.parametrize(("interval", "pv", "fragment"), [(None, 1.0, "needs a 95% interval"), ((1.2, 1.1), 1.0, "invalid interval"),
                                                          ((0.0, math.inf), 1.0, "invalid interval"), ((0.0, 2.0), None, "no numeric")])
def test_interval_errors(interval, pv, fragment: str) -> None:
    out = _mc(interval, pv=pv)
    assert out.verdict == "error" and fragment in out.detail


def test_degenerate_interval_is_valid() -> None:
    assert _mc((1.0, 1.0), printed=None).verdict == "confirmed"


# ----------------------------------------------------------------------------- rule "rate"
def test_theoretical_exponent_is_exact() -> None:
    def rate(x, passed=None, pv=-0.5):
        return judge(_claim(kind="rate", paper_value=pv, printed=str(pv)), Recomputed(x, {}, passed=passed))

    assert rate(-0.5).verdict == "confirmed"
    assert rate(-0.5 + 0.9 * IDENTITY_RTOL).verdict == "confirmed"
    assert rate(-0.5 + 1.1 * IDENTITY_RTOL).verdict == "discrepancy"
    assert rate(-50.0 + 40 * IDENTITY_RTOL, pv=-50.0).verdict == "confirmed"  # relative for |p| > 1
    assert rate(-50.0 + 60 * IDENTITY_RTOL, pv=-50.0).verdict == "discrepancy"
    assert rate(-0.5, passed=False).verdict == "discrepancy"
    out = rate(-0.75)
    assert out.difference == -0.25 and "-0.25" in out.detail
    assert rate(None).verdict == "error"
    assert judge(_claim(kind="rate", paper_value=-0.5), Recomputed(-0.6, {}, interval=(-0.7, -0.45))).verdict == "confirmed"


# ----------------------------------------------------------------------------- rule "inequality"
@pytest.mark.parametrize(
    ("rel", "x", "verdict"),
    [("<", 1.0, "discrepancy"), ("<", 0.99, "confirmed"), ("<=", 1.0, "confirmed"), ("<=", 1.01, "discrepancy"),
     (">", 1.0, "discrepancy"), (">", 1.01, "confirmed"), (">=", 1.0, "confirmed"), (">=", 0.99, "discrepancy")],
)
def test_inequality_at_equality(rel: str, x: float, verdict: str) -> None:
    out = judge(_claim(kind="inequality", paper_value=1.0, relation=rel), Recomputed(x, {}))
    assert out.verdict == verdict
    assert out.difference == pytest.approx(x - 1.0)


def test_inequality_interval_side_and_straddle() -> None:
    def ineq(interval, rel="<", x=0.5):
        return judge(_claim(kind="inequality", paper_value=1.0, relation=rel), Recomputed(x, {}, interval=interval))

    assert ineq((0.2, 0.9)).verdict == "confirmed"
    assert ineq((0.2, 1.0)).verdict == "inconclusive"
    assert ineq((1.0, 1.5), rel="<=").verdict == "inconclusive"
    assert ineq((1.1, 1.5), x=1.2).verdict == "discrepancy"
    assert ineq((1.1, 1.5), x=1.2).difference == pytest.approx(0.2)
    assert ineq((1.1, 1.5), rel=">").verdict == "confirmed"


def test_inequality_infinities_and_flags() -> None:
    def ineq(x, rel="<", pv=1.0, passed=None):
        return judge(_claim(kind="inequality", paper_value=pv, relation=rel), Recomputed(x, {}, passed=passed))

    assert ineq(math.nan).verdict == "error"
    assert ineq(math.inf).verdict == "error"
    assert ineq(3.0, pv=math.inf).verdict == "confirmed"  # sup < inf
    assert ineq(math.inf, pv=math.inf).verdict == "discrepancy"  # inf < inf is false
    assert ineq(math.inf, pv=math.inf).difference is None
    assert ineq(0.5, passed=False).verdict == "discrepancy"
    assert "violated by 0.5" in ineq(1.5).detail and "margin 0.5" in ineq(0.5).detail
    flag = lambda passed: judge(_claim(kind="inequality"), Recomputed(None, {}, passed=passed)).verdict
    assert (flag(True), flag(False), flag(None)) == ("confirmed", "discrepancy", "error")


# ----------------------------------------------------------------------------- assumption, exact
def test_assumption() -> None:
    def a(value, pv):
        return judge(_claim(kind="assumption", paper_value=pv), Recomputed(value, {})).verdict

    assert (a(True, "holds"), a(False, "fails"), a(False, "holds"), a(True, "fails")) == ("confirmed", "confirmed", "discrepancy", "discrepancy")
    assert a(1, "holds") == "error" and a(True, "maybe") == "error"


def test_exact_identity_and_algorithm() -> None:
    def ex(x, pv=2.0, passed=None, kind="identity"):
        return judge(_claim(kind=kind, paper_value=pv), Recomputed(x, {}, passed=passed))

    assert ex(2.0).verdict == "confirmed"
    assert ex(2.0 + 1.9 * IDENTITY_RTOL).verdict == "confirmed"  # |p| = 2: the tolerance is relative
    assert ex(2.0 + 2.1 * IDENTITY_RTOL).verdict == "discrepancy"
    assert ex(0.1 + 0.9 * IDENTITY_RTOL, pv=0.1).verdict == "confirmed"  # |p| < 1: absolute 1e-9
    assert ex(0.1 + 1.1 * IDENTITY_RTOL, pv=0.1).verdict == "discrepancy"
    assert ex(3.0, kind="algorithm").difference == 1.0
    assert ex(2.0, passed=False).verdict == "discrepancy" and ex(2.0, passed=False).difference == 0.0
    assert ex(None, pv=None, passed=True).verdict == "confirmed"
    assert ex(None, pv=None, passed=None).verdict == "error"
    assert ex(None, pv=None, passed=False).verdict == "discrepancy"
    assert ex("abc", pv=2.0).verdict == "error"


def test_exact_string_values() -> None:
    c = _claim(kind="algorithm", paper_value="1e-3")  # a numeric string: compared as a number
    assert judge(c, Recomputed(1e-3, {})).verdict == "confirmed"
    c = _claim(kind="algorithm", paper_value="3")
    assert judge(c, Recomputed(3, {})).verdict == "confirmed"
    assert judge(c, Recomputed(4, {})).verdict == "discrepancy"


# ----------------------------------------------------------------------------- judge()
def test_judge_wrapper() -> None:
    c = _claim(paper_value=0.5, printed="0.5")
    assert judge(c, 0.5).verdict == "error"
    out = judge(c, Recomputed(0.9, {"a": 0.9, "mpmath": 0.9}, inconclusive_reason="a setting left open"))
    assert out.verdict == "inconclusive" and out.detail == "Inconclusive: a setting left open." and out.difference is None
    out = judge(c, Recomputed(0.5, {"a": 0.5, "mpmath": 0.5}, detail="Extra."))
    assert out.verdict == "confirmed" and out.detail.endswith(" Extra.") and out.recomputed.detail == "Extra."
    bad = _claim(paper_value=0.5, printed="0.5")
    object.__setattr__(bad, "rule", "no-such-rule")
    assert judge(bad, Recomputed(0.5, {"a": 0.5, "b": 0.5})).verdict == "error"
    assert set(JUDGES) == set(TOLERANCES)


# ----------------------------------------------------------------------------- the family rule (verify/readings.py)
from verify.readings import ReadingFamily, judge_family, reproduced  # noqa: E402

FAMILY = ReadingFamily("the fit range", ("last decade", "all points", "first decade"), "last decade", "the asymptotic end")


@pytest.mark.parametrize(
    ("reproduces", "status", "ok"),
    [
        ({"last decade": True, "all points": False, "first decade": True}, "natural", ("last decade", "first decade")),
        ({"last decade": False, "all points": False, "first decade": False}, "none", ()),
        ({"last decade": False, "all points": True, "first decade": False}, "other", ("all points",)),
    ],
)
def test_family_rule(reproduces, status: str, ok) -> None:
    j = judge_family(FAMILY, reproduces, {"all points": "-0.98"})
    assert (j.status, j.reproducing, j.natural, j.family) == (status, ok, "last decade", "the fit range")
    if status == "other":
        assert j.reason == ("the paper leaves the fit range open; its printed value is reproduced only by the reading(s) "
                            "all points (-0.98), not by the natural reading last decade (the asymptotic end)")
    else:
        assert j.reason is None


def test_family_rule_errors() -> None:
    with pytest.raises(ValueError, match="missing \\['first decade'\\]"):
        judge_family(FAMILY, {"last decade": True, "all points": True})
    with pytest.raises(ValueError, match="distinct"):
        ReadingFamily("x", ("a", "a"), "a", "")
    with pytest.raises(ValueError, match="non-empty"):
        ReadingFamily("x", (), "a", "")
    with pytest.raises(ValueError, match="natural must be one of"):
        ReadingFamily("x", ("a", "b"), "c", "")
    assert ReadingFamily("x", ("a",), "a", "").readings == ("a",)


def test_reproduced_uses_the_rule_judge() -> None:
    rec = Recomputed(value=0.5, methods={"a": 0.5, "mpmath": 0.5})
    assert reproduced("value", 0.5, rec, printed="0.5")
    assert not reproduced("value", 0.7, rec, printed="0.7")
    assert reproduced("inequality", 1.0, rec, relation="<")
    assert not reproduced("inequality", 1.0, rec, relation=">")
    with pytest.raises(ValueError, match="rule must be one of"):
        reproduced("nonsense", 0.5, rec)


# ----------------------------------------------------------------------------- exact boundaries and reported differences
def test_boundaries_hold_with_equality() -> None:
    half = printed_half_unit("0.0")
    at_spread = METHOD_SPREAD_FRACTION * half  # methods exactly a tenth of the half-unit apart: allowed
    out = judge(_claim(paper_value=0.0, printed="0.0"), Recomputed(0.0, {"a": 0.0, "mpmath": at_spread}))
    assert out.verdict == "confirmed"
    x = half * (1 + 1e-9)  # exactly on the slackened half-unit: confirmed
    assert judge(_claim(paper_value=0.0, printed="0.0"), Recomputed(x, {"a": x, "mpmath": x})).verdict == "confirmed"
    rate = judge(_claim(kind="rate", paper_value=0.0, printed="0"), Recomputed(IDENTITY_RTOL, {}))
    assert rate.verdict == "confirmed"  # |x - p| == IDENTITY_RTOL exactly
    exact = judge(_claim(kind="identity", paper_value=0.0), Recomputed(IDENTITY_RTOL, {}))
    assert exact.verdict == "confirmed"


def test_reported_differences() -> None:
    assert _mc((1.05, 1.2), x=1.1).difference == pytest.approx(0.1)  # confirmed by rounding
    r = lambda x, passed=None: judge(_claim(kind="rate", paper_value=-0.5, printed="-0.5"), Recomputed(x, {}, passed=passed))
    assert r(-0.5, passed=False).difference == 0.0
    assert r(-0.5 + 0.5e-9).difference == pytest.approx(0.5e-9, rel=1e-3)
    e = lambda x: judge(_claim(kind="identity", paper_value=2.0), Recomputed(x, {}))
    out = e(2.0 + 1e-9)
    assert out.difference == pytest.approx(1e-9, rel=1e-3) and "(difference +1e-09)" in out.detail
    out = e(3.0)
    assert out.difference == 1.0 and "(difference +1, tolerance 2e-09)" in out.detail
    big = judge(_claim(kind="inequality", paper_value=1e308, relation="<"), Recomputed(1e308, {}))
    assert big.verdict == "discrepancy" and big.difference == 0.0  # finite x - p although x + p overflows
    assert "(violated by 0)" in big.detail


def test_numbers_the_judges_accept() -> None:
    import mpmath

    c = _claim(paper_value=1.0, printed="1.0")
    assert judge(c, Recomputed(True, {"a": 1.0, "mpmath": 1.0})).verdict == "error"  # a bool is not a number
    assert judge(c, Recomputed(mpmath.mpf("1.0"), {"a": 1.0, "mpmath": mpmath.mpf("1.0")})).verdict == "confirmed"
    out = _mc((0.9, 1.1), x=None)
    assert "(estimate None)" in out.detail
    out = judge(_claim(rule="value.monte_carlo", paper_value=1.0, printed="1.0"), Recomputed("n/a", {}, interval=(0.9, 1.1)))
    assert out.verdict == "confirmed" and "(estimate n/a)" in out.detail
    assert "(estimate 1.04)" in _mc((0.9, 1.1), x=1.04).detail


def test_approximately_near_one_and_errors() -> None:
    assert _approx(1.5, pv=1.0).verdict == "confirmed"  # 1 is not 0: a factor 1.5
    assert _approx(1.0, pv=1.5).verdict == "confirmed"
    assert _approx(1.2, pv=1.5, methods={"a": 1.0, "mpmath": 1.2}).verdict == "confirmed"
    assert _approx(0.0, pv=0.0).difference == 0.0
    out = _approx(10.0, methods={"a": 10.0})
    assert out.verdict == "error" and "only 1 independent method" in out.detail


def test_exact_against_a_string_paper_value() -> None:
    c = _claim(kind="algorithm", paper_value="3")
    assert judge(c, Recomputed("abc", {})).verdict == "discrepancy"

    class Three:
        def __str__(self) -> str:
            return "3"

    assert judge(c, Recomputed(Three(), {})).verdict == "confirmed"


def test_the_stated_tolerances() -> None:
    """Each tolerance is stated once, with its reason, in verify/tolerances.py; changing one changes
    verdicts, so it must be a deliberate edit of this list too (the values the reasons justify)."""
    from verify import tolerances as t

    assert (t.METHOD_SPREAD_FRACTION, t.IDENTITY_RTOL, t.APPROX_FACTOR, t.ONE_SIDED_RTOL, t.EXPONENT_FIT_ATOL) == (0.1, 1e-9, 2.0, 1e-10, 0.02)
    # the spread rule at literal numbers: a tenth of the half-unit 0.05 of "0.5"
    assert _value(0.5, methods={"a": 0.5, "mpmath": 0.5049}).verdict == "confirmed"
    assert _value(0.5, methods={"a": 0.5, "mpmath": 0.5051}).verdict == "error"
