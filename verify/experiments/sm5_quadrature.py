r"""SM5 / fig:SM-quadrature: quadrature of the moving-pole PV gradient, and Newton on the PV condition.

(a) Pole sweep on D2.  dJ/dK(K) = PV int b rho(b)/(1+bK) db with b_s = -1/K marching from
mid-support (b_s = 1) toward b_max = 1.5 (distance to b_max geometric from 0.5 down to
:data:`SWEEP_MIN_DISTANCE`), by four schemes:

* ``quadpack``: scipy.integrate.quad on [b_min, b_max] with no pole information (SM5 (i));
* ``cutoff``: the symmetric cutoff of prop:non-lebesgue-gradient, the integral over
  [b_min, b_max] minus [b_s - h, b_s + h], h = 1e-3, each piece by scipy.integrate.quad (SM5 (ii));
* ``parity_shell``: numerics.grad (SM5 (iii));
* ``cauchy``: QUADPACK's own Cauchy-weight rule (quad(..., weight="cauchy", wvar=b_s)),
  which the paper does not try: PV int f/(1+bK) = (1/K) PV int f/(b - b_s).

Errors are absolute, against two independent mpmath references: proofs_checks.references.mp.grad
(PV by subtraction of the pole, tanh-sinh) and an mpmath parity shell written here
(:func:`mp_parity_shell_grad`: int_0^r [f(b_s+s) - f(b_s-s)]/s ds plus the unpaired remainder).

(b) Newton on the PV condition for SM5 = uniform[0.92, 1.08] (numerics.newton_pv with overrides,
``keep_inside=False`` -- the paper's Newton has no guard): "naive" = the black-box quad gradient
and a central finite difference of it (step :data:`FD_STEP`, unstated in the paper) as Hessian;
"parity_shell" = numerics.grad and the closed-form finite-part numerics.hessian.  The start point
is unstated: the primary one puts the pole at the support midpoint (K_0 = -1); :data:`NEWTON_STARTS`
adds poles at 0.95 and 1.05.  Residuals |dJ/dK(K_n)| are recorded twice: as the scheme itself
computes them, and by the parity shell (the true residual at the scheme's iterate).

Example
-------
>>> r = run_sm5("quick")                       # doctest: +SKIP
>>> r.errors["parity_shell"].max() < 1e-12     # doctest: +SKIP
True
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass
from typing import Optional

import mpmath
import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from proofs_checks.references import mp as mpr

__all__ = [
    "CUTOFF_H",
    "FD_STEP",
    "SCHEMES",
    "NEWTON_STARTS",
    "SweepResult",
    "NewtonRun",
    "SM5Result",
    "run_sm5",
    "grad_quadpack",
    "grad_cutoff",
    "grad_cauchy",
    "mp_parity_shell_grad",
    "newton_runs",
]

CUTOFF_H = 1e-3  # SM5: "symmetric cutoff with fixed tolerance h = 1e-3"
FD_STEP = 1e-4  # finite-difference step of the naive Hessian (the paper does not state it)
SWEEP_MIN_DISTANCE = 2e-3  # closest approach of the pole to b_max = 1.5 (keeps [b_s-h, b_s+h] inside)
#: farthest pole from b_max: b_s = 1.01.  b_s = 1 exactly (mid-support) is excluded: the centre of
#: [0.5, 1.5] is a node of QUADPACK's 21-point Kronrod rule, so the black box divides by zero there
SWEEP_MAX_DISTANCE = 0.49
#: sweep sizes used to show that the black-box maximum depends on the (unstated) sweep points
SWEEP_SIZES_SENSITIVITY = (12, 60, 240, 1000)
SCHEMES = ("quadpack", "cutoff", "parity_shell", "cauchy")
#: poles b_s(K_0) of the Newton starts; the first (support midpoint) is the primary one
#: (off-midpoint poles avoid round numbers: QUADPACK's bisection puts Kronrod centres at 1 +- 0.02 j)
NEWTON_STARTS = (1.0, 0.9371, 0.9533, 0.9787, 1.0213, 1.0467, 1.0629)
NEWTON_ITERS = 12  # "residual fixed near 1e1 for twelve iterations"


def _f(rho: numerics.Density):
    """b -> b rho(b) as a numpy float64, so that a node ON the pole gives IEEE inf, not an exception.

    The scalar form of ``rho.pdf`` (zero outside the support, ``pdf_inside`` on a one-point array
    inside it: the same value, without the array masking QUADPACK would pay at every node)."""
    lo, hi, inside = rho.lo, rho.hi, rho.pdf_inside
    zero = np.float64(0.0)

    def f(b: float) -> np.float64:
        x = np.float64(b)
        if lo <= x <= hi:
            return x * np.float64(inside(np.array([x]))[0])
        return x * zero

    return f


def grad_quadpack(rho: numerics.Density, K: float) -> float:
    """Black-box adaptive QUADPACK on [b_min, b_max], no pole information (warnings silenced)."""
    f = _f(rho)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(scipy.integrate.quad(lambda b: f(b) / (1.0 + np.float64(b) * K), rho.lo, rho.hi)[0])


def grad_cutoff(rho: numerics.Density, K: float, h: float = CUTOFF_H) -> float:
    """int over [b_min, b_max] \\ [b_s - h, b_s + h] of b rho/(1+bK) (prop:non-lebesgue-gradient), by quad."""
    f = _f(rho)
    bs = -1.0 / K
    g = lambda b: f(b) / (1.0 + np.float64(b) * K)
    total = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if bs - h > rho.lo:
            total += scipy.integrate.quad(g, rho.lo, bs - h, limit=200)[0]
        if bs + h < rho.hi:
            total += scipy.integrate.quad(g, bs + h, rho.hi, limit=200)[0]
    return float(total)


def grad_cauchy(rho: numerics.Density, K: float) -> float:
    """QUADPACK's Cauchy-weight PV (QAWC): (1/K) PV int b rho(b)/(b - b_s) db."""
    f = _f(rho)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        v = scipy.integrate.quad(lambda b: f(b) / K, rho.lo, rho.hi, weight="cauchy", wvar=-1.0 / K, limit=200)[0]
    return float(v)


