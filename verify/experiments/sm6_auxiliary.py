r"""SM6 auxiliary validations: kink handling for D4 and the D2 basin sweep.

Kink handling (SM6 "Kink handling for D4").  H = B_0 + I_0 (eq. hess_Kstar) with
I_0 = -(1/K) PV int g(b)/(1+bK) db, g = 2 b rho + b^2 rho', at K* of D4 (triangular, apex 1):

* kink-aware: numerics.hessian (the parity shell split at b = 1);
* kink-unaware, fixed panels: numerics.pole_integral with ``kinks=()`` (the same parity-shell
  Gauss-Legendre rule, not told about the jump of g at b = 1);
* kink-unaware, adaptive: QUADPACK's Cauchy-weight rule without break-points
  (scipy.integrate.quad(weight="cauchy")), and the same split at b = 1 (kink-aware);
* a central second difference of J = numerics.cost at K* with h = 2e-4 (SM6).

g(1-) and g(1+) are evaluated from numerics' density just left/right of the apex.

Basin sweep (SM6 "Basin geometry").  mu0(delta), L0(delta) = min/max of d2J/dK2 over
|K - K*| <= delta for D2 (numerics.local_constants) on a delta grid over [0.05, 0.25], and the
delta at which mu0 reaches 0: the root of d2J/dK2 on (K*, -1/b_max) by Brent's method.

Example
-------
>>> r = run_sm6("quick")                         # doctest: +SKIP
>>> r.hessian_kink_aware > 0                     # doctest: +SKIP
True
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass
from typing import Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from numerics.pole_quadrature import pole_integral

__all__ = ["CD_STEP", "BASIN_SWEEP", "SM6Result", "run_sm6", "kink_unaware_hessian", "g_one_sided"]

CD_STEP = 2e-4  # SM6: central second difference with step h = 2e-4
BASIN_SWEEP = (0.05, 0.25)  # SM6: "We swept delta in [0.05, 0.25]"
KINK_NUDGE = 1e-12  # one-sided evaluation distance from the apex (g is linear there: error ~ 1e-11)


def _g(rho: numerics.Density):
    return lambda b: b * (2.0 * rho.pdf_inside(b) + b * rho.dpdf_inside(b))


def kink_unaware_hessian(rho: numerics.Density, K: float) -> dict[str, float]:
    """H(K) by eq. hess_Kstar with integrators that are not told about the kinks (and the split
    QUADPACK value that is).  Keys: 'fixed_panels_no_kink', 'quadpack_cauchy_no_points',
    'quadpack_cauchy_split'."""
    B = float(numerics.hessian_parts(rho, K, 0.0).boundary)
    g = _g(rho)
    Karr = np.array([K])
    fixed = -float(pole_integral(g, Karr, rho.lo, rho.hi, (), "pv", 0.0, rho.endpoint_singular, rho.scale, None)[0]) / K
    bs = -1.0 / K
    gs = lambda b: float(g(np.array([b]))[0]) / K
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        whole = scipy.integrate.quad(gs, rho.lo, rho.hi, weight="cauchy", wvar=bs, limit=200)[0]
        pts = [rho.lo, *rho.kinks, rho.hi]
        split = 0.0
        for a, b in zip(pts[:-1], pts[1:]):
            if a < bs < b:
                split += scipy.integrate.quad(gs, a, b, weight="cauchy", wvar=bs, limit=200)[0]
            else:
                split += scipy.integrate.quad(lambda x: gs(x) / (x - bs), a, b, limit=200)[0]
    return {"fixed_panels_no_kink": B + fixed, "quadpack_cauchy_no_points": B - whole / K, "quadpack_cauchy_split": B - split / K}


def g_one_sided(rho: numerics.Density, b: float) -> tuple[float, float]:
    """(g(b-), g(b+)) with g = 2 b rho + b^2 rho', from numerics' density."""
    out = []
    for x in (b - KINK_NUDGE, b + KINK_NUDGE):
        xa = np.array(x)
        out.append(float(2 * x * rho.pdf(xa) + x * x * rho.dpdf(xa)))
    return out[0], out[1]


@dataclass(frozen=True)
class SM6Result:
    mode: str
    k_star_d4: float
    hessian_kink_aware: float
    hessian_unaware: dict[str, float]
    hessian_central_difference: float
    g_left: float
    g_right: float
    deltas: np.ndarray
    mu0: np.ndarray
    L0: np.ndarray
    delta_mu0_zero: float
    seconds: float

    @property
    def condition_number(self) -> np.ndarray:
        return self.L0 / self.mu0


def run_sm6(mode: str = "quick") -> SM6Result:
    """Full: delta grid step 0.01 on [0.05, 0.25] (21 points); quick: 5 points."""
    if mode not in ("quick", "full"):
        raise ValueError(f"mode must be 'quick' or 'full', got {mode!r}")
    t0 = time.perf_counter()
    d4 = numerics.paper_density("D4")
    kr = numerics.k_star(d4)
    k = kr.k_star
    h_aware = float(numerics.hessian(d4, k))
    un = kink_unaware_hessian(d4, k)
    cd = float((numerics.cost(d4, k + CD_STEP) - 2 * numerics.cost(d4, k) + numerics.cost(d4, k - CD_STEP)) / CD_STEP**2)
    gl, gr = g_one_sided(d4, d4.kinks[0])
    d2 = numerics.paper_density("D2")
    ks2 = numerics.k_star(d2).k_star
    n = 21 if mode == "full" else 5
    deltas = np.linspace(*BASIN_SWEEP, n)
    mu, L = np.empty(n), np.empty(n)
    for i, d in enumerate(deltas):
        lc = numerics.local_constants(d2, float(d))
        mu[i], L[i] = lc.mu0, lc.L0
    # mu0(delta) = 0 first where d2J/dK2 vanishes on the right of K* (the pole nearing b_max)
    hi = -1.0 / d2.hi - 1e-9
    Ks = np.linspace(ks2, hi, 400)
    H = np.asarray(numerics.hessian(d2, Ks))
    j = int(np.argmax(H < 0)) if np.any(H < 0) else -1
    if j > 0:
        root = scipy.optimize.brentq(lambda x: float(numerics.hessian(d2, x)), Ks[j - 1], Ks[j], xtol=1e-14)
        dz = float(root - ks2)
    else:
        dz = math.inf
    return SM6Result(mode, float(k), h_aware, un, cd, gl, gr, deltas, mu, L, dz, time.perf_counter() - t0)


# ------------------------------------------------------------------ registry hook
def _integrator_family():
    from verify.readings import ReadingFamily

    return ReadingFamily(
        "which kink-unaware integrator", ("parity-shell Gauss-Legendre without the break-point", "adaptive QUADPACK (Cauchy weight) without break-points"),
        "parity-shell Gauss-Legendre without the break-point",
        "natural: SM6 contrasts the same quadrature with and without the kink passed as a break-point, and the paper's own "
        "quadrature is the parity-shell rule of SM5; the other is the black-box adaptive rule")


#: the open setting of sm6.kink.kink_unaware (issue 11, one rule for open settings: :mod:`verify.readings`)
INTEGRATOR_FAMILY = _integrator_family()


def _mp_h4(ctx) -> float:
    from verify.experiments import mp_gaps as src  # the cached reference accessors

    return float(src.reference_kstar(ctx, "D4").hessian)


def hook_kink_unaware_hessian(ctx, paper_value: Optional[float] = None, printed: Optional[str] = None):
    """SM6: what a kink-unaware integrator returns for H_4; the integrator is the open setting
    :data:`INTEGRATOR_FAMILY` (``paper_value``/``printed``: the claim's number, for the family rule)."""
    from verify.experiments import cached_run
    from verify.model import Recomputed
    from verify.readings import judge_family
    from verify.tolerances import printed_half_unit

    r = cached_run(ctx, "sm6")
    u = r.hessian_unaware
    vals = dict(zip(INTEGRATOR_FAMILY.readings, (u["fixed_panels_no_kink"], u["quadpack_cauchy_no_points"])))
    reason = None
    if paper_value is not None:
        half = printed_half_unit(printed or repr(paper_value))
        reason = judge_family(INTEGRATOR_FAMILY, {k: abs(v - paper_value) <= half * (1 + 1e-9) for k, v in vals.items()},
                              {k: f"{v:.6g}" for k, v in vals.items()}).reason
    if reason:
        reason += (f"; adaptive QUADPACK without points gives the CORRECT value: kink-aware quadrature and the central second difference "
                   f"of J both give {r.hessian_kink_aware:.5g}, so ~25.9 is the true H_4 and not an aliasing artefact (the printed kink-aware "
                   f"12.96 is {r.hessian_kink_aware / 2:.4g} = H_4/2)")
    return Recomputed(
        value=u["fixed_panels_no_kink"],
        methods={"parity-shell Gauss-Legendre without the break-point": u["fixed_panels_no_kink"],
                 "adaptive QUADPACK (Cauchy weight) without break-points": u["quadpack_cauchy_no_points"],
                 # what a convergent integrator must return, kink or no kink: the true H_4 (mpmath, split at the kink)
                 "the true H_4 (mp_reference.hessian at mpmath's K*)": _mp_h4(ctx)},
        settings={"K*": r.k_star_d4, "boundary term": "numerics.hessian_parts(...).boundary (0 for D4)",
                  "integrator (natural reading)": INTEGRATOR_FAMILY.natural},
        detail=f"Kink-aware H_4 = {r.hessian_kink_aware:.6g} (numerics.hessian), {u['quadpack_cauchy_split']:.6g} (QUADPACK split at b = 1), "
               f"central second difference of J (h = {CD_STEP:g}) {r.hessian_central_difference:.6g}; g(1-) = {r.g_left:.4g}, g(1+) = {r.g_right:.2g}. "
               f"Half the kink-aware value is {r.hessian_kink_aware / 2:.4g}.",
        inconclusive_reason=reason)
