"""SM5 'Newton-on-PV' residuals with the true residual of the same iterates by the mpmath reference (issue 11 point 8).

:func:`verify.experiments.sm5_quadrature.hook_newton_residual` reports the residuals |dJ/dK(K_n)| as each scheme
computes them and by numerics.grad at the scheme's iterates.  :func:`hook_newton_residual` adds the true residual
|J'(K_n)| by proofs_checks.references.mp.grad (PV by subtraction of the pole) on SM5 = uniform[0.92, 1.08] at the
same iterates; for the parity shell the judged value is the larger of the scheme's and the mpmath residual at
iteration 6 (a residual "reached" must be reached by the true gradient too).

>>> import math
>>> math.isnan(_true_residual(None, float("inf")))
True
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

__all__ = ["hook_newton_residual"]

_DPS = 15  # digits of the mpmath residual: the residuals judged are >= 1e-16 (the float64 iterate's own rounding)


def _true_residual(md: Any, k: float) -> float:
    """|J'(k)| by mp_reference.grad; nan for a non-finite gain or a pole off the support."""
    from proofs_checks.references import mp as mpr

    if not math.isfinite(k) or not (md.lo < -1 / k < md.hi):
        return math.nan
    return abs(float(mpr.grad(md, float(k), dps=_DPS)))


def hook_newton_residual(ctx: Any, scheme: str) -> Any:
    """sm5.newton.parity_residual / naive_residual with the mpmath true residual (see the module)."""
    from verify.experiments import cached_run, sm5_quadrature
    from verify.experiments.mp_gaps import reference_density

    rec = sm5_quadrature.hook_newton_residual(ctx, scheme)
    r, md = cached_run(ctx, "sm5"), reference_density(ctx, "SM5")
    if scheme == "parity_shell":
        its = r.run("parity_shell").iterates
        mp = _true_residual(md, its[6] if its.size > 6 else its[-1])
        return dataclasses.replace(rec, value=max(float(rec.value), mp),
                                   methods={**rec.methods, "true residual |mp_reference.grad| at iterate 6 (midpoint start)": mp})
    vals = []
    for n in r.newton:  # the iterates whose true residuals the hook's median is over (finite own residuals)
        ro = n.residuals_own[1:sm5_quadrature.NEWTON_ITERS + 1]
        if n.scheme == "naive" and ro.size and np.all(np.isfinite(ro)):
            vals.extend(_true_residual(md, k) for k in n.iterates[1:sm5_quadrature.NEWTON_ITERS + 1])
    return dataclasses.replace(rec, methods={**rec.methods, "true residual |mp_reference.grad| at its iterates": float(np.nanmedian(vals))})