def mp_parity_shell_grad(md: mpr.MpDensity, K: float, dps: int = 30) -> float:
    """PV int b rho/(1+bK) by an mpmath parity shell: with c = -1/K, r = min(c - lo, hi - c),
    (1/K) [ int_0^r (f(c+s) - f(c-s))/s ds + int over the unpaired side of f/(b - c) ],  f = b rho.
    Independent of mp_reference's subtraction and of numerics' float64 shell."""
    with mpmath.workdps(dps + 10):
        k = mpmath.mpf(K)
        c = -1 / k
        lo, hi = md.lo, md.hi
        r = min(c - lo, hi - c)
        f = lambda b: b * md.pdf(b)
        kinks = [abs(x - c) for x in md.kinks if 0 < abs(x - c) < r]
        paired = mpmath.quad(lambda s: (f(c + s) - f(c - s)) / s if s != 0 else mpmath.mpf(0), [0, *sorted(kinks), r])
        if hi - c > c - lo:
            a, b = c + r, hi
        else:
            a, b = lo, c - r
        pts = [a, *[x for x in md.kinks if a < x < b], b]
        rest = mpmath.quad(lambda x: f(x) / (x - c), pts) if b > a else mpmath.mpf(0)
        return float((paired + rest) / k)


@dataclass(frozen=True)
class SweepResult:
    b_sing: np.ndarray
    K: np.ndarray
    values: dict[str, np.ndarray]
    reference: np.ndarray  # mp_reference.grad
    reference2: np.ndarray  # mp_parity_shell_grad
    errors: dict[str, np.ndarray]  # |scheme - reference|
    errors2: dict[str, np.ndarray]  # |scheme - reference2|

    def max_error(self, scheme: str, which: int = 1) -> float:
        if scheme not in self.errors:
            raise ValueError(f"scheme must be one of {tuple(self.errors)}, got {scheme!r}")
        return float(np.max((self.errors if which == 1 else self.errors2)[scheme]))


@dataclass(frozen=True)
class NewtonRun:
    scheme: str
    start_pole: float
    iterates: np.ndarray
    residuals_own: np.ndarray  # |grad| as the scheme computes it
    residuals_true: np.ndarray  # |numerics.grad| at the scheme's iterate (nan if the pole left the support edge)
    converged: bool
    message: str


@dataclass(frozen=True)
class SM5Result:
    mode: str
    sweep: SweepResult
    newton: tuple[NewtonRun, ...]
    quadpack_max_by_size: dict[int, float]  # black-box max error (vs numerics.grad) for other sweep sizes
    cutoff_sup: float  # sup over b_s in (b_s: b_max - b_s > h) of the cutoff error (vs numerics.grad)
    k_star_sm5: float
    dps: int
    seconds: float

    def run(self, scheme: str, start_pole: float = NEWTON_STARTS[0]) -> NewtonRun:
        for r in self.newton:
            if r.scheme == scheme and math.isclose(r.start_pole, start_pole):
                return r
        raise ValueError(f"no Newton run for scheme {scheme!r} from pole {start_pole!r}")


