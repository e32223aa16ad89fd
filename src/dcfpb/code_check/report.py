"""The code check's report (Markdown) and figures: the scaled suite against the target, hysteresis loops at
both bounds, mu per cycle of the prototype tests."""

from __future__ import annotations

import math

import numpy as np

from ..audit.precision import format_number
from . import constants as C

CASE_WORDS = {"upper": "upper bound", "lower": "lower bound", "explicit": "explicit P-V-T law"}


def _g(v, fmt="{:.3g}"):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return fmt.format(v)


def _verdict(passed) -> str:
    return "not checked" if passed is None else ("**PASS**" if passed else "**FAIL**")


def inputs_lines(res: dict) -> list[str]:
    b = res["bearing"]
    R = b["Rs_mm"] * (2 if b.get("kinematics", "double") == "double" else 1)
    return [
        "## Bearing and site",
        "",
        f"- Bearing: DCFP, slider {b['phi_mm']:g} mm, plate radius Rs {b['Rs_mm']:.0f} mm (R_eff {R:.0f} mm), "
        f"contact pressure {b['pressure_mpa']:g} MPa, law `{b['law']}` with mu0 {b['mu0']:.4g}, designed for "
        f"mu_n {res['mu_n']:g}.",
        f"- Target: {res['target']}.",
        "",
    ]


def prototype_lines(res: dict) -> list[str]:
    p = res["prototype"]
    e = p["elf_nominal"]
    lines = [
        "## 1. lambda_test from the model (prototype tests)",
        "",
        f"The code's prototype sequence ({C.cite('prototype_amplitudes_DM')}) at the design displacement of the "
        f"equivalent lateral force procedure with the nominal friction, D_M {e['D_M_mm']:.0f} mm (T_M "
        f"{e['T_M_s']:.2f} s, beta_M {e['beta_M']:.3f}, B_M {e['B_M']:.3f}), every test a sine at T_M from "
        f"{p['ambient_c']:g} degC, through the P-V-T model; mu per cycle = loop energy / (4 N A).",
        "",
        "| test | amplitude (mm) | cycles | peak velocity (mm/s) | mu per cycle | peak contact T (degC) |",
        "|---|---|---|---|---|---|",
    ]
    for r in p["results"]:
        mu = r["mu_cycle"]
        shown = ", ".join(f"{m:.4f}" for m in mu[:3]) + (f", ..., {mu[-1]:.4f}" if len(mu) > 3 else "")
        lines.append(
            f"| {r['test']} | {r['amplitude_mm']:.0f} | {r['cycles']} | {r['peak_velocity_mm_s']:.0f} | {shown} | "
            f"{r['T_max_C']:.0f} |"
        )
    cold = p["without_heating"]
    lines += [
        "",
        f"Nominal mu (mean of the three cycles at D_M): **{p['mu_nominal']:.4f}**; lambda_test,max "
        f"**{p['lambda_test_max']:.3f}**, lambda_test,min **{p['lambda_test_min']:.3f}** (the first and the last "
        f"cycle at D_M over the nominal). Without the temperature dependence: {cold['lambda_test_max']:.3f} and "
        f"{cold['lambda_test_min']:.3f}, so the frictional heating accounts for "
        f"{_g(100 * p['heating_share_max'], '{:.0f}')} % and {_g(100 * p['heating_share_min'], '{:.0f}')} % of "
        "(lambda - 1); the rest is the rate of loading.",
    ]
    lab = res.get("lab_check")
    if lab:
        d = lab["relative_difference"]
        lines += [
            "",
            f"From EMULATED measured tests of the same bearing (virtual rig, same protocol, through the measured-test "
            f"format): nominal mu {lab['lab']['mu_nominal']:.4f}, lambda_test,max {lab['lab']['lambda_test_max']:.3f}, "
            f"lambda_test,min {lab['lab']['lambda_test_min']:.3f} ({100 * d['mu_nominal']:+.1f} %, "
            f"{100 * d['lambda_test_max']:+.1f} %, {100 * d['lambda_test_min']:+.1f} % from the model's).",
        ]
    return lines + [""]


