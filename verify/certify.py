r"""Certified verdicts: a rigorous Arb enclosure of the recomputed quantity, judged against the printed interval.

A float64 discrepancy says "the suite's methods agree on 25.91, the paper prints 12.96".  This
module turns it into a proof where the quantity is exact: :data:`CERTIFIERS` maps a claim id to a
python-flint Arb enclosure of the very quantity the claim recomputes
(:mod:`proofs_checks.references.arb` for K*, H(K*), J*; :mod:`proofs_checks.certified` for the
basin constants, the interval extremes and D4's kink values).  :func:`certify` then compares the
enclosure with the paper's *printed set*

* rule ``value``: the closed interval printed value +- half a unit of its last digit
  (``"12.96"`` -> [12.955, 12.965], exact decimal arithmetic), or
* an inequality: the half-line the paper claims (``J* < 0`` -> (-inf, 0)),

and sets ``certified``:

* a **discrepancy** is certified when the enclosure is *disjoint* from the printed set (then no
  value the paper's digits stand for is the true value);
* a **confirmed** claim is certified when the enclosure lies *inside* it;
* anything else (the enclosure straddles an end; a Monte-Carlo or round-off figure with no exact
  value; a quantity without an enclosure yet) gives ``certified = False`` with the reason in
  ``certified_reason`` -- for every discrepancy of severity ``value``, and for every claim that
  has a certifier.  Other claims keep ``certified = None``;
* an **inconclusive** Monte-Carlo verdict with an exact counterpart (Var[psi] in closed form) keeps
  ``certified = None`` but carries the enclosure of the exact value and its position against the
  printed set in ``certified_reason``.

``enclosure`` is ``(lo, hi)`` in floats rounded outward (``lo <= every point of the ball <= hi``).
Every enclosure here costs milliseconds (the K* balls are shared with the claims through the
audit cache), so it runs in quick mode too; :data:`FULL_ONLY` lists certifiers kept for ``--full``.

>>> from verify.model import AuditContext, Claim, Outcome, Recomputed
>>> c = Claim(id="sm6.kink.g_left", ref="SM6", statement="g(1-) = 4.", kind="value", paper_value=4.0, printed="4",
...           recompute=lambda ctx: Recomputed(8.0, {"a": 8.0}))
>>> o = certify(Outcome(c, "discrepancy", "", Recomputed(8.0, {"a": 8.0}), severity="value"), AuditContext())
>>> o.certified, o.enclosure
(True, (8.0, 8.0))
"""

from __future__ import annotations

import dataclasses
import fnmatch
import math
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from fractions import Fraction
from typing import Callable, Optional

from verify.model import AuditContext, Claim, Outcome

__all__ = ["Certificate", "CERTIFIERS", "FULL_ONLY", "NOT_CERTIFIABLE", "printed_set", "certify", "enclosure_of"]


@dataclass(frozen=True)
class Certificate:
    """An Arb ball ``ball`` enclosing the recomputed quantity and how it was obtained (``method``)."""

    ball: object
    method: str
    exact_of: str = ""  # set when the ball encloses the exact counterpart of a Monte-Carlo headline value


_K = "certified root of the PV gradient (Arb closed forms / contour; proofs_checks.references.arb)"
_BB = "branch and bound on the Arb Taylor series of {f} over N_{d} (proofs_checks.certified)"


def _arb_ball(ctx: AuditContext, name: str):
    from verify.claims import _sources as src

    return src.arb(ctx, name)


def _kstar(name: str) -> Callable[[AuditContext], Certificate]:
    return lambda ctx: Certificate(_arb_ball(ctx, name).k_star, f"K* of {name}: {_K}")


def _hessian(name: str) -> Callable[[AuditContext], Certificate]:
    return lambda ctx: Certificate(_arb_ball(ctx, name).hessian, f"H(K*) of {name} (eq. hess_Kstar) on the K* ball: {_K}")


def _jstar(name: str) -> Callable[[AuditContext], Certificate]:
    return lambda ctx: Certificate(_arb_ball(ctx, name).j_star, f"J* = J(K*) of {name} (eq. cost_param) on the K* ball: {_K}")


