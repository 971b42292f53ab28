"""Input checks shared by the algorithms of :mod:`numerics.algorithms` (and the zeroth-order baseline).

Every check raises a ``ValueError`` naming the argument, its value and the valid range.

>>> nbhd(-0.9, 0.14)
(-1.04, -0.76)
>>> nbhd(-0.1, 0.2)
Traceback (most recent call last):
...
ValueError: N_delta = [-0.30000000000000004, 0.1] must not contain K = 0 (valid range: delta < |k_center| = 0.1)
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

from numerics.channel import Density
from numerics.estimators.checks import check_in_support, support_pair
from numerics.objective import cost
from numerics.streams import DirectStream
from numerics.validation import check_gain, check_int_at_least, check_positive

__all__ = [
    "DEFAULT_BLOCK_SAMPLES",
    "DEFAULT_MAX_SAMPLES",
    "nbhd",
    "stream_density",
    "sample_support",
    "n_runs",
    "check_k0",
    "check_L0",
    "block_iterations",
    "validated_block",
    "draw_phase",
]

#: samples drawn per stream call for direct streams (the block is this many samples, in iterations
#: rounded down; 4096 iterations at mini-batch 1 -- 2 MB per block for 60 seeds)
DEFAULT_BLOCK_SAMPLES = 4096
#: default guard on n* N (samples per run) for Algorithms 1/2: beyond this the run is refused with the numbers
DEFAULT_MAX_SAMPLES = 10**8


def nbhd(k_center: float, delta: float) -> tuple[float, float]:
    """N_delta = [k_center - delta, k_center + delta] (lem:uniform-PL-constant), validated."""
    kc = float(check_gain(k_center, "k_center"))
    d = check_positive("delta", delta)
    lo, hi = kc - d, kc + d
    if lo <= 0.0 <= hi:
        raise ValueError(f"N_delta = [{lo!r}, {hi!r}] must not contain K = 0 (valid range: delta < |k_center| = {abs(kc)!r})")
    return lo, hi


def stream_density(stream: Any) -> Optional[Density]:
    """The density a stream samples from, if it exposes one (None otherwise)."""
    rho = getattr(stream, "rho", None)
    if rho is None:  # ClosedLoopStream keeps its DirectStream privately
        rho = getattr(getattr(stream, "_direct", None), "rho", None)
    return rho if isinstance(rho, Density) else None


def sample_support(support: Any, rho: Optional[Density]) -> Optional[tuple[float, float]]:
    """The support the samples are validated against: ``support`` (checked) if given, else rho's (None if unknown)."""
    return support_pair(support) if support is not None else (rho.support if rho is not None else None)


def n_runs(stream: Any) -> tuple[int, bool]:
    """(number of runs, batched?) of a GainStream; an unbatched stream is one run."""
    if not (hasattr(stream, "draw") and hasattr(stream, "set_gain") and hasattr(stream, "samples_used")):
        raise ValueError(f"stream must be a GainStream (draw, set_gain, samples_used), got {type(stream).__name__}")
    n = getattr(stream, "n_seeds", None)
    return (1, False) if n is None else (int(n), True)


def check_k0(k0: Any, m: int, interval: Optional[tuple[float, float]], rho: Optional[Density], name: str = "k0") -> np.ndarray:
    """k0 broadcast to one gain per run, inside N_delta (unless ``interval`` is None) and, when rho is
    known, inside the stabilizing region K_stab = {J < 0}."""
    k = check_gain(k0, name)
    try:
        k = np.array(np.broadcast_to(k, (m,)), dtype=float)
    except ValueError as exc:
        raise ValueError(f"{name} must be a scalar or have shape ({m},) (one gain per run), got shape {k.shape}") from exc
    if interval is not None:
        lo, hi = interval
        bad = (k < lo) | (k > hi)
        if np.any(bad):
            raise ValueError(f"{name} must lie in N_delta = [{lo!r}, {hi!r}], got {float(k[bad][0])!r}")
    if rho is not None:
        J = np.atleast_1d(cost(rho, np.unique(k)))
        if np.any(J >= 0.0):
            kb = float(np.unique(k)[J >= 0.0][0])
            raise ValueError(
                f"{name} = {kb!r} is outside the stabilizing region K_stab = {{K: J(K) < 0}} (def:stab_reg): "
                f"J({kb!r}) = {float(J[J >= 0.0][0])!r} >= 0"
            )
    return k


def check_L0(L0: Any) -> float:
    """The smoothness constant L0 of N_delta: finite and > 0 (inf when a pole of N_delta sits on a kink)."""
    try:
        x = float(L0)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"L0 must be a real number, got {L0!r}") from exc
    if math.isinf(x):
        raise ValueError(
            "L0 = inf: the finite-part Hessian is unbounded on N_delta (a pole of N_delta sits on a kink of rho, "
            "e.g. D4 at K = -1), so the step 1/L0 and n* of Algorithms 1/2 are undefined "
            "(valid range: finite L0 > 0; shrink delta so N_delta avoids the kink)"
        )
    return check_positive("L0", x)


def block_iterations(stream: Any, block: Optional[int], batch: int) -> int:
    """Iterations served per ``stream.draw``: many for a DirectStream, 1 for a gain-dependent stream."""
    direct = isinstance(stream, DirectStream)
    if block is None:
        return max(1, DEFAULT_BLOCK_SAMPLES // batch) if direct else 1
    b = check_int_at_least("block", block, 1)
    if b > 1 and not direct:
        raise ValueError(
            f"block must be 1 for a gain-dependent stream ({type(stream).__name__}: its samples are simulated at the "
            f"current gain, which changes every iteration); got block = {b} (valid range: 1)"
        )
    return b


def validated_block(B: Any, m: int, nb: int, batch: int, batched: bool, support: Optional[tuple[float, float]]) -> np.ndarray:
    """A stream's draw of nb mini-batches as shape (m, nb, batch), checked finite and inside the support."""
    arr = np.asarray(B, dtype=float)
    want = (m, nb * batch) if batched else (nb * batch,)
    if arr.shape != want:
        raise ValueError(f"stream.draw({nb * batch}) returned shape {arr.shape}, expected {want}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("B (samples) must be finite (valid range: the support [b_min, b_max]); the stream returned NaN/inf")
    return check_in_support(arr, support).reshape(m, nb, batch)


def draw_phase(stream: Any, n: int, m: int, batched: bool, support: tuple[float, float]) -> np.ndarray:
    """n samples per run (shape (m, n)): the density-estimation phase of the plug-in algorithms."""
    return validated_block(stream.draw(n), m, 1, n, batched, support)[:, 0, :]