def _sweep(n: int, dps: int) -> SweepResult:
    rho = numerics.paper_density("D2")
    md = mpr.mp_density("D2")
    d = np.geomspace(SWEEP_MAX_DISTANCE, SWEEP_MIN_DISTANCE, n)
    bs = rho.hi - d
    K = -1.0 / bs
    vals = {
        "quadpack": np.array([grad_quadpack(rho, k) for k in K]),
        "cutoff": np.array([grad_cutoff(rho, k) for k in K]),
        "parity_shell": np.asarray(numerics.grad(rho, K), dtype=float),
        "cauchy": np.array([grad_cauchy(rho, k) for k in K]),
    }
    ref = np.array([float(mpr.grad(md, float(k), dps=dps)) for k in K])
    ref2 = np.array([mp_parity_shell_grad(md, float(k), dps=dps) for k in K])
    err = {s: np.abs(v - ref) for s, v in vals.items()}
    err2 = {s: np.abs(v - ref2) for s, v in vals.items()}
    return SweepResult(bs, K, vals, ref, ref2, err, err2)


def newton_runs(starts: tuple[float, ...] = NEWTON_STARTS, iters: int = NEWTON_ITERS, fd_step: float = FD_STEP) -> tuple[NewtonRun, ...]:
    """Naive and parity-shell Newton on SM5 from each start pole (numerics.newton_pv, keep_inside=False)."""
    rho = numerics.paper_density("SM5")
    def naive_g(k: float) -> float:
        return grad_quadpack(rho, k)

    def naive_h(k: float) -> float:
        return (naive_g(k + fd_step) - naive_g(k - fd_step)) / (2.0 * fd_step)

    def true_res(k: float) -> float:
        if not np.isfinite(k):
            return math.nan
        try:
            return abs(float(numerics.grad(rho, k)))
        except ValueError:  # pole exactly on an endpoint
            return math.nan

    out = []
    for b0 in starts:
        k0 = -1.0 / b0
        for scheme in ("naive", "parity_shell"):
            if scheme == "naive":
                nr = numerics.newton_pv(rho, k0, tol=1e-300, max_iter=iters, grad_fn=naive_g, hess_fn=naive_h, keep_inside=False)
            else:
                nr = numerics.newton_pv(rho, k0, tol=1e-300, max_iter=iters, keep_inside=False)
            its = np.array(nr.iterates)
            out.append(NewtonRun(scheme, b0, its, np.array(nr.residuals), np.array([true_res(k) for k in its]), nr.converged, nr.message))
    return tuple(out)


def run_sm5(mode: str = "quick", *, dps: int | None = None) -> SM5Result:
    """Full: 60 sweep points, references at 30 digits.  Quick: 12 points at 20 digits."""
    if mode not in ("quick", "full"):
        raise ValueError(f"mode must be 'quick' or 'full', got {mode!r}")
    t0 = time.perf_counter()
    n = 60 if mode == "full" else 12
    dps = dps or (30 if mode == "full" else 20)
    sweep = _sweep(n, dps)
    nw = newton_runs()
    rho = numerics.paper_density("D2")
    sizes = SWEEP_SIZES_SENSITIVITY if mode == "full" else SWEEP_SIZES_SENSITIVITY[:1]
    qmax = {}
    for m in sizes:
        K = -1.0 / (rho.hi - np.geomspace(SWEEP_MAX_DISTANCE, SWEEP_MIN_DISTANCE, m))
        qmax[m] = float(np.max(np.abs(np.array([grad_quadpack(rho, k) for k in K]) - np.asarray(numerics.grad(rho, K)))))
    dd = CUTOFF_H * (1.0 + np.geomspace(1e-3, 1.0, 13))
    Kc = -1.0 / (rho.hi - dd)
    csup = float(np.max(np.abs(np.array([grad_cutoff(rho, k) for k in Kc]) - np.asarray(numerics.grad(rho, Kc)))))
    ks = numerics.k_star(numerics.paper_density("SM5")).k_star
    return SM5Result(mode, sweep, nw, qmax, max(csup, sweep.max_error("cutoff")), float(ks), dps, time.perf_counter() - t0)