def _pole_margin(name: str) -> Callable[[AuditContext], Certificate]:
    def fn(ctx: AuditContext) -> Certificate:
        from proofs_checks.certified import tau_at

        return Certificate(tau_at(name, _arb_ball(ctx, name).k_star), f"min(b* - b_min, b_max - b*) at the K* ball of {name}")

    return fn


def _extreme(which: int, delta: str) -> Callable[[AuditContext], Certificate]:
    what = ("mu0 = min H", "L0 = max H", "L0/mu0")[which]

    def fn(ctx: AuditContext) -> Certificate:
        from proofs_checks.certified import hessian_extremes

        return Certificate(hessian_extremes("D2", delta)[which], f"{what} of D2: " + _BB.format(f="H (eq. hess_Kstar)", d=delta))

    return fn


def _mu0_sign(ctx: AuditContext) -> Certificate:
    from proofs_checks.certified import hessian_extremes, mu0_zero_crossing

    z = mu0_zero_crossing("D2", "0.25")
    return Certificate(hessian_extremes("D2", "0.25")[0],
                       "min H over N_0.25 of D2: " + _BB.format(f="H", d="0.25") + "; mu0(delta) changes sign at delta_0 = "
                       f"{z.delta_lo.str(15, radius=False)} (bracket width {float((z.delta_hi - z.delta_lo).upper()):.1g}: "
                       "H > 0 certified on N_delta below it, H(K* + delta) < 0 above)")


def _tau(kind: str) -> Callable[[AuditContext], Certificate]:
    def fn(ctx: AuditContext) -> Certificate:
        from proofs_checks.certified import tau_at, tau_over_basin

        if kind == "kstar":
            return Certificate(tau_at("D2", _arb_ball(ctx, "D2").k_star), "tau(K*) of D2 on the K* ball")
        return Certificate(tau_over_basin("D2", "0.14"), "min over N_0.14 of tau(K) (b_sing = -1/K increasing: the basin's ends) on the K* ball")

    return fn


def _cbar(kind: str) -> Callable[[AuditContext], Certificate]:
    def fn(ctx: AuditContext) -> Certificate:
        from proofs_checks.certified import cbar_at, cbar_sup

        if kind == "kstar":
            return Certificate(cbar_at("D2", _arb_ball(ctx, "D2").k_star), "pi rho(b_sing(K*))/|K*| of D2 on the K* ball")
        return Certificate(cbar_sup("D2", "0.14"), "sup C_b of D2: " + _BB.format(f="pi rho(b_sing(K))/|K|", d="0.14"))

    return fn


def _kink(side: str) -> Callable[[AuditContext], Certificate]:
    def fn(ctx: AuditContext) -> Certificate:
        from flint import arb

        from proofs_checks.certified import kink_g

        return Certificate(arb(kink_g(side)), f"g(1{'-' if side == 'left' else '+'}) of D4 in exact rational arithmetic from the triangular pieces")

    return fn


def _variance_slope(name: str) -> Callable[[AuditContext], Certificate]:
    """The least-squares slope of log Var[psi] (exact moments, proofs_checks.certified.variance) on the
    eps grid and fit range of verify.experiments.variance, at the certified K*."""

    def fn(ctx: AuditContext) -> Certificate:
        import flint
        from flint import arb

        from proofs_checks.certified import polynomial_density
        from proofs_checks.certified.variance import loglog_slope, naive_variance
        from proofs_checks.references.arb import PREC
        from verify.experiments.variance import FIT_RANGE, variance_settings

        lo, hi = FIT_RANGE
        grid = [e for e in variance_settings(ctx.mode).eps if lo * (1 - 1e-9) <= e <= hi * (1 + 1e-9)]
        dens, ks = polynomial_density(name), _arb_ball(ctx, name).k_star
        with flint.ctx.workprec(PREC):
            xs = [arb(e) for e in grid]
            slope = loglog_slope(xs, [naive_variance(dens, ks, x) for x in xs])
        return Certificate(slope, f"least-squares slope of log Var[psi] of {name} over the {len(grid)} grid points eps in "
                                  f"[{lo:g}, {hi:g}] of fig:variance(a), Var[psi] in closed form (Arb) at the certified K*",
                           exact_of="the exact-variance slope (the verdict reads the exact quadrature value; Monte Carlo is the second method)")

    return fn


