"""The layout's invariants: modules of one concept, no import cycle, dependencies one way.

Three rooms: ``verify`` -> ``proofs_checks`` -> ``numerics``, never upward.  These tests read the
source with :mod:`ast` (nothing is imported), so a violation is reported with the module and line
that introduce it.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("numerics", "proofs_checks", "verify")
#: the three rooms, lower first: a module may import only from its own room or a lower one
LAYER = {"numerics": 0, "proofs_checks": 1, "verify": 2}
#: "each module one concept, a few hundred lines at most" (the redesign); tests and tools included
MAX_LINES = 400
#: modules allowed past MAX_LINES, each with its reason (a data table that is only data); none today
LONG_MODULES: dict[str, str] = {}
#: lazy (function-level) imports allowed to point upward, each with its reason
UPWARD_EXCEPTIONS = {
    ("numerics", "verify.experiments.guarantee_ratios"):
        "numerics.guarantee_ratios is the deprecated alias of an experiment that moved to verify; "
        "it is imported only when the old name is used, with a DeprecationWarning",
}


def _modules() -> dict[str, Path]:
    out: dict[str, Path] = {}
    for pkg in PACKAGES:
        for p in (ROOT / pkg).rglob("*.py"):
            parts = list(p.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = p
    return out


MODULES = _modules()


def _resolve(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(mod: str) -> list[tuple[str, int, bool]]:
    """(imported project module, line, lazy) for every import statement of ``mod``."""
    path = MODULES[mod]
    tree = ast.parse(path.read_text())
    lazy_nodes: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            lazy_nodes.update(id(n) for n in ast.walk(node) if n is not node)
    out = []
    for node in ast.walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = mod.split(".") if path.name == "__init__.py" else mod.split(".")[:-1]
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            targets = [f"{module}.{a.name}" if f"{module}.{a.name}" in MODULES else module for a in node.names]
        for t in targets:
            r = _resolve(t)
            if r and r != mod:
                out.append((r, node.lineno, id(node) in lazy_nodes))
    return out


def _graph(include_lazy: bool) -> dict[str, set[str]]:
    """Edges of module execution: importing a.b.c also runs the packages a and a.b."""
    g: dict[str, set[str]] = defaultdict(set)
    for m in MODULES:
        for t, _, lazy in _imports(m):
            if lazy and not include_lazy:
                continue
            if (m, t) in UPWARD_EXCEPTIONS:
                continue
            g[m].add(t)
            parts = t.split(".")
            for i in range(1, len(parts)):
                parent = ".".join(parts[:i])
                if parent in MODULES and parent != m and not m.startswith(parent + "."):
                    g[m].add(parent)
    return g


def _cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(set(g) | {w for ws in g.values() for w in ws}):
        if v not in index:
            visit(v)
    return out


def test_the_graph_sees_the_imports() -> None:
    """The parser finds known edges (so an empty cycle list means something)."""
    g = _graph(include_lazy=False)
    assert "numerics.objective" in g["numerics.optimum"]
    assert "numerics.closed_loop" in g["numerics.streams"]
    assert "numerics.channel" in g["numerics.objective"] or "numerics.channel.density" in g["numerics.objective"]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


@pytest.mark.parametrize("include_lazy", [False, True], ids=["module-level", "with-lazy-imports"])
def test_no_import_cycle(include_lazy: bool) -> None:
    assert _cycles(_graph(include_lazy)) == []


def test_dependencies_point_one_way() -> None:
    bad = []
    for m in MODULES:
        for t, line, _ in _imports(m):
            a, b = m.split(".")[0], t.split(".")[0]
            if LAYER[b] > LAYER[a] and (m, t) not in UPWARD_EXCEPTIONS:
                bad.append(f"{MODULES[m].relative_to(ROOT)}:{line} imports {t}")
    assert bad == [], "upward imports (verify -> proofs_checks -> numerics only):\n" + "\n".join(bad)


def test_modules_are_short() -> None:
    files = [p for pkg in (*PACKAGES, "tests", "tools", "benchmarks") for p in (ROOT / pkg).rglob("*.py")]
    long = {str(p.relative_to(ROOT)): n for p in files if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert {k: v for k, v in long.items() if k not in LONG_MODULES} == {}
