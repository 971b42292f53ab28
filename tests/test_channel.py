"""``verify channel SPEC`` (verify/channel/, verify/cli/channel.py) and the generic Arb enclosures behind it.

Every SPEC form runs end to end (in process through ``verify.cli.main(["channel", ...])``, and twice through a subprocess
for the exit codes); bad specifications exit 2 with one line on stderr; the JSON report is
parseable with sorted keys; the certified Arb ball of a Beta(2, 5) channel on [0.3, 1.8] agrees with
numerics' float64 K*.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from flint import arb, ctx

import numerics
from proofs_checks.arb_enclosures import (
    PREC,
    TARGET_RADIUS,
    ULP_TOLERANCE,
    ball_distance_ulp,
    beta_arb,
    enclosures_for,
    triangular_arb,
    truncnorm_arb,
    uniform_arb,
)
from verify.cli import main as verify_main

ROOT = Path(__file__).resolve().parents[1]

#: pdf agreement between the exact Arb twins and numerics' closed forms: float64 rounding of a few terms
PDF_RTOL = 1e-13
#: a shifted K* must be detected: 1e-12 is ~10^4 ulp of K*, far beyond ULP_TOLERANCE
SHIFT = 1e-12


def run_main(tmp_path: Path, *args: str, name: str = "r") -> tuple[int, dict]:
    out = tmp_path / f"{name}.json"
    code = verify_main(["channel", *args, "--json", str(out)])
    return code, (json.loads(out.read_text()) if out.exists() else {})


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "verify", "channel", *args], capture_output=True, text=True, timeout=120, cwd=ROOT)


# ----------------------------------------------------------------------------- Arb enclosures
def test_beta25_enclosure_contains_numerics_kstar() -> None:
    e = enclosures_for(beta_arb(2, 5, "0.3", "1.8"))
    ks = numerics.k_star(numerics.beta(2.0, 5.0, 0.3, 1.8))
    assert e.k_star_rad <= TARGET_RADIUS and e.hessian_rad <= TARGET_RADIUS and e.j_star_rad <= TARGET_RADIUS
    assert bool(e.grad_lo < 0) and bool(e.grad_hi > 0) and bool(e.hessian_on_bracket > 0)
    # a float cannot sit inside a 1e-40 ball: numerics' K* must lie within ULP_TOLERANCE ulp of it
    with ctx.workprec(PREC):
        widened = arb(e.k_star.mid(), e.k_star.rad() + ULP_TOLERANCE * math.ulp(ks.k_star))
        assert widened.contains(arb(ks.k_star))
        assert not widened.contains(arb(ks.k_star + SHIFT))  # the check can fail
    assert ball_distance_ulp(ks.hessian, e.hessian) <= ULP_TOLERANCE


@pytest.mark.parametrize(
    "arb_dens, dens",
    [
        (beta_arb(2, 5, "0.3", "1.8"), numerics.beta(2.0, 5.0, 0.3, 1.8)),
        (beta_arb(3, 1, "0.5", "2"), numerics.beta(3.0, 1.0, 0.5, 2.0)),
        (triangular_arb("0.4", "0.7", "1.9"), numerics.triangular(0.4, 0.7, 1.9)),
        (truncnorm_arb("1.2", "0.4", "0.5", "2"), numerics.truncated_normal(1.2, 0.4, 0.5, 2.0)),
        (uniform_arb("0.92", "1.08"), numerics.uniform(0.92, 1.08)),
    ],
    ids=["beta25", "beta31", "triangular", "truncnorm", "uniform"],
)
def test_arb_twins_match_scipy_pdfs_and_mass(arb_dens, dens) -> None:
    b = np.linspace(dens.lo, dens.hi, 9)[1:-1]
    b = b[~np.isin(b, dens.kinks)]
    with ctx.workprec(PREC):
        exact = np.array([float(arb_dens.rho_at(arb(float(x))).mid()) for x in b])
        mass = float(arb_dens.mass().mid())
    np.testing.assert_allclose(dens.pdf(b), exact, rtol=PDF_RTOL)
    assert abs(mass - 1.0) < PDF_RTOL


def test_arb_constructors_refuse_bad_parameters() -> None:
    with pytest.raises(ValueError, match="integer"):
        beta_arb("2.5", 3, "0.5", "1.5")
    with pytest.raises(ValueError, match="float"):
        uniform_arb(0.5, 1.5)  # floats are not the decimals the user typed
    with pytest.raises(ValueError, match="apex"):
        triangular_arb("0.4", "2", "1.9")


# ----------------------------------------------------------------------------- every SPEC form
def test_beta_spec_through_subprocess_json_sorted(tmp_path: Path) -> None:
    j, m = tmp_path / "b.json", tmp_path / "b.md"
    r = cli("beta:2,5@0.3,1.8", "--json", str(j), "--markdown", str(m))
    assert r.returncode == 0, r.stderr
    text = j.read_text()
    d = json.loads(text)
    assert text == json.dumps(d, sort_keys=True, indent=2) + "\n"  # keys sorted at every level
    assert d["enclosure"]["certified"] and d["enclosure"]["numerics_agrees"]
    assert d["enclosure"]["k_star_rad"] <= TARGET_RADIUS
    ks = numerics.k_star(numerics.beta(2.0, 5.0, 0.3, 1.8)).k_star
    assert d["k_star"]["value"] == ks
    assert d["assumptions"]["A1"] and not d["assumptions"]["A2"]  # Beta(2,5) vanishes at both ends
    assert d["algorithm1"]["available"] and d["algorithm2"]["available"] and d["delta"]["rule_met"]
    assert "K*" in r.stdout and "Algorithm 2" in r.stdout and "# Channel report" in m.read_text()


def test_bad_spec_through_subprocess_one_line() -> None:
    r = cli("beta:2")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert lines == ["verify channel: error: expected beta:A,B@LO,HI such as beta:2,5@0.3,1.8, got 'beta:2'"]


@pytest.mark.parametrize(
    "args, family, certified",
    [
        (("truncnorm:1.2,0.4@0.5,2",), "truncnorm", True),
        (("triangular:0.4,0.7,1.9",), "triangular", True),
        (("uniform:0.5,1.5",), "uniform", True),
        (("uniform@0.5,1.5", "--delta", "0.05"), "uniform", True),
        (("D2", "--delta", "0.1"), "beta", True),
        (("beta:2.5,3@0.5,1.5", "--delta", "0.1"), "beta", False),
        (("tests.channel_fixture:wavy_pdf", "--support", "0.5,1.5", "--smoothness", "inf", "--delta", "0.1"), "callable", False),
        (("tests.channel_fixture:beta25", "--delta", "0.2"), "beta", True),
    ],
    ids=["truncnorm", "triangular", "uniform-colon", "uniform-at", "D2", "beta-noninteger", "module-pdf", "module-density"],
)
def test_spec_forms(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args, family, certified) -> None:
    monkeypatch.chdir(ROOT)
    code, d = run_main(tmp_path, *args)
    assert code == 0
    assert d["channel"]["family"] == family
    assert d["enclosure"]["certified"] is certified
    if not certified:
        assert d["enclosure"]["reason"].startswith("no certified enclosure (not analytic / not representable)")
    else:
        assert d["enclosure"]["numerics_ulp_distance"]["k_star"] <= ULP_TOLERANCE
    assert d["k_star"]["hessian"] > 0 and d["local_constants"]["mu0"] > 0
    lo, hi = d["channel"]["support"]
    assert -1.0 / lo < d["k_star"]["value"] < -1.0 / hi  # the pole is interior (lem:strict-cusp-optimum)


def test_delta_rule_is_met_by_the_choice(tmp_path: Path) -> None:
    code, d = run_main(tmp_path, "truncnorm:1.2,0.4@0.5,2")
    assert code == 0
    dd, c, k = d["delta"], d["local_constants"], d["k_star"]
    assert dd["rule_met"] and c["mu0"] >= 0.5 * k["hessian"] and c["tau_basin"] >= 0.25 * c["tau_kstar"]
    # every larger grid delta failed the rule (they are listed first)
    assert all(not x["ok"] for x in dd["candidates"][:-1]) and dd["candidates"][-1]["ok"]


def _write_gains(tmp_path: Path) -> tuple[Path, Path]:
    x = numerics.beta(2.0, 5.0, 0.3, 1.8).sample(np.random.default_rng(7), 600)
    txt, csvf = tmp_path / "gains.txt", tmp_path / "gains.csv"
    txt.write_text("# observed gains\n" + "\n".join(repr(float(v)) for v in x) + "\n")
    csvf.write_text("t,gain\n" + "\n".join(f"{i},{float(v)!r}" for i, v in enumerate(x)) + "\n")
    return txt, csvf


def test_gains_file_builds_kde_and_learns_by_bootstrap(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    txt, csvf = _write_gains(tmp_path)
    code, d = run_main(tmp_path, "--gains-file", str(txt), "--learn", "--seeds", "3", name="g")
    out = capsys.readouterr().out
    assert code == 0
    assert "DENSITY ESTIMATED FROM DATA" in out and "bootstrap" in out
    assert d["channel"]["kde"]["n"] == 600 and d["channel"]["kde"]["s"] == 2
    x = np.loadtxt(txt)
    assert d["channel"]["support"] == [float(x.min()), float(x.max())]
    assert d["learn"]["samples"].startswith("bootstrap")
    assert not d["enclosure"]["certified"]
    code2, d2 = run_main(tmp_path, "--gains-file", str(csvf), "--column", "gain", "--delta", "0.05", name="c")
    code3, d3 = run_main(tmp_path, "--gains-file", str(csvf), "--column", "1", "--delta", "0.05", name="i")
    assert code2 == code3 == 0 and d2["k_star"]["value"] == d3["k_star"]["value"]


def test_learn_reports_guarantee_ratio(tmp_path: Path) -> None:
    code, d = run_main(tmp_path, "D2", "--delta", "0.1", "--learn", "--seeds", "6", "--seed", "3")
    assert code == 0
    L = d["learn"]
    for key in ("algorithm1", "algorithm2", "plug_and_solve"):
        row = L[key]["final"]
        assert row["ratio"] >= 0 and row["ratio_ci95"][0] <= row["ratio"] <= row["ratio_ci95"][1]
    assert L["algorithm1"]["samples_per_run"] == d["algorithm1"]["total_samples"]
    assert L["algorithm2"]["samples_per_run"] == d["algorithm2"]["total_samples"]
    code2, d2 = run_main(tmp_path, "D2", "--delta", "0.1", "--learn", "--seeds", "6", "--seed", "3", name="again")
    assert d2["learn"]["algorithm1"]["final"] == L["algorithm1"]["final"]  # same seed -> same numbers


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "args, fragment",
    [
        (("beta:2,5@0.3",), "expected beta:A,B@LO,HI"),
        (("beta:x,5@0.3,1.8",), "expected numbers"),
        (("beta:0.5,2@0.3,1.8",), "Beta shapes must satisfy"),
        (("uniform@1.5,0.5",), "b_min < b_max"),
        (("triangular:0.4,0.7",), "expected triangular:LO,APEX,HI"),
        (("foo",), "expected FAMILY:PARAMS@LO,HI"),
        (("nosuchmodule_xyz:f",), "cannot import module"),
        (("tests.channel_fixture:wavy_pdf",), "expected --support"),
        (("tests.channel_fixture:unnormalized_pdf", "--support", "0.5,1.5"), "integrate to 1"),
        (("tests.channel_fixture:broken",), "expected a numerics.Density"),
        (("D2", "--support", "0.5,1.5"), "--support applies only"),
        (("D2", "--eta", "3"), "expected --eta in (0, 1)"),
        (("D2", "--bogus"), "unrecognized arguments"),
        ((), "expected exactly one of SPEC and --gains-file"),
        (("--gains-file", "/nonexistent/gains.txt"), "cannot read --gains-file"),
    ],
)
def test_bad_specs_exit_2_with_one_line(args, fragment, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture) -> None:
    monkeypatch.chdir(ROOT)
    assert verify_main(["channel", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("verify channel: error: ") and fragment in err[0], err


def test_bad_gains_files(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    _, csvf = _write_gains(tmp_path)
    few = tmp_path / "few.txt"
    few.write_text("1.0\n1.1\n")
    neg = tmp_path / "neg.txt"
    neg.write_text("\n".join(["1.0"] * 30 + ["-0.5"]) + "\n")
    for args, fragment in (((str(csvf),), "pass --column"), ((str(csvf), "--column", "nope"), "is not a header"),
                           ((str(few),), "at least"), ((str(neg),), "positive finite gain")):
        extra = ["--column", args[2]] if len(args) == 3 else []
        assert verify_main(["channel", "--gains-file", args[0], *extra]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and fragment in err[0], err
