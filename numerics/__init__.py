"""Fast, vectorized float64 implementation of every object and algorithm of the paper."""

from numerics.density import (
    PAPER_DENSITY_NAMES,
    AssumptionReport,
    Density,
    beta,
    from_callable,
    paper_density,
    triangular,
    truncated_normal,
    uniform,
)

__all__ = [
    "PAPER_DENSITY_NAMES",
    "AssumptionReport",
    "Density",
    "beta",
    "from_callable",
    "paper_density",
    "triangular",
    "truncated_normal",
    "uniform",
]

from numerics.population import HessianParts, b_sing, cost, grad, hessian, hessian_parts, pole_position
from numerics.quadrature import pole_integral

__all__ += ["HessianParts", "b_sing", "cost", "grad", "hessian", "hessian_parts", "pole_position", "pole_integral"]

from numerics.optimum import KStarResult, NewtonResult, k_star, newton_pv, stationary_interval

__all__ += ["KStarResult", "NewtonResult", "k_star", "newton_pv", "stationary_interval"]

from numerics.constants import LocalConstants, bias_coefficient, local_constants, pole_margin, sigma_star_sq_bound

__all__ += ["LocalConstants", "bias_coefficient", "local_constants", "pole_margin", "sigma_star_sq_bound"]

from numerics.closed_loop import ClosedLoopResult, observe_gains, simulate_closed_loop
from numerics.estimators import estimator_moments, naive_psi, paired_psi, plugin_paired_psi, weight_discrepancy
from numerics.kde import KDE, algorithm2_bandwidth, kde, lemma_bandwidth, order_s_kernel
from numerics.streams import ClosedLoopStream, DirectStream

__all__ += [
    "ClosedLoopResult",
    "observe_gains",
    "simulate_closed_loop",
    "estimator_moments",
    "naive_psi",
    "paired_psi",
    "plugin_paired_psi",
    "weight_discrepancy",
    "KDE",
    "algorithm2_bandwidth",
    "kde",
    "lemma_bandwidth",
    "order_s_kernel",
    "ClosedLoopStream",
    "DirectStream",
]

from numerics.algorithms import algorithm1, naive_pg, preliminary_phase, projected_pg, robbins_monro
from numerics.plugin import algorithm2, guarantee_ratios, mle_plugin, plug_and_solve

__all__ += [
    "algorithm1",
    "naive_pg",
    "preliminary_phase",
    "projected_pg",
    "robbins_monro",
    "algorithm2",
    "guarantee_ratios",
    "mle_plugin",
    "plug_and_solve",
]
