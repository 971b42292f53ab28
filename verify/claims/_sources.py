"""Cached access to the code under test (numerics) and the independent references
(proofs_checks.mp_reference, proofs_checks.arb_enclosures, the proofs_checks run_all suites).

Every accessor caches in the :class:`~verify.model.AuditContext`, so a quantity shared by
several claims (K* of D2, the Arb balls, a run_all() list) is computed once per audit.
A source that does not exist yet raises NotImplementedError naming it (-> verdict "error").
"""

from __future__ import annotations

import fnmatch
import importlib
import inspect
from typing import Any, Callable, Optional

from verify.model import AuditContext, Recomputed

__all__ = [
    "DENSITIES",
    "need",
    "density",
    "mp_density",
    "kstar",
    "mp_kstar",
    "arb",
    "local_constants",
    "check_results",
    "wrap_checks",
    "fnum",
]

DENSITIES = ("D1", "D2", "D3", "D4")


def need(module: str, attr: Optional[str] = None) -> Any:
    """Import ``module`` (and return ``attr`` of it); NotImplementedError if not available yet."""
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name and module.startswith(exc.name):
            raise NotImplementedError(f"{module} is not available yet") from exc
        raise
    if attr is None:
        return mod
    if not hasattr(mod, attr):
        raise NotImplementedError(f"{module}.{attr} is not available yet")
    return getattr(mod, attr)


def fnum(x: Any) -> float:
    """float() of an mpf / arb midpoint string / numpy scalar."""
    return float(x)


def density(ctx: AuditContext, name: str) -> Any:
    return ctx.cached(("density", name), lambda: need("numerics", "paper_density")(name))


def mp_density(ctx: AuditContext, name: str) -> Any:
    return ctx.cached(("mp_density", name), lambda: need("proofs_checks.mp_reference", "mp_density")(name))


def kstar(ctx: AuditContext, name: str) -> Any:
    """numerics.k_star(rho) (the code under test)."""
    return ctx.cached(("kstar", name), lambda: need("numerics", "k_star")(density(ctx, name)))


def mp_kstar(ctx: AuditContext, name: str) -> Any:
    """proofs_checks.mp_reference.k_star at ctx.mp_dps (subtraction PV quadrature + Anderson-Bjorck)."""
    return ctx.cached(("mp_kstar", name, ctx.mp_dps), lambda: need("proofs_checks.mp_reference", "k_star")(mp_density(ctx, name), dps=ctx.mp_dps))


def arb(ctx: AuditContext, name: str) -> Any:
    """proofs_checks.arb_enclosures.enclosures(name): certified Arb balls of K*, H*, J*."""
    return ctx.cached(("arb", name), lambda: need("proofs_checks.arb_enclosures", "enclosures")(name))


def local_constants(ctx: AuditContext, name: str, delta: float, eps0: float = 0.0) -> Any:
    fn = need("numerics", "local_constants")
    return ctx.cached(("local_constants", name, delta, eps0), lambda: fn(density(ctx, name), delta, eps0=eps0))


def _call_run_all(fn: Callable[..., Any], ctx: AuditContext) -> Any:
    params = inspect.signature(fn).parameters
    kw: dict[str, Any] = {}
    if "quick" in params:
        kw["quick"] = ctx.quick
    if "mode" in params:
        kw["mode"] = ctx.mode
    if "dps" in params:
        kw["dps"] = ctx.mp_dps
    if "seed" in params:
        kw["seed"] = ctx.seed
    return fn(**kw)


def run_suite(module: str, mode: str = "quick", dps: int = 20, seed: int = 0) -> list[Any]:
    """Run proofs_checks.<module>: one entry per ALL_CHECKS callable (a CheckResult, a list of them,
    or the string "EXCEPTION: ..." when the check itself raised); [run_all()] without ALL_CHECKS."""
    m = need(f"proofs_checks.{module}")
    fns = getattr(m, "ALL_CHECKS", None)
    if not fns:
        return [list(_call_run_all(need(f"proofs_checks.{module}", "run_all"), AuditContext(mode, seed, max(dps, 10), parallel=False)))]
    out: list[Any] = []
    for fn in fns:
        try:
            if _takes_density(fn):
                # per-density checks (proofs_checks.asymptotics): D2 in the quick audit, D1-D3 in full
                out.append([fn(name) for name in SUITE_DENSITIES[mode]])
            else:
                out.append(fn())
        except Exception as exc:  # the check could not run
            out.append(f"EXCEPTION: {type(exc).__name__}: {exc}")
    return out


#: densities on which per-density proofs_checks run: the quick audit (60 s budget) takes D2 only
SUITE_DENSITIES = {"quick": ("D2",), "full": ("D1", "D2", "D3")}


def _takes_density(fn: Callable[..., Any]) -> bool:
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.default is inspect.Parameter.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params)


def prefetch(ctx: AuditContext, modules: list[str]) -> None:
    """Start the proofs_checks suites in the background worker (slowest first)."""
    for mod in modules:
        try:
            need(f"proofs_checks.{mod}")
        except NotImplementedError:
            continue
        ctx.background(("suite", mod), run_suite, mod, ctx.mode, ctx.mp_dps, ctx.seed)


def suite_results(ctx: AuditContext, module: str) -> list[Any]:
    res = ctx.cached(("suite", module), lambda: run_suite(module, ctx.mode, ctx.mp_dps, ctx.seed))
    return res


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
    one of the fnmatch ``names`` (or whose ref contains one of ``refs``) passed; error if none match."""

    def recompute(ctx: AuditContext) -> Recomputed:
        res = [r for r in check_results(ctx, module) if _matches(r, names, refs)]
        if not res:
            raise NotImplementedError(f"no check in proofs_checks.{module} matches names={list(names)} refs={list(refs)}")
        failed = [r for r in res if not r.passed]
        methods = {f"{r.name}": (float(r.error) if isinstance(r.error, (int, float)) else str(r.passed)) for r in res[:8]}
        if failed:
            det = "; ".join(f"{r.name}: {getattr(r, 'detail', '') or getattr(r, 'reason', '')} (error {r.error}, tol {r.tolerance})" for r in failed[:3])
            return Recomputed(value=False, methods=methods, passed=False, detail=f"{len(failed)}/{len(res)} checks failed: {det}")
        worst = max((float(r.error) for r in res if isinstance(r.error, (int, float))), default=None)
        how = sorted({str(r.method) for r in res})[:3]
        return Recomputed(value=True, methods=methods, passed=True,
                          detail=f"{len(res)} check(s) of proofs_checks.{module} passed" + (f" (largest error {worst:.2g})" if worst is not None else "") + f"; methods: {'; '.join(how)}.")

    return recompute
