"""The audit's suites of checks and their runner.

:data:`SUITES` maps each suite name of the claim registry (``identities``, ``exponents``,
``asymptotics``, ``arb_enclosures``, ``proof_steps``) to its checks, in the order that fixes the claim
ids ``checks.<suite>.<check name without check_>``.  The suites are named after the method that
used to group them; the checks themselves live in one module per paper result.

:func:`run_suite` runs one suite: one entry per check, a CheckResult, a list of them (a check taking a
density runs on :data:`SUITE_DENSITIES` of the mode), or the string ``"EXCEPTION: ..."`` when the
check raised.

Example
-------
>>> len(SUITES["asymptotics"]), SUITES["exponents"][2].__name__
(18, 'check_step6_optimal_R')
>>> [all(r.passed for r in res) for res in run_suite("arb_enclosures")]   # one entry per check, each a list here
[True, True, True, True]
"""

from __future__ import annotations

import inspect
from typing import Any, Callable

from proofs_checks import certificates
from proofs_checks.budgets.exact import (
    check_sgd_cross_term_cancellation, check_density_known_budget, check_delta_init_bound, check_step5_budgets,
    check_regularization_budget_slack, check_step4_unroll,
)
from proofs_checks.budgets.rates import (
    check_step6_exponent_sum, check_step6_eta_exponent, check_step6_optimal_R, check_step6_phase_balance,
    check_alg2_n1_exponent, check_alg2_n1_log_factor, check_eps_over_R, check_naive_kde_compute,
    check_step3_complement_threshold, check_kde_rate_special_cases, check_figure_slope,
    check_parametric_n1_constant, check_table_rows, check_sm2_preliminary_cost,
)
from proofs_checks.budgets.steps import (
    check_budget_descent_lemma, check_budget_projection, check_budget_step3, check_budget_worst_case,
    check_budget_unroll, check_budget_delta_init, check_budget_floors, check_budget_regularization_bias,
)
from proofs_checks.hessian_decomposition import (
    check_parity_odd_integral, check_hess_raw_formula, check_hess_ibp_pointwise, check_hess_ibp_polynomial,
    check_hessian_identity, check_hessian_eps_rate, check_hessian_parts_numerics,
)
from proofs_checks.naive_variance.exact import (
    check_cauchy_square_integral, check_cauchy_square_tail, check_linear_term_antiderivative,
    check_linear_term_limit, check_variance_constant_term, check_variance_linear_term_sign,
    check_variance_quadratic_term_order, check_variance_remainder_endpoint_behaviour,
    check_variance_leading_algebra, check_naive_batch_size, check_sm4_quadratic_order,
)
from proofs_checks.naive_variance.limits import (
    check_variance_leading, check_variance_remainder, check_variance_named_term, check_variance_endpoint_growth,
)
from proofs_checks.pairing import (
    check_pole_factorization, check_tildepsi_closed_form, check_unbiasedness_symmetrization, check_unbiased_split,
    check_unbiased_involution, check_unbiased_half_sum, check_unbiased_reflection, check_closed_form_sum,
    check_closed_form_tildepsi, check_pointwise_mvt, check_pointwise_ms_bound, check_variance_paired_zone,
    check_variance_unpaired_zone, check_variance_sigma2_bound, check_sigma_star_sup,
)
from proofs_checks.persistence import (
    check_parity_linear_integral, check_persistence_far_region, check_persistence_C1,
    check_persistence_quadratic_integral, check_persistence_quadratic_bound, check_persistence_gradient,
    check_persistence_k_shift, check_persistence_ck_bound, check_persistence_gap, check_persistence_numerics,
    check_persistence_sign_change, check_persistence_far_identity, check_persistence_linear_term,
    check_persistence_quadratic_term, check_persistence_ck, check_persistence_gap_bound,
)
from proofs_checks.pl_constant import (
    check_pl_edge_distance, check_pl_boundary_bound, check_pl_far_bound, check_pl_constant_term,
    check_pl_linear_term, check_pl_quadratic_term, check_pl_near_decomposition, check_pl_L0_bound,
    check_pl_joint_continuity, check_pl_mu0_positive,
)
from proofs_checks.pl_inequality import (
    check_pl_proof_step, check_plineq_taylor, check_plineq_mvt, check_plineq_chain, check_plineq_conclusion,
)
from proofs_checks.plug_and_solve import (
    check_plug_and_solve_functional_variance, check_supnorm_remark, check_plug_and_solve_rates, check_pas_ift,
    check_pas_derivative_floor, check_pas_J_bound, check_pas_mse,
)
from proofs_checks.plugin_bias.exact import (
    check_parity_s2_integral, check_psi_odd_even_split, check_bias_parity_products, check_bias_representation as
    check_bias_representation_exact,
)
from proofs_checks.plugin_bias.steps import (
    check_bias_representation as check_bias_representation_steps, check_bias_parity, check_bias_delta_bound,
    check_bias_arctan_integral, check_bias_conclusion,
)
from proofs_checks.plugin_variance import (
    check_unpaired_variance_integral, check_pvar_second_moment_split, check_pvar_ms_hat, check_pvar_paired_zone,
    check_pvar_unpaired_domain, check_pvar_unpaired_bound, check_pvar_conclusion,
)
from proofs_checks.pointwise_delta import (
    check_delta_oddness, check_delta_numerator_derivative, check_kde_event, check_delta_numerator,
    check_delta_rho_hat_min, check_delta_rho_hat_min_literal, check_delta_nprime_bound, check_delta_nprime_merged,
    check_delta_denominator, check_delta_conclusion,
)
from proofs_checks.pv_gradient import (
    check_sm1_I0_closed_form, check_sm1_I0_derivative, check_sm1_I1_closed_form, check_sm1_I1_derivative,
    check_sm1_pole_shift, check_sm1_constant_term_limit, check_sm1_linear_term_limit, check_nonlebesgue_log_slope,
    check_pv_directional_derivative, check_pv_numerics,
)
from proofs_checks.regularized_objective import (
    check_frullani_integral, check_frullani_tail, check_t2_log_integral, check_grad_eps_formula,
    check_pointwise_bounds, check_bias_uniform_exact, check_appB1_quadratic_order, check_sm3_quadratic_order,
    check_bias_at_kstar, check_bias_at_optimum, check_bias_numerics,
)

