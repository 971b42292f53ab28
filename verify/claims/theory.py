"""Closed forms, identities and inequalities of sections 2-4, Appendix A/B and SM1, SM3, SM4.

The claims, in report order; their recomputes are in :mod:`verify.claims.theory_integrals` (the
one-dimensional closed forms) and :mod:`verify.claims.theory_densities` (J, its derivatives and the
estimators for D1-D4).  Each recompute evaluates the paper's formula against an independent evaluation (mpmath
quadrature at ``ctx.mp_dps`` vs a closed form / sympy, or numerics vs mp_reference).
Limits read at a finite parameter use :data:`LIMIT_RTOL`.
"""

from __future__ import annotations

from verify.claims import _sources as src
from verify.claims.theory_densities import (
    asymmetry_sign,
    bias_rate,
    boundary_bound,
    hess_decomp,
    j_le_jeps,
    log_divergence,
    one_sided,
    parity_delta,
    persistence,
    phi_signs,
    pl_inequality,
    pv_equals_derivative,
    unbiased,
    variance_bound,
    variance_leading,
)
from verify.claims.theory_integrals import (
    EXACT_RTOL,
    arctan_integral,
    cauchy_parity,
    ck_consistency,
    delta_kernel,
    exact,
    frullani,
    frullani_tail,
    sm1_I,
    sm4_antiderivative,
    sm4_kernel,
    sm4_tail,
)
from verify.model import FROM_QUOTE, Claim

__all__ = ["claims", "LIMIT_RTOL"]

#: A limit (eps -> 0, h -> 0, T -> inf) read at a finite parameter carries a truncation error of the
#: next order (O(eps), O(h)); at the parameters used below that is < 1e-4 relative, so 1e-3 decides.
LIMIT_RTOL = 1e-3


