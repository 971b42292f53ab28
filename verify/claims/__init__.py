"""The claim modules, one per paper section group; :func:`collect` returns every claim.

* :mod:`verify.claims.sec6_numerics` -- section 6 Setup, figures, rem:A3-generic, def:stab_reg, lem:strict-cusp-optimum
* :mod:`verify.claims.supplement_numerics` -- SM5, SM6 numbers
* :mod:`verify.claims.theory` -- closed forms / identities / inequalities of sections 2-4, appendices, SM1, SM3, SM4
* :mod:`verify.claims.rates` -- tab:complexity_bounds_matched rows and every exponent of sections 4-5 and SM2
* :mod:`verify.claims.algorithms` -- alg:density-known-pg, alg:density-unknown-pg, label wrappers of proofs_checks
* :mod:`verify.claims.checks` -- one claim per check of the proofs_checks suites
* :mod:`verify.claims.beyond` -- section 5.1 comparisons beyond the paper (zeroth-order methods)
* :mod:`verify.claims.regularization` -- section 1.2 risk-sensitive family, section 5.6 "Why this regularization"
* :mod:`verify.claims.coverage_intro`, ``coverage_theory``, ``coverage_algorithms``, ``coverage_prelim``, ``coverage_supplement`` --
  the remaining checkable sentences (issue 13; each claim quotes its sentence, tests/data/coverage.tsv maps the rows)
"""

from __future__ import annotations

from types import ModuleType

from verify.claims import algorithms, beyond, checks, rates, regularization, sec6_numerics, supplement_numerics, theory
from verify.claims import coverage_algorithms, coverage_intro, coverage_prelim, coverage_supplement, coverage_theory
from verify.model import Claim

__all__ = ["MODULES", "collect"]

#: the claim modules, in the order their claims are collected (verify.selection then sorts by section)
MODULES: tuple[ModuleType, ...] = (sec6_numerics, supplement_numerics, theory, rates, algorithms, checks, beyond, regularization,
                                   coverage_intro, coverage_theory, coverage_algorithms, coverage_prelim, coverage_supplement)


def collect() -> list[Claim]:
    """Every claim of every module of :data:`MODULES`, in that order."""
    return [c for m in MODULES for c in m.claims()]
