"""One claim per check of the proofs_checks suites (identities, exponents, asymptotics, Arb, proof steps).

Each suite of :data:`proofs_checks.suites.SUITES` (callables returning a CheckResult or a list of
them) yields one claim per callable, id ``checks.<suite>.<callable name without 'check_'>``, ref
``<module>.<callable name>: <first docstring line>``; the whole suite runs once per audit (in a
background process when possible, see :func:`verify.claims._sources.prefetch`).
"""

from __future__ import annotations

from proofs_checks.suites import SUITES, quick_undecided
from verify.claims import _sources as src
from verify.model import AuditContext, Claim, Recomputed

__all__ = ["claims", "SUITES"]


def _one(module: str, index: int):
    def recompute(ctx: AuditContext) -> Recomputed:
        res = src.suite_results(ctx, module)[index]
        if isinstance(res, str):
            raise RuntimeError(res)
        rs = res if isinstance(res, list) else [res]
        failed = [r for r in rs if not r.passed]
        methods = {}
        for r in rs[:6]:
            methods[f"{r.name} reference ({str(r.method)[:120]})"] = r.reference if isinstance(r.reference, (int, float, str)) else str(r.reference)
            methods[f"{r.name} value"] = r.value if isinstance(r.value, (int, float, str)) else str(r.value)
            for label, v in getattr(r, "independent", ()):  # second methods outside numerics (their label names the source)
                methods[f"{r.name} {label}"] = v
        if failed:
            det = " ".join(f"{r.name} [{r.ref}]: {r.detail or r.reason} (error {r.error}, tolerance {r.tolerance})." for r in failed[:3])
            free = [r.undecided for r in failed if r.undecided]
            reason = free[0] if len(free) == len(failed) else None  # every failure is at a free constant
            return Recomputed(value=False, methods=methods, passed=False, detail=f"{len(failed)}/{len(rs)} failed. {det}",
                              inconclusive_reason=reason)
        meth = "; ".join(sorted({str(r.method) for r in rs}))[:300]
        reason = None
        if quick_undecided(module, index, ctx.mode):
            from verify.readings import QUICK_UNDER_RESOLVED

            reason = f"{QUICK_UNDER_RESOLVED} (this check ran on D2 only; the full audit runs it on D1-D3)"
        return Recomputed(value=True, methods=methods, passed=True, detail=f"{len(rs)} check(s) passed ({meth}).", inconclusive_reason=reason)

    return recompute


def claims() -> list[Claim]:
    out: list[Claim] = []
    for mod, fns in SUITES.items():
        for i, fn in enumerate(fns):
            name = fn.__name__.removeprefix("check_")
            doc = (fn.__doc__ or "").strip().splitlines()
            ref = f"{fn.__module__}.{fn.__name__}" + (f": {doc[0].strip()}" if doc else "")
            out.append(Claim(id=f"checks.{mod}.{name}", ref=ref, statement=(doc[0].strip() if doc else f"proofs_checks.suites[{mod}] check {name} passes."),
                             kind="identity", section="checks", recompute=_one(mod, i), prefetch=(mod,)))
    return out
