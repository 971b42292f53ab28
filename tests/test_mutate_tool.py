"""The mutation tester's own logic (tools/mutate.py): the mutants, the served module, the test selection."""

from __future__ import annotations

import ast
import importlib
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
mutate = importlib.import_module("mutate")
fork = importlib.import_module("mutation_fork")

SOURCE = '''
def f(x: int = 2) -> float:
    if x > 1:
        return x + 3 * x
    return -x


def g(x):
    y = x + 1 + 2
    if y:
        return None
    return y
'''


def test_every_kind_of_mutant_and_its_lines() -> None:
    ms = [m for m in mutate.mutants(SOURCE) if m.line < 7]
    kinds = sorted(m.description for m in ms)
    # the annotation's and default's constants: the default 2 is mutated, the annotations are not
    assert kinds == sorted([
        "constant 2 -> 3", "if condition negated", "Gt -> GtE", "constant 1 -> 2", "return value dropped",
        "Add -> Sub", "Mult -> Div", "constant 3 -> 4", "return value dropped",
    ])
    add = next(m for m in ms if m.description == "Add -> Sub")
    assert add.line == 4 and add.stmt_line == 4 and add.lines() == {4}
    cond = next(m for m in ms if m.description == "if condition negated")
    assert cond.lines() == {3, 4}


def test_two_mutants_of_one_kind_on_one_line_have_distinct_keys_and_return_none_is_not_mutated() -> None:
    ms = [m for m in mutate.mutants(SOURCE) if m.line >= 7]
    keys = [m.key("g.py") for m in ms]
    assert len(set(keys)) == len(keys)
    assert sorted(k for k in keys if "Add" in k) == ["g.py:9:Add -> Sub", "g.py:9:Add -> Sub#2"]
    assert [k for k in keys if "return" in k] == ["g.py:12:return value dropped"]


@pytest.mark.parametrize(
    ("description", "x", "value", "original"),
    [("Add -> Sub", 2, 2 - 6, 8), ("Mult -> Div", 2, 2 + 3 / 2, 8), ("Gt -> GtE", 1, 4, -1), ("if condition negated", 2, -2, 8)],
)
def test_applied_mutant_changes_behaviour(description: str, x: int, value: float, original: float) -> None:
    tree = ast.parse(SOURCE)
    m = next(m for m in mutate.mutants(SOURCE) if m.description == description and m.line < 7)
    ns: dict = {}
    exec(compile(ast.unparse(mutate._apply(tree, m.index)), "<mutant>", "exec"), ns)
    assert ns["f"](x) == value
    ns0: dict = {}
    exec(compile(SOURCE, "<original>", "exec"), ns0)
    assert ns0["f"](x) == original


def test_served_module_replaces_the_file(tmp_path: Path) -> None:
    (tmp_path / "pkg_mut").mkdir()
    (tmp_path / "pkg_mut" / "__init__.py").write_text("")
    (tmp_path / "pkg_mut" / "mod.py").write_text("VALUE = 1\n")
    sys.path.insert(0, str(tmp_path))
    finder = fork.Served("pkg_mut.mod", tmp_path / "pkg_mut" / "mod.py", "VALUE = 2\n")
    sys.meta_path.insert(0, finder)
    try:
        mod = importlib.import_module("pkg_mut.mod")
        assert mod.VALUE == 2 and Path(mod.__file__) == tmp_path / "pkg_mut" / "mod.py"
    finally:
        sys.meta_path.remove(finder)
        sys.path.remove(str(tmp_path))
        for name in ("pkg_mut.mod", "pkg_mut"):
            sys.modules.pop(name, None)


def test_module_names() -> None:
    assert fork.module_name("numerics/kde/estimate.py") == "numerics.kde.estimate"
    assert fork.module_name("numerics/kde/__init__.py") == "numerics.kde"


def test_selection_fastest_first_slow_tests_left_out_import_time_lines() -> None:
    names = ["t::fast", "t::slow", "t::mid", "mapped::slow"]
    durations = [0.1, 50.0, 1.0, 40.0]
    lines = {"m.py": {1: [-1], 3: [1, 2, 0], 4: [1], 7: [3]}}
    cov = (names, durations, lines)
    m = mutate.Mutant(0, 3, "x", 3, 3)
    assert mutate._selection(m, "m.py", cov, [], 5.0) == ["t::fast", "t::mid"]
    # only a slow test runs line 4: it is kept rather than leaving the mutant untested
    assert mutate._selection(mutate.Mutant(0, 4, "x", 4, 4), "m.py", cov, [], 5.0) == ["t::slow"]
    # a line run only at import time selects every test that runs the module; mapped files stay in
    sel = mutate._selection(mutate.Mutant(0, 1, "x", 1, 1), "m.py", cov, [], 5.0)
    assert sel == ["t::fast", "t::mid"]
    # ... or only the module's own test files when mutation.toml names them (slow ones included)
    sel = mutate._selection(mutate.Mutant(0, 1, "x", 1, 1), "m.py", cov, ["mapped::"], 5.0)
    assert sel == ["mapped::slow"]
    assert mutate._selection(mutate.Mutant(0, 9, "x", 9, 9), "m.py", cov, [], 5.0) is None


def test_exit_codes() -> None:
    assert fork.status_of(0) == "survived"
    assert fork.status_of(1) == "killed"
    assert fork.status_of(5).startswith("error")
    assert fork.status_of(-9).startswith("killed")


def test_score_table_takes_the_newest_results(tmp_path: Path) -> None:
    import json
    import os

    old, new = tmp_path / "old", tmp_path / "new"
    for d, status, t in ((old, {"a": "survived", "b": "killed"}, 1_000_000), (new, {"a": "killed", "b": "killed", "c": "equivalent"}, 2_000_000)):
        d.mkdir()
        f = d / "m.json"
        f.write_text(json.dumps({"module": "no/such/module.py", "sha256": "x", "seconds": 1.0, "status": status}))
        os.utime(f, (t, t))
    table = mutate.score_table([new, old])
    assert "| no/such/module.py | 2 / 2 | 100 % | 0 | 0 | 1 | 1.0 |" in table
    assert "| **total** | 2 / 2 | 100.0 % |" in table


def test_equivalent_entries_match_one_ordinal_or_all() -> None:
    eq = {"m.py:3:Add -> Sub": "why", "m.py:5:Gt -> GtE#*": "why", "m.py:7:Lt -> LtE#2": "why"}
    assert mutate.is_equivalent("m.py:3:Add -> Sub", eq) and not mutate.is_equivalent("m.py:3:Add -> Sub#2", eq)
    assert mutate.is_equivalent("m.py:5:Gt -> GtE", eq) and mutate.is_equivalent("m.py:5:Gt -> GtE#3", eq)
    assert mutate.is_equivalent("m.py:7:Lt -> LtE#2", eq) and not mutate.is_equivalent("m.py:7:Lt -> LtE", eq)
