"""The paper's experiments (section 6 figures, SM5, SM6), each as an entry point returning data.

Modules: :mod:`~verify.experiments.variance` (fig:variance), :mod:`~verify.experiments.sgd_rate`
(fig:sgd-rate, SM6 raw iterate), :mod:`~verify.experiments.plugin_rates` (fig:plugin),
:mod:`~verify.experiments.sm5_quadrature` (fig:SM-quadrature), :mod:`~verify.experiments.sm6_auxiliary`
(SM6 kink handling, basin sweep), :mod:`~verify.experiments.stats` (slopes, bootstrap, IQR) and
:mod:`~verify.experiments.figures` (the PNGs; registers the figure hooks).

Each experiment has a ``quick`` mode (the default audit: fewer seeds/samples, documented in its
settings) and a ``full`` mode at the paper's scale.  :func:`cached_run` shares one run per
(experiment, mode, seed) between the claims of an audit.  :func:`paper_value` reads, at run time,
what the registry says the paper prints for a hook call -- so that a hook can tell whether an
unstated choice changes the verdict, without any paper number written here.
"""

from __future__ import annotations

import importlib
from typing import Any, Optional

__all__ = ["EXPERIMENTS", "cached_run", "paper_value", "covers"]

#: experiment name -> (module, entry point)
EXPERIMENTS: dict[str, tuple[str, str]] = {
    "variance": ("verify.experiments.variance", "run_variance"),
    "sgd": ("verify.experiments.sgd_rate", "run_sgd"),
    "plugin": ("verify.experiments.plugin_rates", "run_plugin"),
    "sm5": ("verify.experiments.sm5_quadrature", "run_sm5"),
    "sm6": ("verify.experiments.sm6_auxiliary", "run_sm6"),
}
_SEEDED = ("variance", "sgd", "plugin")


def cached_run(ctx: Any, name: str) -> Any:
    """The result of experiment ``name`` for ``ctx.mode`` / ``ctx.seed``, computed once per context."""
    if name not in EXPERIMENTS:
        raise ValueError(f"name must be one of {sorted(EXPERIMENTS)}, got {name!r}")
    mod, fn = EXPERIMENTS[name]

    def run() -> Any:
        f = getattr(importlib.import_module(mod), fn)
        return f(ctx.mode, seed=ctx.seed) if name in _SEEDED else f(ctx.mode)

    return ctx.cached(("verify.experiments", name, ctx.mode, ctx.seed), run)


_PAPER: dict[tuple, Any] = {}


def paper_value(hook_name: str, *args: Any) -> Optional[float]:
    """The registry's paper_value of the claim whose recompute calls ``hook_name(ctx, *args)``
    (None if there is none or it is not a number)."""
    if not _PAPER:
        from verify.registry import all_claims

        for c in all_claims():
            name = getattr(c.recompute, "hook_name", None)
            if name is not None:
                _PAPER.setdefault((name, tuple(getattr(c.recompute, "hook_args", ()))), c.paper_value)
        _PAPER.setdefault(("__loaded__", ()), None)
    v = _PAPER.get((hook_name, tuple(args)))
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def covers(interval: tuple[float, float], value: Optional[float]) -> Optional[bool]:
    """Whether ``value`` lies in the closed ``interval`` (None when there is no value)."""
    if value is None:
        return None
    return bool(interval[0] <= value <= interval[1])
