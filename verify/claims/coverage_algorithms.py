"""Coverage claims of section 5: Algorithms 1 and 2 as implemented against the printed rules, the
bandwidth rule, the Nemirovski-Yudin remark, cor:parametric-special-case's nu' and prop:plug-and-solve-rate's
bias O(h^s) and its weight w.

Every parameter rule is recomputed at 30 digits with mpmath (ceil of an mpf) and compared with what
numerics.algorithms returns, at several eta, and once more on an actual (small) run.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import sympy

import numerics
from numerics.algorithms.density_known import algorithm1_parameters
from numerics.algorithms.density_unknown import Algorithm2Constants
from numerics.algorithms.driver import Projected
from numerics.kde import algorithm2_bandwidth
from numerics.streams import DirectStream
from verify.claims import _sources as src
from verify.claims.coverage_quote import claim
from verify.experiments.coverage_stats import bias_slopes, mle_nu_prime, sd_error_slope
from verify.model import AuditContext, Recomputed
from verify.tolerances import IDENTITY_RTOL

__all__ = ["claims", "ETAS", "RUN_ETA"]

ETAS = ("1e-1", "2e-2", "1e-2", "1e-3", "1e-4")
RUN_ETA = 0.05  # one cheap run of each algorithm (eta large: few samples)
S52, S53, S54, S55 = "section 5.2 / alg:density-known-pg", "section 5.3 / alg:density-unknown-pg", "cor:parametric-special-case", "prop:plug-and-solve-rate"


def _consts(ctx: AuditContext):
    return ctx.cached(("cov.lc", "D2"), lambda: numerics.local_constants(src.density(ctx, "D2"), 0.14))


def _mp(x) -> mpmath.mpf:
    return mpmath.mpf(float(x))


def _alg1_rule(field: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        c = _consts(ctx)
        sig, worst, methods = float(c.sigma_star_sq_kstar), 0.0, {}
        with mpmath.workdps(30):
            for e in ETAS:
                eta = mpmath.mpf(e)
                p = algorithm1_parameters(float(eta), mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=sig, delta=c.delta)
                ref = {"eps": eta / (3 * _mp(c.cb_bar_sup)), "N": mpmath.ceil(3 * _mp(sig) / (2 * _mp(c.mu0) * eta)),
                       "n_star": max(0, mpmath.ceil(_mp(c.L0) / _mp(c.mu0) * mpmath.log(3 * _mp(c.L0) * _mp(c.delta) ** 2 / (2 * eta)))),
                       "step": 1 / _mp(c.L0), "delta_bar": _mp(c.L0) * _mp(c.delta) ** 2 / 2}[field]
                got = getattr(p, field)
                worst = max(worst, float(abs(got - ref) / max(1, abs(ref))))
                methods[f"eta={e}: numerics / mpmath"] = f"{got!r} / {mpmath.nstr(ref, 12)}"
        return Recomputed(value=worst, methods=methods, passed=worst <= IDENTITY_RTOL,
                          detail=f"alg:density-known-pg {field}: largest relative deviation {worst:.1e} over eta in {ETAS} (D2 constants).")

    return recompute


def _alg1_run(ctx: AuditContext) -> Recomputed:
    c, rho = _consts(ctx), src.density(ctx, "D2")
    k = float(c.k_star)
    r = numerics.algorithm1(rho, RUN_ETA, DirectStream(rho, np.random.SeedSequence([ctx.seed, 1301]), n_seeds=2), delta=c.delta, k0=k + 0.05, constants=c,
                            sigma_sq=float(c.sigma_star_sq_kstar))
    p = r.params
    lo, hi = k - c.delta, k + c.delta
    inside = bool(np.all((r.iterates >= lo - 1e-15) & (r.iterates <= hi + 1e-15)))
    g = np.random.default_rng(ctx.seed).normal(0, 50, 64)
    K = np.random.default_rng(ctx.seed + 1).uniform(lo, hi, 64)
    proj = Projected(lo, hi)(K, g, p.step)
    proj_ok = bool(np.array_equal(proj, np.clip(K - p.step * g, lo, hi)))
    # the paper's rule in exact rationals: Pi_N[K - g/L0] of the binary (K, g, 1/L0), eps = eta/(3 C_b), step 1/L0
    from fractions import Fraction as F

    flo, fhi = F(lo), F(hi)
    ulp = max(abs(F(float(x)) - min(max(F(float(k0)) - F(p.step) * F(float(g0)), flo), fhi)) / F(math.ulp(max(abs(float(x)), 1e-300)))
              for x, k0, g0 in zip(proj, K, g))
    rule = max(abs(F(p.eps) / (F(RUN_ETA) / (3 * F(float(c.cb_bar_sup)))) - 1), abs(F(p.step) * F(float(c.L0)) - 1))
    exact_ok = ulp <= 2 and rule <= F(1, 2 ** 50)
    ok = inside and proj_ok and exact_ok and p.eps == RUN_ETA / (3 * c.cb_bar_sup) and r.samples_used == p.n_star * p.N and p.step == 1.0 / c.L0
    return Recomputed(value=ok, methods={"iterates inside N_delta": float(inside), "Projected == clip(K - g/L0)": float(proj_ok),
                                         "samples used / n* N": f"{r.samples_used} / {p.n_star * p.N}",
                                         "exact rationals: max |Projected - Pi_N[K - g/L0]| in ulps (64 pairs)": float(ulp),
                                         "exact rationals: max relative deviation of eps, step from eta/(3 C_b), 1/L0": float(rule)}, passed=ok,
                      detail=f"one run (eta = {RUN_ETA}, 2 seeds, D2): every iterate in N_delta, the update is the projection Pi_N[K - g/L0], step 1/L0.")


def _alg2_rule(field: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        c = _consts(ctx)
        ac = Algorithm2Constants.section6(c, support=src.density(ctx, "D2").support)
        worst, methods = 0.0, {}
        with mpmath.workdps(30):
            for e in ETAS:
                eta, s = mpmath.mpf(e), ac.s
                p = ac.parameters(float(eta))
                R = min(_mp(ac.c_R) * eta ** (mpmath.mpf(1) / (2 * s)), _mp(ac.tau) / 2)
                ref = {"R": R, "eps": eta / (4 * _mp(ac.cb_bar)), "n1": mpmath.ceil(_mp(ac.c_1) * eta ** (-mpmath.mpf(2 * s + 1) / (2 * s))),
                       "N": mpmath.ceil(2 * _mp(ac.C_sigma) / (_mp(ac.mu0) * _mp(p.R) * eta)),
                       "n_star": max(0, mpmath.ceil(_mp(ac.L0) / _mp(ac.mu0) * mpmath.log(4 * _mp(ac.L0) * _mp(ac.delta) ** 2 / 2 / eta))),
                       "step": 1 / _mp(ac.L0)}[field]
                got = getattr(p, field)
                worst = max(worst, float(abs(got - ref) / max(1, abs(ref))))
                methods[f"eta={e}: numerics / mpmath"] = f"{got!r} / {mpmath.nstr(ref, 12)}"
        return Recomputed(value=worst, methods=methods, passed=worst <= IDENTITY_RTOL,
                          detail=f"alg:density-unknown-pg {field}: largest relative deviation {worst:.1e} over eta in {ETAS} (section 6 tuning, D2).")

    return recompute


def _alg2_result(ctx: AuditContext):
    def run():
        c, rho = _consts(ctx), src.density(ctx, "D2")
        ac = Algorithm2Constants.section6(c, support=rho.support)
        seed = np.random.SeedSequence([ctx.seed, 1302])
        r = numerics.algorithm2(RUN_ETA, DirectStream(rho, seed, n_seeds=2), ac, k0=float(c.k_star) + 0.05)
        first = DirectStream(rho, seed, n_seeds=2).draw(r.params.n1)  # the same stream: its first n1 draws are the KDE batch
        return ac, r, np.asarray(first)

    return ctx.cached(("cov.alg2run", ctx.seed), run)


def _alg2_run(what: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        ac, r, first = _alg2_result(ctx)
        p = r.params
        if what == "bandwidth":
            hs = [algorithm2_bandwidth(x, ac.s, ac.c_h) for x in first]
            ref = [ac.c_h * float(np.std(x, ddof=1)) * (math.log(x.size) / x.size) ** (1 / (2 * ac.s + 1)) for x in first]
            err = max(abs(a - b) / b for a, b in zip(r.h, ref))
            from fractions import Fraction as F

            with mpmath.workdps(30):  # the sample stdev in exact rationals, the power in mpmath
                mp_err = 0.0
                for x, hr in zip(first, r.h):
                    xs = [F(float(v)) for v in x]
                    m = sum(xs) / len(xs)
                    var = sum((v - m) ** 2 for v in xs) / (len(xs) - 1)
                    sd = mpmath.sqrt(mpmath.mpf(var.numerator) / var.denominator)
                    href = _mp(ac.c_h) * sd * (mpmath.log(len(xs)) / len(xs)) ** (mpmath.mpf(1) / (2 * ac.s + 1))
                    mp_err = max(mp_err, float(abs(hr - href) / href))
            return Recomputed(value=err, methods={"run's h": str(list(map(float, r.h))), "c_h stdev (log n1/n1)^(1/(2s+1)) of the KDE batch": str(ref),
                                                  "numerics.kde.algorithm2_bandwidth": str(hs),
                                                  "exact rationals + mpmath: max relative deviation of the run's h from the rule": mp_err},
                              passed=err <= IDENTITY_RTOL and mp_err <= IDENTITY_RTOL,
                              detail=f"h of each run equals c_h sd(B_1..B_n1)(log n1/n1)^(1/(2s+1)) with n1 = {p.n1} (relative deviation {err:.1e}).")
        if what == "kernel":
            orders = {int(getattr(k, "s", -1)) for k in r.kdes}
            from proofs_checks import kernels as pk

            exact = {pk.order_of(k.kernel.poly) for k in r.kdes}  # the first nonzero moment of each run's kernel, exactly
            ok = orders == {ac.s} and exact == {ac.s}
            return Recomputed(value=ok, methods={"kernel order of every KDE": str(sorted(orders)), "s": float(ac.s),
                                                 "sympy: order (first nonzero moment) of every run's kernel": float(min(exact)) if len(exact) == 1 else str(sorted(exact))},
                              passed=ok,
                              detail="the KDE of each run uses the order-s kernel of section 4.3.")
        # sample split and projection
        lo, hi = r.interval
        inside = bool(np.all((r.iterates >= lo - 1e-15) & (r.iterates <= hi + 1e-15)))
        with mpmath.workdps(30):  # n1, N, n* by the paper's rules (the tau/2 cap on R), in mpmath
            eta, s_ = mpmath.mpf(RUN_ETA), ac.s
            R = min(_mp(ac.c_R) * eta ** (mpmath.mpf(1) / (2 * s_)), _mp(ac.tau) / 2)
            n1 = int(mpmath.ceil(_mp(ac.c_1) * eta ** (-mpmath.mpf(2 * s_ + 1) / (2 * s_))))
            N = int(mpmath.ceil(2 * _mp(ac.C_sigma) / (_mp(ac.mu0) * R * eta)))
            ns = max(0, int(mpmath.ceil(_mp(ac.L0) / _mp(ac.mu0) * mpmath.log(4 * _mp(ac.L0) * _mp(ac.delta) ** 2 / 2 / eta))))
        ok = inside and r.samples_used == p.n1 + p.n_star * p.N and r.samples_used == n1 + ns * N
        return Recomputed(value=ok, methods={"iterates inside N_delta": float(inside), "samples used / n1 + n* N": f"{r.samples_used} / {p.n1 + p.n_star * p.N}",
                                             "mpmath: n1 + n* N by the paper's rules": float(n1 + ns * N)},
                          passed=ok, detail="the KDE phase takes the first n1 samples, the n* iterations N fresh ones each; iterates stay in N_delta.")

    return recompute


def _thm_vs_alg2_R(ctx: AuditContext) -> Recomputed:
    c = _consts(ctx)
    ac = Algorithm2Constants.section6(c, support=src.density(ctx, "D2").support)
    etas = np.geomspace(9e-5, 5e-2, 200)  # the range section 6 plots
    thm = ac.c_R * etas ** (1 / (2 * ac.s))
    alg = np.array([ac.parameters(float(e)).R for e in etas])
    with mpmath.workdps(30):
        eta_c = float((_mp(ac.tau) / (2 * _mp(ac.c_R))) ** (2 * ac.s))
    dev = float(np.max(np.abs(thm - alg) / alg))
    return Recomputed(value=dev, methods={"max (R_thm - R_alg2)/R_alg2 over eta in [9e-5, 5e-2]": dev, "eta above which the tau/2 cap binds (mpmath)": eta_c,
                                          "R_thm at eta = 5e-2 / tau/2": f"{thm[-1]:.4f} / {ac.tau / 2:.4f}"},
                      passed=dev <= IDENTITY_RTOL,
                      detail=f"Theorem 5.2 states R = c_R eta^(1/(2s)) without the cap; with (c_R, tau) = ({ac.c_R}, {ac.tau:.3f}) the two rules differ for "
                             f"eta > {eta_c:.4g}, where the theorem's R exceeds tau/2 (outside prop:uniform-bias-bound's hypothesis R <= tau/2).")


def _sd_rate(ctx: AuditContext) -> Recomputed:
    md = src.mp_density(ctx, "D2")  # sigma_B = sqrt(E B^2 - (E B)^2) by mpmath quadrature of the paper's density
    with mpmath.workdps(20):
        m1, m2 = (mpmath.quad(lambda b, k=k: md.pdf(b) * b**k, [md.lo, md.hi]) for k in (1, 2))
        sigma = float(mpmath.sqrt(m2 - m1 * m1))
    return sd_error_slope(ctx, src.density(ctx, "D2"), ("mpmath quadrature of rho (mp_reference density)", sigma))


def _ny(which: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        s = sympy.Symbol("s", positive=True)
        total = (2 * s + 1) / (2 * s)
        if which == "slowdown":
            ok = sympy.simplify(total - 1 - 1 / (2 * s)) == 0
            val = float((total - 1).subs(s, 2))
            return Recomputed(value=val, methods={"sympy (2s+1)/(2s) - 1": str(sympy.simplify(total - 1)), "at s = 2": val}, passed=bool(ok),
                              detail="eta^-((2s+1)/(2s)) = eta^-1 * eta^-1/(2s): the slowdown over the Omega(1/eta) floor is eta^(-1/(2s)).")
        lim = sympy.limit(total, s, sympy.oo)
        gt = all((total.subs(s, k) > 1) for k in range(2, 50))
        return Recomputed(value=float(lim), methods={"sympy lim_{s->inf} (2s+1)/(2s)": float(lim), "exponent > 1 for s = 2..49": float(gt)},
                          passed=bool(lim == 1 and gt), detail="the density-unknown exponent exceeds the floor's 1 for every finite s and tends to 1: "
                                                              "it approaches but does not match the floor.")

    return recompute


def _w_smooth(ctx: AuditContext) -> Recomputed:
    c = _consts(ctx)
    rho, k = src.density(ctx, "D2"), float(c.k_star)
    I = (rho.lo + c.tau_basin / 2, rho.hi - c.tau_basin / 2)
    b = sympy.Symbol("b", real=True)
    ks = sympy.nsimplify(k, rational=True)
    bs = -1 / ks
    w = b / (1 + b * ks)
    left, right = sympy.limit(w, b, bs, "-"), sympy.limit(w, b, bs, "+")
    inside = I[0] < float(bs) < I[1]
    bounded = not (inside and (left.is_infinite or right.is_infinite))
    return Recomputed(value=bounded, methods={"b_sing(K*) (D2)": float(bs), "I = [b_min + tau/2, b_max - tau/2]": str(tuple(round(x, 4) for x in I)),
                                              "sympy lim w(b), b -> b_sing-": str(left), "b -> b_sing+": str(right)},
                      detail="w(b) = b/(1 + b K*) has a simple pole at b_sing(K*), which lies in I: w is not bounded on I, let alone C^inf(I). "
                             "What the proof needs is the continuity of the PV pairing rho -> PV int w rho on C^1(I), a different statement.")


def _pns_unique(ctx: AuditContext) -> Recomputed:
    from numerics.algorithms.plugin import plugin_pv_gradient, plugin_pv_hessian
    from numerics.kde import kde
    from proofs_checks.mp_steps import plugin_pv as pv

    c, rho = _consts(ctx), src.density(ctx, "D2")
    k = float(c.k_star)
    x = np.asarray(rho.sample(np.random.default_rng(np.random.SeedSequence([ctx.seed, 5501])), 20000))
    est = kde(x, algorithm2_bandwidth(x, 2), 2)
    dom = est.estimate_support
    Ks = np.linspace(k - c.delta, k + c.delta, 57)
    F = np.asarray(plugin_pv_gradient(est, Ks, dom))
    dF = np.asarray(plugin_pv_hessian(est, Ks, dom))
    roots = int(np.sum(np.diff(np.sign(F)) != 0))
    mono = bool(np.all(np.diff(F) > 0))
    ok = mono and roots == 1 and bool(np.all(dF > 0))
    # second method: F and dF/dK summed sample by sample in closed form (the kernel's Hilbert transform), no binning, no quadrature
    sub = slice(0, None, 4)  # every 4th gain of the 57, both ends included (the closed form sums 20000 samples per gain)
    Fc, dFc = pv.plugin_F(x, est.h, Ks[sub]), pv.plugin_dF(x, est.h, Ks[sub])
    roots_c, mono_c = int(np.sum(np.diff(np.sign(Fc)) != 0)), bool(np.all(np.diff(Fc) > 0))
    agree = bool(np.max(np.abs(Fc - F[sub])) <= 1e-3 * np.max(np.abs(Fc)) and np.max(np.abs(dFc - dF[sub])) <= 1e-2 * np.max(np.abs(dFc)))
    ok_c = mono_c and roots_c == 1 and bool(np.all(dFc > 0))
    return Recomputed(value=bool(ok and ok_c and agree),
                      methods={"min dF/dK on N_delta (plug-in Hadamard Hessian)": float(dF.min()), "sign changes of F on N_delta": float(roots),
                               "F strictly increasing on the grid": float(mono), f"{pv.LABEL}: min dF/dK on every 4th gain of N_delta": float(dFc.min()),
                               f"{pv.LABEL}: sign changes of F on every 4th gain": float(roots_c),
                               f"{pv.LABEL}: max |F - numerics' F| there": float(np.max(np.abs(Fc - F[sub])))}, passed=bool(ok and ok_c and agree),
                      detail="D2, one KDE from n1 = 20000 samples: K -> F(K, rho_hat) is strictly increasing on N_delta with one root (localization and uniqueness)"
                             f"; the closed form (every 4th gain) agrees: {'yes' if agree else 'NO'} (strictly increasing {mono_c}, {roots_c} sign change(s)).")


def _bias(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        return bias_slopes(ctx, name)

    return recompute


def _mle(ctx: AuditContext) -> Recomputed:
    return mle_nu_prime(ctx)


def claims() -> list:
    q = {
        "eps": r"\STATE Set $\varepsilon \gets \eta/(3\bar C_b)$ \STATE Set $N", "N": r"Set $N \gets \lceil 3\sigma_\star^2(\mathcal{N}_\delta)/(2\mu_0\eta)\rceil$",
        "n_star": r"Set $n^\star \gets \lceil(L_0/\mu_0)\log(3 L_0\delta^2/(2\eta))\rceil$", "step": r"\COMMENT{constant step $1/L_0$ throughout}",
        "delta_bar": r"\hfill\COMMENT{computable upper bound on $\Delta_{\rm init}\le L_0\delta^2/2$}",
    }
    q2 = {
        "R": r"Set $R \gets \min(c_R\,\eta^{1/(2s)}, \tau/2)$", "eps": r"\STATE Set $\varepsilon \gets \eta/(4\bar C_b)$ \STATE Set $n_1",
        "n1": r"Set $n_1 \gets \lceil c_1\,\eta^{-(2s+1)/(2s)}\rceil$", "N": r"Set $N \gets \lceil 2C_\sigma/(\mu_0 R\eta)\rceil$",
        "n_star": r"Set $n^\star \gets \lceil (L_0/\mu_0)\log(4\bar\Delta/\eta)\rceil$",
        "step": r"followed by the projected update \begin{equation}\label{eq:alg2_K} K^{(n+1)} := \Pi_{\mathcal{N}_\delta}\!\left[\,K^{(n)} - \frac{1}{L_0}\,\hat g^{(n)}\,\right]",
    }
    out = [claim(id=f"alg:density-known-pg.impl.{f}", ref=S52, section="sec5", kind="algorithm", quote=q[f],
                 statement=f"numerics.algorithms.algorithm1_parameters sets {f} by the rule of Algorithm 1 (D2 constants, several eta).",
                 recompute=_alg1_rule(f)) for f in q]
    out.append(claim(id="alg:density-known-pg.impl.projection", ref=S52, section="sec5", kind="algorithm",
                     quote=r"where $\Pi_{\mathcal N_\delta}$ denotes the projection onto the closed interval $\mathcal N_\delta$",
                     statement="Algorithm 1 as run: K^(n+1) = Pi_{N_delta}[K^(n) - g/L0] (projection onto the closed interval), eps and step by the rules, n* N samples.",
                     recompute=_alg1_run))
    out += [claim(id=f"alg:density-unknown-pg.impl.{f}", ref=S53, section="sec5", kind="algorithm", quote=q2[f],
                  statement=f"Algorithm2Constants.parameters sets {f} by the rule of Algorithm 2 (section 6 tuning, D2, several eta).",
                  recompute=_alg2_rule(f)) for f in q2]
    out += [
        claim(id="alg:density-unknown-pg.impl.bandwidth", ref=S53, section="sec5", kind="algorithm",
              quote=r"$\hat\sigma_B \gets \mathrm{stdev}(B_1,\ldots,B_{n_1})$;\quad $h \gets c_h\,\hat\sigma_B(\log n_1/n_1)^{1/(2s+1)}$",
              statement="Algorithm 2 as run: h = c_h stdev(B_1..B_n1)(log n1/n1)^(1/(2s+1)) from the KDE batch.", recompute=_alg2_run("bandwidth")),
        claim(id="alg:density-unknown-pg.impl.kernel_order", ref=S53, section="sec5", kind="algorithm",
              quote=r"Build $\hat\rho \gets \hat\rho_{n_1, h}$ via an order-$s$ kernel KDE", statement="Algorithm 2 as run builds its KDE with the order-s kernel.",
              recompute=_alg2_run("kernel")),
        claim(id="alg:density-unknown-pg.impl.sample_split", ref=S53, section="sec5", kind="algorithm",
              quote=r"Draw i.i.d.\ mini-batch $B_{n,1}, \ldots, B_{n,N}$, independent of the KDE batch and of past iterations",
              statement="Algorithm 2 as run: n1 KDE samples, then n* fresh mini-batches of N, iterates projected onto N_delta.", recompute=_alg2_run("split")),
        claim(id="sec6.alg2_R_is_theorem_R", ref="section 6 'Density-unknown rates'; thm:total-sample-complexity-pl-basin", section="sec6",
              statement="Section 6's R = min(c_R eta^(1/(2s)), tau/2) is the 'exact' R of Theorem 5.2 (R = c_R eta^(1/(2s))) over the plotted eta range.",
              kind="identity", quote=r"$N = \lceil 2C_\sigma/(\mu_0 R\eta)\rceil$ with $R = c_R\eta^{1/(2s)}$", recompute=_thm_vs_alg2_R),
        claim(id="sec5.3.bandwidth.sd_rate", ref=S53, section="sec5",
              statement="The sample standard deviation satisfies sigma_hat_B = sigma_B + O_p(n1^-1/2) (slope of the RMS error in n1, D2).",
              kind="rate", quote=r"uses the sample standard deviation $\hat\sigma_B = \sigma_B + O_p(n_1^{-1/2})$", pick=1, value_from_quote=True,
              recompute=_sd_rate),
        claim(id="sec5.3.nemirovski_yudin.slowdown", ref="section 5.3 (Nemirovski-Yudin remark)", section="sec5", kind="identity",
              statement="The density-unknown exponent exceeds the Omega(1/eta) floor by the smoothness-dependent slowdown eta^(-1/(2s)).",
              quote=r"the smoothness-dependent slowdown $\eta^{-1/(2s)}$ closing only in the parametric limit", recompute=_ny("slowdown")),
        claim(id="sec5.3.nemirovski_yudin.approaches", ref="section 5.3 (Nemirovski-Yudin remark)", section="sec5", kind="identity", paper_value=1.0,
              statement="Theorem 5.2 approaches but does not match the Omega(1/eta) floor: (2s+1)/(2s) > 1 for every s, -> 1 as s -> inf.",
              quote=r"approaches but does not match this floor", quote_note="paper_value 1 is the floor's exponent", recompute=_ny("limit")),
        claim(id="cor:parametric-special-case.nu_prime_mle", ref=S54, section="sec5",
              statement="For the Beta-family MLE plug-in, nu' = sup_I |rho_hat' - rho'| = O_p(n1^-1/2) (slope of the median in n1, D2).",
              kind="rate", quote=r"\(\nu_{n_1}' = \|\hat\rho'_{\hat\theta_{n_1}} - \rho'_\theta\|_\infty = O_p(n_1^{-1/2})\)", pick=3, value_from_quote=True,
              recompute=_mle),
        claim(id="prop:plug-and-solve-rate.w_smooth", ref=S55 + " (proof, Bias)", section="sec5", kind="assumption", paper_value="holds",
              statement="w(b) = b/(1 + b K*) is C^inf on I.", quote=r"and $w \in C^\infty(I)$ via the parity-shell representation of the PV integral",
              recompute=_w_smooth),
    ]
    out.append(claim(id="prop:plug-and-solve-rate.uniqueness.D2", ref=S55 + " (proof, Localization and uniqueness)", section="sec5", kind="assumption",
                     paper_value="holds", statement="On the KDE event, K -> F(K, rho_hat) is strictly increasing on N_delta and has one root there (D2, n1 = 20000).",
                     quote=r"the map $K \mapsto F(K, \tilde\rho)$ is strictly increasing on $\mathcal{N}_\delta$ and has at most one root there",
                     recompute=_pns_unique))
    q_bias = r"\emph{(Bias)} $\mathbb{E}[F(K^*, \hat\rho_{n_1,h})] - F(K^*, \rho) = \mathrm{PV}\!\int w(b)\,(\mathbb{E}[\hat\rho_{n_1,h}] - \rho)(b)\,db = O(h^s)$"
    for n in ("D1", "D2"):
        out.append(claim(id=f"prop:plug-and-solve-rate.bias_order.{n}", ref=S55 + " (proof, Bias)", section="sec5", kind="rate", paper_value=2.0, printed="2",
                         statement=f"{n}, s = 2 (biweight): E F(K*, rho_hat_h) - F(K*, rho) = O(h^s), exponent s = 2 in h (deterministic: E rho_hat = kappa_h * rho).",
                         quote=q_bias, quote_note="paper_value is s = 2, the kernel order used", recompute=_bias(n)))
    return out
