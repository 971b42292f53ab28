"""The one JSON serializer of the suite's reports (``verify --json`` and ``verify channel --json``).

Both reports are written by :func:`write_json` (sorted keys, two-space indent, a final newline)
from values made JSON-safe here:

* :func:`json_scalar` -- one leaf: None, bools and strings as they are, ints as ints, a float
  (or anything ``float()`` accepts: numpy scalars, mpf) as a float when finite and as its string
  ("inf", "nan") when not; anything else as ``str(x)``.  The audit's claims are made of these leaves
  (a container inside a recomputed setting is a leaf too: its string).
* :func:`json_tree` -- nested data (the channel report): dicts (keys starting with "_" are
  private and dropped) and lists/tuples recursively, numpy integers and bools as ints and bools,
  every other leaf by :func:`json_scalar`.

Example
-------
>>> json_scalar(float("inf")), json_scalar(3), json_scalar((1, 2))
('inf', 3, '(1, 2)')
>>> json_tree({"a": (1.5, float("nan")), "_private": 0})
{'a': [1.5, 'nan']}
>>> print(dumps({"b": 1, "a": [True, None]}), end="")
{
  "a": [
    true,
    null
  ],
  "b": 1
}
"""

from __future__ import annotations

import json
import math
import platform
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["json_scalar", "json_tree", "dumps", "write_json", "package_versions"]


def json_scalar(x: Any) -> Any:
    """One JSON leaf: non-finite floats become strings, non-numbers their ``str``."""
    if x is None or isinstance(x, (bool, str)):
        return x
    if isinstance(x, int):
        return x
    if isinstance(x, float):
        return x if math.isfinite(x) else str(x)
    try:
        f = float(x)
        return f if math.isfinite(f) else str(f)
    except (TypeError, ValueError):
        return str(x)


def json_tree(x: Any) -> Any:
    """Nested data made JSON-safe: dicts (dropping "_"-keys) and sequences recursively, numpy ints/bools kept."""
    if isinstance(x, dict):
        return {str(k): json_tree(v) for k, v in x.items() if not str(k).startswith("_")}
    if isinstance(x, (list, tuple)):
        return [json_tree(v) for v in x]
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    return json_scalar(x)


def dumps(data: Any) -> str:
    """The text of a report: sorted keys, indent 2, final newline."""
    return json.dumps(data, sort_keys=True, indent=2) + "\n"


def write_json(data: Any, path: str | Path) -> None:
    """Write :func:`dumps` of ``data`` to ``path``."""
    Path(path).write_text(dumps(data))


def package_versions() -> dict[str, str]:
    """Versions of python and of the packages the numbers depend on ("not installed" when absent)."""
    out = {"python": platform.python_version()}
    for mod in ("numpy", "scipy", "mpmath", "sympy", "flint", "matplotlib"):
        try:
            m = __import__(mod)
            out[mod] = str(getattr(m, "__version__", "unknown"))
        except Exception:  # not installed
            out[mod] = "not installed"
    return out
