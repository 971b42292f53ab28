"""The paper's claims as pytest items: ``pytest --verify-claims GLOB`` (entry point ``pytest11``).

Each claim selected by a ``--verify-claims`` glob (repeatable, as ``verify --claim``) is one test
item named by its id: it passes when the claim is confirmed, fails when it is a discrepancy (the
evidence, :attr:`verify.model.Outcome.detail`, is the failure message) or when its check could not
run (verdict "error"), and is skipped with the reason when inconclusive or stale.  ``--verify-full``
runs the paper-scale audit, ``--verify-paper PATH`` audits another version of the paper's source,
``--verify-seed N`` sets the root seed.  Works with ``-k``, ``--junitxml`` and ``-n`` (pytest-xdist:
each worker runs its share with its own :class:`~verify.model.AuditContext`).  Without
``--verify-claims`` the plugin collects nothing.

Example
-------
>>> ClaimItem.outcome_kind("confirmed"), ClaimItem.outcome_kind("stale"), ClaimItem.outcome_kind("discrepancy")
('pass', 'skip', 'fail')
"""

from __future__ import annotations

from typing import Any, Optional

import pytest

__all__ = ["LIBRARY_PACKAGES", "pytest_addoption", "pytest_configure", "pytest_collection_modifyitems", "pytest_unconfigure", "ClaimItem", "ClaimFailure"]

_STATE: dict[str, Any] = {}


#: this distribution's top-level packages: library code, not test modules (see :func:`_library_asserts_plain`)
LIBRARY_PACKAGES = ("numerics", "proofs_checks", "verify", "benchmarks")


def _library_asserts_plain(pluginmanager: Any) -> None:
    """Leave the modules of :data:`LIBRARY_PACKAGES` to Python's own import, without assertion rewriting.

    pytest marks every module of a distribution that declares a ``pytest11`` entry point for assertion
    rewriting, as if it were a test module: here the ~200 modules of numerics, proofs_checks and verify.
    Without cached bytecode (``PYTHONDONTWRITEBYTECODE``, as on this project's machines) the rewrite is
    redone in every pytest process: 0.4 s of each one's start, measured (this project's collection 5.3 s -> 4.9 s).
    Their few internal asserts need no introspection; test modules and conftest files are rewritten as
    before.  (pytest's public switch is per module, ``PYTEST_DONT_REWRITE`` in its docstring; the set of
    marked names is internal, so this does nothing if it is not there.)"""
    hook = getattr(pluginmanager, "rewrite_hook", None)
    marked = getattr(hook, "_must_rewrite", None)
    if isinstance(marked, set):
        marked.difference_update(LIBRARY_PACKAGES)
        cache = getattr(hook, "_marked_for_rewrite_cache", None)
        if isinstance(cache, dict):
            cache.clear()


def pytest_addoption(parser: Any, pluginmanager: Any) -> None:
    _library_asserts_plain(pluginmanager)
    g = parser.getgroup("verify", "the paper's claims as test items (verify.pytest_plugin)")
    g.addoption("--verify-claims", action="append", default=[], metavar="GLOB",
                help="collect the claims whose id matches GLOB as test items (repeatable; e.g. 'sec6.setup.*')")
    g.addoption("--verify-full", action="store_true", default=False, help="paper-scale recomputation (default: quick)")
    g.addoption("--verify-paper", default=None, metavar="PATH", help="audit this version of the paper's source (default: the shipped one)")
    g.addoption("--verify-seed", type=int, default=0, metavar="N", help="root seed of the audit (default 0)")


class ClaimFailure(Exception):
    """A claim that is not confirmed: its message is the evidence."""


def _fail_exit(msg: str) -> None:
    """Bad input: one line and exit status 2 (as the ``verify`` command)."""
    pytest.exit(f"verify: error: {msg}", returncode=2)


def pytest_configure(config: Any) -> None:
    config.addinivalue_line("markers", "verify_claim: a claim of the paper collected by --verify-claims")
    globs = config.getoption("verify_claims")
    if not globs:
        return
    from verify import anchors
    from verify.paper import load_paper
    from verify.selection import select_claims

    try:
        paper = load_paper(config.getoption("verify_paper"))
        claims = select_claims(globs, resolve=False)
    except ValueError as exc:  # a glob that matches nothing, a --verify-paper that is not a text file
        _fail_exit(str(exc).replace("--claim ", "--verify-claims ").replace("(see --list)", "(see verify --list)"))
    if config.getoption("verify_seed") < 0:
        _fail_exit(f"--verify-seed must be a non-negative integer, got {config.getoption('verify_seed')}")
    resolved, stale = anchors.resolve_all(claims, paper)
    _STATE.update(claims=resolved, stale=stale, ctx=None)


def _context(config: Any) -> Any:
    if _STATE.get("ctx") is None:
        from verify.model import AuditContext

        # one context per process (per xdist worker); no background pool inside a test process
        _STATE["ctx"] = AuditContext(mode="full" if config.getoption("verify_full") else "quick",
                                     seed=config.getoption("verify_seed"), parallel=False)
    return _STATE["ctx"]


class ClaimItem(pytest.Item):
    """One claim of the paper, run by :func:`verify.audit.run_claim`."""

    def __init__(self, *, claim: Any, stale: Optional[str] = None, **kw: Any) -> None:
        super().__init__(**kw)
        self.claim = claim
        self.stale = stale
        self.add_marker(pytest.mark.verify_claim)
        self.user_properties.append(("ref", claim.ref))

    @staticmethod
    def outcome_kind(verdict: str) -> str:
        """'pass', 'fail' or 'skip' for a verdict."""
        return {"confirmed": "pass", "inconclusive": "skip", "stale": "skip"}.get(verdict, "fail")

    def runtest(self) -> None:
        from verify.audit import run_claim

        if self.stale is not None:
            pytest.skip(f"stale: {self.stale}")
        o = run_claim(self.claim, _context(self.config))
        self.user_properties.append(("verdict", o.verdict))
        kind = self.outcome_kind(o.verdict)
        if kind == "skip":
            pytest.skip(f"{o.verdict}: {o.detail}")
        if kind == "fail":
            raise ClaimFailure(f"{o.verdict}: {o.detail}" + (f"\n{o.traceback}" if o.traceback else ""))

    def repr_failure(self, excinfo: Any, style: Any = None) -> Any:
        if isinstance(excinfo.value, ClaimFailure):
            return f"{self.claim.id} [{self.claim.ref}]\n  statement: {self.claim.statement}\n  {excinfo.value}"
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[str, int, str]:
        return "verify-claims", 0, f"claim {self.claim.id}"


class ClaimCollection(pytest.Collector):
    """The parent node of the claim items (node ids ``verify-claims::<claim id>``)."""

    def collect(self) -> list:
        return []


@pytest.hookimpl(tryfirst=True)  # before -k / -m deselect
def pytest_collection_modifyitems(session: Any, config: Any, items: list) -> None:
    if not _STATE.get("claims"):
        return
    stale = _STATE["stale"]
    parent = ClaimCollection.from_parent(session, name="verify-claims", nodeid="verify-claims")
    for c in _STATE["claims"]:
        items.append(ClaimItem.from_parent(parent, name=c.id, claim=c, stale=stale.get(c.id)))


def pytest_unconfigure(config: Any) -> None:
    ctx = _STATE.pop("ctx", None)
    if ctx is not None:
        ctx.close()
    _STATE.clear()