def _leading(name: str) -> Callable[[AuditContext], Certificate]:
    """|eps Var[psi]/C - 1| at eps = EPS_REF with C = pi rho(b*)/(2|K*|^3) (exact moments, certified K*)."""

    def fn(ctx: AuditContext) -> Certificate:
        import flint
        from flint import arb

        from proofs_checks.certified import naive_variance, polynomial_density
        from proofs_checks.references.arb import PREC
        from verify.experiments.variance import EPS_REF

        dens, ks = polynomial_density(name), _arb_ball(ctx, name).k_star
        with flint.ctx.workprec(PREC):
            e = arb(EPS_REF)
            c = arb.pi() * dens.rho_at(-1 / ks) / (2 * abs(ks) ** 3)
            dev = abs(e * naive_variance(dens, ks, e) / c - 1)
        return Certificate(dev, f"|eps Var[psi]/C - 1| of {name} at eps = {EPS_REF:g}, C = pi rho(b*)/(2|K*|^3), Var[psi] in "
                                "closed form (Arb) at the certified K*", exact_of="the exact deviation (the verdict reads the exact quadrature value; Monte Carlo is the second method)")

    return fn


def _paired(name: str, what: str) -> Callable[[AuditContext], Certificate]:
    """Var[psi~] (``"plateau"``) or Var[psi]/Var[psi~] (``"reduction"``) at eps = EPS_REF, exact, at the certified K*."""

    def fn(ctx: AuditContext) -> Certificate:
        import flint
        from flint import arb

        from proofs_checks.certified import naive_variance, polynomial_density
        from proofs_checks.certified.variance import paired_variance
        from proofs_checks.references.arb import PREC
        from verify.experiments.variance import EPS_REF

        dens, ks = polynomial_density(name), _arb_ball(ctx, name).k_star
        with flint.ctx.workprec(PREC):
            e = arb(EPS_REF)
            vp = paired_variance(dens, ks, e)
            ball = vp if what == "plateau" else naive_variance(dens, ks, e) / vp
        label = "Var[psi~]" if what == "plateau" else "Var[psi]/Var[psi~]"
        return Certificate(ball, f"{label} of {name} at eps = {EPS_REF:g} (closed form off S_K, acb.integral on S_K) at the certified K*",
                           exact_of=f"the exact {label} (the verdict reads the exact quadrature value; Monte Carlo is the second method)")

    return fn


def _registry() -> dict[str, Callable[[AuditContext], Certificate]]:
    out: dict[str, Callable[[AuditContext], Certificate]] = {}
    for d in ("D1", "D2", "D3", "D4"):
        out[f"sec6.setup.kstar.{d}"] = _kstar(d)
        out[f"sec6.setup.hessian.{d}"] = _hessian(d)
        out[f"rem:A3-generic.hessian.{d}"] = _hessian(d)
        out[f"def:stab_reg.kstar_stabilizing.{d}"] = _jstar(d)
        out[f"lem:strict-cusp-optimum.{d}"] = _pole_margin(d)
    out.update({
        "sm6.kink.H4": _hessian("D4"),
        "sm6.kink.g_left": _kink("left"),
        "sm6.kink.g_right": _kink("right"),
        "sm6.basin.kstar.D2": _kstar("D2"),
        "sm6.basin.tau.D2": _tau("kstar"),
        "sm6.basin.ratio.delta0.05": _extreme(2, "0.05"),
        "sm6.basin.ratio.delta0.20": _extreme(2, "0.20"),
        "sm6.basin.mu0_positive": _mu0_sign,
        "sec6.setup.mu0.D2": _extreme(0, "0.14"),
        "sec6.setup.L0.D2": _extreme(1, "0.14"),
        "sec6.setup.tau.D2": _tau("kstar"),
        "sec6.setup.tau_basin.D2": _tau("basin"),
        "sec6.setup.cbar.D2": _cbar("kstar"),
        "sec6.setup.cbar_sup.D2": _cbar("sup"),
        "fig:variance.naive_slope.D4": _variance_slope("D4"),
        "sm6.d4.variance_slope": _variance_slope("D4"),
    })
    for d in ("D1", "D2", "D4"):  # piecewise polynomials: closed-form moments (D3 would need a contour)
        out[f"fig:variance.leading_constant.{d}"] = _leading(d)
        out[f"fig:variance.paired_plateau.{d}"] = _paired(d, "plateau")
    out["fig:variance.reduction.D1"] = _paired("D1", "reduction")
    return out


