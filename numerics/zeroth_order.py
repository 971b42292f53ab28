r"""Zeroth-order (two-point finite-difference) projected policy gradient from observed costs (section 5.1).

Section 5.1 contrasts the paper's single-transition *first-order* oracle psi with the zeroth-order
gradient estimation of the multiplicative-noise LQR literature (Fazel et al. 2018; Malik et al. 2019;
Gravell et al. 2020): perturb the gain by +-r, estimate the two costs by Monte Carlo and difference
them.  This module implements that learner for the log-growth cost, so the rates can be measured
side by side (``verify/beyond/zeroth_order.py``).

What the learner sees.  Only per-step costs

    c_t = log|X_{t+1}/X_t| - log|a| = log|1 + B_t K|,          E[c_t] = J(K)  (section 1.1),

at a gain K it chooses.  It never forms B_t, psi or psi~, and never evaluates rho: a
:class:`CostOracle` returns costs and nothing else.  :class:`ClosedLoopCostOracle` computes c_t from
the simulated transitions of a :class:`numerics.streams.ClosedLoopStream` (the recovered gains the
stream returns are discarded); :class:`DirectCostOracle` draws B_t ~ rho internally and hands out
only log|1 + B_t K|.  The density enters only through the *constants* (mu0, L0, L3, sigma_c^2) that
set the parameters -- as Algorithm 1 takes mu0, L0, C_b, sigma_star^2 as inputs.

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
>>> from numerics.zeroth_order import DirectCostOracle, zeroth_order_constants, zeroth_order_pg
>>> d3 = numerics.paper_density("D3")
>>> zc = zeroth_order_constants(d3, 0.14)
>>> res = zeroth_order_pg(0.05, DirectCostOracle(d3, seed=1, n_seeds=3), zc, k0=zc.k_star + 0.05)
>>> res.k_hat.shape, res.samples_used == 2 * res.params.m * res.params.n_star
((3,), True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Protocol, Union, runtime_checkable

import numpy as np

from numerics.validation import check_eta, check_finite_array, check_gain, check_int_at_least, check_positive

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density
    from numerics.streams import ClosedLoopStream

__all__ = [
    "PRESCRIPTIONS",
    "RADIUS_CAP_FRACTION",
    "COST_CHUNK",
    "CostOracle",
    "DirectCostOracle",
    "ClosedLoopCostOracle",
    "mean_costs",
    "two_point_gradient",
    "smoothed_gradient",
    "cost_variance",
    "third_derivative",
    "ZerothOrderConstants",
    "zeroth_order_constants",
    "ZerothOrderParameters",
    "zeroth_order_parameters",
    "ZerothOrderResult",
    "RawSettings",
    "projected_zeroth_order",
    "zeroth_order_pg",
]

#: the two radius rules (see the module docstring)
PRESCRIPTIONS = ("literature", "c3")
#: r <= RADIUS_CAP_FRACTION * delta: perturbed gains stay within N_{3 delta/2} of the basin's K*
RADIUS_CAP_FRACTION = 0.5
#: costs per run summed per oracle call (memory: 8 bytes x chunk x runs; 2**16 -> 0.5 MB per run)
COST_CHUNK = 1 << 16
#: central-difference step for J''' = d/dK of numerics.hessian: the Hessian is accurate to ~1e-12,
#: so the rounding error is ~1e-8 and the truncation error h^2 J^(5)/6 ~ 1e-8 J^(5): both << L3 ~ 1e2
THIRD_DERIVATIVE_STEP = 1e-4
#: grid over N_delta for the sups L3 and sigma_c^2 (plus the argmax refined on a finer local grid)
CONSTANT_GRID = 161
#: default guard on 2 m n* (samples per run): beyond it the run is refused with the numbers
DEFAULT_MAX_SAMPLES = 2 * 10**8

Seed = Union[int, np.random.SeedSequence]


# =============================================================================
# cost oracles: what the learner observes
# =============================================================================
@runtime_checkable
class CostOracle(Protocol):
    """Per-step costs c_t = log|X_{t+1}/X_t| - log|a| at a chosen gain -- and nothing else.

    ``costs(K, m)`` runs m transitions per run at gain ``K`` (scalar, or one gain per run) and returns
    their costs, shape ``(m,)`` (single run) or ``(n_seeds, m)``; ``samples_used`` counts transitions
    per run; ``n_seeds`` is ``None`` for a single run.
    """

    n_seeds: Optional[int]
    samples_used: int

    def costs(self, K: Any, m: int) -> np.ndarray: ...


def _gain_per_run(K: Any, n_seeds: Optional[int]) -> np.ndarray:
    k = check_gain(K)
    shape = () if n_seeds is None else (n_seeds,)
    try:
        return np.array(np.broadcast_to(k, shape), dtype=float)
    except ValueError as exc:
        raise ValueError(f"K must be a scalar or have shape {shape or '()'} (one gain per run), got shape {k.shape}") from exc


def _fast_sampler(rho: "Density"):
    """An exact sampler ``fill(g, out)`` of rho into a preallocated row (same law as ``rho.sample``, other bits).

    uniform: lo + (hi - lo) U;  Beta(2, 2) on [lo, hi]: the exact inverse cdf
    x = 1/2 + sin(arcsin(2U - 1)/3) of F(x) = 3x^2 - 2x^3 (F(1/2 + sin p) = (1 + sin 3p)/2);
    other beta: numpy's Beta sampler; truncnorm(mu, sigma): rejection from N(mu, sigma^2) (exact;
    acceptance = the mass of [lo, hi], 0.90 for D3).  Other families fall back to ``rho.sample``.
    scipy's truncated-normal sampler costs ~2 us per draw, numpy's Beta ~60 ns, these ~5-35 ns.
    ``tests/test_zeroth_order.py`` KS-tests each against ``rho.cdf``.
    """
    lo, hi = float(rho.lo), float(rho.hi)
    w = hi - lo
    fam = getattr(rho, "family", "")
    if fam == "uniform":
        def fill_uniform(g: np.random.Generator, out: np.ndarray) -> None:
            g.random(out=out)
            out *= w
            out += lo

        return fill_uniform
    if fam == "beta":
        a, b = (float(v) for v in rho.params)
        if a == 2.0 and b == 2.0:
            def fill_beta22(g: np.random.Generator, out: np.ndarray) -> None:
                g.random(out=out)
                out *= 2.0
                out -= 1.0
                np.arcsin(out, out=out)
                out /= 3.0
                np.sin(out, out=out)
                out += 0.5
                out *= w
                out += lo
                np.clip(out, lo, hi, out=out)  # rounding at u -> 0 or 1

            return fill_beta22

        def fill_beta(g: np.random.Generator, out: np.ndarray) -> None:
            out[:] = lo + w * g.beta(a, b, out.size)

        return fill_beta
    if fam == "truncnorm":
        import scipy.special

        mu, sig = (float(v) for v in rho.params)
        p = float(scipy.special.ndtr((hi - mu) / sig) - scipy.special.ndtr((lo - mu) / sig))

        def fill_truncnorm(g: np.random.Generator, out: np.ndarray) -> None:
            n, filled = out.size, 0
            while filled < n:
                need = n - filled
                x = mu + sig * g.standard_normal(int(need / p * 1.02) + 32)
                x = x[(x >= lo) & (x <= hi)][:need]
                out[filled : filled + x.size] = x
                filled += x.size

        return fill_truncnorm

    def fill_generic(g: np.random.Generator, out: np.ndarray) -> None:
        out[:] = rho.sample(g, out.size)

    return fill_generic


class DirectCostOracle:
    """Costs log|1 + B_t K| with B_t ~ rho i.i.d. drawn inside the oracle (the learner sees only costs).

    ``sampler="fast"`` (default) uses an exact family sampler (:func:`_fast_sampler`: scipy's
    truncated-normal sampler costs ~2 us per draw); ``sampler="density"`` uses ``rho.sample`` and then
    the B_t are the draws of ``numerics.streams.DirectStream(rho, seed, n_seeds)``.  Seeding as in
    numerics.streams: run i of a batch uses child i of ``SeedSequence(seed).spawn(n_seeds)``.
    """

    def __init__(self, rho: "Density", seed: Seed, n_seeds: Optional[int] = None, *, sampler: str = "fast") -> None:
        from numerics.streams import make_generators

        if not hasattr(rho, "sample"):
            raise ValueError(f"rho must be a numerics Density (with .sample), got {type(rho).__name__}")
        if sampler not in ("fast", "density"):
            raise ValueError(f"sampler must be 'fast' or 'density', got {sampler!r}")
        self.n_seeds = n_seeds if n_seeds is None else check_int_at_least("n_seeds", n_seeds, 1)
        self._rngs = make_generators(seed, n_seeds)
        if sampler == "fast":
            self._fill = _fast_sampler(rho)
        else:
            def fill(g: np.random.Generator, out: np.ndarray) -> None:
                out[:] = rho.sample(g, out.size)

            self._fill = fill
        self.samples_used = 0

    def costs(self, K: Any, m: int) -> np.ndarray:
        k = _gain_per_run(K, self.n_seeds)
        m = check_int_at_least("m", m, 1)
        c = np.empty((len(self._rngs), m))
        for i, g in enumerate(self._rngs):
            self._fill(g, c[i])  # B_t (private to the oracle)
        c *= np.atleast_1d(k)[:, None]
        c += 1.0
        np.abs(c, out=c)
        np.log(c, out=c)
        self.samples_used += m
        return c if self.n_seeds is not None else c[0]


class ClosedLoopCostOracle:
    """Costs from the transitions of a :class:`numerics.streams.ClosedLoopStream` (section 1.1).

    ``costs(K, m)``: ``stream.set_gain(K)``, ``stream.draw(m)`` (its return value -- the recovered
    gains -- is discarded), then c_t = log|X_{t+1}/X_t| - log|a| from ``stream.last_transitions``
    (exact ratios of the mantissa/exponent state representation).
    """

    def __init__(self, stream: "ClosedLoopStream") -> None:
        for attr in ("set_gain", "draw", "a"):
            if not hasattr(stream, attr):
                raise ValueError(f"stream must be a numerics.streams.ClosedLoopStream (missing .{attr}), got {type(stream).__name__}")
        self.stream = stream
        self.n_seeds = getattr(stream, "n_seeds", None)
        self._log_a = math.log(abs(float(stream.a)))

    @property
    def samples_used(self) -> int:
        return int(self.stream.samples_used)

    def costs(self, K: Any, m: int) -> np.ndarray:
        m = check_int_at_least("m", m, 1)
        self.stream.set_gain(_gain_per_run(K, self.n_seeds))
        self.stream.draw(m)  # the recovered gains are NOT used
        tr = self.stream.last_transitions
        if tr is None or tr.n_steps != m:
            raise ValueError(f"the stream did not expose the {m} transitions it simulated (last_transitions)")
        return np.log(np.abs(tr.ratio())) - self._log_a


def mean_costs(oracle: CostOracle, K: Any, m: int, chunk: int = COST_CHUNK) -> np.ndarray:
    """(1/m) sum_{t<=m} c_t at gain K per run (shape ``(n_seeds,)``; ``()`` for a single run), in chunks."""
    m = check_int_at_least("m", m, 1)
    chunk = check_int_at_least("chunk", chunk, 1)
    total = None
    done = 0
    while done < m:
        n = min(chunk, m - done)
        c = np.asarray(oracle.costs(K, n), dtype=float)
        if c.shape[-1] != n:
            raise ValueError(f"oracle.costs(K, {n}) returned shape {c.shape}, expected (..., {n})")
        if not np.all(np.isfinite(c)):
            raise ValueError("oracle returned non-finite costs (valid range: finite reals; a state hit 0?)")
        s = c.sum(axis=-1)
        total = s if total is None else total + s
        done += n
    return total / m


def two_point_gradient(oracle: CostOracle, K: Any, radius: float, m: int, chunk: int = COST_CHUNK) -> np.ndarray:
    """g_hat = (mean of m costs at K + r - mean of m costs at K - r) / (2 r)  (independent transitions).

    Unbiased for J_r'(K) = (J(K + r) - J(K - r))/(2r) (:func:`smoothed_gradient`); 2m transitions per run.
    """
    r = check_positive("radius (smoothing radius r)", radius)
    n_seeds = getattr(oracle, "n_seeds", None)
    k = _gain_per_run(K, n_seeds)
    for side, kk in (("K + r", k + r), ("K - r", k - r)):
        if np.any(kk == 0.0):
            raise ValueError(f"{side} = 0 for some run (valid range: perturbed gains must be nonzero); K = {k!r}, r = {r!r}")
    plus = mean_costs(oracle, k + r, m, chunk)
    minus = mean_costs(oracle, k - r, m, chunk)
    return (plus - minus) / (2.0 * r)


def smoothed_gradient(rho: "Density", K: Any, radius: float) -> Union[float, np.ndarray]:
    """J_r'(K) = (J(K + r) - J(K - r))/(2r), the mean of :func:`two_point_gradient` (numerics.cost)."""
    from numerics.objective import cost

    r = check_positive("radius (smoothing radius r)", radius)
    k = check_gain(K)
    out = (np.asarray(cost(rho, k + r)) - np.asarray(cost(rho, k - r))) / (2.0 * r)
    return float(out) if k.ndim == 0 else out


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
    from numerics.objective import _check_density, cost
    from numerics.pole_quadrature import one_plus_cK, pole_integral

    rho = _check_density(rho)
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
    from numerics.algorithms import _check_L0, nbhd
    from numerics.basin import local_constants
    from numerics.optimum import k_star
    from numerics.objective import _check_density

    rho = _check_density(rho)
    delta = check_positive("delta", delta)
    c = local_constants(rho, delta) if constants is None else constants
    if abs(float(c.delta) - delta) > 1e-12 * delta:
        raise ValueError(f"constants were computed for delta = {c.delta!r}, but delta = {delta!r}")
    L0 = _check_L0(c.L0)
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


