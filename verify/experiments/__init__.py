"""The paper's experiments (section 6 figures, SM5, SM6), each as an entry point returning data.

Modules: :mod:`~verify.experiments.variance` (fig:variance), :mod:`~verify.experiments.sgd_rate`
(fig:sgd-rate, SM6 raw iterate), :mod:`~verify.experiments.plugin_rates` (fig:plugin),
:mod:`~verify.experiments.sm5_quadrature` (fig:SM-quadrature), :mod:`~verify.experiments.sm6_auxiliary`
(SM6 kink handling, basin sweep), :mod:`~verify.experiments.stats` (slopes, bootstrap, IQR) and
:mod:`~verify.experiments.figures` (the PNGs, listed in :data:`verify.figures.FIGURES`).

Each experiment has a ``quick`` mode (the default audit: fewer seeds/samples, documented in its
settings) and a ``full`` mode at the paper's scale.  :func:`cached_run` shares one run per
(experiment, mode, seed) between the claims of an audit.  The ``hook_*`` functions of each module
are the recomputes of the claims of :mod:`verify.claims`; a claim whose verdict may turn on a
setting the paper leaves unstated passes its paper value (``paper_value=``), without any paper
number written here: the hook evaluates the setting's documented family of readings and applies
the one rule of :mod:`verify.readings` (the natural reading decides; only when it fails and another
reading reproduces the printed value is the claim inconclusive).  Claims measured outside the
paper's regime (quick-mode ranges, capped schedules) are inconclusive with that reason.
"""

from __future__ import annotations

import importlib
from typing import Any, Optional

__all__ = ["EXPERIMENTS", "PARALLEL_WORKERS", "cached_run", "prefetch", "run_all", "covers"]

#: worker processes for the full-scale runs (the brief's machine has 2 cores)
PARALLEL_WORKERS = 2
#: longest first, so that the pool stays busy (full mode, 2 cores: plugin 42 s, sm5 19 s, sgd 14 s,
#: variance 8 s, sm6 1 s of CPU)
_ORDER = ("plugin", "sm5", "sgd", "variance", "sm6")

#: experiment name -> (module, entry point)
EXPERIMENTS: dict[str, tuple[str, str]] = {
    "variance": ("verify.experiments.variance", "run_variance"),
    "sgd": ("verify.experiments.sgd_rate", "run_sgd"),
    "plugin": ("verify.experiments.plugin_rates", "run_plugin"),
    "sm5": ("verify.experiments.sm5_quadrature", "run_sm5"),
    "sm6": ("verify.experiments.sm6_auxiliary", "run_sm6"),
}
_SEEDED = ("variance", "sgd", "plugin")


def _run_one(name: str, mode: str, seed: int) -> Any:
    mod, fn = EXPERIMENTS[name]
    f = getattr(importlib.import_module(mod), fn)
    return f(mode, seed=seed) if name in _SEEDED else f(mode)


def _key(name: str, mode: str, seed: int) -> tuple:
    return ("verify.experiments", name, mode, seed)


def run_all(mode: str, seed: int = 0, workers: int = PARALLEL_WORKERS) -> dict[str, Any]:
    """Every experiment, in ``workers`` processes (1 = sequentially in this process).  A failed
    experiment maps to its exception."""
    if workers <= 1:
        out: dict[str, Any] = {}
        for n in _ORDER:
            try:
                out[n] = _run_one(n, mode, seed)
            except Exception as exc:  # reported per experiment
                out[n] = exc
        return out
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=workers) as pool:
        futs = {n: pool.submit(_run_one, n, mode, seed) for n in _ORDER}
        res = {}
        for n, f in futs.items():
            try:
                res[n] = f.result()
            except Exception as exc:
                res[n] = exc
        return res


def prefetch(ctx: Any, names: tuple[str, ...] = _ORDER) -> None:
    """Start the experiments ``names`` (default: every one) of ``ctx.mode`` / ``ctx.seed`` in the context's background workers
    (:meth:`~verify.model.AuditContext.background`), longest first; a later :func:`cached_run` waits
    for its own run only.  The audit calls it in full mode before the suites start, so the
    paper-scale runs share the two workers with the proofs_checks suites while the other claims
    run; a no-op when the context is not parallel."""
    for n in names:
        if n not in EXPERIMENTS:
            raise ValueError(f"names must be drawn from {sorted(EXPERIMENTS)}, got {n!r}")
        ctx.background(_key(n, ctx.mode, ctx.seed), _run_one, n, ctx.mode, ctx.seed)


def cached_run(ctx: Any, name: str) -> Any:
    """The result of experiment ``name`` for ``ctx.mode`` / ``ctx.seed``, computed once per context.

    Started by :func:`prefetch`: waits for that run.  Otherwise, in full mode, the first request
    runs ALL experiments in :data:`PARALLEL_WORKERS` processes (the paper-scale runs take minutes
    each) and caches every result."""
    if name not in EXPERIMENTS:
        raise ValueError(f"name must be one of {sorted(EXPERIMENTS)}, got {name!r}")
    key = _key(name, ctx.mode, ctx.seed)
    if ctx.mode == "full" and key not in ctx.cache and not ctx.started(key) and PARALLEL_WORKERS > 1:
        for n, res in run_all(ctx.mode, ctx.seed).items():
            k = _key(n, ctx.mode, ctx.seed)
            if k not in ctx.cache:
                ctx.cache[k] = ("exc", res) if isinstance(res, Exception) else ("ok", res)
    return ctx.cached(key, lambda: _run_one(name, ctx.mode, ctx.seed))


def covers(interval: tuple[float, float], value: Optional[float]) -> Optional[bool]:
    """Whether ``value`` lies in the closed ``interval`` (None when there is no value)."""
    if value is None:
        return None
    return bool(interval[0] <= value <= interval[1])