__all__ = ["SUITES", "SUITE_DENSITIES", "run_suite"]

SUITES: dict[str, tuple[Callable[..., Any], ...]] = {
    "identities": (
        check_frullani_integral, check_frullani_tail, check_cauchy_square_integral, check_cauchy_square_tail,
        check_t2_log_integral, check_linear_term_antiderivative, check_linear_term_limit,
        check_variance_constant_term, check_variance_linear_term_sign, check_variance_quadratic_term_order,
        check_variance_remainder_endpoint_behaviour, check_variance_leading_algebra, check_parity_odd_integral,
        check_parity_linear_integral, check_parity_s2_integral, check_grad_eps_formula, check_hess_raw_formula,
        check_hess_ibp_pointwise, check_hess_ibp_polynomial, check_pole_factorization,
        check_tildepsi_closed_form, check_unbiasedness_symmetrization, check_delta_oddness,
        check_delta_numerator_derivative, check_psi_odd_even_split, check_bias_parity_products,
        check_bias_representation_exact, check_sm1_I0_closed_form, check_sm1_I0_derivative,
        check_sm1_I1_closed_form, check_sm1_I1_derivative, check_sm1_pole_shift, check_sm1_constant_term_limit,
        check_sm1_linear_term_limit, check_persistence_far_region, check_persistence_C1,
        check_persistence_quadratic_integral, check_persistence_quadratic_bound, check_pointwise_bounds,
        check_unpaired_variance_integral, check_bias_uniform_exact, check_pl_proof_step,
        check_sgd_cross_term_cancellation, check_plug_and_solve_functional_variance,
    ),
    "exponents": (
        check_step6_exponent_sum, check_step6_eta_exponent, check_step6_optimal_R, check_step6_phase_balance,
        check_alg2_n1_exponent, check_alg2_n1_log_factor, check_eps_over_R, check_supnorm_remark,
        check_naive_kde_compute, check_step3_complement_threshold, check_kde_rate_special_cases,
        check_figure_slope, check_plug_and_solve_rates, check_parametric_n1_constant,
        check_density_known_budget, check_delta_init_bound, check_step5_budgets,
        check_regularization_budget_slack, check_step4_unroll, check_table_rows, check_sm2_preliminary_cost,
        check_naive_batch_size, check_appB1_quadratic_order, check_sm3_quadratic_order,
        check_sm4_quadratic_order,
    ),
    "asymptotics": (
        check_bias_at_kstar, check_bias_at_optimum, check_bias_numerics, check_variance_leading,
        check_variance_remainder, check_variance_named_term, check_variance_endpoint_growth,
        check_persistence_gradient, check_persistence_k_shift, check_persistence_ck_bound,
        check_persistence_gap, check_persistence_numerics, check_hessian_identity, check_hessian_eps_rate,
        check_hessian_parts_numerics, check_nonlebesgue_log_slope, check_pv_directional_derivative,
        check_pv_numerics,
    ),
    "arb_enclosures": certificates.ALL_CHECKS,
    "proof_steps": (
        check_unbiased_split, check_unbiased_involution, check_unbiased_half_sum, check_unbiased_reflection,
        check_closed_form_sum, check_closed_form_tildepsi, check_pointwise_mvt, check_pointwise_ms_bound,
        check_variance_paired_zone, check_variance_unpaired_zone, check_variance_sigma2_bound,
        check_sigma_star_sup, check_pl_edge_distance, check_pl_boundary_bound, check_pl_far_bound,
        check_pl_constant_term, check_pl_linear_term, check_pl_quadratic_term, check_pl_near_decomposition,
        check_pl_L0_bound, check_pl_joint_continuity, check_pl_mu0_positive, check_plineq_taylor,
        check_plineq_mvt, check_plineq_chain, check_plineq_conclusion, check_persistence_sign_change,
        check_persistence_far_identity, check_persistence_linear_term, check_persistence_quadratic_term,
        check_persistence_ck, check_persistence_gap_bound, check_kde_event, check_delta_numerator,
        check_delta_rho_hat_min, check_delta_rho_hat_min_literal, check_delta_nprime_bound,
        check_delta_nprime_merged, check_delta_denominator, check_delta_conclusion,
        check_bias_representation_steps, check_bias_parity, check_bias_delta_bound, check_bias_arctan_integral,
        check_bias_conclusion, check_pvar_second_moment_split, check_pvar_ms_hat, check_pvar_paired_zone,
        check_pvar_unpaired_domain, check_pvar_unpaired_bound, check_pvar_conclusion, check_pas_ift,
        check_pas_derivative_floor, check_pas_J_bound, check_pas_mse, check_budget_descent_lemma,
        check_budget_projection, check_budget_step3, check_budget_worst_case, check_budget_unroll,
        check_budget_delta_init, check_budget_floors, check_budget_regularization_bias,
    ),
}

