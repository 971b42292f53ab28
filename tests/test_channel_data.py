"""Data-driven channels (issue 16): numerics.from_samples, the 95% intervals of verify.channel.uncertainty,
the learner's start, and the readable output of ``verify channel`` (subprocess).

* from_samples against the family it was sampled from: K* within a tolerance derived from n (4 asymptotic
  standard deviations plus the smoothing-bias allowance), the assumption report names the estimator;
* the one-gain integrals behind the bootstrap reproduce numerics' PV gradient, cost and Hessian of the KDE;
* coverage: the bootstrap interval contains the true K* in >= 90% of 200 synthetic data sets (nominal 95%);
* the learner's start never uses K* (numerics.k_star raises inside the learner);
* the CLI prints no 'None', no numpy repr, K_hat with its spread and per-method success, and writes
  k_star_interval / hessian_interval and the figures.
"""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import numerics
from verify.channel import analyze, build_channel, learn
from verify.channel.kde_functionals import one_gain_integrals
from verify.channel.uncertainty import bootstrap_uncertainty

ROOT = Path(__file__).resolve().parents[1]
BETA = (2.0, 5.0, 0.3, 1.8)
#: coverage test: data sets, gains per set, resamples per set, K grid
COVERAGE_SETS, COVERAGE_N, COVERAGE_RESAMPLES, COVERAGE_GRID = 200, 300, 100, 33


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "verify", "channel", *args], capture_output=True, text=True, timeout=300, cwd=ROOT)


def _gains_csv(tmp_path: Path, n: int = 2000, seed: int = 16) -> Path:
    x = numerics.beta(*BETA).sample(np.random.default_rng(np.random.SeedSequence(seed)), n)
    p = tmp_path / "gains.csv"
    p.write_text("A,B\n" + "\n".join(f"{i},{float(v)!r}" for i, v in enumerate(x)) + "\n")
    return p


# ----------------------------------------------------------------------------- from_samples
@pytest.mark.parametrize("family", [numerics.beta(*BETA), numerics.truncated_normal(1.2, 0.4, 0.5, 2.0)], ids=["beta25", "truncnorm"])
def test_from_samples_recovers_the_family(family) -> None:
    n = 2000
    x = family.sample(np.random.default_rng(3), n)
    rho = numerics.from_samples(x, support=family.support)
    assert isinstance(rho, numerics.Density) and rho.family == "kde" and rho.samples.size == n
    truth, est = numerics.k_star(family), numerics.k_star(rho)
    u = bootstrap_uncertainty(rho, n_resamples=100, grid=33)
    # tolerance from n: 4 delta-method sd (~ 1/sqrt(n h)) plus the O(h^2) smoothing bias, bounded by the sd itself here
    tol = 5.0 * u.k_star.asymptotic_sd
    assert abs(est.k_star - truth.k_star) <= tol, (est.k_star, truth.k_star, tol)
    assert not abs(est.k_star - (truth.k_star + 3 * tol)) <= tol  # the check can fail
    assert abs(est.j_star - truth.j_star) <= 5.0 * u.j_star.asymptotic_sd
    lo, hi = u.k_star.bootstrap
    assert lo < est.k_star < hi
    # every population-level function takes it
    c = numerics.local_constants(rho, 0.05)
    assert c.mu0 > 0 and np.isfinite(float(numerics.cost(rho, est.k_star))) and float(numerics.hessian(rho, est.k_star)) > 0


def test_from_samples_assumption_report_names_the_estimator() -> None:
    x = numerics.beta(*BETA).sample(np.random.default_rng(0), 500)
    a = numerics.from_samples(x).assumptions()
    assert a.a1 and a.c2 is None and a.a2 is None
    assert "artefact of the estimator" in a.detail and "not evidence about the channel" in a.detail
    assert "data's range" in a.detail
    assert "support given" in numerics.from_samples(x, support=(0.3, 1.8)).assumptions().detail


@pytest.mark.parametrize("kwargs, fragment", [({"bandwidth": "silverman"}, "bandwidth must be"), ({"bandwidth": -0.1}, "bandwidth must be"),
                                              ({"draws": "x"}, "draws must be"), ({"support": (0.5, 0.9)}, "outside support"),
                                              ({"order": 3}, "kernel order")])
def test_from_samples_bad_input(kwargs, fragment) -> None:
    x = numerics.beta(*BETA).sample(np.random.default_rng(0), 100)
    with pytest.raises(ValueError, match=fragment):
        numerics.from_samples(x, **kwargs)


def test_one_gain_integrals_reproduce_numerics_on_the_kde() -> None:
    x = numerics.beta(*BETA).sample(np.random.default_rng(5), 800)
    rho = numerics.from_samples(x)
    K = np.array([-1.8, -1.3, -0.9])
    f = one_gain_integrals(rho, K)
    Z = f.z.mean()
    assert abs(Z - rho.mass) < 1e-8
    np.testing.assert_allclose(f.phi.mean(1) / Z, numerics.grad(rho, K), atol=1e-5)
    np.testing.assert_allclose(f.j.mean(1) / Z, numerics.cost(rho, K), atol=1e-5)
    np.testing.assert_allclose(f.dphi.mean(1) / Z, numerics.hessian(rho, K), rtol=5e-4)  # exact FD vs binned KDE + quadrature
    np.testing.assert_allclose(f.r.mean(1) / Z, rho.pdf(-1.0 / K), atol=1e-8)


