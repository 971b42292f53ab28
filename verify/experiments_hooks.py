"""Hooks the experiment modules must provide (section 6 figures, SM5, SM6 experiments).

Each hook takes the :class:`~verify.registry.AuditContext` (mode quick|full, seed, cache) and
returns a :class:`~verify.registry.Recomputed` with

* ``value``: the point estimate (median over seeds, fitted slope, ...),
* ``interval``: the 95% interval over seeds / of the fitted slope (Monte-Carlo figures),
* ``methods``: at least two independent methods where a deterministic second method exists
  (e.g. Monte-Carlo and quadrature of the exact variance),
* ``settings``: every choice the paper leaves open (fit range, seeds, M, eps grid),
* ``inconclusive_reason`` when such a choice changes the result.

Each hook delegates to the experiment module of :mod:`verify.experiments` that computes it.
"""

from __future__ import annotations

from verify.registry import AuditContext, Recomputed

__all__ = [
    "HOOKS",
    "naive_variance_slope",
    "naive_variance_leading_constant",
    "paired_variance_plateau",
    "variance_reduction",
    "sgd_gap_slope",
    "sgd_gap_slope_median",
    "sample_complexity_slope",
    "sample_complexity_slope_median",
    "tail_vs_raw_gap_factor",
    "plugin_slope",
    "plugin_gap_ratio",
    "plugin_budget_offset_decades",
    "sm5_pole_sweep_max_error",
    "sm5_newton_residual",
    "sm6_kink_unaware_hessian",
]


# ---------------------------------------------------------------- fig:variance
def naive_variance_slope(ctx: AuditContext, density: str) -> Recomputed:
    """Fitted slope of log Var[psi(B; K*, eps)] vs log eps (fig:variance(a)); interval = 95% CI."""
    from verify.experiments.variance import hook_naive_slope

    return hook_naive_slope(ctx, density)


def naive_variance_leading_constant(ctx: AuditContext, density: str) -> Recomputed:
    """|eps*Var[psi] - pi rho(b*)/(2|K*|^3)| / (pi rho(b*)/(2|K*|^3)) at eps = 1e-5 (relative deviation); interval."""
    from verify.experiments.variance import hook_leading_constant

    return hook_leading_constant(ctx, density)


def paired_variance_plateau(ctx: AuditContext, density: str) -> Recomputed:
    """Var[paired psi~(B; K*, eps)] at eps = 1e-5 (fig:variance(b)); interval over seeds."""
    from verify.experiments.variance import hook_plateau

    return hook_plateau(ctx, density)


def variance_reduction(ctx: AuditContext, density: str) -> Recomputed:
    """Var[psi] / Var[psi~] at eps = 1e-5 (fig:variance caption); interval over seeds."""
    from verify.experiments.variance import hook_reduction

    return hook_reduction(ctx, density)


# ---------------------------------------------------------------- fig:sgd-rate
def sgd_gap_slope(ctx: AuditContext, density: str, averaging: str) -> Recomputed:
    """Last-decade slope (n in [1.2e4, 1.2e5]) of the median gap of density-known projected SGD
    (alpha_n = 2/(mu0 (n+50)), eps = 1e-5, K0 = K*+0.05); averaging = "tail" (Polyak-Ruppert) or "raw"."""
    from verify.experiments.sgd_rate import hook_gap_slope

    return hook_gap_slope(ctx, density, averaging)


def sgd_gap_slope_median(ctx: AuditContext) -> Recomputed:
    """Median over D1-D4 of the tail-averaged last-decade gap slopes (fig:sgd-rate(a))."""
    from verify.experiments.sgd_rate import hook_gap_slope_median

    return hook_gap_slope_median(ctx)


def sample_complexity_slope(ctx: AuditContext, density: str) -> Recomputed:
    """Slope of log N(eta) vs log eta (fig:sgd-rate(b))."""
    from verify.experiments.sgd_rate import hook_sample_complexity_slope

    return hook_sample_complexity_slope(ctx, density)


def sample_complexity_slope_median(ctx: AuditContext) -> Recomputed:
    """Median over D1-D4 of the N(eta) slopes (fig:sgd-rate(b))."""
    from verify.experiments.sgd_rate import hook_sample_complexity_slope_median

    return hook_sample_complexity_slope_median(ctx)


def tail_vs_raw_gap_factor(ctx: AuditContext, density: str) -> Recomputed:
    """Average ratio (raw-iterate gap) / (tail-averaged gap) at fixed n (SM6, 'factor of 1.5')."""
    from verify.experiments.sgd_rate import hook_tail_vs_raw

    return hook_tail_vs_raw(ctx, density)


# ---------------------------------------------------------------- fig:plugin
def plugin_slope(ctx: AuditContext, scheme: str) -> Recomputed:
    """Slope of log E[J - J*] vs log(sample budget) on D2; scheme in
    {"naive", "oracle", "alg2" (last decade), "plug_and_solve"} (fig:plugin)."""
    from verify.experiments.plugin_rates import hook_plugin_slope

    return hook_plugin_slope(ctx, scheme)


def plugin_gap_ratio(ctx: AuditContext, which: str) -> Recomputed:
    """min ("min") or max ("max") over the plotted eta range [9e-5, 5e-2] of E[J(K^)-J*]/eta for Alg 2."""
    from verify.experiments.plugin_rates import hook_gap_ratio

    return hook_gap_ratio(ctx, which)


def plugin_budget_offset_decades(ctx: AuditContext) -> Recomputed:
    """Budget ratio Alg-2 / plug-and-solve at equal accuracy (fig:plugin: 'one decade below')."""
    from verify.experiments.plugin_rates import hook_budget_offset

    return hook_budget_offset(ctx)


# ---------------------------------------------------------------- SM5
def sm5_pole_sweep_max_error(ctx: AuditContext, scheme: str) -> Recomputed:
    """Max over the D2 pole sweep of |dJ/dK error| vs the parity-shell reference; scheme in
    {"quadpack", "cutoff" (h = 1e-3), "parity_shell"} (fig:SM-quadrature(a))."""
    from verify.experiments.sm5_quadrature import hook_sweep_max_error

    return hook_sweep_max_error(ctx, scheme)


def sm5_newton_residual(ctx: AuditContext, scheme: str) -> Recomputed:
    """Newton on the PV condition for uniform[0.92, 1.08] (fig:SM-quadrature(b)): scheme "parity_shell"
    -> |residual| at iteration 6; scheme "naive" -> median |residual| over 12 iterations."""
    from verify.experiments.sm5_quadrature import hook_newton_residual

    return hook_newton_residual(ctx, scheme)


# ---------------------------------------------------------------- SM6
def sm6_kink_unaware_hessian(ctx: AuditContext) -> Recomputed:
    """H_4 from eq. hess_Kstar with a kink-unaware integrator (no break-point at b = 1) (SM6)."""
    from verify.experiments.sm6_auxiliary import hook_kink_unaware_hessian

    return hook_kink_unaware_hessian(ctx)


HOOKS: tuple[str, ...] = tuple(n for n in __all__ if n != "HOOKS")

# Importing the figure module registers the experiments' figure hook (verify --figures DIR).
import verify.experiments.figures  # noqa: E402,F401
