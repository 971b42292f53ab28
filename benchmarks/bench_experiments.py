"""Wall time of every experiment at the paper's full scale, vectorized over seeds vs one seed at a time.

    python -m benchmarks.bench_experiments [--mode full|quick] [--loop-seeds 2] [--parallel]

For each seeded experiment (variance, sgd, plugin) the full run (all seeds at once) is timed, then
the same experiment with ``vectorized=False`` (one seed at a time, identical numbers) on
``--loop-seeds`` seeds, extrapolated linearly to the full seed count; the ratio of the two is
printed from the same invocation.  SM5 and SM6 are deterministic (no seeds): only their time is
printed.  ``--parallel`` also times :func:`verify.experiments.run_all` with 2 worker processes
(what ``verify --full`` does).
"""

from __future__ import annotations

import argparse
import time

from verify.experiments import plugin_rates, run_all, sgd_rate, sm5_quadrature, sm6_auxiliary, variance


def _time(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mode", default="full", choices=("full", "quick"))
    ap.add_argument("--loop-seeds", type=int, default=2, help="seeds run one at a time for the extrapolated baseline")
    ap.add_argument("--parallel", action="store_true", help="also time run_all with 2 worker processes")
    a = ap.parse_args(argv)
    m, k = a.mode, a.loop_seeds
    rows = []
    specs = [
        ("variance (fig:variance)", variance.variance_settings(m).n_seeds,
         lambda: variance.run_variance(m, 0), lambda: variance.run_variance(m, 0, n_seeds=k, vectorized=False)),
        ("sgd (fig:sgd-rate, SM6)", sgd_rate.sgd_settings(m).n_seeds,
         lambda: sgd_rate.run_sgd(m, 0), lambda: sgd_rate.run_sgd(m, 0, n_seeds=k, vectorized=False)),
        ("plugin (fig:plugin)", plugin_rates.plugin_settings(m).n_seeds,
         lambda: plugin_rates.run_plugin(m, 0), lambda: plugin_rates.run_plugin(m, 0, n_seeds=k, vectorized=False)),
    ]
    total = 0.0
    for name, ns, full, loop in specs:
        tv = _time(full)
        tl = _time(loop) * ns / k
        total += tv
        rows.append((name, tv, tl, tl / tv))
    for name, fn in (("sm5 (fig:SM-quadrature)", lambda: sm5_quadrature.run_sm5(m)), ("sm6 (kink, basin)", lambda: sm6_auxiliary.run_sm6(m))):
        tv = _time(fn)
        total += tv
        rows.append((name, tv, float("nan"), float("nan")))
    print(f"mode = {m}; one-seed-at-a-time times extrapolated from {k} seeds")
    print(f"{'experiment':28s} {'vectorized [s]':>15s} {'one seed at a time [s]':>23s} {'ratio':>7s}")
    for name, tv, tl, r in rows:
        print(f"{name:28s} {tv:15.1f} {tl:23.1f} {r:7.2f}")
    print(f"{'total (sequential)':28s} {total:15.1f}")
    if a.parallel:
        tp = _time(lambda: run_all(m, 0, workers=2))
        print(f"{'total (run_all, 2 workers)':28s} {tp:15.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
