"""The real case's report: reports/diagnosis/thesis_case.md and its table (rule write_thesis_case)."""

from __future__ import annotations

import math

from ..axes import PAIR_GAIN
from .thesis_case import OBSERVATIONS
from .thesis_case_fit import SURVIVE_FRACTION, SURVIVE_MIN, run_thesis_case


def _adequacy_text(adq, obs_label) -> list[str]:
    lines = [
        "",
        "### Adequacy of the best effect (the check applied to measured histories, reduced to scalar values)",
        "",
        "The per-axis breakdown and the data-driven correction need test records, which the thesis does not "
        "publish. On its scalar values the adequacy check reads: a value still shows its gap when at least "
        f"{SURVIVE_FRACTION:.0%} of it survives the effect and the remainder is at least {SURVIVE_MIN:.0%} of "
        "the measured value.",
        "",
        "| check value | gap before | gap after | share left | survives |",
        "|---|---|---|---|---|",
    ]
    for r in adq["checks"]:
        lines.append(
            f"| {obs_label[r['value']]} | {r['gap_before']:+.1%} | {r['gap_after']:+.1%} | "
            f"{r['left']:.0%} | {'**yes**' if r['survives'] else ''} |"
        )
    surv = [r for r in adq["checks"] if r["survives"]]
    if surv:
        lines += [
            "",
            f"**`{adq['effect']}` is a partial explanation, not the cause**: the gap survives it on "
            + "; ".join(
                f"{obs_label[r['value']]} (the measured "
                f"{'ratio' if r['value'].startswith('ratio') else 'friction'} is about "
                f"{abs(1 / (1 + r['gap_after']) - 1):.0%} "
                f"{'above' if r['gap_after'] < 0 else 'below'} the model's)"
                for r in surv
            )
            + ". No catalogue effect explains the gap there (unexplained).",
        ]
    else:
        lines += ["", f"`{adq['effect']}` passes: no check value keeps its gap."]
    lines += [
        "",
        "The record-based rules of the adequacy check -- the data-driven correction fitted and scored on "
        "the force and the sensor-temperature channel (a friction multiplier scales the frictional heat), "
        "and a catalogue effect named only as a partial explanation when that correction closes >= "
        f"{PAIR_GAIN:.0%} more of the held-out gap than the effect -- need test records, so they do not act "
        "on these scalar values and do not change this verdict: it rests on the scalar rule above alone.",
    ]
    return lines


def _where_text(base_row, meas, obs_label) -> str:
    gap = {o: base_row[o] / meas[o] - 1 for o in OBSERVATIONS}
    order = sorted(OBSERVATIONS, key=lambda o: -abs(gap[o]))
    text = "Largest gaps first: " + "; ".join(f"{obs_label[o]} {gap[o]:+.1%}" for o in order) + "."
    hot_low = all(gap[o] < -0.05 for o in ("mu_n_phi200", "mu_n_phi300", "mu_n_phi400", "mu_n_spec_l"))
    if hot_low:
        text += " The model's mu is too low in the hot third cycle for every slider size and for Spec. L"
        if gap["mu0_trend_phi300"] < -0.05:
            text += (
                ", it falls faster than the measured mu already in the first cycle (its straight trend through "
                "points a-g meets t = 0 well below mu0)"
            )
        if gap["ratio_eq_2_16"] > 0.05:
            text += ", and the cool/hot ratio of eq 2-16 is too large"
        text += ": the model runs hotter, or reacts more to temperature, than the bearing."
    return text


def _verdict_text(best, others, checks, meas, obs_label) -> str:
    close = [obs_label[c] for c in checks if abs(best[c] / meas[c] - 1) <= 0.05]
    far = [f"{obs_label[c]} ({best[c] / meas[c] - 1:+.1%})" for c in checks if abs(best[c] / meas[c] - 1) > 0.05]
    tied = [
        o["effect"]
        for o in others
        if math.isfinite(o["check_error_mean"]) and o["check_error_mean"] <= best["check_error_mean"] + 0.02
    ]
    text = (
        f"Best single effect on the checks: **{best['effect']}** ({best['param']} = {best['value']:.4g}), check error "
        f"{best['check_error_mean']:.1%}: within 5 % on "
        + (", ".join(close) or "none")
        + "; still off on "
        + (", ".join(far) or "none")
        + "."
    )
    if tied:
        text += " Within 2 points of it: " + ", ".join(tied) + " - these scalar values cannot tell them apart."
    return text


def _baseline_gap_lines(model: str, m: dict, meas: dict, obs_label: dict) -> list[str]:
    """A model's heading and where its baseline misses the thesis values (Table 2-2 protocols, eq 2-16)."""
    lines = [
        f"## Model: {model} (mu0 Spec. M {m['mu0_m']}, Spec. L {m['mu0_l']}, T0 policy {m['T0_policy']})",
        "",
        "### Where the gap lies (baseline)",
        "",
        "| value | measured | model | gap |",
        "|---|---|---|---|",
    ]
    b = m["rows"][0]
    for o in OBSERVATIONS:
        lines.append(f"| {obs_label[o]} | {meas[o]:.4g} | {b[o]:.4g} | {b[o] / meas[o] - 1:+.1%} |")
    lines.append(
        f"| T at T05 point d, phi200 (thesis analysis, context only) | {meas['T_T05_d_analysis']:.4g} degC "
        f"| {b['T_T05_d_phi200']:.4g} degC | {b['T_T05_d_phi200'] / meas['T_T05_d_analysis'] - 1:+.1%} |"
    )
    lines += ["", _where_text(b, meas, obs_label)]
    return lines


