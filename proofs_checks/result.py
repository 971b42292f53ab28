"""The record every check returns, consumed by the tests and by ``verify``."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, Optional, Union

__all__ = ["CheckResult"]

Value = Union[float, int, str, None]


@dataclass(frozen=True)
class CheckResult:
    """One check of one claim of the paper.

    name: stable identifier (e.g. ``"identity.frullani"``).
    ref: where the paper states it (section, label, equation).
    reference: the reference side: the value obtained by the independent method (mpmath, Arb,
        a closed form) or, for a symbolic identity, the expression the paper prints.
    value: the side under test: numerics' float64 value, or what sympy derives.
    error: |value - reference| (absolute or relative, as ``error_kind`` says), or None.
    tolerance: the agreement demanded, with ``reason``.
    passed: whether ``error <= tolerance`` (or the identity simplified to 0).
    method: how ``reference`` was obtained.
    undecided: set when a failure does not decide the paper's claim (it is measured at a constant the
        paper leaves free, so a larger one could meet it): the claim is then inconclusive with this reason.
    independent: (label, value) of second methods outside numerics (the label names its source: mpmath,
        sympy, exact rationals, ...; see :mod:`verify.independence`), attached by
        :func:`proofs_checks.independent.attach`, which also makes ``passed`` require their agreement.
    """

    name: str
    ref: str
    reference: Value
    value: Value
    error: Optional[float]
    tolerance: Optional[float]
    passed: bool
    method: str
    reason: str = ""
    error_kind: str = "abs"
    detail: str = ""
    undecided: str = ""
    independent: tuple[tuple[str, Value], ...] = ()

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)
