"""A small AST mutation tester: does some test fail when the code is wrong?

Each mutant changes one node of one module (``+`` <-> ``-``, ``*`` <-> ``/``, a comparison flipped,
a numeric constant changed, an ``if`` condition negated, a ``return`` value dropped).  The tests that
run the mutated line -- read from a per-test coverage map of the whole suite
(:mod:`mutation_coverage`, built once, ``.mutation/coverage.json``) -- then run against it with
``pytest -x``, fastest first.  A mutant is *killed* when one of them fails (or the run times out),
*survives* otherwise; a mutant on a line that no test runs survives without a run ("not covered").

Speed: a parent process imports numpy, scipy, sympy, mpmath, python-flint, matplotlib, hypothesis and
pytest once and forks one child per mutant; the child imports the repository's own packages afresh,
with the mutated module served from memory by an import hook (the working tree is never modified),
and calls ``pytest.main``.  ``-j N`` runs N children at once.

    python tools/mutate.py --all -j 2                  # every module (numerics/ and verify's judges)
    python tools/mutate.py numerics/optimum.py         # every mutant of one module
    python tools/mutate.py numerics/optimum.py --survivors   # re-run only the last run's survivors
    python tools/mutate.py numerics/optimum.py --list  # the mutants, without running them

Results go to ``.mutation/results/<module>.json`` (status of every mutant, with the source's hash);
``--survivors`` re-runs the survivors of that file when the module is unchanged.  Equivalent mutants
(no behavioural change) are listed in ``tools/mutation.toml`` and ``tools/equivalent/*.toml`` (``[equivalent]``: ``"path:line:mutation"
= "why"``; the n-th mutant of one kind on a line is ``...#n``, and ``...#*`` names them all) and are not counted; ``return None`` is not mutated (dropping its value changes nothing).  Tests slower than ``--max-test-seconds`` (default 5 s: the
whole-audit tests) are left out of a mutant's selection unless nothing else runs its line.
"""

from __future__ import annotations

import argparse
import ast
import copy
import hashlib
import json
import os
import sys
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutation_fork import Pool, preload  # noqa: E402

__all__ = ["Mutant", "mutants", "main"]

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "tools" / "mutation.toml"
RESULTS = ROOT / ".mutation" / "results"
#: modules of verify whose mutants --all runs: the judges, tolerances, readings and severity rules
VERDICT_LOGIC = ("verify/judges.py", "verify/tolerances.py", "verify/readings.py", "verify/findings.py", "verify/causes.py")

_BINOP_SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult}
_CMP_SWAP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq, ast.NotEq: ast.Eq}


@dataclass(frozen=True)
class Mutant:
    """One mutation: the node's position in ``ast.walk`` order, its lines, and what it does."""

    index: int
    line: int
    description: str
    end_line: int = 0
    stmt_line: int = 0

    ordinal: int = 1

    def key(self, path: str) -> str:
        """``path:line:mutation``, with ``#n`` for the n-th mutant of that kind on that line (n >= 2)."""
        base = f"{path}:{self.line}:{self.description}"
        return base if self.ordinal == 1 else f"{base}#{self.ordinal}"

    def lines(self) -> set[int]:
        """The source lines whose execution runs the mutated node (for the coverage map)."""
        return set(range(self.line, max(self.line, self.end_line) + 1)) | {self.stmt_line}


def _candidates(tree: ast.AST) -> list[tuple[int, ast.AST, str]]:
    out: list[tuple[int, ast.AST, str]] = []
    for i, node in enumerate(ast.walk(tree)):
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOP_SWAP:
            out.append((i, node, f"{type(node.op).__name__} -> {_BINOP_SWAP[type(node.op)].__name__}"))
        elif isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _CMP_SWAP:
            out.append((i, node, f"{type(node.ops[0]).__name__} -> {_CMP_SWAP[type(node.ops[0])].__name__}"))
        elif isinstance(node, ast.Constant) and type(node.value) in (int, float) and not isinstance(node.value, bool):
            out.append((i, node, f"constant {node.value!r} -> {_bumped(node.value)!r}"))
        elif isinstance(node, ast.If):
            out.append((i, node, "if condition negated"))
        elif isinstance(node, ast.Return) and node.value is not None and not (isinstance(node.value, ast.Constant) and node.value.value is None):
            out.append((i, node, "return value dropped"))
    return out


