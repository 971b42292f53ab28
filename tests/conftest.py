"""Shared test configuration: hypothesis profiles, a seeded Generator, markers, the session's shared results.

Profiles (choose with HYPOTHESIS_PROFILE):
  ci   -- deterministic (derandomize, no database, no deadline); the default
  dev  -- searching, more examples
"""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

from shared_results import SharedResults

settings.register_profile(
    "ci",
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=25,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile("dev", deadline=None, max_examples=200)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def rng() -> np.random.Generator:
    """A Generator with a fixed seed: every stochastic test is reproducible."""
    return np.random.default_rng(np.random.SeedSequence(20261212))


@pytest.fixture(scope="session")
def shared_results(tmp_path_factory: pytest.TempPathFactory) -> SharedResults:
    """proofs_checks results computed once per session (tests/shared_results.py).

    With pytest-xdist every worker's base temp directory is a child of the session's, so the folder
    beside them is shared by the workers; without xdist it lies inside the session's own directory.
    """
    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    return SharedResults(root / "shared-results")


@pytest.fixture(autouse=True)
def _mpmath_precision_unchanged():
    """Precision is set locally (mpmath.workdps), never globally: a test or a module imported for it that
    leaves mpmath's global precision changed fails here (the doctests compare digits printed at the default)."""
    import mpmath

    before = mpmath.mp.prec
    yield
    assert mpmath.mp.prec == before == 53, f"mpmath's global precision is {mpmath.mp.prec} bits (53 expected): set it locally with mpmath.workdps"


#: glibc's malloc settings for the run's worker processes and subprocesses (:func:`pytest_configure`)
MALLOC_TUNABLES = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=4294967296:glibc.malloc.top_pad=67108864"


def pytest_configure(config: pytest.Config) -> None:
    """The pytest-xdist workers and every subprocess of the run start with :data:`MALLOC_TUNABLES` in
    ``GLIBC_TUNABLES`` (set here, in the controlling process, before the workers start; a user's own
    ``glibc.malloc`` settings are kept as they are).

    glibc's default maps every block above its mmap threshold (128 KiB, raised only as larger mapped blocks
    are freed) and unmaps it at free, and trims the heap once twice that lies free at its top; numpy's
    temporaries of 0.1-30 MB (samples, quadrature grids, KDE tables) then page-fault afresh at many an
    allocation.  With a fixed 32 MiB mmap threshold (glibc's largest), a 64 MiB top pad and no trimming
    below 4 GiB, the heap keeps those pages (measured side by side: the test run's system time 14.2 -> 9.8 s
    and 13.8 -> 9.8 s, its wall time 126.6 -> 114.3 s and 120.1 -> 118.4 s; tests/test_sampling.py with
    tests/test_kde.py 17.2 -> 14.4 s and 16.8 -> 14.2 s).  Other C libraries ignore the variable; no result
    depends on it."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return
    current = os.environ.get("GLIBC_TUNABLES", "")
    if "glibc.malloc." not in current:
        os.environ["GLIBC_TUNABLES"] = ":".join(t for t in (current, MALLOC_TUNABLES) if t)


def pytest_collection_finish(session: pytest.Session) -> None:
    """After collection, every imported module, the claim registry and sympy's caches live until the session
    ends: ``gc.freeze()`` moves them to the permanent generation, so that the cyclic collector no longer walks
    them at every full collection (measured: 11 s of the two xdist workers' CPU went to the collector, 4 s of it
    in pytest's five final collections).  Objects made after collection are collected as usual."""
    import gc

    gc.collect()
    gc.freeze()


def pytest_collection_modifyitems(config: pytest.Config, items: list) -> None:
    """The tests marked ``slow`` first (in their collected order), then the rest: pytest-xdist's worksteal
    scheduler hands each worker a contiguous half of this list and an idle worker steals from the back of a
    busy worker's queue, so the last tests of the run are short ones (measured: a 10 s test ending one
    worker's half left the other idle for 7 s)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
