"""Assertions shared by the tests of the audit's suites (proofs_checks.suites.SUITES).

A check either holds (``r.passed``) or is a recorded finding about the paper: then it must fail and its
detail must contain the key phrase of the correction.
"""

from __future__ import annotations

import sys
from typing import Any, Callable, Iterable, Mapping

from proofs_checks.result import CheckResult


def assert_holds_or_finding(r: Any, prefix: str, findings: Mapping[str, str]) -> None:
    """``r`` is a CheckResult named ``<prefix>.*`` with a paper reference; a name of ``findings`` fails with
    its phrase in the detail, every other check passes."""
    assert isinstance(r, CheckResult)
    assert r.name.startswith(prefix + ".") and r.ref
    if r.name in findings:
        assert not r.passed, f"{r.name} was expected to be a finding"
        assert findings[r.name] in r.detail, r.detail
    else:
        assert r.passed, f"{r.name}: reference={r.reference} value={r.value} detail={r.detail}"


def assert_registry_consistent(checks: Iterable[Callable[..., Any]], prefix: str = "",
                               findings: Iterable[str] = ()) -> None:
    """The checks have distinct names, each in its module's ``__all__``; every finding names one of them
    (as ``<prefix>.<name without check_>``)."""
    checks = list(checks)
    names = [fn.__name__ for fn in checks]
    assert len(names) == len(set(names))
    assert all(fn.__name__ in sys.modules[fn.__module__].__all__ for fn in checks)
    assert set(findings) <= {f"{prefix}.{n.removeprefix('check_')}" for n in names}
