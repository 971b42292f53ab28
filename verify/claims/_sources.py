"""Cached access to the code under test (numerics) and the independent references
(proofs_checks.references.mp, proofs_checks.references.arb, the suites of proofs_checks.suites).

Every accessor caches in the :class:`~verify.model.AuditContext`, so a quantity shared by
several claims (K* of D2, the Arb balls, a suite's results) is computed once per audit.
"""

from __future__ import annotations

import fnmatch
from typing import Any, Callable

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.suites import run_suite
from verify.model import AuditContext, CheckNotFound, Recomputed

__all__ = [
    "DENSITIES",
    "density",
    "mp_density",
    "kstar",
    "mp_kstar",
    "arb",
    "local_constants",
    "prefetch",
    "suite_results",
    "check_results",
    "wrap_checks",
    "fnum",
]

DENSITIES = ("D1", "D2", "D3", "D4")


def _arb_enclosures(name: str) -> Any:
    from proofs_checks.references.arb import enclosures  # python-flint loads only when a claim needs a ball

    return enclosures(name)


def fnum(x: Any) -> float:
    """float() of an mpf / arb midpoint string / numpy scalar."""
    return float(x)


def density(ctx: AuditContext, name: str) -> Any:
    return ctx.cached(("density", name), lambda: numerics.paper_density(name))


def mp_density(ctx: AuditContext, name: str) -> Any:
    return ctx.cached(("mp_density", name), lambda: mpr.mp_density(name))


def kstar(ctx: AuditContext, name: str) -> Any:
    """numerics.k_star(rho) (the code under test)."""
    return ctx.cached(("kstar", name), lambda: numerics.k_star(density(ctx, name)))


def mp_kstar(ctx: AuditContext, name: str) -> Any:
    """proofs_checks.references.mp.k_star at ctx.mp_dps (subtraction PV quadrature + Anderson-Bjorck)."""
    return ctx.cached(("mp_kstar", name, ctx.mp_dps), lambda: mpr.k_star(mp_density(ctx, name), dps=ctx.mp_dps))


def arb(ctx: AuditContext, name: str) -> Any:
    """proofs_checks.references.arb.enclosures(name): certified Arb balls of K*, H*, J*."""
    return ctx.cached(("arb", name), lambda: _arb_enclosures(name))


def local_constants(ctx: AuditContext, name: str, delta: float, eps0: float = 0.0) -> Any:
    fn = numerics.local_constants
    return ctx.cached(("local_constants", name, delta, eps0), lambda: fn(density(ctx, name), delta, eps0=eps0))


def prefetch(ctx: AuditContext, suites: list[str]) -> None:
    """Start the proofs_checks suites in the background worker (in the order given: slowest first)."""
    for suite in suites:
        ctx.background(("suite", suite), run_suite, suite, ctx.mode)


def suite_results(ctx: AuditContext, module: str) -> list[Any]:
    """The entries of :func:`proofs_checks.suites.run_suite` for ``module`` (cached per audit)."""
    return ctx.cached(("suite", module), lambda: run_suite(module, ctx.mode))


def check_results(ctx: AuditContext, module: str) -> list[Any]:
    """Every CheckResult of proofs_checks.<module> (cached, flattened; entries that raised are skipped)."""
    out: list[Any] = []
    for r in suite_results(ctx, module):
        if isinstance(r, list):
            out.extend(r)
        elif not isinstance(r, str):
            out.append(r)
    return out


def _matches(r: Any, names: tuple[str, ...], refs: tuple[str, ...]) -> bool:
    nm = str(getattr(r, "name", ""))
    rf = str(getattr(r, "ref", ""))
    if any(fnmatch.fnmatchcase(nm, p) for p in names):
        return True
    return any(s.lower() in rf.lower() for s in refs)


def wrap_checks(module: str, names: tuple[str, ...] = (), refs: tuple[str, ...] = ()) -> Callable[[AuditContext], Recomputed]:
    """A recompute that passes when every CheckResult of proofs_checks.<module> whose name matches
    one of the fnmatch ``names`` (or whose ref contains one of ``refs``) passed; :class:`~verify.model.CheckNotFound`
    (verdict "error", naming them) if none match."""

    def recompute(ctx: AuditContext) -> Recomputed:
        res = [r for r in check_results(ctx, module) if _matches(r, names, refs)]
        if not res:
            raise CheckNotFound(f"no check in proofs_checks.suites[{module}] matches names={list(names)} refs={list(refs)}")
        failed = [r for r in res if not r.passed]
        methods = {f"{r.name} ({str(r.method)[:120]})": (float(r.error) if isinstance(r.error, (int, float)) else str(r.passed)) for r in res[:8]}
        for r in res[:8]:  # the checks' second methods outside numerics (their label names the source)
            methods.update({f"{r.name} {label}": v for label, v in getattr(r, "independent", ())})
        if failed:
            det = "; ".join(f"{r.name}: {getattr(r, 'detail', '') or getattr(r, 'reason', '')} (error {r.error}, tol {r.tolerance})" for r in failed[:3])
            return Recomputed(value=False, methods=methods, passed=False, detail=f"{len(failed)}/{len(res)} checks failed: {det}")
        worst = max((float(r.error) for r in res if isinstance(r.error, (int, float))), default=None)
        how = sorted({str(r.method) for r in res})[:3]
        return Recomputed(value=True, methods=methods, passed=True,
                          detail=f"{len(res)} check(s) of proofs_checks.suites[{module}] passed" + (f" (largest error {worst:.2g})" if worst is not None else "") + f"; methods: {'; '.join(how)}.")

    return recompute
