"""The test run's own setup (tests/conftest.py): the malloc settings its worker processes start with."""

from __future__ import annotations

import os

import pytest

import conftest  # tests/conftest.py, the module pytest loaded


def test_malloc_tunables_reach_the_workers_and_keep_a_users_settings(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("PYTEST_XDIST_WORKER", raising=False)
    for before, after in ((None, conftest.MALLOC_TUNABLES),
                          ("glibc.cpu.hwcaps=-AVX2", "glibc.cpu.hwcaps=-AVX2:" + conftest.MALLOC_TUNABLES),
                          ("glibc.malloc.arena_max=2", "glibc.malloc.arena_max=2")):  # the user's malloc settings win
        if before is None:
            monkeypatch.delenv("GLIBC_TUNABLES", raising=False)
        else:
            monkeypatch.setenv("GLIBC_TUNABLES", before)
        conftest.pytest_configure(None)
        assert os.environ["GLIBC_TUNABLES"] == after
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")  # a worker changes nothing (it started with them)
    monkeypatch.delenv("GLIBC_TUNABLES")
    conftest.pytest_configure(None)
    assert "GLIBC_TUNABLES" not in os.environ


def test_an_xdist_worker_started_with_them() -> None:
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        pytest.skip("not a pytest-xdist worker (the default run is: -n auto)")
    assert conftest.MALLOC_TUNABLES in os.environ.get("GLIBC_TUNABLES", "")  # inherited from the controlling process
