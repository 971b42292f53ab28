r"""The learning algorithms of the paper, all run by one projected-SGD driver.

* :mod:`numerics.algorithms.driver` -- the loop K_{n+1} = Pi_{N_delta}[K_n - alpha_n g_n] with
  its projection, recorded iterates and tail average; gradient oracles only say how g_n is made;
* :mod:`numerics.algorithms.step_rules` -- Robbins--Monro (section 6) and the constant-step
  mini-batch projected PG of Algorithms 1/2;
* :mod:`numerics.algorithms.density_known` -- Algorithm 1 (alg:density-known-pg), the naive-psi
  PG, Newton on the PV equation (section 5.6);
* :mod:`numerics.algorithms.density_unknown` -- Algorithm 2 (alg:density-unknown-pg) and its
  constants (section 6's: :data:`SECTION6_ALGORITHM2`);
* :mod:`numerics.algorithms.plugin` -- the parametric MLE plug-in (cor:parametric-special-case)
  and plug-and-solve (prop:plug-and-solve-rate);
* :mod:`numerics.algorithms.preliminary` -- the preliminary phase of SM2;
* :mod:`numerics.algorithms.checks` -- the input checks they share.

The in-loop estimators (:func:`paired_estimator`, :func:`naive_estimator`, :func:`plugin_estimator`)
live in :mod:`numerics.estimators` and are re-exported here.

>>> import numerics.algorithms as A
>>> A.SECTION6_ALGORITHM2
Algorithm2Tuning(c_R=0.6, c_1=0.5, c_h=1.0, C_sigma=1.0)
"""

from numerics.algorithms import density_known, density_unknown, driver, plugin, preliminary, step_rules
from numerics.algorithms.checks import DEFAULT_BLOCK_SAMPLES, DEFAULT_MAX_SAMPLES, nbhd
from numerics.algorithms.density_known import (
    Algorithm1Parameters,
    Algorithm1Result,
    algorithm1,
    algorithm1_parameters,
    naive_pg,
    newton_density_known,
)
from numerics.algorithms.density_unknown import (
    SECTION6_ALG2_CONSTANTS,
    SECTION6_ALGORITHM2,
    Algorithm2Constants,
    Algorithm2Parameters,
    Algorithm2Result,
    Algorithm2Tuning,
    algorithm2,
    algorithm2_parameters,
    nonnegative,
)
from numerics.algorithms.driver import GradientOracle, Projected, SampleGradient, SGDRun, run_sgd
from numerics.algorithms.driver import check_tail, tail_average_path, tail_start
from numerics.algorithms.plugin import (
    MLEPluginResult,
    PlugAndSolveResult,
    mle_plugin,
    mle_plugin_schedule,
    plug_and_solve,
    plugin_pv_gradient,
    plugin_pv_hessian,
)
from numerics.algorithms.preliminary import PrelimConstants, PreliminaryResult, prelim_constants, preliminary_phase
from numerics.algorithms.step_rules import ProjectedPGResult, RobbinsMonroResult, projected_pg, robbins_monro
from numerics.estimators.naive import Estimator, naive_estimator
from numerics.estimators.pairing import paired_estimator, plugin_estimator

# each submodule's public names, as it lists them; only the three shared checks and the in-loop
# estimators are picked one by one
__all__ = [
    *driver.__all__,
    "nbhd",
    "DEFAULT_MAX_SAMPLES",
    "DEFAULT_BLOCK_SAMPLES",
    "Estimator",
    "paired_estimator",
    "naive_estimator",
    "plugin_estimator",
    *step_rules.__all__,
    *density_known.__all__,
    *density_unknown.__all__,
    *plugin.__all__,
    *preliminary.__all__,
]
