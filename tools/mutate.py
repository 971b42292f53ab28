"""A small AST mutation tester: does some test fail when the code is wrong?

Each mutant changes one node of one module (``+`` <-> ``-``, ``*`` <-> ``/``, a comparison flipped,
a numeric constant changed, an ``if`` condition negated, a ``return`` value dropped), is written into
a scratch copy of the repository, and the tests that cover the module run against it with
``pytest -x``.  A mutant is *killed* when those tests fail (or time out), *survives* otherwise.

    python tools/mutate.py numerics/optimum.py                 # every mutant of one module
    python tools/mutate.py numerics/optimum.py --sample 25     # a seeded random sample
    python tools/mutate.py --all                               # every module of tools/mutation.toml
    python tools/mutate.py numerics/optimum.py --list          # the mutants, without running them

The tests run for a module are listed in ``tools/mutation.toml`` (``[modules]`` table: module path ->
test files); a module not listed runs the whole ``tests/`` folder.  Equivalent mutants (no
behavioural change) are listed in the ``[equivalent]`` table as ``"path:line:mutation" = "why"`` and
are not counted.  The scratch copy lives in a temporary folder: the working tree is never modified.
"""

from __future__ import annotations

import argparse
import ast
import copy
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Mutant", "mutants", "main"]

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "tools" / "mutation.toml"

_BINOP_SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult}
_CMP_SWAP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq, ast.NotEq: ast.Eq}


@dataclass(frozen=True)
class Mutant:
    """One mutation: the node's position in ``ast.walk`` order, its line, and what it does."""

    index: int
    line: int
    description: str

    def key(self, path: str) -> str:
        return f"{path}:{self.line}:{self.description}"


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
        elif isinstance(node, ast.Return) and node.value is not None:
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


def _in_docstring_or_annotation(tree: ast.AST) -> set[int]:
    """ids of nodes that cannot change behaviour when mutated (annotations, __all__ entries)."""
    skip: set[int] = set()
    for node in ast.walk(tree):
        for ann in (getattr(node, "annotation", None), getattr(node, "returns", None)):
            if ann is not None:
                skip.update(id(n) for n in ast.walk(ann))
    return skip


def mutants(source: str) -> list[Mutant]:
    """Every mutant of a module's source, in a fixed order."""
    tree = ast.parse(source)
    skip = _in_docstring_or_annotation(tree)
    return [Mutant(i, getattr(n, "lineno", 0), d) for i, n, d in _candidates(tree) if id(n) not in skip]


def _config() -> tuple[dict[str, list[str]], dict[str, str]]:
    if not CONFIG.exists():
        return {}, {}
    data = tomllib.loads(CONFIG.read_text())
    return dict(data.get("modules", {})), dict(data.get("equivalent", {}))


def _run_one(scratch: Path, rel: str, source: str, m: Mutant, tests: list[str], timeout: float) -> str:
    target = scratch / rel
    tree = _apply(ast.parse(source), m.index)
    target.write_text(ast.unparse(tree))
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", "-p", "no:randomly", *tests]
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", HYPOTHESIS_PROFILE=os.environ.get("HYPOTHESIS_PROFILE", "ci"))
    try:
        r = subprocess.run(cmd, cwd=scratch, env=env, capture_output=True, timeout=timeout)
        status = "survived" if r.returncode == 0 else ("killed" if r.returncode in (1, 2, 3) else f"killed (exit {r.returncode})")
    except subprocess.TimeoutExpired:
        status = "killed (timeout)"
    finally:
        target.write_text(source)
    return status


def _scratch_copy() -> Path:
    d = Path(tempfile.mkdtemp(prefix="mutate-"))
    for name in ("numerics", "proofs_checks", "verify", "tests", "pyproject.toml"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, d / name, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.exists():
            shutil.copy(src, d / name)
    return d


def run_module(rel: str, sample: int | None, seed: int, timeout: float, listing: bool) -> tuple[int, int, int]:
    """Mutate one module; returns (killed, survived, equivalent)."""
    modules, equivalent = _config()
    source = (ROOT / rel).read_text()
    ms = mutants(source)
    if sample is not None and sample < len(ms):
        ms = sorted(random.Random(seed).sample(ms, sample), key=lambda m: m.index)
    tests = modules.get(rel, ["tests"])
    if listing:
        for m in ms:
            print(m.key(rel))
        return 0, 0, 0
    scratch = _scratch_copy()
    killed = survived = equiv = 0
    try:
        t0 = time.perf_counter()
        for m in ms:
            if m.key(rel) in equivalent:
                equiv += 1
                continue
            status = _run_one(scratch, rel, source, m, tests, timeout)
            if status == "survived":
                survived += 1
                print(f"SURVIVED {m.key(rel)}", flush=True)
            else:
                killed += 1
        dt = time.perf_counter() - t0
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    total = killed + survived
    score = f"{100.0 * killed / total:.0f} %" if total else "n/a"
    print(f"SCORE {rel}: killed {killed} / {total} non-equivalent ({score}); {equiv} equivalent; {dt:.0f} s", flush=True)
    return killed, survived, equiv


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="AST mutation testing, per module against the tests that cover it.")
    p.add_argument("modules", nargs="*", help="module paths relative to the repository root")
    p.add_argument("--all", action="store_true", help="every module listed in tools/mutation.toml")
    p.add_argument("--sample", type=int, help="a random sample of this many mutants per module")
    p.add_argument("--seed", type=int, default=0, help="seed of the sample (default 0)")
    p.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant before it counts as killed")
    p.add_argument("--list", action="store_true", help="list the mutants and exit")
    a = p.parse_args(argv)
    mods = list(a.modules) + (list(_config()[0]) if a.all else [])
    if not mods:
        p.error("name a module or pass --all")
    for rel in mods:
        if not (ROOT / rel).is_file():
            print(f"mutate: no such module {rel!r} (paths are relative to {ROOT})", file=sys.stderr)
            return 2
    for rel in mods:
        run_module(rel, a.sample, a.seed, a.timeout, a.list)
    return 0


if __name__ == "__main__":
    sys.exit(main())