def _bumped(v: float) -> float:
    return v + 1 if v == 0 or isinstance(v, int) else v * 1.5


def _apply(tree: ast.AST, index: int) -> ast.AST:
    tree = copy.deepcopy(tree)
    for i, node in enumerate(ast.walk(tree)):
        if i != index:
            continue
        if isinstance(node, ast.BinOp):
            node.op = _BINOP_SWAP[type(node.op)]()
        elif isinstance(node, ast.Compare):
            node.ops = [_CMP_SWAP[type(node.ops[0])]()]
        elif isinstance(node, ast.Constant):
            node.value = _bumped(node.value)
        elif isinstance(node, ast.If):
            node.test = ast.UnaryOp(op=ast.Not(), operand=node.test)
        elif isinstance(node, ast.Return):
            node.value = None
        return ast.fix_missing_locations(tree)
    raise IndexError(index)


def _skipped(tree: ast.AST) -> set[int]:
    """ids of nodes that cannot change behaviour when mutated (annotations)."""
    skip: set[int] = set()
    for node in ast.walk(tree):
        for ann in (getattr(node, "annotation", None), getattr(node, "returns", None)):
            if ann is not None:
                skip.update(id(n) for n in ast.walk(ann))
    return skip


def _statement_lines(tree: ast.AST) -> dict[int, int]:
    """id(node) -> first line of the innermost statement holding it."""
    out: dict[int, int] = {}

    def visit(node: ast.AST, stmt_line: int) -> None:
        if isinstance(node, ast.stmt):
            stmt_line = node.lineno
        out[id(node)] = stmt_line
        for child in ast.iter_child_nodes(node):
            visit(child, stmt_line)

    visit(tree, 0)
    return out


def mutants(source: str) -> list[Mutant]:
    """Every mutant of a module's source, in a fixed order."""
    tree = ast.parse(source)
    skip = _skipped(tree)
    stmt = _statement_lines(tree)
    seen: dict[tuple[int, str], int] = {}
    out = []
    for i, n, d in _candidates(tree):
        if id(n) in skip:
            continue
        line = getattr(n, "lineno", 0)
        seen[(line, d)] = seen.get((line, d), 0) + 1
        out.append(Mutant(i, line, d, getattr(n, "end_lineno", 0) or 0, stmt.get(id(n), 0), seen[(line, d)]))
    return out


def _config() -> tuple[dict[str, list[str]], dict[str, str]]:
    """([modules] of tools/mutation.toml, the equivalent mutants of it and of tools/equivalent/*.toml)."""
    if not CONFIG.exists():
        return {}, {}
    data = tomllib.loads(CONFIG.read_text())
    equivalent = dict(data.get("equivalent", {}))
    for extra in sorted((CONFIG.parent / "equivalent").glob("*.toml")):
        equivalent.update(tomllib.loads(extra.read_text()).get("equivalent", {}))
    return dict(data.get("modules", {})), equivalent


def every_module() -> list[str]:
    """verify's verdict logic, then numerics' modules (``__init__`` files with code included)."""
    mods = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "numerics").rglob("*.py") if "__pycache__" not in p.parts)
    return list(VERDICT_LOGIC) + [m for m in mods if mutants((ROOT / m).read_text())]


# ----------------------------------------------------------------------------- selection and a module's run
def _selection(m: Mutant, rel: str, cov, mapped: list[str], max_s: float) -> list[str] | None:
    names, durations, lines = cov
    per = lines.get(rel, {})
    ids = set()
    for ln in m.lines():
        ids.update(per.get(ln, ()))
    if ids == {-1} or (not ids and -1 in per.get(m.stmt_line, ())):
        # import-time code (a module constant): the module's own tests ([modules] of mutation.toml),
        # else every test that runs the module
        ids = {i for v in per.values() for i in v}
        own = {i for i in ids if i >= 0 and any(names[i].startswith(t) for t in mapped)}
        ids = own or ids
    ids.discard(-1)
    if not ids:
        return None
    chosen = sorted(ids, key=lambda i: durations[i])
    fast = [i for i in chosen if durations[i] <= max_s or any(names[i].startswith(t) for t in mapped)]
    return [names[i] for i in (fast or chosen)]


