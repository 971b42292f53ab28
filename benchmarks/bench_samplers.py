"""Cost per sample of every channel family's sampler against ``numpy.random.Generator.random``.

    python -m benchmarks.bench_samplers [--n 10000000]

For D1 (uniform), D2 (Beta), D3 (truncated normal), D4 (triangular) and a user callable
(:func:`numerics.channel.from_callable`, a quadratic pdf without a sampler of its own), ``n``
samples are drawn; the ratio is (sampler time) / (``rng.random(n)`` time), both the best of a few
repetitions in the same run, so that another process on the machine cannot decide the ratio.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from numerics import paper_density
from numerics.channel.from_callable import from_callable

__all__ = ["densities", "run", "main"]


def densities():
    """(label, Density) of every family benchmarked."""
    user = from_callable(lambda b: 1.5 * (1.0 - (2.0 * (b - 1.0)) ** 2), 0.5, 1.5, name="quadratic (callable)")
    return [(f"{n} ({paper_density(n).family})", paper_density(n)) for n in ("D1", "D2", "D3", "D4")] + [("callable", user)]


def _timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def run(n: int = 10_000_000, repeat: int = 5, seed: int = 0) -> list[tuple[str, float, float]]:
    """[(label, seconds per sample, ratio to Generator.random)]: the reference and the sampler timed
    alternately ``repeat`` times per family, the best of each kept."""
    rows = []
    for label, rho in densities():
        rng = np.random.default_rng(np.random.SeedSequence(seed))
        rho.sample(rng, 1000)  # warm-up (a lazily built table)
        t_ref = t = math.inf
        for _ in range(repeat):
            t_ref = min(t_ref, _timed(lambda: rng.random(n)))
            t = min(t, _timed(lambda: rho.sample(rng, n)))
        rows.append((label, t / n, t / t_ref))
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=float, default=1e7, help="samples per draw (default 1e7)")
    a = ap.parse_args(argv)
    rows = run(int(a.n))
    print(f"{'family':28s} {'ns/sample':>10s} {'x Generator.random':>19s}")
    for label, per, ratio in rows:
        print(f"{label:28s} {per * 1e9:10.2f} {ratio:19.2f}")
    print(f"maximum ratio: {max(r for _, _, r in rows):.2f} (target <= 5)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
