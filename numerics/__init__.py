"""Fast, vectorized float64 implementation of every object and algorithm of the paper.

Population level (sections 2-3): :func:`cost`, :func:`grad`, :func:`hessian`, :func:`hessian_parts`
(:mod:`numerics.objective`), :func:`k_star`, :func:`newton_pv` (:mod:`numerics.optimum`),
:func:`local_constants` (:mod:`numerics.basin`), over the channel densities of
:mod:`numerics.channel`, all through the parity-shell quadrature of :mod:`numerics.pole_quadrature`.
Stochastic side (sections 4-6): the closed loop (:mod:`numerics.closed_loop`), sample streams
(:mod:`numerics.streams`), the estimators (:mod:`numerics.estimators`), order-s KDE
(:mod:`numerics.kde`), the algorithms (:mod:`numerics.algorithms`), the zeroth-order baseline
(:mod:`numerics.baselines.zeroth_order`) and the alternative regularizations
(:mod:`numerics.baselines.regularizations`).

``numerics.guarantee_ratios`` (a seeded Monte Carlo experiment) now lives in
:mod:`verify.experiments.guarantee_ratios`; the name here still works, with a DeprecationWarning.
"""

from numerics.algorithms import (
    algorithm1,
    algorithm2,
    mle_plugin,
    naive_pg,
    plug_and_solve,
    preliminary_phase,
    projected_pg,
    robbins_monro,
)
from numerics.closed_loop import ClosedLoopResult, observe_gains
from numerics.basin import LocalConstants, bias_coefficient, local_constants, pole_margin, sigma_star_sq_bound
from numerics.channel import (
    PAPER_DENSITY_NAMES,
    AssumptionReport,
    Density,
    beta,
    KDEDensity,
    from_callable,
    from_samples,
    paper_density,
    triangular,
    truncated_normal,
    uniform,
)
from numerics.estimators import estimator_moments, naive_psi, paired_psi, plugin_paired_psi, weight_discrepancy
from numerics.kde import KDE, algorithm2_bandwidth, kde, lemma_bandwidth, order_s_kernel
from numerics.optimum import KStarResult, NewtonResult, k_star, newton_pv, stationary_interval
from numerics.objective import HessianParts, b_sing, cost, grad, hessian, hessian_parts, pole_position
from numerics.pole_quadrature import pole_integral
from numerics.streams import ClosedLoopStream, DirectStream, simulate_closed_loop

__all__ = [
    # densities
    "PAPER_DENSITY_NAMES",
    "AssumptionReport",
    "Density",
    "beta",
    "from_callable",
    "from_samples",
    "KDEDensity",
    "paper_density",
    "triangular",
    "truncated_normal",
    "uniform",
    # population level
    "HessianParts",
    "b_sing",
    "cost",
    "grad",
    "hessian",
    "hessian_parts",
    "pole_position",
    "pole_integral",
    "KStarResult",
    "NewtonResult",
    "k_star",
    "newton_pv",
    "stationary_interval",
    "LocalConstants",
    "bias_coefficient",
    "local_constants",
    "pole_margin",
    "sigma_star_sq_bound",
    # stochastic side
    "ClosedLoopResult",
    "observe_gains",
    "simulate_closed_loop",
    "ClosedLoopStream",
    "DirectStream",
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
    # algorithms
    "algorithm1",
    "naive_pg",
    "preliminary_phase",
    "projected_pg",
    "robbins_monro",
    "algorithm2",
    "mle_plugin",
    "plug_and_solve",
]


def __getattr__(name: str):
    """Lazy, deprecated access to names that moved out of numerics (numerics never imports verify itself)."""
    if name == "guarantee_ratios":
        import warnings

        warnings.warn(
            "numerics.guarantee_ratios is an experiment and has moved to verify.experiments.guarantee_ratios; "
            "import it from there",
            DeprecationWarning,
            stacklevel=2,
        )
        from verify.experiments.guarantee_ratios import guarantee_ratios

        return guarantee_ratios
    raise AttributeError(f"module 'numerics' has no attribute {name!r}")