def _results_path(rel: str) -> Path:
    return RESULTS / (rel.replace("/", "__") + ".json")


def is_equivalent(key: str, equivalent: dict[str, str]) -> bool:
    """Whether ``key`` is listed: exactly, or as ``path:line:mutation#*`` (every ordinal on that line)."""
    return key in equivalent or f"{key.split('#')[0]}#*" in equivalent


def _done(rel: str) -> bool:
    path = _results_path(rel)
    if not path.exists():
        return False
    return json.loads(path.read_text()).get("sha256") == hashlib.sha256((ROOT / rel).read_text().encode()).hexdigest()


def run_module(rel: str, cov, jobs: int, max_s: float, only_survivors: bool, listing: bool) -> tuple[int, int, int, int]:
    """Mutate one module; returns (killed, survived, not covered, equivalent) and writes its results."""
    modules, equivalent = _config()
    source = (ROOT / rel).read_text()
    digest = hashlib.sha256(source.encode()).hexdigest()
    ms = mutants(source)
    if listing:
        for m in ms:
            print(m.key(rel))
        return 0, 0, 0, 0
    previous: dict[str, str] = {}
    path = _results_path(rel)
    if only_survivors and path.exists():
        old = json.loads(path.read_text())
        if old.get("sha256") == digest:
            previous = old["status"]
    tree = ast.parse(source)
    mapped = modules.get(rel, [])
    status: dict[str, str] = {}
    pool = Pool(jobs)
    t0 = time.perf_counter()

    def record(done):
        for key, st in done:
            status[key] = st
            if st != "killed" and not st.startswith("killed ("):
                print(f"{st.upper().split(' ')[0]} {key}" + (f"  [{st}]" if " " in st else ""), flush=True)

    base = sorted({t for m in ms for t in (_selection(m, rel, cov, mapped, max_s) or [])}, key=lambda t: t)
    if base:  # the unmutated module must pass its tests, else every mutant would look killed
        pool.submit("__baseline__", rel, source, base, 600.0)
        (_, st), = pool.drain()
        if st != "survived":
            print(f"mutate: {rel}: its tests fail without a mutation ({st}); module skipped", flush=True)
            return 0, 0, 0, 0
    for m in ms:
        key = m.key(rel)
        if is_equivalent(key, equivalent):
            status[key] = "equivalent"
            continue
        if previous.get(key, "").startswith("killed"):  # a survivor, or an equivalent no longer listed, runs again
            status[key] = previous[key]
            continue
        tests = _selection(m, rel, cov, mapped, max_s)
        if tests is None:
            record([(key, "not covered")])
            continue
        timeout = 60.0 + 5.0 * sum(cov[1][cov[0].index(t)] for t in tests)
        record(pool.submit(key, rel, ast.unparse(_apply(tree, m.index)), tests, timeout))
    record(pool.drain())
    dt = time.perf_counter() - t0
    RESULTS.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"module": rel, "sha256": digest, "seconds": round(dt, 1), "status": status}, indent=1))
    killed = sum(1 for s in status.values() if s.startswith("killed"))
    survived = sum(1 for s in status.values() if s == "survived")
    uncovered = sum(1 for s in status.values() if s == "not covered")
    equiv = sum(1 for s in status.values() if s == "equivalent")
    errors = sum(1 for s in status.values() if s.startswith("error"))
    total = killed + survived + uncovered
    score = f"{100.0 * killed / total:.0f} %" if total else "n/a"
    print(f"SCORE {rel}: killed {killed} / {total} non-equivalent ({score}); {survived} survived, {uncovered} not covered, "
          f"{equiv} equivalent" + (f", {errors} errors" if errors else "") + f"; {dt:.0f} s", flush=True)
    return killed, survived, uncovered, equiv