#: claim id -> the enclosure of the quantity that claim recomputes
CERTIFIERS: dict[str, Callable[[AuditContext], Certificate]] = _registry()

#: certifiers too slow for the quick audit (run in --full only); none today (each takes milliseconds)
FULL_ONLY: frozenset[str] = frozenset()

_MC = ("a Monte-Carlo / stochastic-optimization figure: the recomputed value is a random estimate with a 95 % interval, "
       "not an exact quantity an enclosure could bound")
#: (fnmatch pattern, why no enclosure): the reason a discrepancy of severity value stays uncertified
NOT_CERTIFIABLE: tuple[tuple[str, str], ...] = (
    ("sm5.sweep.parity_shell", "a float64 round-off figure: the largest error of one float64 implementation over a pole sweep "
                               "depends on its rounding, not on mathematics, so it has no exact value to enclose (the exact "
                               "gradients it is measured against are well-defined; its error is not)"),
    ("fig:*", _MC),
    ("sec5.1.*", _MC),
    ("sm6.tail.*", _MC),
    ("sm6.d4.*", _MC),
)
_DEFAULT_REASON = "no Arb enclosure of this quantity is implemented in verify.certify"


def _reason(claim_id: str) -> str:
    for pat, why in NOT_CERTIFIABLE:
        if fnmatch.fnmatchcase(claim_id, pat):
            return why
    return _DEFAULT_REASON


def _exact(x: object) -> Optional[Fraction]:
    try:
        return Fraction(Decimal(str(x).strip().replace("\u2212", "-")))
    except (InvalidOperation, ValueError):
        return None


def printed_set(claim: Claim) -> Optional[tuple[Optional[Fraction], Optional[Fraction], bool, bool, str]]:
    """The paper's printed set as (lo, hi, lo_open, hi_open, text), exact; None when the claim prints none.

    >>> from verify.model import Recomputed
    >>> c = Claim(id="x", ref="r", statement="s", kind="value", paper_value=12.96, printed="12.96", recompute=lambda ctx: Recomputed())
    >>> printed_set(c)[4]
    '[12.955, 12.965]'
    """
    if claim.rule in ("value", "rate", "value.monte_carlo") and claim.printed is not None:
        p = _exact(claim.printed)
        if p is None:
            return None
        exp = Decimal(claim.printed.strip().replace("\u2212", "-")).as_tuple().exponent
        half = Fraction(5) * Fraction(10) ** (int(exp) - 1)
        lo, hi = p - half, p + half
        return lo, hi, False, False, f"[{float(lo):.10g}, {float(hi):.10g}]"
    if claim.kind == "inequality" and claim.relation and isinstance(claim.paper_value, (int, float)):
        p = _exact(claim.printed if claim.printed is not None else repr(float(claim.paper_value)))
        if p is None:
            return None
        rel = claim.relation
        if rel in ("<", "<="):
            return None, p, True, rel == "<", f"(-inf, {float(p):.10g}{')' if rel == '<' else ']'}"
        return p, None, rel == ">", True, f"{'(' if rel == '>' else '['}{float(p):.10g}, inf)"
    return None


def _position(ball, s) -> str:
    """'inside', 'outside' (disjoint) or 'straddles' for an Arb ball against a printed set."""
    from flint import arb, fmpq

    lo, hi, lo_open, hi_open, _ = s

    def q(x: Fraction):
        return arb(fmpq(x.numerator, x.denominator))

    above_lo = True if lo is None else bool(ball > q(lo)) or (not lo_open and bool(ball >= q(lo)))
    below_hi = True if hi is None else bool(ball < q(hi)) or (not hi_open and bool(ball <= q(hi)))
    if above_lo and below_hi:
        return "inside"
    left = lo is not None and (bool(ball < q(lo)) or (lo_open and bool(ball <= q(lo))))
    right = hi is not None and (bool(ball > q(hi)) or (hi_open and bool(ball >= q(hi))))
    return "outside" if (left or right) else "straddles"


