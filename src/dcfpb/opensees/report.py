"""The text of reports/opensees/opensees.md, generated from the main and explanation tables and the run facts.

``markdown_report`` is the whole report; ``explanations`` the bullets attributing each gap above
``THRESHOLD`` to the FPBearingPTV switches.
"""

from __future__ import annotations

import pandas as pd

THRESHOLD = 0.02
"""Differences above this (2 %) are explained in the report."""


def _pct(x) -> str:
    return "n/a" if pd.isna(x) else f"{x:+.2%}"


def _attribution(case: pd.DataFrame, metric: str) -> str:
    """'a -> b: switch1 +x pp, switch2 -y pp' from the cumulative rows of one case."""
    cum = case[case["mode"] == "cumulative"].reset_index(drop=True)
    steps = []
    for k in range(1, len(cum)):
        delta = cum.loc[k, metric] - cum.loc[k - 1, metric]
        if abs(delta) >= 0.002:
            steps.append((abs(delta), f"{cum.loc[k, 'switches'].lstrip('+')} {delta * 100:+.2f} pp"))
    steps.sort(reverse=True)
    head = f"{_pct(cum.loc[0, metric])} -> {_pct(cum.loc[len(cum) - 1, metric])} with every switch on"
    return head + (": " + ", ".join(s for _, s in steps) if steps else " (no switch moves it by 0.2 pp or more)")


def explanations(main: pd.DataFrame, expl: pd.DataFrame) -> list[str]:
    """One Markdown bullet per case and metric whose gap exceeds THRESHOLD, with its attribution."""
    out = []
    metrics = (
        ("d_rel_err", "d_gap_to_opensees", "peak displacement"),
        ("T_rise_rel_err", "T_rise_gap_to_opensees", "peak temperature rise"),
        ("F_nrmse", "F_nrmse", "force-history NRMSE"),
    )
    for row in main.itertuples(index=False):
        case = expl[(expl.record == row.record) & (expl.dims == row.dims) & (expl.length_s == row.length_s)]
        for col, ecol, label in metrics:
            val = getattr(row, col)
            if pd.isna(val) or abs(val) <= THRESHOLD or case.empty:
                continue
            text = _attribution(case, ecol)
            note = ""
            if col == "T_rise_rel_err" and row.T_opensees_C - 20.0 < 2.0:
                note = (
                    f" OpenSees's rise is only {row.T_opensees_C - 20.0:.2f} degC: it heats while sticking "
                    "(elastic velocity), dcfpb does not, so the relative number means little."
                )
            shown = _pct(val) if col != "F_nrmse" else f"{val:.2%}"
            out.append(f"- RSN {int(row.record)} {int(row.dims)}D {row.length_s:g} s, {label} {shown}: {text}.{note}")
    return out


PERCENT_COLUMNS = {
    "pendulum_force_nrmse",
    "d_rel_err",
    "T_rise_rel_err",
    "F_nrmse",
    "u_nrmse",
    "heat_share_opensees",
    "d_gap_all_switches",
    "T_gap_all_switches",
    "F_nrmse_all_switches",
    "dcfpb_dt_error",
    "pendulum_force_excess",
    "d_gap_to_opensees",
    "T_rise_gap_to_opensees",
    "d_change_vs_dcfpb",
    "d_spread",
}


UNSIGNED_COLUMNS = {
    "F_nrmse",
    "u_nrmse",
    "heat_share_opensees",
    "F_nrmse_all_switches",
    "pendulum_force_excess",
    "pendulum_force_nrmse",
    "d_spread",
}


def _fmt_pct(x, signed: bool = True) -> str:
    if pd.isna(x):
        return ""
    return f"{x * 100:+.2f} %" if signed else f"{x * 100:.2f} %"


