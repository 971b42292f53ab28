"""benchmarks.bench_core.referee: where numerics and the QUADPACK loop disagree, the mpmath reference says which is off."""

from __future__ import annotations

import numpy as np

import numerics
from benchmarks.bench_core import referee, referee_lines


def test_the_referee_blames_the_method_that_is_off() -> None:
    rho = numerics.paper_density("D4")
    K = np.array([-1.0 / 0.9999728780113013])  # a pole 2.7e-5 from D4's kink: QUADPACK's worst gain in the benchmark
    for qty, fn in (("grad", numerics.grad), ("hessian", numerics.hessian)):
        good = np.asarray(fn(rho, K), dtype=float)
        bad = good * (1 + 1e-9)
        ((pole, e_good, e_bad),) = referee("D4", qty, K, good, bad)
        assert pole == 0.9999728780113013
        assert e_good < 1e-14 < 5e-10 < e_bad  # numerics' value agrees with mpmath; the perturbed one does not
        ((_, e1, e2),) = referee("D4", qty, K, bad, good)  # the sides are kept apart
        assert e1 > 5e-10 > 1e-14 > e2
    (line,) = referee_lines(((1.0, 2e-15, 3e-13),))
    assert line == "pole 1: numerics 2.0e-15, QUADPACK 3.0e-13 from mpmath (30 digits)"
