"""Timings of the binned-FFT KDE against direct summation (section 5.6, par:compute-complexity).

Run ``python -m benchmarks.bench_kde [--orders 2 4] [--queries 1000000] [--json]``.

For n1 = 10^4, 10^5, 10^6 draws a D2 sample (seeded), uses the Algorithm-2
bandwidth, and prints, from one run each:

* setup: time of ``kde(...)`` (sort, linear binning, FFT table: O(n1 log n1 + G log G));
* binned: time of ``pdf`` + ``dpdf`` at ``--queries`` uniform query points;
* exact: the windowed direct sum ``pdf_exact`` + ``dpdf_exact`` (<= O(n1) per query),
  timed on a subset and extrapolated linearly to ``--queries``;
* naive: the full O(n1)-per-query double sum over all samples (the "naive KDE"
  of par:compute-complexity), timed on a few queries and extrapolated;
* the ratios exact/binned and naive/binned, and the measured max binned-vs-exact
  error on the timed subset (relative to the max).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from numerics import paper_density
from numerics.kde import algorithm2_bandwidth, kde

SIZES = (10_000, 100_000, 1_000_000)
#: elements (queries x samples) timed for the extrapolated direct sums: keeps each run ~1 s
_EXACT_WORK = 3e7
_NAIVE_WORK = 2e7


def _naive(est, q: np.ndarray) -> np.ndarray:
    """Full double sum over all n1 samples (no window), chunked."""
    x, h, k = est.sample, est.h, est.kernel
    out = np.empty(q.size)
    step = max(1, int(2**22 // x.size))
    for i in range(0, q.size, step):
        out[i : i + step] = k((q[i : i + step, None] - x[None, :]) / h).sum(axis=1) / (x.size * h)
    return out


def run(orders: tuple[int, ...], n_queries: int, seed: int = 2026, sizes: tuple[int, ...] = SIZES, rtol: float = 1e-6) -> list[dict]:
    rows = []
    d2 = paper_density("D2")
    root = np.random.SeedSequence(seed)
    for s in orders:
        for n1, child in zip(SIZES, root.spawn(len(SIZES))):
            if n1 not in sizes:
                continue
            rng = np.random.default_rng(child)
            x = d2.sample(rng, n1)
            h = algorithm2_bandwidth(x, s)
            t0 = time.perf_counter()
            est = kde(x, h, s, rtol=rtol)
            t_setup = time.perf_counter() - t0
            q = rng.uniform(d2.lo, d2.hi, n_queries)
            t0 = time.perf_counter()
            pb, db = est.pdf_and_dpdf(q)  # one cell look-up per query for both
            t_binned = time.perf_counter() - t0
            window = max(1.0, 2 * h * n1 * 1.5)
            m = int(min(n_queries, max(20, _EXACT_WORK / window)))
            t0 = time.perf_counter()
            pe, de = est.pdf_exact(q[:m]), est.dpdf_exact(q[:m])
            t_exact = (time.perf_counter() - t0) * n_queries / m
            mn = int(min(n_queries, max(5, _NAIVE_WORK / n1)))
            t0 = time.perf_counter()
            pn = _naive(est, q[:mn])
            t_naive = (time.perf_counter() - t0) * n_queries / mn * 2  # x2: pdf and dpdf
            rows.append(
                dict(
                    s=s,
                    n1=n1,
                    h=h,
                    M=est.points_per_bandwidth,
                    grid_cells=est.n_cells,
                    setup_s=t_setup,
                    binned_s=t_binned,
                    binned_per_query_s=t_binned / n_queries,
                    exact_extrapolated_s=t_exact,
                    exact_queries_timed=m,
                    naive_extrapolated_s=t_naive,
                    naive_queries_timed=mn,
                    ratio_exact_over_binned=t_exact / t_binned,
                    ratio_naive_over_binned=t_naive / t_binned,
                    pdf_rel_err=float(np.max(np.abs(pb[:m] - pe)) / np.max(pe)),
                    dpdf_rel_err=float(np.max(np.abs(db[:m] - de)) / np.max(np.abs(de))),
                    naive_vs_exact=float(np.max(np.abs(pn - pe[:mn])) / np.max(pe)),
                )
            )
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.bench_kde", description=__doc__.splitlines()[0])
    ap.add_argument("--orders", type=int, nargs="+", default=[2], help="kernel orders s (even)")
    ap.add_argument("--queries", type=float, default=1e6, help="number of query points (default 1e6)")
    ap.add_argument("--json", action="store_true", help="print JSON (sorted keys) instead of a table")
    args = ap.parse_args(argv)
    rows = run(tuple(args.orders), int(args.queries))
    if args.json:
        print(json.dumps(rows, sort_keys=True, indent=1))
        return 0
    nq = int(args.queries)
    print(f"D2 sample, Algorithm-2 bandwidth, {nq} queries (pdf + dpdf); exact/naive extrapolated from a timed subset")
    hdr = (f"{'s':>2} {'n1':>8} {'h':>7} {'M':>6} {'cells':>7} {'setup[s]':>9} {'binned[s]':>9} {'per-q[ns]':>9} "
           f"{'exact[s]':>9} {'naive[s]':>9} {'ex/bin':>8} {'nv/bin':>8} {'pdf err':>8} {'dpdf err':>8}")
    print(hdr)
    for r in rows:
        print(f"{r['s']:>2} {r['n1']:>8} {r['h']:7.4f} {r['M']:>6} {r['grid_cells']:>7} {r['setup_s']:9.3f} "
              f"{r['binned_s']:9.3f} {r['binned_per_query_s'] * 1e9:9.0f} {r['exact_extrapolated_s']:9.1f} "
              f"{r['naive_extrapolated_s']:9.1f} {r['ratio_exact_over_binned']:8.0f} {r['ratio_naive_over_binned']:8.0f} "
              f"{r['pdf_rel_err']:8.1e} {r['dpdf_rel_err']:8.1e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