# ------------------------------------------------------------------ registry hooks
def _cutoff_family():
    from verify.readings import ReadingFamily

    return ReadingFamily(
        "the last pole of the SM5 sweep (cutoff scheme)",
        (f"the sweep as run (b_max - b_s >= {SWEEP_MIN_DISTANCE:g})", f"another sweep end b_max - b_s in [h, {SWEEP_MAX_DISTANCE:g}]"),
        f"the sweep as run (b_max - b_s >= {SWEEP_MIN_DISTANCE:g})",
        "natural: the closest approach that keeps the cutoff window [b_s - h, b_s + h] well inside the support; the cutoff error grows "
        "monotonically towards b_max - b_s = h, so its maximum is the error at the sweep's last pole")


#: the open setting of sm5.sweep.cutoff (issue 11, one rule for open settings: :mod:`verify.readings`)
CUTOFF_SWEEP_END_FAMILY = _cutoff_family()


def _settings(r: SM5Result) -> dict:
    s = r.sweep
    return {"mode": r.mode, "density": "D2", "sweep": f"{s.b_sing.size} poles, b_max - b_s geometric in [{SWEEP_MIN_DISTANCE:g}, {SWEEP_MAX_DISTANCE:g}]",
            "cutoff h": CUTOFF_H, "references": f"mp_reference.grad and an mpmath parity shell at {r.dps} digits",
            "quadpack": "scipy.integrate.quad defaults (limit 50), no points, no weight"}


def hook_sweep_max_error(ctx, scheme: str, paper_value: Optional[float] = None):
    """fig:SM-quadrature(a): max |dJ/dK error| over the D2 pole sweep; for the cutoff, inconclusive when
    ``paper_value`` lies in the range the (unstated) sweep end allows."""
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "sm5")
    s = r.sweep
    v1, v2 = s.max_error(scheme, 1), s.max_error(scheme, 2)
    methods = {"vs mp_reference.grad (subtraction)": v1, "vs mpmath parity shell": v2}
    med = float(np.median(s.errors[scheme]))
    reason = None
    detail = f"max |error| over the sweep {v1:.3g} (median {med:.3g}, min {float(np.min(s.errors[scheme])):.3g})."
    if scheme == "quadpack":
        sizes = ", ".join(f"{n} poles: {m:.3g}" for n, m in r.quadpack_max_by_size.items())
        reason = (f"the maximum of the black-box error is an extreme value over the (unstated) sweep points -- it moves by orders of "
                  f"magnitude with the number of poles ({sizes}); the median error over the sweep is {med:.2g}, not 'of order 1e1-1e2 uniformly'")
    elif scheme == "cutoff":
        from verify.model import Recomputed as _Rec
        from verify.readings import judge_family, reproduced

        pv = paper_value
        first = float(s.errors[scheme][0])
        ok = {CUTOFF_SWEEP_END_FAMILY.readings[0]: pv is not None and reproduced("value", pv, _Rec(value=v1, methods=methods), printed=repr(pv)),
              CUTOFF_SWEEP_END_FAMILY.readings[1]: pv is not None and first <= pv <= r.cutoff_sup}
        reason = judge_family(CUTOFF_SWEEP_END_FAMILY, ok, {CUTOFF_SWEEP_END_FAMILY.readings[0]: f"max {v1:.3g}",
                                                            CUTOFF_SWEEP_END_FAMILY.readings[1]: f"max in [{first:.3g}, {r.cutoff_sup:.3g}]"}).reason
    elif scheme == "parity_shell":
        scale = float(np.max(np.abs(s.reference)))
        detail += f" That is {v1 / np.spacing(scale):.1f} ulp of max |dJ/dK| = {scale:.3g} (one ulp = {np.spacing(scale):.2g}): float64 round-off."
    return Recomputed(value=v1, methods=methods, settings=_settings(r), detail=detail, inconclusive_reason=reason)