#: densities on which per-density checks run in full mode, and in quick mode for every check not in
#: :data:`QUICK_D2_ONLY`
SUITE_DENSITIES = {"quick": ("D1", "D2", "D3"), "full": ("D1", "D2", "D3")}
#: per-density checks too slow for the quick audit's budget on D1-D3 (measured: >= 0.5 s on D2 alone,
#: 60 s together on D1 + D3): quick mode runs them on D2 only, and a pass there is *undecided*
#: (:func:`quick_undecided`): a check that passes on D2 may fail on D1 or D3 (measured:
#: asymptotics.variance_endpoint_growth and proof_steps.pvar_unpaired_bound did), so a D2-only pass
#: must not be reported as confirmed when the full run covers D1-D3.
QUICK_D2_ONLY = frozenset({
    "check_pas_mse", "check_unbiased_split", "check_nonlebesgue_log_slope", "check_hessian_parts_numerics",
    "check_hessian_identity", "check_persistence_gap", "check_persistence_ck_bound", "check_persistence_gradient",
    "check_bias_at_kstar", "check_hessian_eps_rate", "check_variance_leading", "check_bias_at_optimum",
    # measured on D1 + D3 after the merge with main: 20 s, 9 s, 1 s, 1 s
    "check_persistence_k_shift", "check_variance_remainder", "check_bias_numerics", "check_unbiased_involution",
})


def densities_for(fn: Callable[..., Any], mode: str) -> tuple[str, ...]:
    """The densities a per-density check runs on in ``mode``."""
    if mode == "quick" and getattr(fn, "__name__", "") in QUICK_D2_ONLY:
        return ("D2",)
    return SUITE_DENSITIES[mode]


def quick_undecided(suite: str, index: int, mode: str) -> bool:
    """Whether check ``index`` of ``suite`` covers fewer densities in ``mode`` than in full mode (a pass
    there does not decide the check).

    >>> quick_undecided("asymptotics", 0, "full")
    False
    """
    fn = SUITES[suite][index]
    return _takes_density(fn) and len(densities_for(fn, mode)) < len(SUITE_DENSITIES["full"])


def _takes_density(fn: Callable[..., Any]) -> bool:
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.default is inspect.Parameter.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params)


def run_suite(suite: str, mode: str = "quick") -> list[Any]:
    """Run every check of ``SUITES[suite]`` in order: one entry per check (a CheckResult, a list of
    them, or the string "EXCEPTION: ..." when the check itself raised)."""
    out: list[Any] = []
    for fn in SUITES[suite]:
        try:
            if _takes_density(fn):
                # per-density checks: D1-D3 (the slow ones: D2 only in the quick audit)
                out.append([fn(name) for name in densities_for(fn, mode)])
            else:
                out.append(fn())
        except Exception as exc:  # the check could not run
            out.append(f"EXCEPTION: {type(exc).__name__}: {exc}")
    return out