def claims() -> list[Claim]:
    def ex(id, ref, st, sec, fn, rtol=EXACT_RTOL):
        return Claim(id=id, ref=ref, statement=st, kind="identity", section=sec, recompute=exact(fn, rtol))

    def ineq(id, ref, st, sec, fn, bound=0.0, rel="<="):
        return Claim(id=id, ref=ref, statement=st, kind="inequality", section=sec, paper_value=bound, relation=rel, recompute=fn)

    out = [
        ex("sm3.frullani", "SM3; appB (B.1); prop:properties-J-epsilon(c)", "I_inf = int (1/2)log(1+1/t^2) dt over R equals pi.", "SM3", frullani),
        ex("sm3.frullani_tail", "SM3", "The tail int_{|t|>T} (1/2)log(1+1/t^2) dt = 1/T + O(T^-3).", "SM3", frullani_tail, LIMIT_RTOL),
        ex("sm4.delta_kernel_integral", "SM4; thm:variance-scaling-naive-estimator", "int t^2/(1+t^2)^2 dt over R equals pi/2.", "SM4", sm4_kernel),
        ex("sm4.delta_kernel_tail", "SM4", "The tail int_{|t|>T} t^2/(1+t^2)^2 dt = 2/T + O(T^-3).", "SM4", sm4_tail, LIMIT_RTOL),
        ex("sm4.linear_antiderivative", "SM4; appB (B.2)", "(1/2)[log(1+t^2) + 1/(1+t^2)] is an antiderivative of t^3/(1+t^2)^2.", "SM4", sm4_antiderivative),
        ex("lem:pv_directional_derivative.I0", "lem:pv_directional_derivative (SM1)", "I_0(c) = (delta-c)log(delta-c) + (delta+c)log(delta+c) - 2 delta log delta.", "SM1", sm1_I("I0")),
        ex("lem:pv_directional_derivative.I0_prime", "lem:pv_directional_derivative (SM1)", "I_0'(0) = 0.", "SM1", sm1_I("I0", True)),
        ex("lem:pv_directional_derivative.I1", "lem:pv_directional_derivative (SM1)", "I_1(c) = (1/2)(delta^2-c^2)log((delta-c)/(delta+c)) - c delta.", "SM1", sm1_I("I1")),
        ex("lem:pv_directional_derivative.I1_prime", "lem:pv_directional_derivative (SM1)", "I_1'(0) = -2 delta.", "SM1", sm1_I("I1", True)),
        ex("appA.linear_term", "appendix A Step 1; lem:persistence-regularized-minimizer (b.1)",
           "int_{-R}^{R} K s^2/(K^2 s^2+eps^2) ds = (1/K)[2R - (2 eps/|K|) arctan(|K|R/eps)].", "appA", arctan_integral("linear")),
        ex("prop:uniform-bias-bound.arctan_integral", "prop:uniform-bias-bound (proof)",
           "int_{-R}^{R} s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - (2 eps/|K|^3) arctan(|K|R/eps).", "sec4", arctan_integral("bias")),
        ex("lem:uniform-PL-constant.parity_vanishing", "lem:uniform-PL-constant (mechanism); appendix A",
           "The Cauchy-kernel piece int_{-R}^{R} Ks/(K^2 s^2+eps^2) ds vanishes for every eps.", "sec3", cauchy_parity),
        ex("thm:variance-scaling-naive-estimator.kernel", "thm:variance-scaling-naive-estimator (proof)",
           "int_R K^2 s^2/(K^2 s^2+eps^2)^2 ds = pi/(2 eps |K|).", "sec4", delta_kernel),
        ex("lem:persistence-regularized-minimizer.CK", "lem:persistence-regularized-minimizer (b)", "C_K = 2 C_1/mu0 with C_1 = pi|rho'(b*)b* + rho(b*)|/K*^2.", "sec3", ck_consistency),
        ex("prop:non-lebesgue-gradient.c", "prop:non-lebesgue-gradient(c)", "phi_K -> -inf*sign(K) from the left of b_sing and +inf*sign(K) from the right.", "sec2", phi_signs),
        ineq("prop:properties-J-epsilon.b", "prop:properties-J-epsilon(b)", "J(K) <= J_eps(K) for every K and eps >= 0.", "sec3", j_le_jeps, 0.0, ">="),
        ineq("thm:uniform-epsilon-pl-inequality.eps0", "thm:uniform-epsilon-pl-inequality; eq:PL_ineq", "(1/2)(dJ/dK)^2 >= mu0 (J - J*) on N_0.14 for D2 (eps = 0).", "sec3", pl_inequality(0.0), 0.0, ">="),
        ineq("thm:uniform-epsilon-pl-inequality.eps1e-3", "thm:uniform-epsilon-pl-inequality; eq:PL_ineq", "(1/2)(dJ_eps/dK)^2 >= mu0 (J_eps - J_eps*) on N_0.14 for D2 (eps = 1e-3).", "sec3", pl_inequality(1e-3), 0.0, ">="),
        ineq("appA.boundary_bound", "appendix A Step 1 (C_B)", "|B_eps(K)| <= C_B = rho_max (b_max^2 + b_min^2)/(tau (|K*| - delta)^2) on N_0.14 (D2).", "appA", boundary_bound),
        ineq("lem:persistence-regularized-minimizer.b", "lem:persistence-regularized-minimizer (b)", "|K_eps* - K*| <= C_K eps (D2, eps = 1e-3).", "sec3", persistence("b")),
        ineq("lem:persistence-regularized-minimizer.c", "lem:persistence-regularized-minimizer (c)", "0 <= J_eps(K*) - J_eps(K_eps*) <= (L0/2) C_K^2 eps^2 (D2, eps = 1e-3).", "sec3", persistence("c")),
        Claim(id="prop:properties-J-epsilon.c.remainder_order", ref="prop:properties-J-epsilon(c); eq:Jeps_bias_at_Kstar; SM3",
              statement="J_eps(K*) - J(K*) = (pi rho(b*)/|K*|) eps + O(eps^2): the remainder decays with exponent {printed}.", kind="rate", section="sec3",
              printed=FROM_QUOTE, recompute=bias_rate),
        ineq("prop:unbiased-variance-psi-tilde.d", "prop:unbiased-variance-psi-tilde(c,d); eq:sigma2_bound", "Var[psi~] <= M_S^2 Pr(B in S_K) + sup_A |b/(1+bK)|^2 (D2, K*, eps = 1e-3).", "sec4", variance_bound),
        Claim(id="prop:unbiased-variance-psi-tilde.a", ref="prop:unbiased-variance-psi-tilde(a); def:symmetric-pairing-estimator",
              statement="E[psi~(B; K, eps)] = dJ_eps/dK(K) (D2, K*, eps = 1e-3).", kind="identity", section="sec4", recompute=unbiased),
        Claim(id="lem:parity-weight-discrepancy.odd", ref="lem:parity-weight-discrepancy; def:plug-in-symmetric-pairing-estimator",
              statement="Delta = w_rho^ - w_rho is exactly odd under reflection through b_sing(K).", kind="identity", section="sec4", recompute=parity_delta),
    ]
    for d in src.DENSITIES:
        out.append(ex(f"thm:hessian-decomposition.{d}", "thm:hessian-decomposition; eq:hess_decomp; eq:hess_raw",
                      f"B_eps + I_eps equals the raw second derivative eq. (hess_raw) for {d} (eps = 1e-2).", "sec3", hess_decomp(d), 1e-9))
        out.append(ex(f"thm:variance-scaling-naive-estimator.leading.{d}", "thm:variance-scaling-naive-estimator; eq:variance_scaling",
                      f"eps*Var[psi] -> pi rho(b_sing)/(2|K|^3) as eps -> 0 for {d} at K*.", "sec4", variance_leading(d), LIMIT_RTOL))
        out.append(Claim(id=f"sec6.variance.asymmetry_explains_slope.{d}", ref="sec. 6 'Variance reduction'; eq:R-form; appB (B.2)",
                         statement=f"For {d}, the slope excess over -1 is the asymmetry term of eq. R-form as printed: sgn(K) f1(K*)/K*^2 log|s+/s-| < 0 (a negative O(1) term steepens the slope).",
                         kind="inequality", section="sec6", paper_value=0.0, relation="<", recompute=asymmetry_sign(d)))
    for d in ("D1", "D2"):
        out.append(ex(f"prop:non-lebesgue-gradient.b.{d}", "prop:non-lebesgue-gradient(b); lem:pv_directional_derivative",
                      f"The PV gradient equals the derivative of J ({d}, K = -1.05).", "sec2", pv_equals_derivative(d), 1e-6))
        out.append(Claim(id=f"prop:non-lebesgue-gradient.b.one_sided.{d}", ref="prop:non-lebesgue-gradient(b)",
                         statement=f"Both one-sided difference quotients of J converge to the PV gradient ({d}).", kind="identity", section="sec2",
                         recompute=one_sided(d)))
        out.append(ex(f"prop:non-lebesgue-gradient.a.{d}", "prop:non-lebesgue-gradient(a)",
                      f"int |phi_K| = +inf: the truncated integral grows like 2 rho(b_s) b_s/|K| log(1/h) ({d}).", "sec2", log_divergence(d), LIMIT_RTOL))
    return out
