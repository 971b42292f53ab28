"""proofs_checks.smoothness decides C^2 from the pdf's values: a jump of rho'' or rho' anywhere fails it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import mpmath
import pytest

from proofs_checks.references.mp import mp_density, mp_density_from_spec
from proofs_checks.smoothness import c2_closed_interval


@dataclass(frozen=True)
class _Pdf:
    f: Callable[[mpmath.mpf], mpmath.mpf]
    lo: mpmath.mpf = mpmath.mpf("0.5")
    hi: mpmath.mpf = mpmath.mpf("1.5")

    def pdf(self, b: mpmath.mpf) -> mpmath.mpf:
        return self.f(b)


@pytest.mark.parametrize("name, c2", [("D1", True), ("D2", True), ("D3", True), ("D4", False)])
def test_paper_densities(name: str, c2: bool) -> None:
    assert c2_closed_interval(mp_density(name)).c2 is c2


@pytest.mark.parametrize("kink", ["0.8", "1.0", "1.2371"])
def test_a_jump_of_the_second_derivative_anywhere_is_not_c2(kink: str) -> None:
    c = mpmath.mpf(kink)
    jump2 = _Pdf(lambda b: 1 + (b - c) ** 2 * (b > c))  # rho'' jumps by 2 at c, rho' continuous
    r = c2_closed_interval(jump2)
    assert not r.c2 and abs(r.where - float(c)) < 0.01


def test_a_small_jump_of_rho_double_prime_is_still_found() -> None:
    c = mpmath.mpf("1.1")
    assert not c2_closed_interval(_Pdf(lambda b: 1 + (b - 1) ** 3 + mpmath.mpf("1e-3") * (b - c) ** 2 * (b > c))).c2


def test_smooth_and_endpoint_cases() -> None:
    assert c2_closed_interval(_Pdf(lambda b: 1 + (b - 1) ** 3 * (b > 1))).c2  # C^2 (rho''' jumps only)
    assert not c2_closed_interval(mp_density_from_spec("beta", ("2.5", "3"), "0.5", "1.5")).c2  # rho'' ~ t^-0.5 at the end
    assert c2_closed_interval(mp_density_from_spec("beta", ("3", "3"), "0.5", "1.5")).c2


def test_bad_grid_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="n \\(grid intervals\\)"):
        c2_closed_interval(mp_density("D1"), n=3)
