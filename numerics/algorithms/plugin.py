r"""Plug-in learning without the iteration of Algorithm 2's KDE: the parametric MLE plug-in and plug-and-solve.

* :func:`mle_plugin` -- cor:parametric-special-case: a Beta family fitted by maximum likelihood on
  the known support replaces the KDE of Algorithm 2; R = c_R, n1 = ceil(c_1/eta),
  N = ceil(c_N/(R eta)), n* = ceil(c_iter log(1/eta));
* :func:`plug_and_solve` -- prop:plug-and-solve-rate (section 5.5): the root of
  PV int b rho_hat(b)/(1 + bK) db in N_delta closest to a warm start (:func:`plugin_pv_gradient`,
  with its finite-part derivative :func:`plugin_pv_hessian`).

Example
-------
>>> import numpy as np, numerics
>>> d2 = numerics.paper_density("D2"); ks = numerics.k_star(d2).k_star
>>> x = d2.sample(np.random.default_rng(0), 20000)
>>> r = plug_and_solve(x, 2, d2.support, ks, search_interval=(ks - 0.14, ks + 0.14))
>>> bool(r.found[0]), bool(abs(r.k_hat[0] - ks) < 0.05)
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

from numerics.algorithms.checks import check_k0, check_L0, draw_phase, n_runs, nbhd, stream_density
from numerics.algorithms.step_rules import projected_pg
from numerics.estimators.checks import support_pair
from numerics.estimators.pairing import PairedKernel, PerRunEstimator
from numerics.kde import KDE, algorithm2_bandwidth, kde
from numerics.pole_quadrature import pole_integral
from numerics.validation import check_eta, check_finite_array, check_int_at_least, check_positive

__all__ = [
    "MLEPluginResult",
    "mle_plugin",
    "mle_plugin_schedule",
    "PlugAndSolveResult",
    "plug_and_solve",
    "plugin_pv_gradient",
    "plugin_pv_hessian",
]


@dataclass(frozen=True, eq=False)
class MLEPluginResult:
    """cor:parametric-special-case with a Beta family on the known support: fitted shapes per run
    (``a_hat``, ``b_hat``), the PG run (K^{(n*)} and the tail average), samples n1 + n* N per run."""

    k_hat: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    a_hat: np.ndarray
    b_hat: np.ndarray
    eta: float
    R: float
    eps: float
    n1: int
    N: int
    n_star: int
    step: float
    k_center: float
    interval: tuple[float, float]


def _beta_pdf(a: float, b: float, lo: float, hi: float) -> Callable[[np.ndarray], np.ndarray]:
    dist = scipy.stats.beta(a, b, loc=lo, scale=hi - lo)
    return lambda x: dist.pdf(x)


def mle_plugin_schedule(eta: float, *, c_1: float, c_N: float, c_iter: float, R: float) -> tuple[int, int, int]:
    """(n1, N, n*) of :func:`mle_plugin`: n1 = ceil(c_1/eta), N = ceil(c_N/(R eta)), n* = max(1, ceil(c_iter log(1/eta))).

    >>> mle_plugin_schedule(0.01, c_1=2.0, c_N=1.0, c_iter=3.0, R=0.1)
    (200, 1000, 14)
    """
    eta = check_eta(eta)
    n1 = int(math.ceil(check_positive("c_1", c_1) / eta))
    N = int(math.ceil(check_positive("c_N", c_N) / (R * eta)))
    n_star = max(1, int(math.ceil(check_positive("c_iter", c_iter) * math.log(1.0 / eta))))
    return n1, N, n_star


def mle_plugin(
    eta: float,
    stream: Any,
    *,
    support: Any,
    delta: float,
    k_center: float,
    k0: Any,
    c_R: float,
    c_1: float,
    c_N: float,
    c_iter: float,
    L0: float,
    cb_bar: float,
    tau: float,
    record: bool = True,
    block: Optional[int] = None,
) -> MLEPluginResult:
    r"""Parametric plug-in PG (cor:parametric-special-case) with a Beta family on the known support.

    n1 = ceil(c_1/eta) samples -> (a_hat, b_hat) = scipy.stats.beta.fit(data, floc=b_min,
    fscale=b_max - b_min) per run; then the Algorithm-2 iteration with rho_hat = Beta(a_hat, b_hat)
    on [b_min, b_max] in psi~_{rho_hat, R}: R = c_R (in (0, tau/2]), eps = eta/(4 C_b_bar),
    N = ceil(c_N/(R eta)), n* = ceil(c_iter log(1/eta)), step 1/L0.  The corollary leaves
    c_R, c_1, c_N, c_iter unspecified: they are required inputs.
    """
    eta = check_eta(eta)
    R = check_positive("c_R (R)", c_R)
    tau = check_positive("tau", tau)
    if R > tau / 2.0:
        raise ValueError(f"R = c_R must lie in (0, tau/2] = (0, {tau / 2.0!r}], got {R!r}")
    n1, N, n_star = mle_plugin_schedule(eta, c_1=c_1, c_N=c_N, c_iter=c_iter, R=R)
    L0 = check_L0(L0)
    eps = eta / (4.0 * check_positive("cb_bar", cb_bar))
    sup = support_pair(support)
    interval = nbhd(k_center, delta)
    m, batched = n_runs(stream)
    k = check_k0(k0, m, interval, stream_density(stream))
    check_int_at_least("n1", n1, 2)
    used0 = int(stream.samples_used)
    X = draw_phase(stream, n1, m, batched, sup)
    a_hat, b_hat, kernels = [], [], []
    for i in range(m):
        a, b, _, _ = scipy.stats.beta.fit(X[i], floc=sup[0], fscale=sup[1] - sup[0])
        a_hat.append(a)
        b_hat.append(b)
        kernels.append(PairedKernel(eps, _beta_pdf(a, b, *sup), sup[0], sup[1], R))
    run = projected_pg(stream, PerRunEstimator(kernels), k, 1.0 / L0, delta, k_center, n_star, N, record=record, block=block,
                       support=sup)
    return MLEPluginResult(run.k_final, run.k_tail_average, run.iterates, int(stream.samples_used) - used0,
                           np.array(a_hat), np.array(b_hat), eta, R, eps, n1, N, n_star, 1.0 / L0, float(k_center), interval)


# =============================================================================
# plug-and-solve (prop:plug-and-solve-rate)
# =============================================================================
def _domain(est: KDE, support: tuple[float, float], domain: str) -> tuple[float, float]:
    if domain == "kde":
        return est.estimate_support
    if domain == "support":
        return support
    raise ValueError(f"domain must be 'kde' or 'support', got {domain!r}")


def plugin_pv_gradient(est: KDE, K: Any, domain: tuple[float, float]) -> np.ndarray:
    """F(K, rho_hat) = PV int_domain b rho_hat(b)/(1 + bK) db (binned KDE, parity-shell quadrature)."""
    k = np.atleast_1d(np.asarray(K, dtype=float))
    a, c = domain
    return pole_integral(lambda b: b * est.pdf(b), k, a, c, (), "pv", 0.0, scale=0.5 * est.h)


def plugin_pv_hessian(est: KDE, K: Any, domain: tuple[float, float]) -> np.ndarray:
    """d F/dK = B_0 + I_0 of eq. (hess_Kstar) with rho -> rho_hat (Hadamard finite part):
    (1/K)[rho_hat b^2/(1+bK)]_{a}^{c} - (1/K) PV int (2 b rho_hat + b^2 rho_hat')/(1 + bK) db."""
    k = np.atleast_1d(np.asarray(K, dtype=float))
    a, c = domain
    bnd = (est.pdf(np.array(c)) * c * c / (1.0 + c * k) - est.pdf(np.array(a)) * a * a / (1.0 + a * k)) / k
    g = lambda b: b * (2.0 * est.pdf(b) + b * est.dpdf(b))  # noqa: E731
    return bnd - pole_integral(g, k, a, c, (), "pv", 0.0, scale=0.5 * est.h) / k


@dataclass(frozen=True, eq=False)
class PlugAndSolveResult:
    """prop:plug-and-solve-rate per run: ``k_hat`` (the plug-in PV root in the search interval closest
    to ``k_warm``), ``found`` (a sign change was bracketed; else k_hat = the grid point of smallest
    |F|), ``residual`` = |F(k_hat)|, ``hessian`` = plug-in finite-part dF/dK at k_hat, ``h``, ``n1``,
    ``n_roots`` found in the interval, the KDEs."""

    k_hat: np.ndarray
    found: np.ndarray
    residual: np.ndarray
    hessian: np.ndarray
    n_roots: np.ndarray
    h: np.ndarray
    n1: int
    s: int
    domain: str
    search_interval: tuple[float, float]
    kdes: tuple[KDE, ...]


def plug_and_solve(
    sample: Any,
    s: int,
    support: Any,
    k_warm: Any,
    *,
    search_interval: tuple[float, float],
    c_h: float = 1.0,
    domain: str = "kde",
    n_scan: int = 33,
    kde_kwargs: Optional[dict] = None,
) -> PlugAndSolveResult:
    r"""Plug-and-solve (section 5.5): root of F(K) = PV int b rho_hat(b)/(1 + bK) db closest to k_warm.

    ``sample``: (n1,) or (n_runs, n1); one KDE per run with h = c_h stdev (log n1/n1)^{1/(2s+1)}
    (Algorithm 2's bandwidth) and the order-s kernel.  ``domain="kde"`` (default) integrates over
    the KDE's own support [min B - h, max B + h] -- the literal plug-in: rho_hat is a density on R
    that vanishes outside it (and its boundary term B_0 vanishes); ``"support"`` restricts to the
    known [b_min, b_max] (and keeps the boundary term).  Roots: F on ``n_scan`` gains of
    ``search_interval`` (N_delta), Brent (scipy.optimize.brentq, xtol 1e-14) on every sign change.
    """
    x = check_finite_array("sample", sample)
    if x.ndim == 1:
        x = x[None, :]
    if x.ndim != 2:
        raise ValueError(f"sample must have shape (n1,) or (n_runs, n1), got {x.shape}")
    sup = support_pair(support)
    lo_b, hi_b = sup
    if np.any((x < lo_b) | (x > hi_b)):
        raise ValueError(f"sample must lie in the support [{lo_b!r}, {hi_b!r}], got {float(x[(x < lo_b) | (x > hi_b)][0])!r}")
    n1 = check_int_at_least("n1 (sample size)", x.shape[1], 2)
    s = check_int_at_least("s (smoothness exponent)", s, 2)
    c_h = check_positive("c_h", c_h)
    n_scan = check_int_at_least("n_scan", n_scan, 2)
    a, b = nbhd(0.5 * (search_interval[0] + search_interval[1]), 0.5 * (search_interval[1] - search_interval[0]))
    kw = np.broadcast_to(check_finite_array("k_warm", k_warm), (x.shape[0],))
    order = s if s % 2 == 0 else s + 1
    Kg = np.linspace(a, b, n_scan)
    out_k, found, res, hess, nroots, hs, kdes = [], [], [], [], [], [], []
    for i in range(x.shape[0]):
        h = algorithm2_bandwidth(x[i], s, c_h)
        est = kde(x[i], h, order, support=sup, **(kde_kwargs or {}))
        dom = _domain(est, sup, domain)
        F = plugin_pv_gradient(est, Kg, dom)
        roots = [float(Kg[j]) for j in np.flatnonzero(F == 0.0)]
        for j in np.flatnonzero(np.sign(F[:-1]) * np.sign(F[1:]) < 0):
            roots.append(scipy.optimize.brentq(lambda kk: float(plugin_pv_gradient(est, kk, dom)[0]), Kg[j], Kg[j + 1],
                                               xtol=1e-14, rtol=1e-15))
        if roots:
            kh = min(roots, key=lambda r: abs(r - kw[i]))
            ok = True
        else:
            kh = float(Kg[int(np.argmin(np.abs(F)))])
            ok = False
        out_k.append(kh)
        found.append(ok)
        nroots.append(len(roots))
        res.append(abs(float(plugin_pv_gradient(est, kh, dom)[0])))
        hess.append(float(plugin_pv_hessian(est, kh, dom)[0]))
        hs.append(h)
        kdes.append(est)
    return PlugAndSolveResult(np.array(out_k), np.array(found), np.array(res), np.array(hess), np.array(nroots),
                              np.array(hs), n1, s, domain, (a, b), tuple(kdes))
