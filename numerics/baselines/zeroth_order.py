r"""Zeroth-order (two-point finite-difference) projected policy gradient from observed costs (section 5.1).

Section 5.1 contrasts the paper's single-transition *first-order* oracle psi with the zeroth-order
gradient estimation of the multiplicative-noise LQR literature (Fazel et al. 2018; Malik et al. 2019;
Gravell et al. 2020): perturb the gain by +-r, estimate the two costs by Monte Carlo and difference
them.  This module implements that learner for the log-growth cost, so the rates can be measured
side by side (``verify/beyond/zeroth_order.py``).

What the learner sees: only per-step costs c_t = log|1 + B_t K| at a gain K it chooses, from a
:class:`~numerics.baselines.cost_oracles.CostOracle` (:mod:`numerics.baselines.cost_oracles`); it
never forms B_t, psi or psi~, and never evaluates rho.  The density enters only through the
*constants* (mu0, L0, L3, sigma_c^2) that set the parameters -- as Algorithm 1 takes mu0, L0, C_b,
sigma_star^2 as inputs.  The loop is :func:`numerics.algorithms.driver.run_sgd` with the oracle
:class:`~numerics.baselines.cost_oracles.TwoPointGradient`.

Which objective.  The learner optimizes J itself (it sees unregularized costs; no eps appears).
The two-point estimator

    g_hat(K) = ( mean_{i<=m} c_i(K + r) - mean_{i<=m} c'_i(K - r) ) / (2 r)

uses 2m *independent* transitions (the closed loop runs one gain at a time: there are no common
random numbers, whereas the two evaluations of the two-point setting of Malik et al. share their
randomness).  It is unbiased for the derivative
of the r-smoothed cost

    J_r(K) = (1/(2r)) int_{-r}^{r} J(K + v) dv,     J_r'(K) = (J(K + r) - J(K - r)) / (2r),

(uniform smoothing on the 1-ball, Nesterov--Spokoiny / Flaxman et al.), with variance
(Var c(K+r) + Var c(K-r)) / (4 m r^2) <= sigma_c^2/(2 m r^2), sigma_c^2 := sup Var[log|1 + BK|].

Iteration (projected, constant step, as Algorithms 1-2):
K_{n+1} = Pi_{N_delta}[K_n - (1/L0) g_hat(K_n)], n = 0..n*-1, K_hat = K_{n*}.  Note that the
smoothing radius r is not the basin radius delta of N_delta = [K* - delta, K* + delta].

Parameter prescriptions (PL-SGD on J_r with the local constants mu0, L0 of N_delta;
a_n := E[J_r(K_n) - min J_r] <= gamma^n Delta_bar + Var/(2 mu0), gamma = 1 - mu0/L0,
Delta_bar = L0 delta^2/2 as in Algorithm 1):

* ``"literature"`` (r ~ eta^{1/2}): only L0-smoothness is used, as in the smoothing analyses of
  Fazel et al. (2018) and Malik et al. (2019), where an L-smooth cost has function-value smoothing
  bias O(L r^2), so the radius must shrink like sqrt(eta/L).  J is convex on N_delta (mu0 > 0), so
  0 <= J_r - J <= L0 r^2/6 (E[u^2] = 1/3 for u ~ U[-1, 1]), and
  J(K_hat) - J* <= (J_r(K_hat) - min J_r) + L0 r^2/6.  Each of the three terms gets eta/3:

      r = sqrt(2 eta / L0),   m = ceil(3 sigma_c^2 / (4 mu0 r^2 eta))   [Var/(2 mu0) = sigma_c^2/(4 mu0 m r^2)],
      n* = ceil((L0/mu0) log(3 Delta_bar / eta)),          total 2 m n* = O(eta^-2 log(1/eta)).

* ``"c3"`` (r ~ eta^{1/4}): uses the local C^3 smoothness of J, L3 := sup_{N_delta} |J'''|.  The
  central difference has gradient bias |J_r' - J'| <= L3 r^2/6, so with D := J - J_r and
  g := J(K_hat) - J*:  g <= (J_r(K_hat) - min J_r) + |D'| |K_hat - K*| <= a + c sqrt(g),
  c = (L3 r^2/6) sqrt(2/mu0) (strong convexity: |K_hat - K*| <= sqrt(2 g/mu0)), hence
  g <= 2a + c^2.  Budget: a <= eta/4 (contraction eta/8, variance eta/8), c^2 <= eta/2:

      r = (9 mu0 eta)^{1/4} / sqrt(L3),   m = ceil(2 sigma_c^2 / (mu0 r^2 eta)),
      n* = ceil((L0/mu0) log(8 Delta_bar / eta)),          total = O(eta^-3/2 log(1/eta)).

Both radii are capped at r <= delta/2 (:data:`RADIUS_CAP_FRACTION`; the perturbed gains stay in
N_{3 delta/2}); under the cap m still follows its rule with the capped r (the bias term is then
below its budget).  Caveat, stated once: the recursion uses mu0, L0 of N_delta for J_r, whose
curvature is an average of J'' over [K - r, K + r] -- the same local-constant idealization as the
paper's; the verify measurement checks E[J(K_hat) - J*] <= eta empirically.

Example
-------
>>> import numerics
>>> from numerics.baselines.zeroth_order import DirectCostOracle, zeroth_order_constants, zeroth_order_pg
>>> d3 = numerics.paper_density("D3")
>>> zc = zeroth_order_constants(d3, 0.14)
>>> res = zeroth_order_pg(0.05, DirectCostOracle(d3, seed=1, n_seeds=3), zc, k0=zc.k_star + 0.05)
>>> res.k_hat.shape, res.samples_used == 2 * res.params.m * res.params.n_star
((3,), True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np

from numerics.algorithms.checks import check_L0, nbhd
from numerics.algorithms.driver import Projected, run_sgd
from numerics.baselines.cost_oracles import (
    COST_CHUNK,
    ClosedLoopCostOracle,
    CostOracle,
    DirectCostOracle,
    TwoPointGradient,
    gain_per_run,
    mean_costs,
    smoothed_gradient,
    two_point_gradient,
)
from numerics.validation import check_eta, check_finite_array, check_gain, check_int_at_least, check_positive

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = [
    # this module: the learner
    "PRESCRIPTIONS", "RADIUS_CAP_FRACTION", "cost_variance", "third_derivative", "ZerothOrderConstants",
    "zeroth_order_constants", "ZerothOrderParameters", "zeroth_order_parameters", "ZerothOrderResult", "RawSettings",
    "projected_zeroth_order", "zeroth_order_pg",
    # what it observes (numerics.baselines.cost_oracles, re-exported)
    "COST_CHUNK", "CostOracle", "DirectCostOracle", "ClosedLoopCostOracle", "mean_costs", "two_point_gradient",
    "smoothed_gradient", "TwoPointGradient",
]

#: the two radius rules (see the module docstring)
PRESCRIPTIONS = ("literature", "c3")
#: r <= RADIUS_CAP_FRACTION * delta: perturbed gains stay within N_{3 delta/2} of the basin's K*
RADIUS_CAP_FRACTION = 0.5
#: central-difference step for J''' = d/dK of numerics.hessian: the Hessian is accurate to ~1e-12,
#: so the rounding error is ~1e-8 and the truncation error h^2 J^(5)/6 ~ 1e-8 J^(5): both << L3 ~ 1e2
THIRD_DERIVATIVE_STEP = 1e-4
#: grid over N_delta for the sups L3 and sigma_c^2 (plus the argmax refined on a finer local grid)
CONSTANT_GRID = 161
#: default guard on 2 m n* (samples per run): beyond it the run is refused with the numbers
DEFAULT_MAX_SAMPLES = 2 * 10**8


# =============================================================================
# constants
# =============================================================================
def cost_variance(rho: "Density", K: Any) -> Union[float, np.ndarray]:
    """sigma_c^2(K) = Var[log|1 + BK|] = int rho log^2|1 + bK| db - J(K)^2, by the parity-shell quadrature.

    The second moment is ``numerics.pole_integral`` with the ``"log"`` kernel applied to
    f(b) = rho(b) log|1 + bK| (1 + bK by the error-free product): the log^2 singularity at the pole
    is integrated in u = log|b - b_sing| where it is smooth.

    >>> import numerics
    >>> round(cost_variance(numerics.paper_density("D1"), -1.0), 10)   # 2 int_0^{1/2} log^2 s ds - (log 2 + 1)^2
    1.0
    """
    from numerics.channel.density import check_density
    from numerics.objective import cost
    from numerics.pole_quadrature import one_plus_cK, pole_integral

    rho = check_density(rho)
    k = check_gain(K)
    ks = np.atleast_1d(k).ravel()
    second = np.empty(ks.size)
    for i, kk in enumerate(ks):
        kf = float(kk)

        def f(b: np.ndarray, kf: float = kf) -> np.ndarray:
            # a node b_sing + t with t below ulp(b_sing) rounds onto the pole: floor |1 + bK| at |K| ulp(b)
            # (those nodes carry weight ~ t, so the floor changes the integral by < 1e-15)
            v = np.maximum(np.abs(one_plus_cK(kf, b)), abs(kf) * np.spacing(b))
            return rho.pdf_inside(b) * np.log(v)

        second[i] = pole_integral(f, np.array([kf]), rho.lo, rho.hi, rho.kinks, "log", 0.0, rho.endpoint_singular,
                                  rho.scale, None)[0]
    var = second - np.asarray(cost(rho, ks)) ** 2
    return float(var[0]) if k.ndim == 0 else var.reshape(k.shape)


def third_derivative(rho: "Density", K: Any, step: float = THIRD_DERIVATIVE_STEP) -> Union[float, np.ndarray]:
    """J'''(K) as the central difference (H(K + h) - H(K - h))/(2h) of ``numerics.hessian`` (eps = 0)."""
    from numerics.objective import hessian

    h = check_positive("step", step)
    k = check_gain(K)
    out = (np.asarray(hessian(rho, k + h)) - np.asarray(hessian(rho, k - h))) / (2.0 * h)
    return float(out) if k.ndim == 0 else out


@dataclass(frozen=True)
class ZerothOrderConstants:
    """Constants of the zeroth-order learner on N_delta = [K* - delta, K* + delta].

    mu0, L0: from ``numerics.local_constants(rho, delta)`` (the same as Algorithms 1-2);
    L3 = sup_{N_delta} |J'''| (at ``L3_at``); sigma_c_sq = sup_{N_delta} Var[log|1 + BK|] (at
    ``sigma_c_sq_at``), sigma_c_sq_kstar = its value at K*; delta_bar = L0 delta^2/2 (the computable
    bound on Delta_init of Algorithm 1); radius_cap = RADIUS_CAP_FRACTION * delta.
    """

    rho_name: str
    k_star: float
    j_star: float
    hessian_kstar: float
    delta: float
    mu0: float
    L0: float
    L3: float
    L3_at: float
    sigma_c_sq: float
    sigma_c_sq_at: float
    sigma_c_sq_kstar: float
    delta_bar: float
    radius_cap: float


def _sup_on(f, lo: float, hi: float, n: int) -> tuple[float, float]:
    """max of f on a grid of [lo, hi], refined on a 41-point grid around the grid argmax."""
    x = np.linspace(lo, hi, n)
    v = np.asarray(f(x), dtype=float)
    i = int(np.argmax(v))
    dx = (hi - lo) / (n - 1)
    xf = np.linspace(max(lo, x[i] - dx), min(hi, x[i] + dx), 41)
    vf = np.asarray(f(xf), dtype=float)
    j = int(np.argmax(vf))
    return (float(vf[j]), float(xf[j])) if vf[j] >= v[i] else (float(v[i]), float(x[i]))


def zeroth_order_constants(rho: "Density", delta: float, constants: Any = None) -> ZerothOrderConstants:
    """mu0, L0 (numerics.local_constants), L3, sigma_c^2 on N_delta; see :class:`ZerothOrderConstants`."""
    from numerics.basin import local_constants
    from numerics.optimum import k_star
    from numerics.channel.density import check_density

    rho = check_density(rho)
    delta = check_positive("delta", delta)
    c = local_constants(rho, delta) if constants is None else constants
    if abs(float(c.delta) - delta) > 1e-12 * delta:
        raise ValueError(f"constants were computed for delta = {c.delta!r}, but delta = {delta!r}")
    L0 = check_L0(c.L0)
    ks = k_star(rho)
    lo, hi = nbhd(c.k_star, delta)
    L3, L3_at = _sup_on(lambda x: np.abs(np.asarray(third_derivative(rho, x))), lo, hi, CONSTANT_GRID)
    if not math.isfinite(L3):
        raise ValueError(f"L3 = sup |J'''| on N_delta is not finite for {rho.name} (a pole crosses a kink); shrink delta")
    var, var_at = _sup_on(lambda x: np.asarray(cost_variance(rho, x)), lo, hi, 41)
    return ZerothOrderConstants(
        rho_name=getattr(rho, "name", ""), k_star=float(c.k_star), j_star=float(ks.j_star), hessian_kstar=float(ks.hessian),
        delta=delta, mu0=float(c.mu0), L0=float(L0), L3=L3, L3_at=L3_at, sigma_c_sq=var, sigma_c_sq_at=var_at,
        sigma_c_sq_kstar=float(cost_variance(rho, c.k_star)), delta_bar=float(L0) * delta * delta / 2.0,
        radius_cap=RADIUS_CAP_FRACTION * delta,
    )


# =============================================================================
# parameters
# =============================================================================
@dataclass(frozen=True)
class ZerothOrderParameters:
    """The radius, batch and iteration rules (module docstring) at target accuracy ``eta``.

    ``radius_rule`` is the uncapped radius, ``radius`` = min(radius_rule, radius_cap);
    ``m`` costs per side per iteration (2m transitions per iteration); ``n_star`` iterations;
    ``step`` = 1/L0; ``total_samples`` = 2 m n* per run.  ``bound_*``: the three terms of the
    guarantee the rule budgets (contraction gamma^n* Delta_bar, variance floor, smoothing bias),
    combined as ``bound_total`` (literature: sum; c3: 2(contraction + variance) + bias) <= eta.
    """

    eta: float
    prescription: str
    radius: float
    radius_rule: float
    radius_capped: bool
    m: int
    n_star: int
    step: float
    mu0: float
    L0: float
    L3: float
    sigma_c_sq: float
    delta_bar: float
    total_samples: int
    bound_contraction: float
    bound_variance: float
    bound_bias: float
    bound_total: float


def zeroth_order_parameters(eta: float, constants: ZerothOrderConstants, prescription: str = "literature") -> ZerothOrderParameters:
    """r, m, n*, step for ``prescription`` in :data:`PRESCRIPTIONS` (formulas in the module docstring).

    >>> zc = ZerothOrderConstants("demo", -0.9, -0.9, 15.0, 0.14, 5.0, 30.0, 100.0, -0.8, 1.2, -0.8, 1.1, 0.3, 0.07)
    >>> p = zeroth_order_parameters(0.01, zc, "literature")
    >>> round(p.radius, 6) == round((2 * 0.01 / 30.0) ** 0.5, 6), p.m > 0
    (True, True)
    """
    eta = check_eta(eta)
    if prescription not in PRESCRIPTIONS:
        raise ValueError(f"prescription must be one of {PRESCRIPTIONS}, got {prescription!r}")
    if not isinstance(constants, ZerothOrderConstants):
        raise ValueError(f"constants must be a ZerothOrderConstants (zeroth_order_constants(rho, delta)), got {type(constants).__name__}")
    mu0, L0, L3, sig, Dbar = constants.mu0, constants.L0, constants.L3, constants.sigma_c_sq, constants.delta_bar
    gamma = 1.0 - mu0 / L0
    if prescription == "literature":
        r_rule = math.sqrt(2.0 * eta / L0)
        share_contr = 3.0  # contraction, variance floor and smoothing bias get eta/3 each
    else:
        r_rule = (9.0 * mu0 * eta) ** 0.25 / math.sqrt(L3)
        share_contr = 8.0  # eta/8 each (a <= eta/4, doubled in g <= 2a + c^2)
    r = min(r_rule, constants.radius_cap)
    capped = r < r_rule
    if prescription == "literature":
        m = int(math.ceil(3.0 * sig / (4.0 * mu0 * r * r * eta)))
    else:
        m = int(math.ceil(2.0 * sig / (mu0 * r * r * eta)))
    arg = share_contr * Dbar / eta
    n_star = max(0, int(math.ceil((L0 / mu0) * math.log(arg)))) if arg > 1.0 else 0
    contraction = gamma**n_star * Dbar
    variance = sig / (2.0 * m * r * r) / (2.0 * mu0)
    if prescription == "literature":
        bias = L0 * r * r / 6.0
        total = contraction + variance + bias
    else:
        bias = (L3 * r * r / 6.0) ** 2 * 2.0 / mu0
        total = 2.0 * (contraction + variance) + bias
    return ZerothOrderParameters(eta, prescription, r, r_rule, capped, m, n_star, 1.0 / L0, mu0, L0, L3, sig, Dbar,
                                 2 * m * n_star, contraction, variance, bias, total)


# =============================================================================
# the algorithm
# =============================================================================
@dataclass(frozen=True, eq=False)
class ZerothOrderResult:
    """Projected zeroth-order PG: ``k_hat`` = K_{n*} (shape ``(n_seeds,)``), ``k_tail_average`` (mean of
    the last half of the iterates), ``iterates[:, n]`` = K_n (None unless recorded), ``samples_used``
    (transitions per run), ``params`` (a :class:`ZerothOrderParameters`, or the raw settings of
    :func:`projected_zeroth_order`), N_delta ``interval``, ``k0``."""

    k_hat: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    params: Any
    k_center: float
    interval: tuple[float, float]
    k0: np.ndarray


@dataclass(frozen=True)
class RawSettings:
    """The settings of a :func:`projected_zeroth_order` run (no rule behind them)."""

    step: float
    radius: float
    m: int
    n_iter: int


def projected_zeroth_order(
    oracle: CostOracle, k0: Any, *, step: float, radius: float, m: int, n_iter: int, delta: float, k_center: float,
    record: bool = True, chunk: int = COST_CHUNK, params: Any = None,
) -> ZerothOrderResult:
    """K_{n+1} = Pi_{N_delta}[K_n - step * g_hat(K_n)], n = 0..n_iter-1, g_hat = :func:`two_point_gradient`.

    N_delta = [k_center - delta, k_center + delta]; every run of the oracle's batch at once.
    """
    for attr in ("costs", "samples_used"):
        if not hasattr(oracle, attr):
            raise ValueError(f"oracle must be a CostOracle (costs, samples_used, n_seeds), missing .{attr}: {type(oracle).__name__}")
    step = check_positive("step", step)
    r = check_positive("radius (smoothing radius r)", radius)
    m = check_int_at_least("m (costs per side per iteration)", m, 1)
    n_iter = check_int_at_least("n_iter", n_iter, 0)
    lo, hi = nbhd(k_center, delta)
    nbhd(k_center, float(delta) + r)  # the perturbed gains K +- r must avoid K = 0 as well
    n_seeds = getattr(oracle, "n_seeds", None)
    k = np.atleast_1d(gain_per_run(check_finite_array("k0", k0), n_seeds)).astype(float)
    bad = (k < lo) | (k > hi)
    if np.any(bad):
        raise ValueError(f"k0 must lie in N_delta = [{lo!r}, {hi!r}], got {float(k[bad][0])!r}")
    k0_arr = k.copy()
    tail_from = n_iter // 2
    run = run_sgd(TwoPointGradient(oracle, r, m, chunk), k, np.full(n_iter, step), Projected(lo, hi), record=record,
                  tail_from=tail_from, running_tail=True)
    k = run.k_final
    tail_avg = run.tail_sum / (n_iter - tail_from) if n_iter > 0 else k.copy()
    return ZerothOrderResult(
        k_hat=k, k_tail_average=tail_avg, iterates=run.iterates, samples_used=run.samples_used,
        params=params if params is not None else RawSettings(step, r, m, n_iter),
        k_center=float(k_center), interval=(lo, hi), k0=k0_arr,
    )


def zeroth_order_pg(
    eta: float, oracle: CostOracle, constants: ZerothOrderConstants, *, k0: Any, prescription: str = "literature",
    record: bool = True, max_samples: int = DEFAULT_MAX_SAMPLES, chunk: int = COST_CHUNK,
) -> ZerothOrderResult:
    """Zeroth-order projected PG with the parameters of ``prescription`` at target accuracy ``eta``.

    N_delta = [K* - delta, K* + delta] from ``constants``; step 1/L0; returns K_hat = K_{n*}.
    Raises ValueError when 2 m n* exceeds ``max_samples`` (with the numbers).
    """
    p = zeroth_order_parameters(eta, constants, prescription)
    cap = check_int_at_least("max_samples", max_samples, 1)
    if p.total_samples > cap:
        raise ValueError(
            f"zeroth-order PG ({prescription}) at eta = {eta!r} needs 2 m n* = 2 x {p.m} x {p.n_star} = {p.total_samples:.3e} "
            f"transitions per run, above max_samples = {cap:.3e}; raise max_samples to run it"
        )
    return projected_zeroth_order(oracle, k0, step=p.step, radius=p.radius, m=p.m, n_iter=p.n_star, delta=constants.delta,
                                  k_center=constants.k_star, record=record, chunk=chunk, params=p)