_check_eta = check_eta  # one rule for every algorithm (numerics.validation)


def zeroth_order_parameters(eta: float, constants: ZerothOrderConstants, prescription: str = "literature") -> ZerothOrderParameters:
    """r, m, n*, step for ``prescription`` in :data:`PRESCRIPTIONS` (formulas in the module docstring).

    >>> zc = ZerothOrderConstants("demo", -0.9, -0.9, 15.0, 0.14, 5.0, 30.0, 100.0, -0.8, 1.2, -0.8, 1.1, 0.3, 0.07)
    >>> p = zeroth_order_parameters(0.01, zc, "literature")
    >>> round(p.radius, 6) == round((2 * 0.01 / 30.0) ** 0.5, 6), p.m > 0
    (True, True)
    """
    eta = _check_eta(eta)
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
    from numerics.algorithms import nbhd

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
    k = np.atleast_1d(_gain_per_run(check_finite_array("k0", k0), n_seeds)).astype(float)
    bad = (k < lo) | (k > hi)
    if np.any(bad):
        raise ValueError(f"k0 must lie in N_delta = [{lo!r}, {hi!r}], got {float(k[bad][0])!r}")
    k0_arr = k.copy()
    its = np.empty((n_iter + 1, k.size)) if record else None
    if its is not None:
        its[0] = k
    tail_from = n_iter // 2
    tail = np.zeros(k.size)
    used0 = int(oracle.samples_used)
    for n in range(n_iter):
        g = np.atleast_1d(two_point_gradient(oracle, k if n_seeds is not None else float(k[0]), r, m, chunk))
        k = np.clip(k - step * g, lo, hi)
        if its is not None:
            its[n + 1] = k
        if n + 1 > tail_from:
            tail += k
    tail_avg = tail / (n_iter - tail_from) if n_iter > 0 else k.copy()
    return ZerothOrderResult(
        k_hat=k, k_tail_average=tail_avg, iterates=None if its is None else np.ascontiguousarray(its.T),
        samples_used=int(oracle.samples_used) - used0, params=params if params is not None else RawSettings(step, r, m, n_iter),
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