# ----------------------------------------------------------------------------- coverage
@pytest.mark.slow
def test_bootstrap_interval_covers_the_true_kstar() -> None:
    truth = numerics.beta(*BETA)
    kt = numerics.k_star(truth).k_star
    hits = 0
    for i in range(COVERAGE_SETS):
        x = truth.sample(np.random.default_rng(np.random.SeedSequence([i, 99])), COVERAGE_N)
        u = bootstrap_uncertainty(numerics.from_samples(x, support=truth.support), n_resamples=COVERAGE_RESAMPLES, seed=i, grid=COVERAGE_GRID)
        lo, hi = u.k_star.bootstrap
        hits += lo <= kt <= hi
    assert hits / COVERAGE_SETS >= 0.90, hits


# ----------------------------------------------------------------------------- the learner
def test_learner_start_never_uses_kstar(monkeypatch: pytest.MonkeyPatch) -> None:
    rep = analyze(build_channel("D2"), 5e-2, delta=0.1)
    kstar = rep.k_star.k_star

    def forbidden(*a, **k):
        raise AssertionError("the learner called numerics.k_star")

    import numerics.basin
    import numerics.optimum

    for mod in (numerics, numerics.optimum, numerics.basin):
        monkeypatch.setattr(mod, "k_star", forbidden)
    L = learn(rep, seeds=4, max_samples=50_000)
    st = L["start"]
    assert st["k_centre"] == 0.5 * (-1.0 / 0.5 - 1.0 / 1.5)  # the centre of the stationary interval of D2
    assert "preliminary phase" in st["method"] and st["prelim_samples"] > 0
    assert abs(L["k0"] - (kstar + 0.05)) > 1e-6  # not the old K* + delta/2
    for key in ("algorithm1", "algorithm2", "plug_and_solve"):
        s = L[key]["success"]
        assert 0 <= s["succeeded"] <= 4 and s["succeeded"] + sum(s["failures"].values()) >= 4


# ----------------------------------------------------------------------------- readable output (subprocess)
def test_gains_file_cli_output_and_json(tmp_path: Path) -> None:
    csvf = _gains_csv(tmp_path, n=1000)
    j, figs = tmp_path / "r.json", tmp_path / "figs"
    r = _cli("--gains-file", str(csvf), "--column", "B", "--eta", "0.05", "--learn", "--seeds", "4", "--resamples", "100",
             "--json", str(j), "--figures", str(figs))
    assert r.returncode == 0, r.stderr
    out = r.stdout
    for bad in ("None", "np.float64", "np.int64", "array("):
        assert bad not in out, bad
    long = [line for line in out.splitlines() if len(line) > 100]  # report.WIDTH
    assert not long, long
    assert "95% CI" in out and "(bootstrap)" in out and "(asymptotic)" in out
    assert "A2 not decided" in out and "artefact of the estimator" in out
    assert "K_hat =" in out and "sd " in out and "succeeded" in out and "preliminary phase" in out
    d = json.loads(j.read_text())
    k, (lo, hi), (hlo, hhi) = d["k_star"]["value"], d["k_star_interval"], d["hessian_interval"]
    assert lo < k < hi and hlo < d["k_star"]["hessian"] < hhi
    assert d["uncertainty"]["level"] == 0.95 and d["delta"]["chosen"] >= max(k - lo, hi - k) - 1e-12
    assert {p.name for p in figs.iterdir()} == {"channel_density.png", "channel_cost.png", "channel_learning.png"}
    assert "verify channel --learn" in r.stderr  # progress went to stderr


def test_callable_that_vanishes_reports_a2_fails(tmp_path: Path) -> None:
    r = _cli("tests.channel_fixture:ramp_pdf", "--support", "0.5,1.5", "--delta", "0.05")
    assert r.returncode == 0, r.stderr
    assert "A2 fails" in r.stdout and "None" not in r.stdout


def test_error_messages_print_plain_numbers() -> None:
    r = _cli("tests.channel_fixture:negative_pdf", "--support", "0.5,1.5")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "nonnegative" in r.stderr and "np." not in r.stderr and "got -0.5 at b = 0.5" in r.stderr


def test_progress_is_sparse_without_a_tty() -> None:
    from verify.progress import Progress

    s = io.StringIO()
    p = Progress(stream=s)
    for i in range(200):
        p(i, 200, f"claim.{i}")
    p(200, 200, "")
    lines = [ln for ln in s.getvalue().splitlines() if ln.strip()]
    assert 1 <= len(lines) <= 5 and "200/200" in lines[-1] and "\r" not in s.getvalue()


def test_audit_figures_follow_the_claim_selection() -> None:
    from verify.figures import FIGURE_CLAIMS, selected_figures

    assert [n for n, _ in selected_figures(["fig:sgd-rate.gap_slope.D2"])] == ["experiments.sgd_rate"]
    assert [n for n, _ in selected_figures(["sm3.frullani"])] == []
    assert len(selected_figures(None)) == len(FIGURE_CLAIMS) == 6
