"""The causes table: every error of the paper the audit finds, once, with its severity and correction.

Data for :mod:`verify.findings` (which attaches them to the discrepancies of an audit).  Each entry
was graded from the evidence of the claims it explains and, for the proof-level ones, from an
independent re-derivation; where the evidence supports less than a claim's verdict suggests, the
correction says so (e.g. "no consequence for D1-D3").  A claim id may match one cause only (the
first); a test checks that every pattern matches a registered claim.

Example
-------
>>> [c.id for c in CAUSES][:2]
['d4-kink', 'tau-basin']
>>> CAUSES[0].explains("sec6.setup.hessian.D4")
True
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fnmatch import fnmatchcase
from typing import Mapping

__all__ = ["SEVERITIES", "UNCLASSIFIED", "Cause", "CAUSES"]

#: most serious first; the errata and the summary are ordered by it
SEVERITIES: tuple[str, ...] = ("value", "statement", "proof", "interpretation", "typo")
UNCLASSIFIED = "unclassified"


@dataclass(frozen=True)
class Cause:
    """One error of the paper and every claim it explains.

    id: short stable id ("d4-kink"); severity: one of :data:`SEVERITIES` (the default of its claims);
    title: one line; where: the paper's location; correction: the corrected value or statement;
    claims: fnmatch patterns on claim ids; severity_of / correction_of: per-pattern overrides.
    """

    id: str
    severity: str
    title: str
    where: str
    correction: str
    claims: tuple[str, ...]
    severity_of: Mapping[str, str] = field(default_factory=dict)
    correction_of: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for s in (self.severity, *self.severity_of.values()):
            if s not in SEVERITIES:
                raise ValueError(f"cause {self.id}: severity must be one of {SEVERITIES}; got {s!r}")
        for p in (*self.severity_of, *self.correction_of):
            if not any(fnmatchcase(p, q) for q in self.claims):
                raise ValueError(f"cause {self.id}: override pattern {p!r} is not within its claims {self.claims}")

    def explains(self, claim_id: str) -> bool:
        return any(fnmatchcase(claim_id, p) for p in self.claims)

    def _override(self, table: Mapping[str, str], claim_id: str, default: str) -> str:
        for p, v in table.items():
            if fnmatchcase(claim_id, p):
                return v
        return default

    def severity_for(self, claim_id: str) -> str:
        return self._override(self.severity_of, claim_id, self.severity)

    def correction_for(self, claim_id: str) -> str:
        return self._override(self.correction_of, claim_id, self.correction)



def _c(id: str, severity: str, title: str, where: str, correction: str, claims: tuple[str, ...],
       severity_of: Mapping[str, str] | None = None, correction_of: Mapping[str, str] | None = None) -> Cause:
    return Cause(id, severity, title, where, correction, claims, dict(severity_of or {}), dict(correction_of or {}))


CAUSES: tuple[Cause, ...] = (
    _c("d4-kink", "value", "D4's kink term g(1-) and its Hessian H_4 are wrong; the value SM6 calls aliased is the correct one",
       "sec. 6 Setup; rem:A3-generic; SM6 'Kink handling for D4'",
       "H_4 = d2J/dK2(K*) = {value} for D4 (an Arb enclosure, mpmath, a central difference of the gradient and the "
       "parity shell agree). The kink term is g(1-) = 2 b rho(b) + b^2 rho'(b-) at b = 1, i.e. 2 rho(1) + rho'(1-); "
       "what SM6 attributes to a kink-unaware integrator is the correct H_4.",
       ("sec6.setup.hessian.D4", "rem:A3-generic.hessian.D4", "sm6.kink.H4", "sm6.kink.g_left", "sm6.kink.factor_two"),
       severity_of={"sm6.kink.factor_two": "interpretation"},
       correction_of={"sm6.kink.factor_two": "A kink-unaware integrator returns values close to the correct H_4 (adaptive "
                      "QUADPACK without a break-point returns the correct value; this suite's fixed-panel rule a factor {value} "
                      "of it), not twice it: the factor two is between the paper's H_4 and the correct one.",
                      "sm6.kink.g_left": "g(1-) = 2 rho(1) + rho'(1-) = {value} for the triangular D4 (g(1+) = 0)."}),
    _c("tau-basin", "value", "Section 6's pole-to-edge margin tau is tau(K*), not the margin over N_0.14 that the lemma needs",
       "sec. 6 Setup (D2 constants); lem:uniform-PL-constant(a)",
       "tau = {value} on N_0.14 = [K*-0.14, K*+0.14] for D2 (the pole-to-edge margin at the basin's worst end); the printed "
       "value is tau(K*), correct as such, but lem:uniform-PL-constant(a) and the cap R <= tau/2 of Alg. 2 need the margin "
       "over the basin.",
       ("sec6.setup.tau_basin.D2",)),
    _c("cb-definition", "typo", "Two definitions of C_b: its value at K* (notation table, sec. 6) and its sup over N_delta (sec. 5.2)",
       "sec. 5.2 vs sec. 6 Setup and tab:notation",
       "The printed value is C_b(K*), correct for the definition printed beside it (and all prop:properties-J-epsilon(c) "
       "needs); the sup over N_0.14 that sec. 5.2 defines is {value}. Use one definition throughout.",
       ("sec6.setup.cbar_sup.D2",)),
    _c("sm6-basin", "value", "SM6's basin sweep: the condition numbers are misprinted and mu0 changes sign inside the swept range",
       "SM6 'Basin geometry'",
       "Recompute L0/mu0 from the Hessian on each basin and stop the sweep before the pole reaches the support edge.",
       ("sm6.basin.ratio.delta*", "sm6.basin.mu0_positive"),
       severity_of={"sm6.basin.mu0_positive": "statement"},
       correction_of={"sm6.basin.ratio.delta*": "L0/mu0 = {value} at this delta for D2.",
                      "sm6.basin.mu0_positive": "mu0(delta) is not bounded away from zero on the swept range: min d2J/dK2 = "
                      "{value} at the largest delta, where the pole comes within reach of b_max; the sweep must stop before that."}),
    _c("remainder-sign", "statement", "The sgn(K) factor of R(K)'s log term is spurious: the log term has the opposite sign for K < 0",
       "thm:variance-scaling-naive-estimator eq. (R-form); App. B.2 (ii); SM4 'Linear-in-t term'",
       "R(K) = (f_1(K)/K^2) log|s_+/s_-| + O(1), without sgn(K): SM4's substitution t = K s/eps reverses the "
       "orientation of the limits for K < 0, so for every gain of interest the printed term has the wrong sign. "
       "Exactly, R(K) = -d2J/dK2(K) - (dJ/dK(K))^2 (finite parts), so R(K*) = -H(K*) < 0.",
       ("checks.identities.variance_linear_term_sign", "checks.asymptotics.variance_named_term",
        "sec6.variance.asymmetry_explains_slope.*"),
       severity_of={"sec6.variance.asymmetry_explains_slope.*": "interpretation"},
       correction_of={"sec6.variance.asymmetry_explains_slope.*": "As printed (with sgn(K)) the asymmetry term is "
                      "positive at K* and would make the slope shallower than -1; the steeper slopes come from the "
                      "corrected term (negative) together with the rest of the O(1) remainder, of which the log term "
                      "is only a part."}),
    _c("remainder-quadratic-order", "proof", "The quadratic remainder of E[psi^2] is O(1), not O(eps)",
       "App. B.2 (iii); SM4 quadratic remainder",
       "eps^2 * O(1/eps) / (eps |K|) is O(1), not O(eps): the quadratic Taylor term contributes "
       "(f''/2)(s_+ - s_-)/K^2 (1 + o(1)). Theorem 4.1 survives because R(K) carries '+ O(1)'; the closed form of the "
       "remainder must include this term.",
       ("checks.identities.variance_quadratic_term_order", "checks.exponents.sm4_quadratic_order")),
    _c("remainder-endpoint-growth", "statement", "|R(K)| grows like 1/dist(b_sing, endpoint), not logarithmically",
       "thm:variance-scaling-naive-estimator (remarks on R(K))",
       "|R(K)| -> infinity like rho(b_sing)/(K^4 dist(b_sing, endpoint)) as the pole approaches a support endpoint "
       "(not logarithmically), and the O(1) remainder does not vanish in the symmetric case (only its log term does); "
       "sup of |R| over N_delta stays finite, so the rate conclusions are unaffected.",
       ("checks.identities.variance_remainder_endpoint_behaviour", "checks.asymptotics.variance_endpoint_growth")),
    _c("persistence-factor", "typo", "A factor |K*| dropped in the persistence lemma's quadratic bound",
       "lem:persistence-regularized-minimizer (b.1)",
       "|int r(s) K s/(K^2 s^2 + eps^2) ds| <= ||f''|| R^2/(2|K*|), not ||f''|| R^2/(2 K*^2); any eps-uniform "
       "bound suffices for the O(eps) conclusion, which stands (and for |K*| < 1, as for D1-D4, the printed bound is the larger).",
       ("checks.identities.persistence_quadratic_bound",)),
    _c("pl-last-step", "proof", "The last step of the PL proof uses J - J* <= (mu0/2)(K - K*)^2, the reverse of Taylor",
       "thm:uniform-epsilon-pl-inequality (proof, last display)",
       "The theorem holds with constant mu0, by strong convexity: J* >= J(K) + J'(K)(K* - K) + (mu0/2)(K* - K)^2 "
       ">= J(K) - J'(K)^2/(2 mu0), i.e. J'(K)^2 >= 2 mu0 (J(K) - J*). The printed chain (mu0^2/2)(K-K*)^2 >= mu0 (J - J*) "
       "is false in general (it needs d2J/dK2 <= mu0).",
       ("checks.identities.pl_proof_step", "checks.proof_steps.plineq_chain")),
    _c("plug-and-solve-variance", "proof", "Var[F(K*, rho_hat)] = Theta(1/(n1 h)), not O(1/n1)",
       "prop:plug-and-solve-rate (proof, Variance)",
       "phi_(K*,h) is not bounded uniformly in h: h Var[phi_h] -> pi^2 ||kappa||_2^2 rho(b_s)/K*^4 > 0, so "
       "Var[F(K*, rho_hat)] = Theta(1/(n1 h)). With the corrected variance the MSE is O(h^(2s) + 1/(n1 h)).",
       ("checks.identities.plug_and_solve_functional_variance",)),
    _c("alg2-n1-log", "proof", "Algorithm 2's n1 has no log factor, so the Step-5 bias floor fails for small eta",
       "alg:density-unknown-pg (n1); thm:total-sample-complexity-pl-basin Step 5",
       "Use n1 = ceil(c1 eta^(-(2s+1)/(2s)) log^a(1/eta)) with the log power Step 5 needs; with n1 as printed "
       "(bias floor)/eta grows like (log n1)^2 whatever c1 is. The O~ rate of the theorem is unchanged.",
       ("checks.exponents.alg2_n1_log_factor", "checks.proof_steps.budget_floors"),
       correction_of={"checks.proof_steps.budget_floors": "At the implementation's constants the bias floor exceeds "
                      "eta/4 by large factors; only about 2x of that is the missing log factor (cause alg2-n1-log), the "
                      "rest is the worst-case C_beta and a KDE not yet in its asymptotic regime, and c1 is free in the "
                      "theorem: the floors can be met by a larger c1 except for the log factor."}),
    _c("step3-strict", "typo", "Step 3 needs c > 6s/(2s+1), strictly",
       "thm:total-sample-complexity-pl-basin Step 3",
       "'for c > 6s/(2s+1)': at equality the complement event contributes Theta(eta), not o(eta).",
       ("checks.exponents.step3_complement_threshold",)),
    _c("parametric-n1-factor", "typo", "The parametric special case needs n1 >= 2 R^2/(mu0 eta)",
       "cor:parametric-special-case (proof)",
       "|beta|^2 = R^2/n1 <= mu0 eta/2 gives n1 >= 2 R^2/(mu0 eta), twice the printed R^2/(mu0 eta); the O(1/eta) rate stands.",
       ("checks.exponents.parametric_n1_constant",)),
    _c("delta-init", "proof", "Delta_init <= L0 delta^2/2 fails when K_eps* != K*",
       "alg:density-known-pg, alg:density-unknown-pg (Delta_init)",
       "Delta_init <= (L0/2)(delta + |K_eps* - K*|)^2 <= 2 L0 delta^2 for eps small enough; only the log factor of n* changes.",
       ("checks.exponents.delta_init_bound",)),
    _c("regularization-slack", "proof", "eps = eta/(share C_b) leaves no slack for a positive O(eps^2) term",
       "thm:total-sample-complexity-pl-basin Step 5; thm:sample-complexity-density-known",
       "Take eps = eta/(8 C_b) (valid for eta <= 8 C_b^2/c_2), or state the bias as eta/4 + O(eta^2). No consequence "
       "for D1-D3, whose eps^2 coefficient is negative, so the printed choice suffices there.",
       ("checks.exponents.regularization_budget_slack",)),
    _c("appB1-order", "typo", "App. B.1's bookkeeping O(eps) x eps x O(1/eps) reads O(eps), the Taylor factor is O(eps^2)",
       "App. B.1 (quadratic remainder)",
       "The Taylor prefactor is (1/2)(eps t/K*)^2 rho'' = O(eps^2) (as SM3 writes it), so the remainder is O(eps^2) as concluded.",
       ("checks.exponents.appB1_quadratic_order",)),
    _c("sm2-preliminary", "proof", "SM2's preliminary-phase cost: its premises give d0^-8, and the premises are unproved for J_1",
       "prop:preliminary-phase-sample-cost-eta; SM2 'Boundary behavior'; par:prelim-phase-pointer",
       "From mu1 = Omega(d0^2) and L1 = O(d0^-2), T0 = O(d0^-4 log) and N0 = O(d0^-4), so T0 N0 = O(d0^-8 log(|K0|/delta)), "
       "not O(d0^-4 log). The premises do not follow from eq. (hess_Kstar), which concerns eps = 0 at K*: for J_1 "
       "(eps = 1) |d2J_1/dK2| <= b_max^2, so L_1 = O(1), and mu_1 > 0 is a hypothesis that needs stating, as does "
       "argmin J_1 in N_delta. The cost is eta-independent, so the headline rates are unaffected.",
       ("prop:preliminary-phase-sample-cost-eta.cost", "checks.exponents.sm2_preliminary_cost")),
    _c("pvar-domain", "proof", "In the proof of prop:uniform-variance-bound, |s| on A_K(R) is not bounded by delta_K",
       "prop:uniform-variance-bound (proof)",
       "A_K(R) reaches the far endpoint, so |s| runs up to max(b_s - b_min, b_max - b_s), not delta_K; bound I_A by "
       "2 b_max^2 ||rho||/(K_min^2 R) directly (drop the -1/delta_K term), which is the bound the statement uses.",
       ("checks.proof_steps.pvar_unpaired_domain", "checks.proof_steps.pvar_unpaired_bound", "prop:uniform-variance-bound.checks")),
    _c("d2-positivity", "statement", "D2 vanishes at its support ends, so it does not satisfy Assumption 2's positivity",
       "sec. 6 Setup ('D1-D3 satisfy Assumptions 1-3'); asm:regularity",
       "D2 (Beta-type on [0.5, 1.5]) has rho(b_min) = rho(b_max) = 0: it satisfies Assumption 1 and the C^2 part of "
       "Assumption 2 but not rho > 0 on the closed interval; say 'D1 and D3' or weaken the assumption.",
       ("sec6.setup.assumptions.D2.A2.positive", "checks.proof_steps.sigma_star_sup"),
       severity_of={"checks.proof_steps.sigma_star_sup": "proof"},
       correction_of={"checks.proof_steps.sigma_star_sup": "For D2 the bound sigma_star^2 of eq. (sigma2_bound) is "
                      "infinite (rho_min = 0 on N_delta), while sup over N_delta of Var[psi~] is finite: no conclusion for "
                      "D2 fails, but the proof's bound is vacuous there (D2 is outside asm:regularity)."}),
    _c("sm5-parity-precision", "typo", "The parity shell's printed sweep error is below half an ulp of the values it measures",
       "SM5 'Pole-sweep error' (fig:SM-quadrature(a))",
       "State the reference: a maximum absolute error of the printed size is below half an ulp of |dJ/dK| (a few "
       "units on this sweep), so it is either a comparison of the parity shell with itself or not a float64 error "
       "against an exact reference. This suite's parity shell against mpmath: {value} (its implementation, not the paper's).",
       ("sm5.sweep.parity_shell",)),
    _c("zeroth-order-rate", "interpretation", "The zeroth-order comparison: eta^-2 is the L-smooth analysis' bound; this cost's C^3 smoothness allows fewer samples",
       "sec. 5.1 'Comparison with zeroth-order methods'",
       "Optional wording: the eta^-2 quoted is the rate of the L-smooth analyses (function-value bias L delta^2 <= eta), an "
       "upper bound whose tightness the paper leaves open; with the central difference on this C^3 cost the gradient bias "
       "is ~ delta^2 and eta^(-3/2) samples suffice.",
       ("sec5.1.zeroth_order.bias_variance_exponent", "sec5.1.zeroth_order_c3.slope.*")),
    _c("d4-variance-slope", "value", "D4's naive variance slope differs from the exact integral",
       "sec. 6 'Variance reduction' (fig:variance(a)); SM6 'Necessity of Assumption 2'",
       "The slope of log Var[psi] against log eps for D4 on the figure's eps range is {value} (exact quadrature of "
       "Var[psi]; Monte Carlo {interval}).",
       ("fig:variance.naive_slope.D4", "sm6.d4.variance_slope")),
    _c("fig-variance-constants", "value", "A printed leading constant or slope of figure 1 differs from the exact integral",
       "fig:variance; sec. 6 'Variance reduction'",
       "The exact value is {value} (quadrature of Var[psi]; Monte-Carlo interval {interval}).",
       ("fig:variance.naive_slope.D[123]", "fig:variance.leading_constant.*", "fig:variance.paired_plateau.*",
        "fig:variance.reduction.*")),
    _c("sgd-rate-median", "value", "Figure 2's median slope of N(eta) is steeper than printed",
       "fig:sgd-rate(b); sec. 6 'SGD rate'",
       "A reproducibility request: this suite's reimplementation gives a median slope over D1-D4 of {value} (95 % interval "
       "{interval}) under every reading of N(eta) it evaluates; please define N(eta) and the eta grid so that the printed slope can be reproduced.",
       ("fig:sgd-rate.sample_complexity.*", "fig:sgd-rate.gap_slope.*", "fig:sgd-rate.regularization_bias")),
    _c("fig-plugin", "value", "Figure 3 (density-unknown): gap ratios and slopes differ from the printed ones at this implementation's constants",
       "fig:plugin caption; sec. 6 'Density-unknown rates'",
       "A reproducibility request: this suite's run with the constants section 6 states (c_R, c1, c_h, C_sigma and the D2 "
       "local constants) gives {value} (95 % interval {interval}); the paper leaves the kernel, the seeds, Delta_bar and the "
       "naive schedule open, so please state them so that the printed numbers can be reproduced.",
       ("fig:plugin.*",),
       severity_of={"fig:plugin.naive_no_improvement": "interpretation"},
       correction_of={"fig:plugin.naive_no_improvement": "The naive-psi trace does improve, slowly (gap slope {value} over the "
                      "budget range, 95 % interval {interval}), far less than the oracle's: 'improves far "
                      "less than the oracle' rather than 'does not improve'."}),
    _c("subgradient-near-kstar", "interpretation", "J's subgradient is bounded near K*: it is the channel-edge gains where J' and J'' blow up",
       "sec. 1.2 (J not weakly convex)",
       "J is C^1 with d2J/dK2 in [mu0, L0] on N_delta (lem:uniform-PL-constant at eps = 0), so its subgradient near K* is "
       "{{J'(K)}}, bounded. J is still not weakly convex on K_stab, because J' and J'' blow up at the channel-edge gains "
       "-1/b_min and -1/b_max: replace 'near K*' by 'near the channel-edge gains'.",
       ("sec1.2.subgradient_unbounded_near_kstar",)),
    _c("zero-extension", "proof", "The zero extension of rho is not C^1 (not even continuous) on the real line under Assumption 2",
       "prop:non-lebesgue-gradient (b), proof; Lemma SM1.1",
       "Assumption 2 gives rho(b_min) > 0, so extending rho by zero makes it jump at b_min and Lemma SM1.1's hypothesis "
       "rho in C^1(R) fails; restate the lemma for rho in L^1 with compact support and C^1 near b0 = -1/K, which is all "
       "its proof uses. The conclusion stands.",
       ("prop:non-lebesgue-gradient.b.zero_extension_C1",)),
    _c("eps-inverse-remark", "interpretation", "Without the odd cancellation the piece would grow like log(1/eps), not eps^-1",
       "sec. 3.3 (uniform-in-eps smoothness remark)",
       "Without the cancellation the one-sided piece is (2K)^-1 log(1 + K^2 R^2/eps^2) = Theta(log 1/eps); only a crude "
       "sup-norm bound gives R/eps. The conclusion (no eps-uniform L0 without it) stands.",
       ("sec3.3.without_vanishing_eps_inverse",)),
    _c("plug-and-solve-w", "proof", "w = b/(1 + bK*) has a pole inside I, so w is not in C^infinity(I)",
       "prop:plug-and-solve-rate (proof, Bias)",
       "b_sing(K*) lies inside I = [b_min + tau/2, b_max - tau/2], where w has a simple pole: the bias step needs another "
       "argument (e.g. bias = int kappa(t)[G(ht) - G(0)] dt with G(t) = PV int w(b) rho(b - t) db, giving O(h^s log(1/h)); "
       "a C^1(I) bound gives only O(h^(s-1))).",
       ("prop:plug-and-solve-rate.w_smooth",)),
    _c("prelim-j1", "statement", "The preliminary phase on J_1: J_1 is not convex on every compact set away from the channel-edge gains, and SGD on it need not enter N_delta",
       "prop:preliminary-phase-sample-cost-eta; SM2; par:prelim-phase-pointer; L3",
       "SGD on J_1 converges to argmin J_1, which is not K*: the phase enters N_delta only if delta > |argmin J_1 - K*| "
       "(state it, or add an eps-continuation). J_1's Hessian does not degenerate at the channel-edge gains (that is J's, "
       "at eps = 0) but it is negative on compact sets bounded away from them, so 'convex on any compact subset' must be "
       "replaced by a gradient-domination condition, and the 'any compact-subset initialization' claims restated.",
       ("sm2.prelim.enters_small_delta.*", "sm2.prelim.convex_away_from_edges.*", "sm2.prelim.hessian_degenerates_at_edges",
        "sec7.L3.mu1_scaling"),
       severity_of={"sm2.prelim.hessian_degenerates_at_edges": "proof", "sm2.prelim.convex_away_from_edges.*": "proof"},
       correction_of={"sm2.prelim.enters_small_delta.*": "For this density and delta, argmin J_1 lies outside N_delta, so SGD on "
                      "J_1 never enters it: the proposition needs delta > |argmin J_1 - K*|.",
                      "sm2.prelim.hessian_degenerates_at_edges": "J_1's Hessian at the channel-edge gains is positive (it "
                      "vanishes elsewhere: beyond -1/b_min and as K -> 0-): the degeneracy belongs to J (eps = 0), not to J_1.",
                      "sm2.prelim.convex_away_from_edges.*": "J_1's Hessian is negative (recomputed {value}) on a compact set "
                      "bounded away from the channel-edge gains: continuity and positivity at the minimizer do not give "
                      "convexity there; use gradient domination instead.",
                      "sec7.L3.mu1_scaling": "With L3's d0 (distance to the boundary of K_stab) the curvature mu_1 of J_1 is not "
                      "positive (recomputed {value}), so mu_1 = Omega(d0^2) fails; L3's d0 also disagrees with sec. 5.6 and SM2."}),
    _c("alg2-R-cap", "typo", "Theorem 5.2's R has no tau/2 cap, while Algorithm 2 and section 6 use min(c_R eta^(1/(2s)), tau/2)",
       "thm:total-sample-complexity-pl-basin vs alg:density-unknown-pg and sec. 6",
       "Put the cap R = min(c_R eta^(1/(2s)), tau/2) into the theorem (the variance bound needs R <= tau/2); with section 6's "
       "constants the two differ on part of the plotted eta range.",
       ("sec6.alg2_R_is_theorem_R",)),
    _c("bias-noise-floor", "interpretation", "C_b eps is not below the SGD noise floor at the plotted iterates; the figure is unaffected for another reason",
       "fig:sgd-rate; sec. 6",
       "C_b eps exceeds sigma^2/(2 mu0 n) over the plotted n (recomputed ratio {value}); the figure is unaffected because "
       "the gap only sees the shift of the minimizer K_eps* - K*, which is O(eps^2)-small in the gap.",
       ("fig:sgd-rate.bias_below_noise_floor",)),
    _c("alg2-measured", "interpretation", "Algorithms 1 and 2 at section 6's constants: a measured rate or guarantee off the printed one",
       "thm:total-sample-complexity-pl-basin; sec. 5.1",
       "A reproduction note, not an error of the theorem (whose constants come from its proof): with section 6's constants "
       "this suite measures {value} (95 % interval {interval}); the paper reports no run of this density.",
       ("sec5.1.algorithm2.*", "sec5.1.first_order.*"),
       correction_of={"sec5.1.first_order.*": "A reproduction note: the measured exponent of N~ (n* frozen) is {value} (95 % "
                      "interval {interval}), slightly steeper than -1 at this seed; O~(1/eta) allows the log factor of n*, and "
                      "the seed-to-seed spread (verify --full --seed 1, 2) decides whether this is noise: no evidence against the theorem."}),
)