def _table(df: pd.DataFrame, cols, fmt="{:.4g}") -> str:
    """Markdown table of df[cols]; fractions shown as percentages, ints as ints."""
    from ..audit.provenance import markdown_table

    view = df[list(cols)].copy()
    for c in view.columns:
        if c in PERCENT_COLUMNS:
            view[c] = view[c].map(lambda v, signed=c not in UNSIGNED_COLUMNS: _fmt_pct(v, signed))
        elif c in ("record", "dims", "n_steps", "runs"):
            view[c] = view[c].map(lambda v: "" if pd.isna(v) else str(int(v)))
    return markdown_table(view, float_format=fmt)


def _pivot(expl: pd.DataFrame, mode: str, value: str) -> pd.DataFrame:
    """One row per case, one column per switch set (in run order), cells = value."""
    sub = expl[expl["mode"] == mode].copy()
    order = list(dict.fromkeys(sub["switches"]))
    sub["case"] = sub.apply(lambda r: f"{int(r.record)} {int(r.dims)}D {r.length_s:g} s", axis=1)
    wide = sub.pivot_table(index="case", columns="switches", values=value, sort=False)
    wide = wide[order].reset_index()
    return wide


def _pivot_table(expl: pd.DataFrame, mode: str, value: str) -> str:
    from ..audit.provenance import markdown_table

    wide = _pivot(expl, mode, value)
    for c in wide.columns[1:]:
        wide[c] = wide[c].map(lambda v: _fmt_pct(v, value not in UNSIGNED_COLUMNS))
    return markdown_table(wide)


def _setup_lines(meta: dict) -> list[str]:
    """Title, the common SDOF of both programs and how the timings were taken."""
    return [
        "# dcfpb vs OpenSees FPBearingPTV: agreement and speed",
        "",
        "Same SDOF in both programs: rigid mass on one single-concave bearing (effective radius 4500 mm, "
        "slider phi 400 mm, 60 MPa, mu_ref 0.075), Kumar et al. (2015) friction laws (p_ref 60 MPa, a = 100 s/m), "
        "plate-centre heating, 20 degC, Newmark average acceleration, dt = 0.0025 s, same mass N/g. "
        "Unscaled FEMA P695 records (dcfpb.ground_motions), C1 along x (1D) and C1/C2 along x/y (2D), resampled "
        "to dt and then cut to the length or padded with zeros (free vibration) up to it. dcfpb: "
        "`BearingModel(kinematics='single', model='simplified', law=kumar2015(60, 100))`. OpenSees: zeroLength-type "
        "FPBearingPTV between a fixed and a mass node (3D, 6 dof), static vertical load first, Newton iterations.",
        "",
        f"Machine: {meta['machine']}; {meta['cpus']} CPUs shared with other users (load average "
        f"{meta['load_start']} at start, {meta['load_end']} at end). dcfpb {meta['dcfpb']}, openseespy "
        f"{meta['openseespy']}, numba {meta['numba']}, Python {meta['python']}. Times are medians of "
        f"{meta['repeats']} OpenSees runs and {meta['repeats']} x 5 dcfpb runs in one process, the two programs "
        "taking turns so that both see the same load: dcfpb = kernel solve after compilation (`runtime_s`), "
        "OpenSees = wall time of the analysis loop (recorders included; they cost no measurable time here). "
        "The thesis has no OpenSees comparison, so there "
        "is no thesis column.",
        "",
    ]


def _agreement_lines(main: pd.DataFrame) -> list[str]:
    """The agreement table: peak displacement, peak temperature (rise) and force-history NRMSE per case."""
    return [
        "## Results",
        "",
        "d_rel_err = (d_dcfpb - d_opensees) / d_opensees; T_rise_rel_err is the same on the peak temperature "
        "*rise* above 20 degC; F_nrmse = RMS of the (vector) force difference / peak OpenSees force.",
        "",
        _table(
            main,
            [
                "record",
                "dims",
                "length_s",
                "d_dcfpb_mm",
                "d_opensees_mm",
                "d_rel_err",
                "T_dcfpb_C",
                "T_opensees_C",
                "T_rise_rel_err",
                "F_nrmse",
            ],
        ),
        "",
    ]