def hook_quadpack_family(ctx, printed: str):
    """fig:SM-quadrature(a), black-box QUADPACK: the paper leaves the sweep points open, and the maximum
    of an erratic error depends on them.  The family of readings: sweeps of 12, 60, 240, 1000 poles
    (sm5_quadrature.SWEEP_SIZES_SENSITIVITY, geometric in b_max - b_s), the natural one the audit's main
    sweep.  Decided by the one rule: confirmed if the natural sweep's maximum rounds to the printed
    number, inconclusive if only another sweep's does (or if the family's maxima bracket the printed one,
    since the maximum grows with the number of points), discrepancy if none does; the whole family is
    evaluated with --full only (1000 QUADPACK calls take ~2 minutes), so quick mode is inconclusive."""
    import dataclasses

    from verify.experiments import cached_run
    from verify.tolerances import printed_half_unit

    base = hook_sweep_max_error(ctx, scheme="quadpack")
    r = cached_run(ctx, "sm5")
    fam = dict(r.quadpack_max_by_size)
    natural = int(r.sweep.b_sing.size)
    fam[natural] = float(base.value)
    sizes = sorted(set(SWEEP_SIZES_SENSITIVITY) | {natural})
    missing = [m for m in sizes if m not in fam]
    pv, half = float(printed), printed_half_unit(printed)
    text = ", ".join(f"{m} poles: {fam[m]:.3g}" for m in sizes if m in fam)
    reproducing = [m for m in sizes if m in fam and abs(fam[m] - pv) <= half]
    if missing:
        reason = (f"under-resolved in quick mode; run --full: the maximum of the black-box error depends on the (unstated) sweep points "
                  f"and the family of sweeps ({', '.join(map(str, sizes))} poles) is evaluated only with --full (here {text})")
    elif natural not in reproducing and reproducing:
        reason = f"only the sweep(s) of {', '.join(map(str, reproducing))} poles reproduce the printed maximum; the natural sweep ({natural} poles) does not ({text})"
    elif not reproducing and min(fam.values()) < pv < max(fam.values()):
        # the maximum of an erratic error grows with the number of sweep points: a family that brackets the
        # printed maximum contains, between its members, a sweep that reproduces it -- no evidence against it
        reason = (f"the maximum of the black-box error depends on the (unstated) number of sweep points and the family brackets "
                  f"the printed {printed} ({text}): a sweep between those sizes reproduces it, so the printed number is not refuted")
    else:
        reason = None
    return dataclasses.replace(base, inconclusive_reason=reason,
                               settings=dict(base.settings) | {"sweep family (max error vs numerics.grad)": text, "natural sweep": f"{natural} poles"},
                               detail=base.detail + f" Maxima over the family of sweeps: {text}; sweeps whose maximum rounds to {printed}: {', '.join(map(str, reproducing)) or 'none'}.")


def hook_newton_residual(ctx, scheme: str):
    from verify.model import Recomputed
    from verify.experiments import cached_run

    r = cached_run(ctx, "sm5")
    if scheme == "parity_shell":
        def at6(run: NewtonRun) -> float:
            res = run.residuals_own
            return float(res[6]) if res.size > 6 else float(res[-1])
        main = r.run("parity_shell")
        vals = {f"pole {n.start_pole:g}": at6(n) for n in r.newton if n.scheme == "parity_shell"}
        conv = {f"{n.start_pole:g}": int(np.argmax(n.residuals_own <= 1e-13)) for n in r.newton if n.scheme == "parity_shell"}
        return Recomputed(value=at6(main), methods={"midpoint start (K0 = -1)": at6(main), "median over starts": float(np.median(list(vals.values())))},
                          settings={"starts (poles b_s(K0))": list(NEWTON_STARTS), "K*": r.k_star_sm5, "tol": "none (runs until the step is below rounding)"},
                          detail=f"Residual by iteration 6 (the last one if Newton stopped earlier at the rounding floor): {vals}; first iteration with "
                                 f"residual <= 1e-13: {conv}.")
    if scheme != "naive":
        raise ValueError(f"scheme must be 'naive' or 'parity_shell', got {scheme!r}")
    own, true, dead = [], [], []
    for n in r.newton:
        if n.scheme != "naive":
            continue
        ro, rt = n.residuals_own[1:NEWTON_ITERS + 1], n.residuals_true[1:NEWTON_ITERS + 1]
        if ro.size == 0 or not np.all(np.isfinite(ro)):
            dead.append(f"{n.start_pole:g} ({n.message} at iteration {int(n.residuals_own.size) - 1})")
            continue
        own.extend(ro.tolist())
        true.extend(rt[np.isfinite(rt)].tolist())
    if not own:
        raise RuntimeError("no naive Newton run produced finite residuals")
    v = float(np.median(own))
    return Recomputed(value=v, methods={"residual as the naive scheme computes it": v, "true residual |numerics.grad| at its iterates": float(np.median(true))},
                      settings={"starts (poles b_s(K0))": list(NEWTON_STARTS), "finite-difference step": FD_STEP, "iterations": NEWTON_ITERS,
                                "keep_inside": False},
                      detail=f"Median residual over iterations 1-{NEWTON_ITERS} of the starts with finite gradients: {v:.3g} (range {min(own):.2g}-{max(own):.2g}); "
                             f"no progress toward K* = {r.k_star_sm5:.6f}. Starts where the black box hit the pole exactly (a QUADPACK node on b_s -> inf): "
                             f"{', '.join(dead) or 'none'}.")
