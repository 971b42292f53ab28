"""The figures ``verify --figures DIR`` writes: one explicit table of (name, function), each with its claims.

Each function is ``fn(ctx: AuditContext, outdir) -> list of paths``; it runs (or reuses, through
the context's cache) the computation its figure shows.  :data:`FIGURE_CLAIMS` names, per figure, the
claim-id patterns it illustrates: :func:`write_figures` with ``--claim`` writes only the figures of
the selected claims, with a tqdm progress bar (:func:`verify.progress.bar`).  Importing this module
imports matplotlib.

Example
-------
>>> [name for name, _ in FIGURES]
['experiments', 'beyond.zeroth_order', 'regularizations']
>>> [name for name, _ in selected_figures(["fig:plugin.gap_ratio.D2"])]
['experiments.plugin']
"""

from __future__ import annotations

import fnmatch
import sys
from pathlib import Path
from typing import Any, Callable, Optional, Sequence

from verify.beyond import regularization, zeroth_order_accuracy
from verify.experiments import figures as experiment_figures

__all__ = ["FIGURES", "FIGURE_CLAIMS", "selected_figures", "write_figures"]

#: (name, fn(ctx, outdir)): section 6 / SM5 figures, the zeroth-order comparison, the regularizations
FIGURES: tuple[tuple[str, Callable[..., Any]], ...] = (
    ("experiments", experiment_figures.write_all),
    ("beyond.zeroth_order", zeroth_order_accuracy.write_figures),
    ("regularizations", regularization.write_figures),
)

#: one entry per PNG: (name, fn(ctx, outdir), claim-id patterns it illustrates)
_SINGLE: tuple[tuple[str, Callable[..., Any], tuple[str, ...]], ...] = tuple(
    (f"experiments.{key}", experiment_figures.writer(key), pats) for key, pats in experiment_figures.FIGURE_CLAIMS.items()
) + (
    ("beyond.zeroth_order", zeroth_order_accuracy.write_figures, ("sec5.1.*",)),
    ("regularizations", regularization.write_figures, ("sec5.6.why_regularization*", "sec1.2.risk_sensitive*")),
)
FIGURE_CLAIMS: dict[str, tuple[str, ...]] = {name: pats for name, _, pats in _SINGLE}


def selected_figures(claim_ids: Optional[Sequence[str]]) -> list[tuple[str, Callable[..., Any]]]:
    """The figures illustrating at least one of ``claim_ids`` (all of them for None)."""
    if claim_ids is None:
        return [(n, f) for n, f, _ in _SINGLE]
    return [(n, f) for n, f, pats in _SINGLE if any(fnmatch.fnmatchcase(c, p) for c in claim_ids for p in pats)]


def write_figures(ctx: Any, outdir: str | Path, claim_ids: Optional[Sequence[str]] = None, progress: bool = True) -> int:
    """Write the figures of the selected claims into ``outdir``: 0, or 2 if one failed (its error on stderr)."""
    from verify.progress import bar

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    jobs = selected_figures(claim_ids)
    if not jobs:
        print("verify: --figures: no figure illustrates the selected claims; none written", file=sys.stderr)
        return 0
    code = 0
    pb = bar(jobs, desc="verify --figures", unit="figure", enabled=progress)
    for name, fn in pb:
        pb.set_postfix_str(name, refresh=False)
        try:
            fn(ctx, out)
        except Exception as exc:
            print(f"verify: figure {name!r} failed: {type(exc).__name__}: {exc}", file=sys.stderr)
            code = 2
    return code