def _speed_lines(main: pd.DataFrame) -> list[str]:
    """The speed table (with the share of OpenSees's time in its O(N^2) heat sum when timed) and its range."""
    lines = ["## Speed", ""]
    speed_cols = ["record", "dims", "length_s", "n_steps", "t_dcfpb_s", "t_opensees_s", "speedup"]
    if "t_opensees_noheat_s" in main:
        speed_cols += ["t_opensees_noheat_s", "heat_share_opensees"]
        lines += [
            "`t_opensees_noheat_s`: FPBearingPTV with IsTemperatureDependent = 20, which skips its O(N^2) "
            "heat sum (0 does not: any flag within 10 of 1 runs it); heat_share_opensees = the part of "
            "OpenSees's time spent in that sum. dcfpb's sum-of-exponentials heat is O(N).",
            "",
        ]
    lines += [_table(main, speed_cols), ""]
    lines += [
        f"Speedup range x{main.speedup.min():.0f} .. x{main.speedup.max():.0f}; it grows with the record "
        "length because FPBearingPTV's temperature costs O(N^2).",
        "",
    ]
    return lines


def _switch_lines(main: pd.DataFrame, expl: pd.DataFrame) -> list[str]:
    """The FPBearingPTV switches added one by one in dcfpb: the gap each closes, per case and metric."""
    lines = [
        "Each FPBearingPTV modelling choice is switched on in dcfpb (through its hooks, see "
        "`dcfpb.opensees.emulate`): `pi_22_7` (p = N/(22/7 r^2), heat gain with 22/7, heated "
        "while |u| < r sqrt(22/28)), `kT_0789` (kT = 0.789(...) instead of 0.79(...)), `quadrature` (their "
        "rectangle rule of eq 2-18, dt/sqrt(tau) at the old end of each step: reads low), "
        "`heat_sticking` (flux mu p |v| also while sticking), `sphere_speed` (speed "
        "including the vertical component on the sphere), `velocity_lag` (kv from the previous step's speed: "
        "their factors are set once per step at the Newmark predictor). Switches are added one after the "
        "other (cumulative); pp = percentage points of the gap to OpenSees.",
        "",
    ]
    bullets = explanations(main, expl)
    lines += bullets or ["No difference above 2 %."]
    lines += [""]
    lines += [
        "### Gap of the peak displacement to OpenSees as switches are added",
        "",
        _pivot_table(expl, "cumulative", "d_gap_to_opensees"),
        "",
        "### Gap of the peak temperature rise (the temperature that enters mu)",
        "",
        _pivot_table(expl, "cumulative", "T_rise_gap_to_opensees"),
        "",
        "### Force-history NRMSE against OpenSees",
        "",
        _pivot_table(expl, "cumulative", "F_nrmse"),
        "",
        "### One switch at a time: change of dcfpb's peak displacement",
        "",
        _pivot_table(expl, "alone", "d_change_vs_dcfpb"),
        "",
        "All rows, with the number of fixed-point runs and the spread of the peak, are in `opensees_explain.csv`.",
        "",
    ]
    lines += [
        "`runs`: dcfpb runs of the fixed point that feeds the OpenSees-style temperature/speed back "
        "through `T_override_c` / `v_override_mm_s`; `d_spread`: relative spread of the peak over the last "
        "runs when stick-slip switching late in a record keeps a few steps flipping.",
        "",
    ]
    return lines


def _residual_lines(main: pd.DataFrame) -> list[str]:
    """What no switch covers (pendulum stiffness, step scheme), bounded rather than switched."""
    lines = [
        "### What is left after every switch",
        "",
        "Two differences have no dcfpb hook and are bounded instead: FPBearingPTV's pendulum stiffness "
        "N/sqrt(R^2 - u^2) per axis (dcfpb: N/R; `pendulum_force_excess` = its extra force at OpenSees's peak "
        "displacement as a fraction of the total, an upper bound of its effect; it makes OpenSees's peaks "
        "smaller; `pendulum_force_nrmse` = the force-history NRMSE that term alone causes on OpenSees's own "
        "displacement history) and the step scheme (Newton-converged steps vs dcfpb's release of the unbalanced "
        "force into "
        "the next step; `dcfpb_dt_error` = change of dcfpb's peak at dt/4).",
        "",
    ]
    res_cols = ["record", "dims", "length_s"] + [
        c
        for c in (
            "d_gap_all_switches",
            "T_gap_all_switches",
            "F_nrmse_all_switches",
            "pendulum_force_excess",
            "pendulum_force_nrmse",
            "dcfpb_dt_error",
        )
        if c in main
    ]
    lines += [_table(main, res_cols), ""]
    return lines