def enclosure_of(ball) -> tuple[float, float]:
    """(lo, hi) floats with lo <= ball <= hi (outward rounding of the ball's ends)."""
    from flint import arb

    lo_a, hi_a = ball.lower(), ball.upper()
    lo, hi = float(lo_a), float(hi_a)
    if arb(lo) > lo_a:
        lo = math.nextafter(lo, -math.inf)
    if arb(hi) < hi_a:
        hi = math.nextafter(hi, math.inf)
    return lo, hi


def _ball_text(ball) -> str:
    return f"{ball.mid().str(12, radius=False)} +/- {float(ball.rad()):.2g}"


def certify(o: Outcome, ctx: AuditContext) -> Outcome:
    """``o`` with ``certified``, ``enclosure`` and ``certified_reason`` set (see the module docstring)."""
    cid = o.claim.id
    fn = CERTIFIERS.get(cid)
    if o.verdict == "inconclusive" and fn is not None:
        return _exact_for_inconclusive(o, ctx, fn)
    if o.verdict not in ("confirmed", "discrepancy"):
        return o
    if fn is None or (ctx.quick and cid in FULL_ONLY):
        if o.verdict == "discrepancy" and o.severity == "value":
            why = _reason(cid) if fn is None else "the enclosure runs in --full only"
            return dataclasses.replace(o, certified=False, certified_reason=why)
        return o
    try:
        cert = ctx.cached(("certify", cid), lambda: fn(ctx))
    except Exception as exc:  # an enclosure that cannot be certified is reported, never hidden
        return dataclasses.replace(o, certified=False, certified_reason=f"enclosure failed: {type(exc).__name__}: {exc}")
    s = printed_set(o.claim)
    enc = enclosure_of(cert.ball)
    if s is None:
        return dataclasses.replace(o, certified=False, enclosure=enc,
                                   certified_reason=f"Arb ball {_ball_text(cert.ball)} ({cert.method}); the claim prints no interval to compare it with")
    pos = _position(cert.ball, s)
    want = "outside" if o.verdict == "discrepancy" else "inside"
    ok = pos == want
    rel = {"outside": "disjoint from", "inside": "inside", "straddles": "straddling an end of"}[pos]
    what = f" of {cert.exact_of}" if cert.exact_of else ""
    text = f"Arb ball{what} {_ball_text(cert.ball)} ({cert.method}) is {rel} the printed set {s[4]}"
    if not ok:
        text += ("; the float64 verdict is not certified" if pos == "straddles" else
                 f"; the exact value disagrees with the Monte-Carlo verdict {o.verdict!r}" if cert.exact_of else
                 f"; this CONTRADICTS the float64 verdict {o.verdict!r}")
    return dataclasses.replace(o, certified=ok, enclosure=enc, certified_reason=text)


def _exact_for_inconclusive(o: Outcome, ctx: AuditContext, fn: Callable[[AuditContext], Certificate]) -> Outcome:
    """An inconclusive Monte-Carlo verdict keeps ``certified = None``; the enclosure of the exact
    counterpart and its position against the printed set are reported alongside."""
    try:
        cert = ctx.cached(("certify", o.claim.id), lambda: fn(ctx))
    except Exception as exc:
        return dataclasses.replace(o, certified_reason=f"enclosure failed: {type(exc).__name__}: {exc}")
    s = printed_set(o.claim)
    pos = "no printed set" if s is None else {"outside": "disjoint from", "inside": "inside",
                                              "straddles": "straddling an end of"}[_position(cert.ball, s)] + f" the printed set {s[4]}"
    what = f" of {cert.exact_of}" if cert.exact_of else ""
    return dataclasses.replace(o, enclosure=enclosure_of(cert.ball),
                               certified_reason=f"verdict inconclusive, not certified; Arb ball{what} {_ball_text(cert.ball)} "
                                                f"({cert.method}) is {pos}")
