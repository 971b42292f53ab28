"""Wall time of the section-6 algorithm drivers (numerics.algorithms).

    python -m benchmarks.bench_algorithms [--seeds 60] [--iters 120000]

* Robbins--Monro, density known (section 6 "Density-known sample complexity"): ``--seeds`` runs x
  ``--iters`` iterations at mini-batch 1 with the fast paired estimator, per paper density, and the
  same with the library estimator ``lambda B, K: paired_psi(B, K, eps, rho)`` on 2000 iterations
  (its per-call validation is what the fast estimator removes; both give bit-identical values);
* Algorithm 2 on D2 at eta = 2e-3 with the section-6 constants (KDE build per run + iteration phase).

Prints seconds; the machine load (os.getloadavg) is printed beside them because the times scale with it.
"""

from __future__ import annotations

import argparse
import os
import time

import numerics
from numerics.algorithms import Algorithm2Constants, algorithm2, paired_estimator, robbins_monro
from numerics.estimators import paired_psi
from numerics.streams import DirectStream


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=60)
    ap.add_argument("--iters", type=int, default=120000)
    a = ap.parse_args()
    print(f"load average: {os.getloadavg()}")
    for name in ("D1", "D2", "D3", "D4"):
        rho = numerics.paper_density(name)
        ks = numerics.k_star(rho).k_star
        mu0 = numerics.local_constants(rho, 0.14).mu0
        t0 = time.perf_counter()
        robbins_monro(DirectStream(rho, 1, n_seeds=a.seeds), paired_estimator(rho, 1e-5), ks + 0.05, mu0, 0.14, ks, a.iters)
        t1 = time.perf_counter()
        robbins_monro(DirectStream(rho, 1, n_seeds=a.seeds), lambda B, K, r=rho: paired_psi(B, K, 1e-5, r), ks + 0.05,
                      mu0, 0.14, ks, 2000)
        t2 = time.perf_counter()
        print(f"{name}: RM {a.seeds} seeds x {a.iters} its, fast estimator: {t1 - t0:.2f} s "
              f"({(t1 - t0) / a.iters * 1e6:.1f} us/it); library paired_psi: {(t2 - t1) / 2000 * 1e6:.1f} us/it")
    rho = numerics.paper_density("D2")
    c = numerics.local_constants(rho, 0.14)
    t0 = time.perf_counter()
    r = algorithm2(2e-3, DirectStream(rho, 3, n_seeds=a.seeds), Algorithm2Constants.section6(c, support=rho.support),
                   k0=c.k_star + 0.05, record=False)
    print(f"D2 Algorithm 2, eta = 2e-3, {a.seeds} runs: {time.perf_counter() - t0:.2f} s "
          f"(n1 = {r.params.n1}, N = {r.params.N}, n* = {r.params.n_star})")


if __name__ == "__main__":
    main()
