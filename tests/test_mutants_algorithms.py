"""Exact boundaries and documented behaviour of numerics.algorithms' input checks and parameter rules
(the survivors of tools/mutate.py in numerics/algorithms/checks.py and density_known.py).

Every expected value is a closed form of the docstrings / the paper's parameter rules re-typed here,
or a documented error; the tests use tiny inputs (no long runs).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import numerics
from numerics.algorithms import checks
from numerics.algorithms import algorithm1
from numerics.streams import ClosedLoopStream, DirectStream

D2 = numerics.paper_density("D2")


# ------------------------------------------------------------------ checks.py
def test_sample_support_given_or_rho_or_none():
    """sample_support: the given support (checked), else rho's support, else None."""
    assert checks.sample_support((0.25, 2.0), None) == (0.25, 2.0)
    assert checks.sample_support(None, D2) == D2.support == (0.5, 1.5)
    assert checks.sample_support(None, None) is None


def test_check_k0_interval_is_closed():
    """k0 in the closed N_delta = [lo, hi]: both end points are accepted, the next floats are not."""
    lo, hi = -1.0, -0.8
    assert np.array_equal(checks.check_k0([lo, hi], 2, (lo, hi), None), [lo, hi])
    above = math.nextafter(hi, 0.0)
    with pytest.raises(ValueError, match=rf"k0 must lie in N_delta = \[-1.0, -0.8\], got {above!r}"):
        checks.check_k0(above, 1, (lo, hi), None)
    below = math.nextafter(lo, -2.0)
    with pytest.raises(ValueError, match=rf"got {below!r}"):
        checks.check_k0([below], 1, (lo, hi), None)


def test_check_k0_names_the_first_gain_outside():
    with pytest.raises(ValueError, match=r"got -0.5$"):
        checks.check_k0([-0.9, -0.5, -0.3], 3, (-1.0, -0.8), None)


def test_check_k0_cost_zero_is_outside_K_stab(monkeypatch):
    """K_stab = {J < 0} is open: a gain with J(K) = 0 exactly is refused (def:stab_reg)."""
    monkeypatch.setattr(checks, "cost", lambda rho, k: np.where(np.asarray(k) == -0.5, 0.0, -1.0))
    assert np.array_equal(checks.check_k0([-0.9, -0.7], 2, None, D2), [-0.9, -0.7])
    with pytest.raises(ValueError, match=r"k0 = -0.5 is outside the stabilizing region .* J\(-0.5\) = 0.0 >= 0"):
        checks.check_k0([-0.9, -0.5], 2, None, D2)


def test_check_k0_real_cost_boundary():
    """J(K) > 0 for K far beyond the pole region of D2 (K = -3: |1 + K b| >= 0.5 ... 3.5) is refused."""
    with pytest.raises(ValueError, match=r"k0 = -3.0 is outside the stabilizing region"):
        checks.check_k0(-3.0, 1, None, D2)


def test_block_iterations_default_and_limits():
    """DirectStream: DEFAULT_BLOCK_SAMPLES // batch iterations (at least 1); gain-dependent streams: 1."""
    direct = DirectStream(D2, 0)
    assert checks.DEFAULT_BLOCK_SAMPLES == 4096  # the documented block: 4096 iterations at mini-batch 1
    assert checks.block_iterations(direct, None, 1) == 4096
    assert checks.block_iterations(direct, None, 3) == 4096 // 3
    assert checks.block_iterations(direct, None, 4097) == 1  # batch above the block -> 1, not 0
    loop = ClosedLoopStream(D2, 2.0, -0.9, 0)
    assert checks.block_iterations(loop, None, 1) == 1
    assert checks.block_iterations(loop, 1, 1) == 1  # block = 1 is allowed for a gain-dependent stream
    with pytest.raises(ValueError, match=r"block must be 1 for a gain-dependent stream .* got block = 2"):
        checks.block_iterations(loop, 2, 1)
    assert checks.block_iterations(direct, 7, 5) == 7


def test_validated_block_shape_message():
    with pytest.raises(ValueError, match=r"stream.draw\(6\) returned shape \(5,\), expected \(6,\)"):
        checks.validated_block(np.ones(5), 1, 2, 3, False, None)
    with pytest.raises(ValueError, match=r"expected \(2, 6\)"):
        checks.validated_block(np.ones((2, 5)), 2, 3, 2, True, None)
    out = checks.validated_block(np.arange(12.0).reshape(2, 6), 2, 3, 2, True, None)
    assert out.shape == (2, 3, 2) and out[1, 2, 1] == 11.0


def _fake_constants(sigma_sq):
    return SimpleNamespace(delta=0.14, mu0=5.0, L0=30.0, cb_bar_sup=5.0, sigma_star_sq=sigma_sq, k_star=-0.9276935052366928)


def test_default_max_samples_is_1e8():
    """The default guard refuses n* N > 10^8 per run (DEFAULT_MAX_SAMPLES), before any sampling.

    At eta = 0.01, mu0 = 5, L0 = 30, delta = 0.14: n* = ceil(6 log(3 * 30 * 0.14^2 / 0.02)) = 27 and
    N = ceil(3 sigma^2 / (2 * 5 * 0.01)) = ceil(30 sigma^2).
    """
    assert checks.DEFAULT_MAX_SAMPLES == 10**8
    sig = 3703704.0 / 30.0 - 1e-6  # N = 3703704 -> n* N = 100000008 > 1e8
    n = int(math.ceil(3.0 * sig / (2.0 * 5.0 * 0.01)))
    assert n == 3703704 and 27 * n == 100000008
    with pytest.raises(ValueError, match=r"needs n\* N = 27 x 3703704 = 1.000e\+08 samples .* above max_samples = 1.000e\+08"):
        algorithm1(D2, 0.01, object(), delta=0.14, k0=-0.9, constants=_fake_constants(sig))
