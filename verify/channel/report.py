"""The report of ``verify channel``: its JSON form (written by :mod:`verify.serialize`, the serializer of
the audit's report too), the terminal summary and the Markdown report.

Example
-------
>>> from verify.channel.analysis import analyze
>>> from verify.channel.source import build_channel
>>> print(summary_text(analyze(build_channel("uniform:0.5,1.5"), 1e-2)).splitlines()[0])
verify channel: uniform:0.5,1.5  ->  uniform@[0.5,1.5] on [0.5, 1.5]
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from verify import serialize
from verify.channel.analysis import ChannelReport
from verify.serialize import json_tree, package_versions

__all__ = ["to_json_dict", "write_json", "summary_text", "write_markdown"]


def to_json_dict(rep: ChannelReport) -> dict:
    """The report as plain JSON data (written with sorted keys by :func:`write_json`)."""
    from verify import __version__

    ch, rho, ks, c = rep.channel, rep.channel.density, rep.k_star, rep.constants
    a = rho.assumptions()
    return json_tree({
        "schema": "verify-channel/1",
        "verify_version": __version__,
        "versions": package_versions(),
        "settings": rep.settings,
        "seconds": round(rep.seconds, 3),
        "channel": {"spec": ch.spec.text, "kind": ch.spec.kind, "source": ch.source, "name": rho.name, "family": rho.family,
                    "params": list(rho.params), "support": [rho.lo, rho.hi], "kinks": list(rho.kinks),
                    "smoothness": rho.smoothness, "mean": rho.mean(), "std": rho.std(), "notes": list(ch.notes), "kde": ch.kde},
        "assumptions": {"A1": a.a1, "A2": a.a2, "c2": a.c2, "positive_on_closed_interval": a.positive_on_closed_interval,
                        "min_pdf": a.min_pdf, "argmin_pdf": a.argmin_pdf, "detail": a.detail,
                        "A3": bool(ks.hessian > 0), "A3_detail": f"H(K*) = {ks.hessian:.6g} (eq. hess_Kstar) {'>' if ks.hessian > 0 else '<='} 0"},
        "k_star": {"value": ks.k_star, "b_sing": ks.b_sing, "j_star": ks.j_star, "hessian": ks.hessian, "roots": list(ks.roots),
                   "residual": ks.residual, "method": "numerics.k_star: Brent on the parity-shell PV gradient + Newton polish"},
        "enclosure": rep.enclosure,
        "delta": {"chosen": rep.delta.delta, "d_max": rep.delta.d_max, "rule_met": rep.delta.met, "rule": rep.delta.rule,
                  "candidates": [{"delta": d, "mu0": m, "tau_basin": t, "L0_finite": l, "ok": ok} for d, m, t, l, ok in rep.delta.candidates]},
        "local_constants": {"delta": c.delta, "mu0": c.mu0, "mu0_at": list(c.mu0_at), "L0": c.L0, "L0_at": list(c.L0_at),
                            "tau_kstar": c.tau_kstar, "tau_basin": c.tau_basin, "cb_bar_sup": c.cb_bar_sup,
                            "cb_bar_kstar": c.cb_bar_kstar, "sigma_star_sq": c.sigma_star_sq,
                            "sigma_star_sq_kstar": c.sigma_star_sq_kstar, "pl_holds": c.pl_holds,
                            "condition_number": c.L0 / c.mu0 if c.mu0 > 0 else math.inf,
                            "interval": [ks.k_star - c.delta, ks.k_star + c.delta]},
        "algorithm1": rep.alg1,
        "algorithm2": rep.alg2,
        "learn": rep.learn,
        "uncertainty": rep.uncertainty,
        "k_star_interval": None if rep.uncertainty is None else rep.uncertainty["k_star"]["bootstrap"],
        "hessian_interval": None if rep.uncertainty is None else rep.uncertainty["hessian"]["bootstrap"],
    })


def write_json(rep: ChannelReport, path: str | Path) -> None:
    serialize.write_json(to_json_dict(rep), path)


#: prose lines of the terminal report are wrapped at this width
WIDTH = 100


def _g(x: Any, n: int = 4) -> str:
    """A number as a number: n significant digits, ``n/a`` for a missing value (never ``None`` or a numpy repr)."""
    if x is None:
        return "n/a"
    if isinstance(x, str):
        return x
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return repr(v) if n >= 17 else f"{v:.{n}g}"  # 17 digits: the shortest repr that round-trips


def _ci(pair: Any, n: int = 4) -> str:
    return "n/a" if pair is None else f"[{_g(pair[0], n)}, {_g(pair[1], n)}]"


def _holds(v: Any) -> str:
    return {True: "holds", False: "fails"}.get(v, "not decided")


def _wrap(text: str, indent: str = "  ") -> list[str]:
    return textwrap.wrap(text, WIDTH, subsequent_indent=indent, break_on_hyphens=False) or [""]


def _learn_lines(L: dict, eta: float) -> list[str]:
    st = L["start"]
    out = _wrap(f"learning runs: {L['seeds']} independent runs (seed {L['seed']}); samples: {L['samples']}")
    out += _wrap(f"  start: {st.get('method', st['rule'])}; mean K0 = {_g(st['k0_mean'], 5)} (rule: {st['rule']})", "    ")
    for key, label in (("algorithm1", "Algorithm 1"), ("algorithm2", "Algorithm 2"), ("plug_and_solve", "plug-and-solve")):
        r = L.get(key, {})
        if "skipped" in r:
            out += _wrap(f"  {label}: skipped: {r['skipped']}", "    ")
            continue
        f = r["final"]
        n = r.get("samples_per_run", r.get("n1"))
        ok = r["success"]
        why = "; ".join(f"{why} in {k} of {L['seeds']} runs" for why, k in ok["failures"].items() if k)
        out.append(f"  {label}: K_hat = {_g(f['k_mean'], 5)} (sd {_g(f['k_sd'], 2)} over runs), {_g(n)} samples/run")
        out.append(f"    E[J(K_hat) - J*]/eta = {_g(f['ratio'], 3)}, 95% CI {_ci(f['ratio_ci95'], 3)}"
                   + (f"; tail average {_g(r['tail']['ratio'], 3)}" if "tail" in r else ""))
        out += _wrap(f"    succeeded (J(K_hat) - J* <= eta) in {ok['succeeded']} of {L['seeds']} runs" + (f"; {why}" if why else ""), "      ")
        out += _wrap(f"    {r['verdict']}", "      ")
    return out


def _quantity_line(label: str, value: Any, unc: Any, key: str, digits: int) -> str:
    if unc is None:
        return f"{label} = {_g(value, digits)}"
    q = unc[key]
    return (f"{label} = {_g(value, digits)}   95% CI {_ci(q['bootstrap'])} (bootstrap), {_ci(q['asymptotic'])} (asymptotic)")


def summary_text(rep: ChannelReport) -> str:
    """The terminal report: readable lines, numbers as numbers, prose wrapped at :data:`WIDTH` columns."""
    d = to_json_dict(rep)
    ch, a, k, e, c, u = d["channel"], d["assumptions"], d["k_star"], d["enclosure"], d["local_constants"], d["uncertainty"]
    digits = 17 if e["certified"] else (5 if u is not None else 10)
    L = [f"verify channel: {ch['spec']}  ->  {ch['name']} on [{_g(ch['support'][0], 6)}, {_g(ch['support'][1], 6)}]"]
    L += _wrap(f"  source: {ch['source']}", "    ")
    for note in ch["notes"]:
        L += [""] + _wrap("*** " + note, "    ")
    L += [""] + _wrap(f"assumptions: A1 {_holds(a['A1'])}; A2 {_holds(a['A2'])} ({a['detail']}); A3 {_holds(a['A3'])} ({a['A3_detail']})")
    L.append(_quantity_line("K*    ", k["value"], u, "k_star", digits))
    L.append(_quantity_line("H(K*) ", k["hessian"], u, "hessian", digits if u is None else 4))
    L.append(_quantity_line("J*    ", k["j_star"], u, "j_star", digits))
    L.append(f"  b_sing(K*) = {_g(k['b_sing'], 6)}; {len(k['roots'])} PV root(s)")
    if u is not None:
        L += _wrap(f"  intervals: {u['method']} bootstrap over the {ch['kde']['n']} gains ({u['n_resamples']} resamples, seed {u['seed']}; "
                   f"{u['held_fixed']}) and the {u['asymptotic_method']}; neither contains the KDE's smoothing bias O(h^2)", "    ")
    if e["certified"]:
        L.append(f"  certified: K* in {e['k_star_mid'][:22]} +/- {_g(e['k_star_rad'], 3)}; H in {e['hessian_mid'][:22]} +/- {_g(e['hessian_rad'], 3)}")
        L.append(f"             J* in {e['j_star_mid'][:22]} +/- {_g(e['j_star_rad'], 3)}")
        dist = e["numerics_ulp_distance"]
        L.append(f"  numerics' float64 values lie {_g(dist['k_star'], 3)} (K*), {_g(dist['hessian'], 3)} (H), {_g(dist['j_star'], 3)} (J*) ulp "
                 f"from the balls: {'within' if e['numerics_agrees'] else 'OUTSIDE'} the {_g(e['ulp_tolerance'])}-ulp tolerance")
    else:
        L += _wrap(f"  {e['reason']}", "    ")
    dd = d["delta"]
    L.append(f"N_delta = [{_g(c['interval'][0], 5)}, {_g(c['interval'][1], 5)}]: delta = {_g(dd['chosen'])} (d_max = {_g(dd['d_max'])}; "
             f"{'rule met' if dd['rule_met'] else 'RULE NOT MET on the grid: smallest delta used'})")
    L += _wrap(f"  rule: {dd['rule']}", "    ")
    if u is not None:
        L += _wrap(f"  on the estimate alone the rule gives delta = {_g(u['delta_rule_on_estimate'])}; 95% intervals over N_delta: "
                   f"mu0 {_ci(u['basin']['mu0'])}, L0 {_ci(u['basin']['L0'])}, C_b {_ci(u['basin']['cb_bar_sup'])}", "    ")
    L += _wrap(f"  mu0 = {_g(c['mu0'])}, L0 = {_g(c['L0'])} (L0/mu0 = {_g(c['condition_number'])}), tau(K*) = {_g(c['tau_kstar'])}, "
               f"tau(N_delta) = {_g(c['tau_basin'])}, C_b = {_g(c['cb_bar_sup'])} (sup; {_g(c['cb_bar_kstar'])} at K*), "
               f"sigma_star^2 = {_g(c['sigma_star_sq'])} (bound eq. sigma2_bound)" + ("; mu0, L0, C_b at the conservative ends" if u else ""), "    ")
    if u is not None:
        for w in u["warnings"]:
            L += _wrap(f"*** WARNING: {w}", "    ")
        if not u["meaningful"]:
            L += _wrap("*** WARNING: the intervals are too wide for the algorithm parameters below to mean anything; "
                       "collect more gains before relying on them", "    ")
    a1 = d["algorithm1"]
    if a1["available"]:
        wb = a1["with_bound"]
        L.append(f"Algorithm 1 (eta = {_g(rep.eta)}): eps = {_g(a1['eps'])}, N = {a1['N']}, n* = {a1['n_star']}, step 1/L0 = {_g(a1['step'])}, "
                 f"n* N = {a1['total_samples']}")
        L += _wrap(f"  sigma^2 = {_g(a1['sigma_sq'])} [{a1['sigma_sq_source']}]", "    ")
        L.append(f"  with the literal sigma_star^2 = {_g(wb['sigma_sq'])}: N = {wb['N']}, n* = {wb['n_star']}, n* N = {wb['total_samples']}")
    else:
        L += _wrap(f"Algorithm 1: parameters unavailable: {a1['reason']}")
    a2 = d["algorithm2"]
    if a2["available"]:
        L.append(f"Algorithm 2 (eta = {_g(rep.eta)}, s = {a2['s']}): R = {_g(a2['R'])}, eps = {_g(a2['eps'])}, n1 = {a2['n1']}, N = {a2['N']}, "
                 f"n* = {a2['n_star']}, n1 + n* N = {a2['total_samples']}")
        L += _wrap(f"  {a2['h_rule']} (~{_g(a2['h_at_population_stdev'])} at the channel's stdev); c_R = {_g(a2['c_R'])}, c_1 = {_g(a2['c_1'])}, "
                   f"c_h = {_g(a2['c_h'])} ({a2['constants_source']})", "    ")
        L += _wrap(f"  C_sigma = {_g(a2['C_sigma'])} [{a2['C_sigma_source']}]; eps <= |K|R on N_delta: {_g(a2['eps_le_KR'])}", "    ")
    else:
        L += _wrap(f"Algorithm 2: parameters unavailable: {a2['reason']}")
    if d["learn"] is not None:
        L += [""] + _learn_lines(d["learn"], rep.eta)
    out: list[str] = []
    for line in L:  # any line still longer than WIDTH is wrapped under its own indentation
        ind = " " * (len(line) - len(line.lstrip()))
        out += [line] if len(line) <= WIDTH else textwrap.wrap(line, WIDTH, initial_indent="", subsequent_indent=ind + "  ",
                                                               break_on_hyphens=False)
    return "\n".join(out)


def write_markdown(rep: ChannelReport, path: str | Path) -> None:
    d = to_json_dict(rep)
    ch, a, k, e, c = d["channel"], d["assumptions"], d["k_star"], d["enclosure"], d["local_constants"]
    out = [f"# Channel report: `{ch['spec']}`", "", f"{ch['name']} on [{_g(ch['support'][0])}, {_g(ch['support'][1])}] -- {ch['source']}.", ""]
    for note in ch["notes"]:
        out += [f"> **{note}**", ""]
    out += ["## Assumptions", "", "| assumption | holds | detail |", "|---|---|---|",
            f"| A1 compact positive support | {_holds(a['A1'])} | |", f"| A2 C^2 and rho > 0 | {_holds(a['A2'])} | {a['detail']} |",
            f"| A3 H(K*) > 0 | {_holds(a['A3'])} | {a['A3_detail']} |", "", "## Optimum", "", "| quantity | numerics | certified ball |", "|---|---|---|"]
    for q, key in (("K*", "k_star"), ("H(K*)", "hessian"), ("J*", "j_star")):
        val = k["value"] if key == "k_star" else k[key]
        ball = f"{e[key + '_mid']} ± {_g(e[key + '_rad'], 3)}" if e["certified"] else "-"
        iv = "" if d["uncertainty"] is None else f" (95% CI {_ci(d['uncertainty'][key]['bootstrap'])})"
        out.append(f"| {q} | {_g(val, 17 if e['certified'] else (5 if d['uncertainty'] else 10))}{iv} | {ball} |")
    if not e["certified"]:
        out += ["", e["reason"]]
    for w in ([] if d["uncertainty"] is None else d["uncertainty"]["warnings"]):
        out += ["", f"> **Warning:** {w}"]
    dd = d["delta"]
    out += ["", "## Basin and local constants", "", f"delta = {_g(dd['chosen'])} ({dd['rule']}; rule met: {dd['rule_met']}).", "",
            "| constant | value |", "|---|---|"]
    for key in ("mu0", "L0", "condition_number", "tau_kstar", "tau_basin", "cb_bar_sup", "cb_bar_kstar", "sigma_star_sq", "pl_holds"):
        out.append(f"| {key} | {_g(c[key])} |")
    for name, key in (("Algorithm 1", "algorithm1"), ("Algorithm 2", "algorithm2")):
        p = d[key]
        out += ["", f"## {name} (eta = {rep.eta:g})", ""]
        if not p["available"]:
            out.append(f"unavailable: {p['reason']}")
            continue
        out += [p["rules"] + ".", "", "| parameter | value |", "|---|---|"]
        keys = ("eps", "N", "n_star", "step", "total_samples", "sigma_sq", "sigma_sq_source") if key == "algorithm1" else \
            ("R", "eps", "n1", "N", "n_star", "step", "total_samples", "c_R", "c_1", "c_h", "C_sigma", "C_sigma_source", "h_rule", "eps_le_KR")
        out += [f"| {x} | {_g(p[x])} |" for x in keys]
    if d["learn"] is not None:
        out += ["", "## Learning runs", ""] + ["- " + ln.strip() for ln in _learn_lines(d["learn"], rep.eta)]
    Path(path).write_text("\n".join(out) + "\n")
