"""Every benchmark in one process, ending with one ``RESULT`` line per target of issue 14.

    python -m benchmarks [--skip-audits] [--reports DIR] [--seed 0]

Runs :mod:`benchmarks.bench_core` (principal-value gradient/Hessian against a per-gain QUADPACK
``weight="cauchy"`` loop), :mod:`benchmarks.bench_kde` (binned KDE at n1 = 1e6 against the exact
sum), :mod:`benchmarks.bench_samplers` (every family's sampler against ``Generator.random`` on
1e7 samples) and -- unless ``--skip-audits`` -- the quick and the full audit, each as a
subprocess (``python -m verify [--full] --quiet --json``), timed by wall clock and by the CPU
time of the child.  The last lines are, in this order and measured side by side in this run::

    RESULT pv_min_ratio <value> (target >= 50)
    RESULT kde_queries_per_s <value> (target >= 5000000)
    RESULT sampler_max_ratio <value> (target <= 5)
    RESULT full_audit_s <value> (target <= 60)
    RESULT quick_audit_s <value> (target <= 20)

(an audit skipped prints ``nan``).  A benchmark is a measurement, not a test: nothing here fails
because the machine is slow; the exit status is 0 unless a benchmark itself raised.
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from benchmarks import bench_core, bench_kde, bench_samplers

#: (name, comparison, target) of every RESULT line, in the order printed
TARGETS = (
    ("pv_min_ratio", ">=", 50),
    ("kde_queries_per_s", ">=", 5_000_000),
    ("sampler_max_ratio", "<=", 5),
    ("full_audit_s", "<=", 60),
    ("quick_audit_s", "<=", 20),
)


#: the binned KDE's bound target: the default 1e-6 leaves the derivative ~1.5e-8 off the exact sum at
#: n1 = 1e6; 6e-8 (M ~ 37000 points per bandwidth) brings both errors under the 1e-9 of the target
KDE_RTOL = 6e-8


def _pv() -> float:
    print("== principal-value gradient / Hessian vs QUADPACK weight='cauchy' (bench_core)")
    rows = bench_core.run(gains=10_000, baseline_gains=1_000, repeat=(9, 2))
    for name, qty, per_v, per_b, ratio, diff, refereed in rows:
        print(f"   {name} {qty:8s} {per_v:8.3f} us/gain vs {per_b:8.2f} us/gain  ratio {ratio:7.1f}  max rel diff {diff:.1e}")
        for line in bench_core.referee_lines(refereed):
            print(f"      refereed: {line}")
    bad = [r for r in rows if not r[5] <= bench_core.AGREEMENT]
    if bad:
        print(f"   WARNING: agreement worse than {bench_core.AGREEMENT:g}: {[(r[0], r[1], r[5]) for r in bad]}"
              " (the refereed lines say which method is off)")
    return min(r[4] for r in rows)


def _kde() -> float:
    print(f"== binned KDE, n1 = 1e6, 1e6 pdf + dpdf queries, rtol = {KDE_RTOL:g} (bench_kde)")
    best = 0.0
    for _ in range(3):
        (r,) = bench_kde.run((2,), 1_000_000, sizes=(1_000_000,), rtol=KDE_RTOL)
        best = max(best, 1.0 / r["binned_per_query_s"])
        print(f"   {r['binned_per_query_s'] * 1e9:7.1f} ns/query, setup {r['setup_s']:.3f} s, "
              f"M = {r['M']}, error vs exact: pdf {r['pdf_rel_err']:.1e}, dpdf {r['dpdf_rel_err']:.1e} (relative to the max; target <= 1e-9)")
    return best


def _samplers() -> float:
    print("== samplers, 1e7 samples, x numpy.random.Generator.random (bench_samplers)")
    rows = bench_samplers.run(10_000_000)
    for label, per, ratio in rows:
        print(f"   {label:28s} {per * 1e9:8.2f} ns/sample  x{ratio:6.2f}")
    return max(r[2] for r in rows)


def _audit(full: bool, reports: Path, seed: int) -> float:
    tag = "full" if full else "quick"
    out = reports / f"{tag}.json"
    cmd = [sys.executable, "-m", "verify", *(["--full"] if full else []), "--quiet", "--seed", str(seed), "--json", str(out)]
    print(f"== {tag} audit: {' '.join(cmd[1:])}")
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    print(f"   {proc.stdout.strip()}  (exit {proc.returncode}; wall {wall:.1f} s, CPU {cpu:.1f} s)")
    if proc.returncode == 2:
        print(proc.stderr[-2000:])
    return wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.splitlines()[0])
    ap.add_argument("--skip-audits", action="store_true", help="skip the quick and full audits (their RESULT is nan)")
    ap.add_argument("--reports", default=None, help="directory for the audits' JSON reports (default: a temporary one)")
    ap.add_argument("--seed", type=int, default=0, help="root seed of the audits (default 0)")
    a = ap.parse_args(argv)
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {os.cpu_count()} CPUs; numpy {np.__version__}")
    t0 = time.process_time()
    values = {"pv_min_ratio": _pv(), "kde_queries_per_s": _kde(), "sampler_max_ratio": _samplers()}
    print(f"   (kernels: {time.process_time() - t0:.1f} s CPU in this process)")
    values["full_audit_s"] = values["quick_audit_s"] = math.nan
    if not a.skip_audits:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            reports = Path(a.reports or tmp)
            reports.mkdir(parents=True, exist_ok=True)
            values["full_audit_s"] = _audit(True, reports, a.seed)
            values["quick_audit_s"] = _audit(False, reports, a.seed)
    print(f"load average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    for name, op, target in TARGETS:
        v = values[name]
        txt = f"{v:.0f}" if name == "kde_queries_per_s" and math.isfinite(v) else f"{v:.3g}" if name.endswith("ratio") else f"{v:.1f}"
        print(f"RESULT {name} {txt} (target {op} {target})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
