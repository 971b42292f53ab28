"""Coverage claims of section 6, section 7, appendix B and the supplement (SM3, SM5, SM6).

Exponent arithmetic by sympy; integrals by mpmath; the SM5/SM6 and fig:plugin numbers reuse the
experiments of :mod:`verify.experiments` (shared, cached runs).
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start
import sympy

import numerics
from numerics.estimators import estimator_moments
from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.claims.coverage_quote import claim, normalize, printed_token
from verify.model import AuditContext, Recomputed
from verify.tolerances import IDENTITY_RTOL

__all__ = ["claims", "GAP_STEPS"]

GAP_STEPS = (0.016, 0.008, 0.004, 0.002)
EPS_FIG = 1e-5  # fig:variance / fig:sgd-rate: eps = 1e-5
Q_BIAS = r"(so the regularization bias $\bar C_b\varepsilon \!\sim\! 5\!\cdot\!10^{-5}$ from \cref{prop:properties-J-epsilon}(c) sits well below the noise floor at the plotted iterates)"
Q_NRANGE = r"over the last decade of $n \in [1.2\!\cdot\!10^4, 1.2\!\cdot\!10^5]$, with median $-0.92$"


def _gap_cubic(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        k = float(src.kstar(ctx, name).k_star)
        js, H = float(numerics.cost(rho, k)), float(numerics.hessian(rho, k))
        slopes, methods = [], {}
        for side in (1.0, -1.0):
            r = np.array([float(numerics.cost(rho, k + side * d)) - js - H / 2 * d * d for d in GAP_STEPS])
            loc = np.diff(np.log(np.abs(r))) / np.diff(np.log(GAP_STEPS))
            p_ex = float(loc[-1] - (loc[-2] - loc[-1]) / (2.0 - 1.0))  # Richardson: correction ~ d, step ratio 2
            slopes += [float(loc[-1]), p_ex]
            methods[f"local slopes of |J - J* - (H/2) d^2|, K = K* {'+' if side > 0 else '-'} d"] = str([round(x, 4) for x in loc])
        d = GAP_STEPS[-1]
        with mpmath.workdps(max(ctx.mp_dps, 25)):
            rm = float(mpr.cost(mrho, k + d, dps=max(ctx.mp_dps, 25)) - mpr.cost(mrho, k, dps=max(ctx.mp_dps, 25))) - H / 2 * d * d
        methods["remainder at d = 0.002 (numerics / mpmath)"] = f"{float(numerics.cost(rho, k + d)) - js - H / 2 * d * d:.4e} / {rm:.4e}"
        gap = max(slopes) - min(slopes)
        lo, hi = min(slopes) - gap, max(slopes) + gap
        return Recomputed(value=float(np.median(slopes)), interval=(lo, hi), methods=methods,
                          detail=f"{name}: the remainder of the quadratic gap scales as |K - K*|^p with p in [{lo:.3f}, {hi:.3f}] "
                                 "(smallest-step local slopes on both sides and their Richardson extrapolations, widened by their spread).")

    return recompute


def _reduction_range(ctx: AuditContext) -> Recomputed:
    red = {}
    for n in src.DENSITIES:
        rho, k = src.density(ctx, n), float(src.kstar(ctx, n).k_star)
        red[n] = float(estimator_moments("naive", rho, k, EPS_FIG).variance) / float(estimator_moments("paired", rho, k, EPS_FIG).variance)
    mp2 = float(mpr.variance_psi(src.mp_density(ctx, "D1"), float(src.kstar(ctx, "D1").k_star), EPS_FIG, dps=15))
    ok = min(red, key=red.get) == "D1" and max(red, key=red.get) == "D3"
    return Recomputed(value=ok, methods={f"Var[psi]/Var[psi~] at eps=1e-5, {n}": v for n, v in red.items()} | {"Var[psi] D1 (mpmath, 15 digits)": mp2},
                      passed=ok, detail="exact variances (graded Gauss-Legendre): D1 smallest, D3 largest, D2 and D4 between.")


def _bias_vs_floor(ctx: AuditContext) -> Recomputed:
    rho = src.density(ctx, "D2")
    ks = src.kstar(ctx, "D2")
    k = float(ks.k_star)
    lc = numerics.local_constants(rho, 0.14)
    H = float(numerics.hessian(rho, k))
    s2 = float(estimator_moments("paired", rho, k, EPS_FIG).variance)
    n_max = printed_token(normalize(Q_NRANGE), 1)[0]
    floor_mu0 = s2 / (2 * lc.mu0 * n_max)  # sigma^2/(2 mu0 n): the rate section 6 names
    floor_H = s2 / (2 * H * n_max)  # the Polyak-Ruppert asymptote of J(K_bar) - J*
    bias = lc.cb_bar_kstar * EPS_FIG
    keps = scipy.optimize.brentq(lambda x: float(numerics.grad(rho, x, EPS_FIG)), k - 0.01, k + 0.01, xtol=1e-15)
    eff = H / 2 * (keps - k) ** 2
    from verify.experiments import cached_run

    sg = cached_run(ctx, "sgd")  # the fig:sgd-rate experiment (shared): the plotted tail-averaged gaps themselves
    i = sg.index("D2")
    measured = float(np.median(sg.gap_tail[i], axis=0)[-1])
    # the same ratio from the independent references: C_b by mpmath at mpmath's K*, sigma^2 = Var[psi~] and mu0 in Arb
    from proofs_checks.certified import hessian_extremes
    from verify.experiments.mp_gaps import RATIO_AGREEMENT, disagreement
    from verify.experiments.variance_reference import paired_variances

    md, km = src.mp_density(ctx, "D2"), src.mp_kstar(ctx, "D2").k_star
    cb_mp = float(mpmath.pi * md.pdf(-1 / km) / abs(km))
    s2_arb = float(paired_variances(ctx, "D2", (EPS_FIG,))[0][0])
    mu0_arb = float(hessian_extremes("D2", "0.14")[0].mid())
    ref = cb_mp * EPS_FIG / (s2_arb / (2 * mu0_arb * n_max))
    bad = disagreement("C_b eps / noise floor", "numerics", bias / floor_mu0, "mpmath C_b, Arb sigma^2 and mu0", ref, RATIO_AGREEMENT, relative=True)
    return Recomputed(value=bias / floor_mu0, inconclusive_reason=bad, methods={
                                                       "C_b eps / floor (mpmath C_b at mpmath's K*, Arb Var[psi~] and mu0)": ref,f"median tail-averaged gap at n = {int(sg.checkpoints[-1])} (fig:sgd-rate experiment)": measured,"C_b eps (D2, eps = 1e-5)": bias, "sigma*^2(K*)/(2 mu0 n) at n = 1.2e5": floor_mu0,
                                                       "sigma*^2(K*)/(2 H n) at n = 1.2e5": floor_H, "(H/2)(K_eps* - K*)^2": eff},
                      detail=f"C_b eps = {bias:.2e} exceeds the noise floor sigma^2/(2 mu0 n) = {floor_mu0:.2e} at the last plotted n by a factor "
                             f"{bias / floor_mu0:.0f} (factor {bias / (floor_mu0 * 10):.0f} at the first plotted n = 1.2e4). "
                             f"The figure is unaffected for another reason: eps moves the minimizer only by |K_eps* - K*| = {abs(keps - k):.1e}, "
                             f"a gap (H/2)(K_eps* - K*)^2 = {eff:.1e}, far below the floor.")


def _slope_match(scheme: str, quote: str, pick: int, target: float):
    """|measured slope - target| / |target| against the printed percentage (fig:plugin), via the plug-in experiment."""

    def recompute(ctx: AuditContext) -> Recomputed:
        from verify.experiments.plugin_rates import hook_plugin_slope

        r = hook_plugin_slope(ctx, scheme)
        lo, hi = r.interval
        dev = [abs(x - target) / abs(target) for x in (lo, hi, r.value)]
        iv = (0.0 if lo <= target <= hi else min(dev[:2]), max(dev[:2]))
        bound = printed_token(normalize(quote), pick)[0] / 100
        reason = r.inconclusive_reason
        if reason is None and ctx.quick and iv[0] <= bound < iv[1]:
            reason = "under-resolved in quick mode; run --full"
        mp = {k: float(v) for k, v in r.methods.items() if "mp_reference" in k}  # the slope from the mpmath gaps (agreement gated there)
        return Recomputed(value=dev[2], interval=iv, methods={f"{scheme} slope (fig:plugin experiment)": float(r.value), "target slope": target,
                                                              **{f"{scheme} slope, {k}": v for k, v in mp.items()}},
                          detail=f"relative deviation of the {scheme} slope from {target}: {dev[2]:.2%}, 95% interval [{iv[0]:.2%}, {iv[1]:.2%}].",
                          settings=dict(r.settings), inconclusive_reason=reason)

    return recompute


def _lecam(ctx: AuditContext) -> Recomputed:
    s, eta = sympy.symbols("s eta", positive=True)
    w = eta ** (1 / (2 * s))  # width of the bump at the pole: amplitude a = w^s (C^s) must shift K* by ~ a = eta^(1/2)
    a = w**s
    n = 1 / (a**2 * w)  # chi^2 ~ n a^2 w: indistinguishable below this many samples
    expo = sympy.simplify(-sympy.log(n) / sympy.log(eta))
    gap = sympy.simplify(sympy.log(a**2) / sympy.log(eta))  # J gap ~ (Delta K*)^2 = a^2
    ok = sympy.simplify(expo - (2 * s + 1) / (2 * s)) == 0 and gap == 1
    stone = sympy.Rational(2 * 2 + 1, 2 * (2 - 1))
    return Recomputed(value=float(expo.subs(s, 2)), methods={"sympy exponent of n (two-point bump at the pole)": str(expo), "J-gap exponent": str(gap),
                                                            "via the sup-norm derivative rate instead (s = 2)": float(stone)},
                      passed=bool(ok), detail="A C^s bump of width eta^(1/(2s)) and height eta^(1/2) at the pole shifts K* by Theta(eta^(1/2)) (PV weight ~ 1/(b - b_s)) and "
                                             "is invisible to fewer than eta^-(2s+1)/(2s) samples: the conjectured exponent. (Routing it through Stone's "
                                             "derivative rate, as the text suggests, would give (2s+1)/(2(s-1)) instead.)")


def _vector(which: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        s, d, n, eta, h = sympy.symbols("s d n eta h", positive=True)
        hopt = n ** (-1 / (2 * s + d))  # the balance h^(2s) = 1/(n h^d), checked next
        assert sympy.simplify(sympy.expand_power_base(sympy.powsimp(hopt ** (2 * s + d) * n), force=True)) == 1
        rmse = -s / (2 * s + d)  # log(h^s)/log(n)
        if which == "stone":
            ok = sympy.simplify(sympy.expand_log(sympy.log(hopt**s), force=True) / sympy.log(n) - rmse) == 0
            return Recomputed(value=float(rmse.subs({s: 2, d: 1})), methods={"sympy: log(rmse)/log(n)": str(rmse)}, passed=bool(ok),
                              detail="bias h^s = sd n^-1/2 h^-d/2 gives h = n^-1/(2s+d) and error n^-s/(2s+d) (d = 1: n^-s/(2s+1)).")
        expo = 1 / (2 * rmse)  # MSE n^(2 rmse) = eta  =>  log n / log eta = 1/(2 rmse)
        ok = sympy.simplify(expo + (2 * s + d) / (2 * s)) == 0 and sympy.simplify(expo.subs(d, 1) + (2 * s + 1) / (2 * s)) == 0
        return Recomputed(value=float(expo.subs({s: 2, d: 1})), methods={"sympy: log n / log eta": str(expo)}, passed=bool(ok),
                          detail="MSE n^(-2s/(2s+d)) = eta needs n = eta^-(2s+d)/(2s); d = 1 recovers the scalar eta^-(2s+1)/(2s).")

    return recompute


def _far_series(ctx: AuditContext) -> Recomputed:
    e, v = sympy.symbols("epsilon v", positive=True)
    ser = sympy.series(sympy.log(1 + e**2 / v**2) / 2, e, 0, 6).removeO()
    ok = sympy.simplify(ser - (e**2 / (2 * v**2) - e**4 / (4 * v**4))) == 0
    return Recomputed(value=ok, methods={"sympy series": str(ser)}, passed=bool(ok), detail="1/2 log(1 + eps^2/v^2) = eps^2/(2v^2) - eps^4/(4v^4) + O(eps^6).")


def _shell(ctx: AuditContext, R=0.1):
    mrho, k = src.mp_density(ctx, "D2"), float(src.kstar(ctx, "D2").k_star)
    return mrho, mpmath.mpf(k), R


def _far_order(ctx: AuditContext) -> Recomputed:
    mrho, K, R = _shell(ctx)
    with mpmath.workdps(ctx.mp_dps):
        bs = -1 / K
        far = lambda f: mpmath.quad(f, [mrho.lo, bs - R]) + mpmath.quad(f, [bs + R, mrho.hi])
        lead = far(lambda b: mrho.pdf(b) / (2 * (1 + b * K) ** 2))
        vals = [far(lambda b, e=e: mrho.pdf(b) * mpmath.log(1 + (e / (1 + b * K)) ** 2) / 2) / e**2 for e in (mpmath.mpf("1e-2"), mpmath.mpf("1e-3"))]
    err = [abs(float(v - lead)) for v in vals]
    ok = err[1] < err[0] / 50 and err[1] <= 1e-4 * float(lead)
    return Recomputed(value=float(vals[-1]), methods={"F_eps/eps^2, eps=1e-2 / 1e-3 (mpmath)": f"{float(vals[0]):.8f} / {float(vals[1]):.8f}",
                                                      "int_far rho/(2 v^2) (mpmath)": float(lead)}, passed=ok,
                      detail=f"the far-region piece is eps^2 int rho/(2v^2) + O(eps^4): F_eps = O(eps^2) (D2, R = {R}).")


def _near_integral(ctx: AuditContext) -> Recomputed:
    mrho, K, R = _shell(ctx)
    with mpmath.workdps(ctx.mp_dps):
        bs, e = -1 / K, mpmath.mpf("1e-3")
        direct = mpmath.quad(lambda b: mrho.pdf(b) * mpmath.log(1 + (e / (1 + b * K)) ** 2) / 2, [bs - R, bs, bs + R])
        T = abs(K) * R / e
        sub = e / abs(K) * mpmath.quad(lambda t: mrho.pdf(bs + e * t / K) * mpmath.log(1 + 1 / t**2) / 2, [-T, -1, 0, 1, T])
    err = abs(float(direct - sub))
    return Recomputed(value=float(sub), methods={"direct near-shell integral (mpmath)": float(direct), "eq. near_region_integral (mpmath)": float(sub)},
                      passed=err <= IDENTITY_RTOL * max(1.0, abs(float(direct))), detail=f"D2, eps = 1e-3, R = {R}: the substitution t = K* s/eps is exact (difference {err:.1e}).")


def _sm3_log(ctx: AuditContext) -> Recomputed:
    t = sympy.Symbol("t", real=True, nonzero=True)
    lhs, rhs = sympy.log(1 + 1 / t**2), sympy.log(1 + sympy.I * t) + sympy.log(1 - sympy.I * t) - 2 * sympy.log(sympy.Abs(t))
    ok_sym = sympy.simplify(sympy.expand_log(sympy.exp(rhs), force=True) - (1 + 1 / t**2)) == 0
    rng = np.random.default_rng(ctx.seed)
    worst = 0.0
    with mpmath.workdps(ctx.mp_dps):
        for x in list(rng.uniform(-50, 50, 20)) + [1e-6, -1e-6, 1e6]:
            x = mpmath.mpf(x)
            l = mpmath.log(1 + 1 / x**2)
            r = mpmath.log(1 + 1j * x) + mpmath.log(1 - 1j * x) - 2 * mpmath.log(abs(x))
            worst = max(worst, float(abs(l - r)) / max(1.0, float(abs(l))))
    return Recomputed(value=worst, methods={"sympy: exp(rhs) == 1 + 1/t^2": float(ok_sym), "mpmath max rel. difference (principal logs)": worst},
                      passed=bool(ok_sym) and worst <= IDENTITY_RTOL, detail="(1 + it)(1 - it) = 1 + t^2 and the principal logs of the conjugate pair add without a 2 pi i jump.")


def _sm5(what: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        from verify.experiments import cached_run

        r = cached_run(ctx, "sm5")
        if what == "floor":
            run = r.run("parity_shell")
            res = np.asarray(run.residuals_true, dtype=float)
            tail = res[7:] if res.size > 7 else res[-1:]
            its = np.asarray(run.iterates, dtype=float)
            its = its[7:] if its.size > 7 else its[-1:]
            md = src.mp_density(ctx, "SM5")  # the true residual |J'(K)| at the same iterates, by the mpmath reference
            mp = float(max(abs(float(mpr.grad(md, float(k), dps=15))) for k in its))
            return Recomputed(value=max(float(np.nanmax(tail)), mp), methods={"parity-shell Newton residuals after iteration 6": str([f"{x:.1e}" for x in tail]),
                                                                             "max true residual |mp_reference.grad| at those iterates": mp},
                              detail="the residual stays at the machine-precision floor after iteration 6 (the larger of numerics' and the mpmath residual).")
        e = np.asarray(r.sweep.errors[what], dtype=float)
        e2 = np.asarray(r.sweep.errors2[what], dtype=float)  # against the second reference, the mpmath parity shell
        band = {"cutoff": (1e-4, 1e-2), "quadpack": (1e1, 1e2)}[what]
        lo, hi = band[0] * 10 ** -0.5, band[1] * 10 ** 0.5  # "of order": half a decade either way (ORDER_OF_MAGNITUDE_DECADES)
        inside = float(min(np.mean((e >= lo) & (e <= hi)), np.mean((e2 >= lo) & (e2 <= hi))))  # both references must agree
        reason = None
        if what == "quadpack" and inside < 1.0:
            reason = (f"the paper does not state the sweep's poles, and the black-box error is erratic in them: here {inside:.0%} of the errors "
                      f"lie in the band (median {np.median(e):.2g}), so 'uniformly of order 1e1-1e2' depends on the unstated sweep")
        return Recomputed(inconclusive_reason=reason, value=inside == 1.0, methods={f"{what} errors: min / median / max": f"{e.min():.2e} / {np.median(e):.2e} / {e.max():.2e}",
                                                        "fraction of the sweep inside the band": inside,
                                                        "fraction inside, errors vs mp_reference.grad": float(np.mean((e >= lo) & (e <= hi))),
                                                        "fraction inside, errors vs the mpmath parity shell": float(np.mean((e2 >= lo) & (e2 <= hi)))},
                          passed=inside == 1.0, detail=f"{what}: {inside:.0%} of the {e.size} sweep errors lie within half a decade of [{band[0]:g}, {band[1]:g}].")

    return recompute


def _sm5_extra(what: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        from verify.experiments import cached_run

        r = cached_run(ctx, "sm5")
        if what == "grows":
            bs, e = np.asarray(r.sweep.b_sing), np.asarray(r.sweep.errors["cutoff"])
            order = np.argsort(bs)
            es = e[order]
            half = es.size // 2
            # "degrade as the pole nears the endpoint": a trend, not strict monotonicity (the 60-pole sweep has a
            # dip near mid-support): the errors of the half of the sweep nearest b_max exceed those of the half
            # nearest mid-support (medians), and the last pole's error is in the top quarter -- against both references

            def trend(x: np.ndarray) -> bool:
                return bool(np.median(x[half:]) > np.median(x[:half]) and x[-1] >= np.quantile(x, 0.75))

            e2 = np.asarray(r.sweep.errors2["cutoff"])[order]
            ok = trend(es) and trend(e2)
            monotone = bool(np.all(np.diff(es) > 0))
            rho = src.density(ctx, "D2")
            pred = [2e-3 * abs(float(rho.pdf(b) + b * rho.dpdf(b)) * b) for b in bs[order][-1:]]  # 2h |f'(b_s)/K| with f = b rho, 1/|K| = b_s
            return Recomputed(value=ok, methods={"cutoff errors, pole from mid-support to b_max": str([f"{x:.2e}" for x in es]),
                                                 "median error, half nearest b_max / half nearest mid-support": float(np.median(es[half:]) / np.median(es[:half])),
                                                 "the same ratio, errors vs the mpmath parity shell": float(np.median(e2[half:]) / np.median(e2[:half])),
                                                 "2h|f'(b_s)|/|K| at the last pole": pred[0]}, passed=ok,
                              detail=(f"the cutoff error's trend along the {es.size}-pole sweep rises toward b_max (strictly monotone: "
                                      f"{'yes' if monotone else 'no'}); its size matches the excluded linear term 2h|f'(b_s)/K| of the "
                                      "symmetric cutoff (shown at the last pole)."))
        res = np.asarray(r.run("parity_shell").residuals_true, dtype=float)
        res = res[np.isfinite(res) & (res > 1e-13)]
        q = res[1:] / res[:-1] ** 2  # quadratic convergence: r_(k+1) <= C r_k^2
        ok = res.size >= 3 and bool(np.all(res[1:] < res[:-1])) and float(np.max(q[1:])) < 10 * float(np.max(q[:2]))
        return Recomputed(value=ok, methods={"residuals above 1e-13": str([f"{x:.2e}" for x in res]), "r_(k+1)/r_k^2": str([f"{x:.3g}" for x in q])},
                          passed=ok, detail="the parity-shell Newton residuals fall with r_(k+1)/r_k^2 bounded: quadratic convergence.")

    return recompute


def _sm6_monotone(ctx: AuditContext) -> Recomputed:
    from verify.experiments import cached_run

    r = cached_run(ctx, "sm6")
    keep = np.asarray(r.deltas) <= 0.20 + 1e-12  # the sentence's range, 0.05..0.20 (at 0.25 mu0 < 0: sm6.basin.mu0_positive)
    c = np.asarray(r.condition_number)[keep]
    from proofs_checks.certified import hessian_extremes  # the certified ratio (Arb branch and bound on H's Taylor series)

    balls = [hessian_extremes("D2", f"{d:.2f}")[2] for d in np.asarray(r.deltas)[keep]]
    ok_arb = all(bool(a < b) for a, b in zip(balls[:-1], balls[1:]))  # certified strict increase
    ok = bool(np.all(np.diff(c) > 0)) and ok_arb
    arb_m = {f"L0/mu0 at delta = {d:.2f} (Arb certified, proofs_checks.certified)": float(b.mid()) for d, b in zip(np.asarray(r.deltas)[keep], balls)}
    return Recomputed(value=ok, methods={f"L0/mu0 at delta = {d:.2f}": float(x) for d, x in zip(np.asarray(r.deltas)[keep], c)} | arb_m, passed=ok,
                      detail="the condition number L0/mu0 of N_delta (D2) increases with delta over the sweep points in [0.05, 0.20].")


def claims() -> list:
    q_fig = r"The oracle paired estimator $\widetilde\psi$ matches \cref{thm:sample-complexity-density-known}'s $\Theta(1/\eta)$ rate to $1.3\%$ in slope"
    q_pns = r"achieves slope $-0.79$, matching $-0.80$ to within $1\%$"
    out = [
        claim(id=f"sec6.gap_cubic.{n}", ref="section 6 Setup", section="sec6", kind="rate", statement=f"{n}: J(K) - J* = (H/2)(K - K*)^2 + O((K - K*)^3).",
              quote=r"$J(K) - J^* \approx (H/2)(K - K^*)^2$, exact to $O((K-K^*)^3)$", pick=2, value_from_quote=True, recompute=_gap_cubic(n))
        for n in src.DENSITIES
    ]
    out += [
        claim(id="fig:variance.reduction_range", ref="fig:variance caption", section="sec6", kind="assumption", paper_value="holds",
              statement="The variance reduction at eps = 1e-5 ranges from D1 (smallest) to D3 (largest); D2, D4 lie between.",
              quote=r"Variance reduction at $\varepsilon = 10^{-5}$ ranges from $1.1\!\times\!10^5$ (D1) to $1.8\!\times\!10^6$ (D3)", recompute=_reduction_range),
        claim(id="fig:sgd-rate.bias_below_noise_floor", ref="section 6 'Density-known sample complexity'", section="sec6", kind="inequality",
              paper_value=1.0, relation="<", statement="C_b eps ~ 5e-5 sits well below the noise floor sigma*^2/(2 mu0 n) at the plotted iterates (value: the ratio at n = 1.2e5).",
              quote=Q_BIAS, quote_note="paper_value 1: 'below' is ratio < 1; n = 1.2e5 is read from the sentence giving the plotted range", recompute=_bias_vs_floor),
        claim(id="fig:plugin.oracle_within_1.3pct", ref="section 6 'Density-unknown rates'", section="sec6", kind="inequality", relation="<=",
              paper_value=printed_token(normalize(q_fig), 1)[0] / 100, statement="The oracle slope matches -1 to 1.3% (relative deviation <= 0.013).",
              quote=q_fig, pick=1, quote_note="the printed 1.3 is a percentage", recompute=_slope_match("oracle", q_fig, 1, -1.0)),
        claim(id="fig:plugin.pns_within_1pct", ref="fig:plugin caption", section="sec6", kind="inequality", relation="<=",
              paper_value=printed_token(normalize(q_pns), 2)[0] / 100, statement="The plug-and-solve slope matches -0.80 to within 1% (relative deviation <= 0.01).",
              quote=q_pns, pick=2, quote_note="the printed 1 is a percentage; -0.80 is -2s/(2s+1) at s = 2", recompute=_slope_match("plug_and_solve", q_pns, 2, -0.8)),
        claim(id="sec7.L2.lecam_exponent", ref="section 7.2 (L2)", section="sec6", kind="identity",
              statement="The Le Cam two-point reduction gives the lower-bound exponent (2s+1)/(2s) with a Theta(eta) J-gap.",
              quote=r"The matching $\Omega(\eta^{-(2s+1)/(2s)})$ lower bound is conjectured via a Le Cam two-point reduction", recompute=_lecam),
        claim(id="sec7.vector.stone_rate", ref="section 7.3 (iv)", section="sec6", kind="identity", statement="Stone's d-dimensional KDE rate is n^-s/(2s+d).",
              quote=r"Stone's $d$-dimensional KDE rate $n^{-s/(2s+d)}$ replaces the scalar rate $n^{-s/(2s+1)}$", recompute=_vector("stone")),
        claim(id="sec7.vector.sample_complexity", ref="section 7.3 (iv)", section="sec6", kind="identity",
              statement="The conjectural vector sample complexity is O~(eta^-(2s+d)/(2s)).", quote=r"yielding the conjectural sample complexity $\tilde O(\eta^{-(2s+d)/(2s)})$",
              recompute=_vector("vector")),
        claim(id="appB.far_region.series", ref="appendix B.1", section="appB", kind="identity", statement="On the far region 1/2 log(1 + eps^2/v^2) = eps^2/(2v^2) + O(eps^4).",
              quote=r"On the far region $|v|\ge|K^*|R$, so $\tfrac{1}{2}\log(1+\varepsilon^2/v^2) = \tfrac{\varepsilon^2}{2v^2} + O(\varepsilon^4)$, contributing $O(\varepsilon^2)$",
              recompute=_far_series),
        claim(id="appB.far_region.order", ref="appendix B.1", section="appB", kind="identity", statement="The far-region contribution is O(eps^2) (D2, mpmath).",
              quote=r"\emph{Far region:} On $|s| > R$, $|v| \ge |K^*|R$", recompute=_far_order),
        claim(id="appB.near_region_integral", ref="appendix B.1 eq. near_region_integral", section="appB", kind="identity",
              statement="The near-shell piece equals (eps/|K*|) int_{-T}^{T} rho(b* + eps t/K*) 1/2 log(1 + 1/t^2) dt, T = |K*|R/eps (D2).",
              quote=r"On the near-shell, the substitution $t = K^* s/\varepsilon$ produces", recompute=_near_integral),
        claim(id="sm3.log_identity", ref="SM3", section="SM3", kind="identity", statement="log(1 + 1/t^2) = log(1 + it) + log(1 - it) - 2 log|t| for real t != 0.",
              quote=r"$\log(1+1/t^2) = \log(1+it) + \log(1-it) - 2\log|t|$", recompute=_sm3_log),
        claim(id="sm5.sweep.cutoff_band", ref="fig:SM-quadrature(a) caption", section="SM5", kind="inequality",
              statement="The symmetric-cutoff scheme (h = 1e-3) returns errors of order 1e-2 to 1e-4 over the D2 pole sweep.",
              quote=r"with a fixed tolerance $h = 10^{-3}$ returns errors of order $10^{-2}$--$10^{-4}$", recompute=_sm5("cutoff")),
        claim(id="sm5.sweep.quadpack_band", ref="fig:SM-quadrature(a) caption", section="SM5", kind="inequality",
              statement="Black-box QUADPACK returns errors of order 1e1 to 1e2 uniformly over the D2 pole sweep.",
              quote=r"returns errors of order $10^1$--$10^2$ uniformly", recompute=_sm5("quadpack")),
        claim(id="sm5.newton.machine_floor", ref="SM5 'Newton-on-PV'", section="SM5", kind="inequality", relation="<=",
              statement="After iteration 6 the parity-shell Newton residual stays at the machine-precision floor (<= 2.6e-14).",
              quote=r"reaching residual $2.6 \cdot 10^{-14}$ by iteration~$6$ and machine-precision floor thereafter", value_from_quote=True, recompute=_sm5("floor")),
        claim(id="sm5.sweep.cutoff_grows_near_endpoint", ref="SM5 'Pole-sweep error'", section="SM5", kind="assumption", paper_value="holds",
              statement="The symmetric-cutoff error degrades (grows) as the pole nears the support endpoint b_max (D2).",
              quote=r"with errors that degrade as the pole nears the support endpoint", recompute=_sm5_extra("grows")),
        claim(id="sm5.newton.quadratic_rate", ref="SM5 'Newton-on-PV'", section="SM5", kind="assumption", paper_value="holds",
              statement="With parity-shell quadrature and the Hadamard Hessian, Newton converges at the quadratic rate (narrow-support uniform).",
              quote=r"finite-part Hessian of \eqref{eq:hess_Kstar}, Newton converges at the expected quadratic rate", recompute=_sm5_extra("quadratic")),
        claim(id="sm6.basin.condition_monotone", ref="SM6 'Basin geometry'", section="SM6", kind="assumption", paper_value="holds",
              statement="L0/mu0 rises with delta (from 1.5 at 0.05 to 7.4 at 0.20) on D2.", quote=r"the condition number $L_0/\mu_0$ rises from $1.5$ at $\delta=0.05$ to $7.4$ at $\delta=0.20$",
              recompute=_sm6_monotone),
    ]
    return out