def _kinematics_lines(main: pd.DataFrame) -> list[str]:
    """Why the comparison runs dcfpb on a single surface: the DCFP kinematics beside it."""
    return [
        "### Kinematics",
        "",
        "FPBearingPTV is a single concave surface, so dcfpb runs with `kinematics='single'` (slider at d, "
        "sliding at v). The same stiffness as a DCFP bearing (two plates of 2250 mm, dcfpb's default "
        "kinematics) heats each plate at half the flux along half the path: the comparison would then "
        "mix kinematics into every gap.",
        "",
        _table(
            main,
            [
                "record",
                "dims",
                "length_s",
                "d_dcfpb_mm",
                "d_dcfpb_double_mm",
                "d_opensees_mm",
                "T_dcfpb_C",
                "T_dcfpb_double_C",
                "T_opensees_C",
            ],
        ),
        "",
    ]


def _note_lines(main: pd.DataFrame, expl: pd.DataFrame, meta: dict) -> list[str]:
    """Notes: cases without sliding, switch runs short of the history tolerance, FPBearingPTV's fixed facts."""
    lines = ["## Notes", ""]
    still = main[main.d_opensees_mm < 1.0]
    if len(still):
        cases = ", ".join(f"RSN {int(r.record)} {int(r.dims)}D {r.length_s:g} s" for r in still.itertuples())
        lines += [
            f"- No sliding in {cases} (peak below 1 mm, elastic only): both programs agree on the motion, and "
            "only OpenSees warms the plate, because it heats while sticking. Relative numbers of these rows "
            "(temperature gaps, dcfpb_dt_error) describe a sub-millimetre elastic vibration."
        ]
    if not expl.empty and "converged" in expl:
        loose = expl[expl.converged == 0]
        if len(loose):
            worst = loose.d_spread.max()
            lines += [
                f"- {len(loose)} of {len(expl)} switch runs did not reach the history tolerance within their "
                f"{int(expl.runs.max())} fixed-point runs (mostly with `velocity_lag` / `sphere_speed`): a few "
                f"stick-slip steps keep flipping between runs. Their peaks are settled (spread at most "
                f"{worst:.1e} relative), but the force history of the last run carries the flip, which is why "
                "the force NRMSE of such a row can jump (see `converged` in opensees_explain.csv)."
            ]
    lines += [
        "- FPBearingPTV's friction factors are fixed for the whole step from the previous step's state, its "
        "temperature is a rectangle rule (the newest step weighs sqrt(dt) instead of 2 sqrt(dt): a constant flux "
        "reads 1.46 / (2 sqrt(n)) low after n steps, 3.6 % after 1 s at dt = 0.0025 s), ambient is fixed at "
        "20 degC, pi = 22/7. These facts were read from FPBearingPTV.cpp and are asserted on its own responses "
        "in tests/test_opensees.py.",
        f"- Generated {meta['created']} by `{meta['command'].strip()}`.",
        "",
    ]
    return lines


def markdown_report(main: pd.DataFrame, expl: pd.DataFrame, meta: dict) -> str:
    """The Markdown report (all numbers from the two tables and meta)."""
    lines = _setup_lines(meta) + _agreement_lines(main) + _speed_lines(main)
    lines += ["## Differences above 2 % and what explains them", ""]
    if not expl.empty:
        lines += _switch_lines(main, expl)
    lines += _residual_lines(main)
    if "d_dcfpb_double_mm" in main:
        lines += _kinematics_lines(main)
    lines += _note_lines(main, expl, meta)
    return "\n".join(lines)