def bounds_lines(res: dict) -> list[str]:
    b = res["bounds"]
    p = res["prototype"]
    return [
        "## 2. Bounds",
        "",
        f"lambda_max = (1 + {b['lambda_ae_weight']:g} (lambda_ae,max - 1)) lambda_test,max lambda_spec,max = "
        f"(1 + {b['lambda_ae_weight']:g} ({b['lambda_ae_max']:g} - 1)) {p['lambda_test_max']:.3f} x "
        f"{b['lambda_spec_max']:g} = **{b['lambda_max']:.3f}**; lambda_min = (1 - {b['lambda_ae_weight']:g} (1 - "
        f"lambda_ae,min)) lambda_test,min lambda_spec,min = **{b['lambda_min']:.3f}** "
        f"({C.cite('lambda_ae_weight')}). lambda_ae and lambda_spec: the values given, or the defaults of the "
        "constants table below.",
        "",
        f"Upper-bound mu **{b['mu_upper']:.4f}**, lower-bound mu **{b['mu_lower']:.4f}** (nominal "
        f"{p['mu_nominal']:.4f}).",
        "",
    ]


def suite_lines(res: dict) -> list[str]:
    s = res["suite"]
    lo, hi = s["range_s"]
    lines = [
        "## 3. Record suite",
        "",
        f"Scaling range {lo:.2f}..{hi:.2f} s ({C.value('scaling_period_low_TM'):g} T_M at the upper bound, "
        f"{s['elf_upper']['T_M_s']:.2f} s, to {C.value('scaling_period_high_TM'):g} T_M at the lower bound, "
        f"{s['elf_lower']['T_M_s']:.2f} s; {C.cite('scaling_period_low_TM')}). {len(s['pairs'])} pairs of "
        f"{s['n_candidates']} candidates ({s['n_within_factors']} within the allowed factors), each scaled to the "
        f"target in the mean of ln RotD100 over the range, the suite then by {s['amplification']:.3f}: its mean "
        f"RotD100 is at least {s['min_mean_over_target']:.3f} times the target over the range.",
        "",
        "| RSN | earthquake | station | source | scale factor | misfit (sd of ln) |",
        "|---|---|---|---|---|---|",
    ]
    for p in s["pairs"]:
        lines.append(
            f"| {p['rsn']} | {p['event']} | {p['station']} | {p['source']} | {p['scale_factor']:.3f} | "
            f"{p['misfit']:.3f} |"
        )
    return lines + [""]


def response_lines(res: dict) -> list[str]:
    r = res["response"]
    lines = [
        "## 4. Response histories (2D, rigid mass on the bearing)",
        "",
        "| case | mu | D_M (mm) | D_TM (mm) | peak force / W | residual (mm), mean / max |",
        "|---|---|---|---|---|---|",
    ]
    for case, c in r["cases"].items():
        lines.append(
            f"| {CASE_WORDS[case]} | {_g(c['mu'], '{:.4f}')} | {c['D_M_mm']:.0f} | {c['D_TM_mm']:.0f} | "
            f"{c['force_max_W']:.3f} | {format_number(c['residual_mm'], 'residual_mm')} / "
            f"{format_number(c['residual_max_mm'], 'residual_mm')} |"
        )
    g = r["governs"]
    cs = r["cases"]
    between = (
        min(cs["upper"]["D_M_mm"], cs["lower"]["D_M_mm"])
        <= cs["explicit"]["D_M_mm"]
        <= max(cs["upper"]["D_M_mm"], cs["lower"]["D_M_mm"])
    )
    tf = cs["lower"]["torsion_factor"]
    lines += [
        "",
        f"D_TM = D_M (1 + (y / P_T^2) 12 e / (b^2 + d^2)) = {tf:.3f} D_M, not less than "
        f"{C.value('torsion_floor'):g} D_M ({C.cite('torsion_coefficient')}). The {CASE_WORDS[g['D_M_mm']]} "
        f"governs the displacement, the {CASE_WORDS[g['force_max_W']]} the force, the "
        f"{CASE_WORDS[g['residual_mm']]} the residual displacement. The explicit-law D_M "
        + (
            "lies between the bounds."
            if between
            else "lies outside the bounds: the law's friction over the suite leaves the range the bounds span."
        ),
        "",
    ]
    return lines