def score_table(dirs: list[Path]) -> str:
    """Markdown table of the results files in ``dirs`` (per module, the newest file); a module whose
    source changed since its run is marked stale."""
    rows: dict[str, dict] = {}
    newest: dict[str, float] = {}
    for d in dirs:
        for f in sorted(Path(d).glob("*.json")):
            data = json.loads(f.read_text())
            if f.stat().st_mtime >= newest.get(data["module"], 0.0):
                rows[data["module"]], newest[data["module"]] = data, f.stat().st_mtime
    out = ["| module | killed / non-equivalent | score | survived | not covered | equivalent | run (s) |", "|---|---|---|---|---|---|---|"]
    tk = tn = 0
    for rel in sorted(rows):
        st = list(rows[rel]["status"].values())
        k = sum(s.startswith("killed") for s in st)
        n = k + sum(s in ("survived", "not covered") for s in st)
        tk, tn = tk + k, tn + n
        now = hashlib.sha256((ROOT / rel).read_text().encode()).hexdigest() if (ROOT / rel).exists() else None
        stale = "" if now in (None, rows[rel].get("sha256")) else " (stale)"
        out.append(f"| {rel}{stale} | {k} / {n} | {100.0 * k / n:.0f} % | {st.count('survived')} | {st.count('not covered')} | "
                   f"{st.count('equivalent')} | {rows[rel].get('seconds', '')} |" if n else f"| {rel} | 0 / 0 | n/a | | | {st.count('equivalent')} | |")
    out.append(f"| **total** | {tk} / {tn} | {100.0 * tk / tn:.1f} % | | | | |" if tn else "| **total** | 0 / 0 | | | | | |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="AST mutation testing against the tests that run each mutated line.")
    p.add_argument("modules", nargs="*", help="module paths relative to the repository root")
    p.add_argument("--all", action="store_true", help="every numerics module and verify's verdict logic")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="mutants run at once (default: cores)")
    p.add_argument("--map", type=Path, default=None, help="the coverage map (default .mutation/coverage.json; built if missing)")
    p.add_argument("--rebuild-map", action="store_true", help="rebuild the coverage map first")
    p.add_argument("--max-test-seconds", type=float, default=5.0, help="leave slower tests out of a selection (default 5)")
    p.add_argument("--survivors", action="store_true", help="re-run only the survivors of the last run of an unchanged module")
    p.add_argument("--resume", action="store_true", help="skip modules whose unchanged source already has results")
    p.add_argument("--list", action="store_true", help="list the mutants and exit")
    p.add_argument("--table", nargs="*", type=Path, metavar="DIR",
                   help="print the per-module score table of the results in DIR (default .mutation/results) and exit")
    a = p.parse_args(argv)
    if a.table is not None:
        print(score_table(a.table or [RESULTS]))
        return 0
    mods = list(a.modules) + (every_module() if a.all else [])
    if not mods:
        p.error("name a module or pass --all")
    if a.jobs < 1:
        p.error(f"--jobs must be >= 1, got {a.jobs}")
    for rel in mods:
        if not (ROOT / rel).is_file():
            print(f"mutate: no such module {rel!r} (paths are relative to {ROOT})", file=sys.stderr)
            return 2
    if a.list:
        for rel in mods:
            run_module(rel, None, 1, a.max_test_seconds, False, True)
        return 0
    sys.path.insert(0, str(ROOT / "tools"))
    import mutation_coverage

    map_path = a.map or mutation_coverage.DEFAULT_MAP
    if a.rebuild_map or not map_path.exists():
        mutation_coverage.build(map_path)
    cov = mutation_coverage.load(map_path)
    preload()
    totals = [0, 0, 0, 0]
    for rel in dict.fromkeys(mods):
        if a.resume and _done(rel):
            print(f"mutate: {rel}: unchanged since its last run, skipped (--resume)", flush=True)
            continue
        for i, v in enumerate(run_module(rel, cov, a.jobs, a.max_test_seconds, a.survivors, False)):
            totals[i] += v
    k, s, u, e = totals
    n = k + s + u
    print(f"TOTAL killed {k} / {n} non-equivalent ({100.0 * k / n:.1f} %); {e} equivalent" if n else "TOTAL nothing run", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
