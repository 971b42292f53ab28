"""Throughput of numerics.grad / numerics.hessian (eps = 0) against a per-gain QUADPACK loop.

    python -m benchmarks.bench_core [--gains 10000] [--baseline-gains 2000]

For each paper density the same gains (poles drawn uniformly inside the support, 1e-3 away
from the ends) are evaluated by the vectorized parity-shell quadrature and by a Python loop of
``scipy.integrate.quad(..., weight="cauchy", wvar=b_sing)`` (QUADPACK QAWC; the pieces without
the pole by plain ``quad``), with fast scalar pdfs written with ``math``.  The Hessian baseline is
eq. (hess_Kstar): the boundary term plus QAWC on g = 2b rho + b^2 rho'.  Both run at
epsabs = 1e-14, epsrel = 1e-13; the printed max difference between the two shows they agree
at that accuracy.  The ratio is (baseline time per gain) / (vectorized time per gain), measured
in the same run; each side is the best of several repetitions (15 vectorized, 3 baseline), so
that another process on the machine cannot decide the ratio.

Where the two differ by more than :data:`AGREEMENT`, a third method decides which one is off: the
mpmath reference of proofs_checks (``proofs_checks.references.mp.grad`` / ``.hessian``, :data:`REFEREE_DPS` digits) at
the :data:`REFEREED` gains of largest difference (:func:`referee`; measured on D4, whose kink is
within 3e-5 of the worst poles: numerics within 4e-15 of mpmath there, QUADPACK 1.2e-13 and 2.3e-13 off).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
import scipy.integrate

import numerics

#: the agreement the two methods are held to (relative to max(1, |value|)), how many of the gains of
#: largest difference the mpmath reference referees when they miss it, and its digits
AGREEMENT = 1e-13
REFEREED = 3
REFEREE_DPS = 30

C3 = 1.0 / (0.3 * math.sqrt(2 * math.pi) * (math.erf(0.5 / (0.3 * math.sqrt(2))) ))


def scalar_pdfs(name):
    """(rho, rho') as fast scalar functions for the QUADPACK baseline."""
    if name == "D1":
        return (lambda b: 1.0), (lambda b: 0.0)
    if name == "D2":
        return (lambda b: 6.0 * (b - 0.5) * (1.5 - b)), (lambda b: 6.0 * (2.0 - 2.0 * b))
    if name == "D3":
        return (lambda b: C3 * math.exp(-((b - 1.0) ** 2) / 0.18)), (lambda b: -(b - 1.0) / 0.09 * C3 * math.exp(-((b - 1.0) ** 2) / 0.18))
    if name == "D4":
        return (lambda b: 4.0 * (b - 0.5) if b < 1.0 else 4.0 * (1.5 - b)), (lambda b: 4.0 if b < 1.0 else -4.0)
    raise ValueError(name)


def pieces(rho):
    return list(zip(rho.breakpoints[:-1], rho.breakpoints[1:]))


def quad_pv(F, rho, bs):
    """PV int F(b)/(b - bs) db over the support, split at the kinks."""
    total = 0.0
    for a, b in pieces(rho):
        if a < bs < b:
            total += scipy.integrate.quad(F, a, b, weight="cauchy", wvar=bs, epsabs=1e-14, epsrel=1e-13, limit=200)[0]
        else:
            total += scipy.integrate.quad(lambda x: F(x) / (x - bs), a, b, epsabs=1e-14, epsrel=1e-13, limit=200)[0]
    return total


def baseline_grad(rho, name, K):
    p, _ = scalar_pdfs(name)
    return np.array([quad_pv(lambda b: b * p(b), rho, -1.0 / k) / k for k in K])


def baseline_hessian(rho, name, K):
    p, dp = scalar_pdfs(name)
    out = []
    for k in K:
        B = (p(rho.hi) * rho.hi**2 / (1 + rho.hi * k) - p(rho.lo) * rho.lo**2 / (1 + rho.lo * k)) / k
        I = -quad_pv(lambda b: 2 * b * p(b) + b * b * dp(b), rho, -1.0 / k) / (k * k)
        out.append(B + I)
    return np.array(out)


def timed(fn, *args, repeat=3):
    best = math.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn(*args)
        best = min(best, time.perf_counter() - t)
    return best, out


def run(gains: int = 10_000, baseline_gains: int = 2_000, seed: int = 0, repeat: tuple[int, int] = (15, 3)) -> list[tuple]:
    """[(density, quantity, vectorized us/gain, loop us/gain, ratio, max rel diff)], D1-D4 x (grad, hessian)."""
    rows = []
    for name in ("D1", "D2", "D3", "D4"):
        rho = numerics.paper_density(name)
        rng = np.random.default_rng(np.random.SeedSequence(seed))
        L = rho.hi - rho.lo
        poles = rng.uniform(rho.lo + 1e-3 * L, rho.hi - 1e-3 * L, gains)
        for c in rho.kinks:  # keep poles off the kink (no finite-part Hessian there)
            poles = np.where(np.abs(poles - c) < 1e-6, poles + 2e-6, poles)
        K = -1.0 / poles
        Kb = K[:baseline_gains]
        for qty, vec, base in (("grad", numerics.grad, baseline_grad), ("hessian", numerics.hessian, baseline_hessian)):
            tv, yv = timed(vec, rho, K, repeat=repeat[0])
            tb, yb = timed(base, rho, name, Kb, repeat=repeat[1])
            per_v = tv / K.size * 1e6
            per_b = tb / Kb.size * 1e6
            rel = np.abs(yv[: Kb.size] - yb) / np.maximum(1.0, np.abs(yb))
            diff = float(np.max(rel))
            worst = np.argsort(rel)[::-1][:REFEREED]
            refereed = referee(name, qty, Kb[worst], yv[worst], yb[worst]) if diff > AGREEMENT else ()
            rows.append((name, qty, per_v, per_b, per_b / per_v, diff, refereed))
    return rows


def referee(name: str, qty: str, K: np.ndarray, numerics_values: np.ndarray,
            quadpack_values: np.ndarray) -> tuple[tuple[float, float, float], ...]:
    """((pole, |numerics - mp|, |QUADPACK - mp|) relative to max(1, |mp|), ...) at the gains ``K``, mp the mpmath
    reference of proofs_checks at :data:`REFEREE_DPS` digits (an independent third method: tanh-sinh with the PV
    by subtraction).

    >>> r = referee("D1", "grad", np.array([-1.0]), np.array([1.0]), np.array([1.0]))
    >>> r[0][0], r[0][1] == r[0][2]
    (1.0, True)
    """
    import mpmath

    from proofs_checks.references import mp as mpr

    md = mpr.mp_density(name)
    fn = mpr.grad if qty == "grad" else mpr.hessian
    out = []
    for k, a, b in zip(K, numerics_values, quadpack_values):
        ref = float(fn(md, mpmath.mpf(float(k)), 0, REFEREE_DPS))
        scale = max(1.0, abs(ref))
        out.append((float(-1.0 / k), abs(float(a) - ref) / scale, abs(float(b) - ref) / scale))
    return tuple(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gains", type=int, default=10_000)
    ap.add_argument("--baseline-gains", type=int, default=2_000, help="gains for the (slow) QUADPACK loop; its time is per gain")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rows = run(args.gains, args.baseline_gains, args.seed)
    print(f"{'density':8s} {'quantity':9s} {'vectorized us/gain':>19s} {'quad loop us/gain':>18s} {'ratio':>7s} {'max |diff|':>11s}")
    for name, qty, per_v, per_b, ratio, diff, refereed in rows:
        print(f"{name:8s} {qty:9s} {per_v:19.3f} {per_b:18.3f} {ratio:7.1f} {diff:11.2e}")
        for line in referee_lines(refereed):
            print("    " + line)
    print(f"minimum ratio over D1-D4: {min(r[4] for r in rows):.1f} (target >= 50)")
    return 0


def referee_lines(refereed: tuple[tuple[float, float, float], ...]) -> list[str]:
    """One line per refereed gain (:func:`referee`)."""
    return [f"pole {pole:.12g}: numerics {e_num:.1e}, QUADPACK {e_quad:.1e} from mpmath ({REFEREE_DPS} digits)"
            for pole, e_num, e_quad in refereed]


if __name__ == "__main__":
    raise SystemExit(main())