def _single_effect_lines(m: dict, res: dict, meas: dict, obs_label: dict) -> list[str]:
    """The candidate effects ranked by check error, the best one's verdict and its adequacy check."""
    rows = m["rows"]
    lines = [
        "",
        "### Which effect closes it (calibrated on one value, checked on the others)",
        "",
        "| effect | parameter | fitted | "
        + " | ".join(obs_label[o] for o in OBSERVATIONS)
        + " | check error mean | max | shrink of check error |",
        "|---|---|---|" + "---|" * len(OBSERVATIONS) + "---|---|---|",
    ]
    # the baseline stays first; a candidate that cannot reach the calibration value ranks last
    ranked = [rows[0]] + sorted(
        rows[1:], key=lambda r: r["check_error_mean"] if math.isfinite(r["check_error_mean"]) else math.inf
    )
    best = ranked[1] if len(ranked) > 1 and math.isfinite(ranked[1]["check_error_mean"]) else None
    for r in ranked:
        if r["effect"] != "(baseline)" and not math.isfinite(r["value"]):
            lines.append(
                f"| {r['effect']} | {r['param']} | no value in range reproduces the calibration value |"
                + " - |" * (len(OBSERVATIONS) + 3)
            )
            continue
        vals = " | ".join(f"{r[o]:.4g}" for o in OBSERVATIONS)
        fitted = "-" if not math.isfinite(r["value"]) else f"{r['value']:.4g}"
        lines.append(
            f"| {r['effect']} | {r['param'] or '-'} | {fitted} | {vals} | {r['check_error_mean']:.1%} | "
            f"{r['check_error_max']:.1%} | {r['shrink_checks']:+.0%} |"
        )
    if best is not None:
        lines += ["", _verdict_text(best, ranked[2:], res["checks"], meas, obs_label)]
        if m.get("adequacy"):
            lines += _adequacy_text(m["adequacy"], obs_label)
    return lines


def _pair_lines(m: dict, obs_label: dict) -> list[str]:
    """The pairs of effects calibrated on two values, those that reach both ranked by check error."""
    ok = sorted(
        [p for p in m["pairs"] if p.get("check_error_mean") is not None and p["params"]],
        key=lambda p: p["check_error_mean"],
    )
    if not m["pair_targets"]:
        return [""]
    lines = [
        "",
        "### Two effects (calibrated on "
        + " and ".join(obs_label[t] for t in m["pair_targets"])
        + ", checked on "
        + ", ".join(obs_label[c] for c in m["pair_checks"])
        + ")",
        "",
        f"Baseline check error on these checks: {m['baseline_pair_check_error']:.1%}. "
        f"{len(m['pairs']) - len(ok)} of {len(m['pairs'])} pairs cannot reproduce both calibration values "
        "within their parameter ranges.",
        "",
        "| effects | fitted | " + " | ".join(obs_label[o] for o in OBSERVATIONS) + " | check error mean | max |",
        "|---|---|" + "---|" * len(OBSERVATIONS) + "---|---|",
    ]
    for p in ok:
        vals = " | ".join(f"{p[o]:.4g}" for o in OBSERVATIONS)
        lines.append(
            f"| {p['effects']} | {p['params']} | {vals} | {p['check_error_mean']:.1%} | {p['check_error_max']:.1%} |"
        )
    lines.append("")
    return lines


def thesis_case_markdown(res: dict) -> str:
    """reports/diagnosis/thesis_case.md."""
    meas = res["measured"]
    obs_label = {
        "mu_n_phi200": "mu_n phi200 (T05 e,f)",
        "mu_n_phi300": "mu_n phi300",
        "mu_n_phi400": "mu_n phi400",
        "ratio_eq_2_16": "ratio eq 2-16 (T02 a / T05 d, phi200)",
        "mu0_trend_phi300": "mu0 trend t->0 (T05, phi300)",
        "mu_n_spec_l": "mu_n Spec. L (mu0 0.013)",
    }
    lines = [
        "# Sim-to-real gap diagnosis: the thesis values (real case)",
        "",
        "The thesis publishes no test records, only values derived from them; this is a diagnosis of the "
        "validation stage's model against those values (no emulated data here). Measured values are from "
        "`src/dcfpb/data/thesis/thesis_validation_values.csv` (source: experiment); model values are computed on the "
        "Table 2-2 protocols with the validation config (T0 policy, Rs, dt). Each candidate effect gets one "
        f"parameter, calibrated on **{obs_label[res['calibrate_on']]}**, and is checked on the other values "
        "(check error = mean |model/measured - 1| over the checks). Nothing here is tuned toward a thesis number "
        "except the one calibration value per candidate, which is the point of the exercise.",
        "",
    ]
    for model, m in res["models"].items():
        lines += _baseline_gap_lines(model, m, meas, obs_label)
        lines += _single_effect_lines(m, res, meas, obs_label)
        lines += _pair_lines(m, obs_label)
    lines += ["Measured values: " + ", ".join(f"{obs_label[o]} = {meas[o]:g}" for o in OBSERVATIONS) + ".", ""]
    return "\n".join(lines)


def thesis_case_stage(cfg: dict, log=None, workers: int = 1):
    """Entry point of rule write_thesis_case: (result, Markdown, table) of the real case, its models on
    ``workers`` processes (``diagnosis.thesis_case`` with the schema's defaults filled in)."""
    import pandas as pd

    from ...audit.config_schema import fill_defaults

    t = fill_defaults("diagnosis", cfg["diagnosis"])["thesis_case"]
    res = run_thesis_case(
        cfg,
        calibrate_on=t["calibrate_on"],
        models=tuple(t["models"]),
        log=log,
        pair_targets=tuple(t["pair_targets"]) if t["pairs"] else None,
        workers=workers,
    )
    rows = [{"model": model, **r} for model, m in res["models"].items() for r in m["rows"]]
    return res, thesis_case_markdown(res), pd.DataFrame(rows)
