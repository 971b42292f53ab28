"""Which methods of a recomputation are independent of the code under test (numerics)?

Issue 11 point 8: every numeric claim must have at least one method outside numerics -- an mpmath
reference, an Arb ball, sympy, an exact rational computation or an exact integral in proofs_checks.

The convention (how a recompute names its methods, :attr:`verify.model.Recomputed.methods`): a method
label is *independent* when it names its independent source as a word -- one of
:data:`INDEPENDENT_SOURCES` ("mpmath", "mp_reference", "proofs_checks", "arb", "sympy", "exact
rationals") -- e.g. "proofs_checks.references.mp.k_star (mpmath, subtracted PV)", "mpmath: J^M_eps
at that minimizer", "sympy: exponent of the paper's rules", "vs mp_reference.grad (subtraction)".
Every other label ("numerics.hessian", "central difference of numerics.grad", "Monte Carlo",
"float64 grid") counts as numerics.  A numeric claim is one whose recompute returns at least one
numeric method or a numeric value (assumptions decided from a bool are not numeric claims unless
they carry numeric methods).

Example
-------
>>> is_independent("proofs_checks.references.arb (certified Arb ball)"), is_independent("numerics.hessian grid")
(True, False)
>>> is_independent("Monte Carlo (mean over seeds)"), is_independent("sympy: exponent of the paper's rules")
(False, True)
"""

from __future__ import annotations

import math
import re
from typing import Any, Mapping

__all__ = ["INDEPENDENT_SOURCES", "is_independent", "independent_methods", "is_numeric_result"]

#: the words that mark a method label as independent of numerics
INDEPENDENT_SOURCES: tuple[str, ...] = ("mpmath", "mp_reference", "proofs_checks", "arb", "sympy", "exact rationals")
_PATTERN = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(re.escape(w) for w in INDEPENDENT_SOURCES) + r")(?![A-Za-z0-9_])", re.IGNORECASE)


def is_independent(label: str) -> bool:
    """True when ``label`` names one of :data:`INDEPENDENT_SOURCES` as a word."""
    return bool(_PATTERN.search(str(label)))


def independent_methods(methods: Mapping[str, Any]) -> list[str]:
    """The labels of ``methods`` that are independent of numerics."""
    return [k for k in methods if is_independent(k)]


def _is_number(v: Any) -> bool:
    if isinstance(v, bool) or v is None:
        return False
    try:
        return math.isfinite(float(v)) or math.isinf(float(v))
    except (TypeError, ValueError):
        return False


def is_numeric_result(value: Any, methods: Mapping[str, Any]) -> bool:
    """A numeric claim: a numeric method, or a numeric headline value.

    >>> is_numeric_result(True, {}), is_numeric_result(0.3, {"a": "x"}), is_numeric_result(True, {"m": 1.0})
    (False, True, True)
    """
    return _is_number(value) or any(_is_number(v) for v in methods.values())
