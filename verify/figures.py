"""The figures ``verify --figures DIR`` writes: one explicit table of (name, function).

Each function is ``fn(ctx: AuditContext, outdir) -> list of paths``; it runs (or reuses, through
the context's cache) the computation its figure shows.  Importing this module imports matplotlib.

Example
-------
>>> [name for name, _ in FIGURES]
['experiments', 'beyond.zeroth_order', 'regularizations']
"""

from __future__ import annotations

from typing import Any, Callable

from verify.beyond import regularization, zeroth_order_accuracy
from verify.experiments import figures as experiment_figures

__all__ = ["FIGURES"]

#: (name, fn(ctx, outdir)): section 6 / SM5 figures, the zeroth-order comparison, the regularizations
FIGURES: tuple[tuple[str, Callable[..., Any]], ...] = (
    ("experiments", experiment_figures.write_all),
    ("beyond.zeroth_order", zeroth_order_accuracy.write_figures),
    ("regularizations", regularization.write_figures),
)