def check_lines(res: dict) -> list[str]:
    lines = ["## 5. Checks", "", "| clause | check | value | limit | result | note |", "|---|---|---|---|---|---|"]
    for c in res["checks"]:
        cells = (c["clause"], c["check"], _g(c["value"]), c["limit"], _verdict(c["passed"]), c["note"])
        lines.append("| " + " | ".join(cells) + " |")
    return lines + [""]


def constants_lines(used: dict | None = None) -> list[str]:
    lines = [
        "## Code constants used",
        "",
        "From `dcfpb/data/codes/code_constants.csv`; where a value could not be checked against the code's "
        "text it is a parameter of the check.",
        "",
        "| key | value | code, clause | checked |",
        "|---|---|---|---|",
    ]
    for k, r in (used or C.table()).items():
        value = f"**{r['value']}** (given)" if r.get("overridden") else r["value"]
        lines.append(f"| {k} | {value} | {r['code']} {r['clause']} | {r['checked']} |")
    return lines + [""]


def markdown(res: dict, figure_names: dict | None = None) -> str:
    """The whole report."""
    figure_names = figure_names or {}
    lines = ["# Code-format design check of a DCFP isolation layer", ""]
    passed = [c["passed"] for c in res["checks"]]
    lines += [
        f"**{sum(p is True for p in passed)} checks pass, {sum(p is False for p in passed)} fail, "
        f"{sum(p is None for p in passed)} not checked.** The friction bounds come from the bearing's own P-V-T "
        "model (lambda_test) and the code's default factors for aging, environment and specification; the "
        "response from the model on a suite scaled to the target.",
        "",
    ]
    lines += inputs_lines(res) + prototype_lines(res) + bounds_lines(res) + suite_lines(res)
    lines += response_lines(res) + check_lines(res)
    for key, cap in (
        ("suite", "scaled suite against the target"),
        ("loops", "hysteresis loops at both bounds"),
        ("cycles", "mu per cycle of the prototype tests"),
    ):
        if key in figure_names:
            lines += [f"![{cap}]({figure_names[key]})", ""]
    lines += constants_lines(res.get("constants_used"))
    return "\n".join(lines)


def figures(res: dict) -> dict:
    """{name: matplotlib figure}: suite, loops, cycles."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = {}
    s = res["suite"]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    T = s["periods_s"]
    for p in s["pairs"]:
        ax.loglog(T, p["scale_factor"] * p["sa_g"], color="0.75", lw=0.8)
    ax.loglog(T, s["mean_sa_g"], "b-", lw=2, label="suite mean (RotD100, scaled)")
    ax.loglog(T, s["target_sa_g"], "k--", lw=2, label="target")
    ax.set(xlabel="period (s)", ylabel="spectral acceleration (g)", title="Scaled suite over the scaling range")
    ax.legend()
    out["suite"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    cases = res["response"]["cases"]
    k = int(np.argmax([r["d_max_mm"] for r in cases["lower"]["runs"]]))
    W = res["bearing"]["pressure_mpa"] * math.pi * res["bearing"]["phi_mm"] ** 2 / 4.0
    for case, style in (("upper", "r-"), ("lower", "b-")):
        r = cases[case]["runs"][k]
        ax.plot(r["ux_mm"], r["Fx_N"] / W, style, lw=0.7, label=f"{CASE_WORDS[case]}, mu {cases[case]['mu']:.4f}")
    ax.set(
        xlabel="displacement x (mm)", ylabel="force x / W", title=f"Hysteresis, RSN {cases['lower']['runs'][k]['rsn']}"
    )
    ax.legend()
    out["loops"] = fig
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    n = 0
    for r in res["prototype"]["results"]:
        mu = r["mu_cycle"]
        ax.plot(np.arange(n + 1, n + 1 + len(mu)), mu, "o-", ms=3, label=r["test"])
        n += len(mu)
    ax.axhline(res["prototype"]["mu_nominal"], color="k", ls="--", lw=1, label="nominal")
    ax.set(xlabel="cycle of the sequence", ylabel="mu per cycle", title="Prototype tests through the P-V-T model")
    ax.legend(fontsize=7)
    out["cycles"] = fig
    return out
