"""The dcfpb-vs-FPBearingPTV study: every case run, the main and explanation tables, the facts of the run.

``run_study`` does every case (record x dims x length) in one process: the timed runs,
the switch-by-switch explanation and the time-step check.  The main table has one row per
case, the agreement and speed columns first.
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import sys

import pandas as pd

from .. import __version__
from . import compare

MAIN_COLUMNS = [
    "record",
    "dims",
    "length_s",
    "d_dcfpb_mm",
    "d_opensees_mm",
    "d_rel_err",
    "T_dcfpb_C",
    "T_opensees_C",
    "t_dcfpb_s",
    "t_opensees_s",
    "speedup",
    "F_nrmse",
]
"""Agreement and speed columns (plus the force-history NRMSE), in order; extra columns follow."""

EXTRA_COLUMNS = [
    "T_rise_rel_err",
    "u_nrmse",
    "t_opensees_noheat_s",
    "heat_share_opensees",
    "d_all_switches_mm",
    "d_gap_all_switches",
    "T_gap_all_switches",
    "F_nrmse_all_switches",
    "dcfpb_dt_error",
    "pendulum_force_excess",
    "pendulum_force_nrmse",
    "d_dcfpb_double_mm",
    "T_dcfpb_double_C",
    "record_s",
    "padded_s",
    "cut_s",
    "n_steps",
    "opensees_retried_steps",
]


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_study(
    records=(1063, 1503),
    dims=(1, 2),
    lengths_s=(20.0, 80.0, 180.0),
    repeats: int = 3,
    time_noheat: bool = True,
    explain: bool = True,
    catalogue_nc=None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """All cases: (main table, explanation table).  Needs openseespy."""
    from ..bearing.simulate import warm_up

    warm_up()  # numba compilation / cache load stays out of dcfpb's timings
    main, expl = [], []
    model = compare.comparison_model()
    for rsn in records:
        for nd in dims:
            for length in lengths_s:
                ex = compare.excitation(rsn, nd, length, catalogue_nc=catalogue_nc)
                _log(f"[opensees] RSN {rsn} {nd}D {length:g} s: timing ({repeats} runs each)")
                row, _, os_ = compare.compare_case(ex, model, repeats=repeats, time_noheat=time_noheat)
                if time_noheat:
                    row["heat_share_opensees"] = 1.0 - row["t_opensees_noheat_s"] / row["t_opensees_s"]
                row["pendulum_force_excess"] = compare.pendulum_bound(row["d_opensees_mm"], model)
                row["pendulum_force_nrmse"] = compare.pendulum_force_nrmse(os_, model)
                row["dcfpb_dt_error"] = compare.timestep_check(ex, model)["d_change"]
                row.update(compare.kinematics_contrast(ex, model))
                if explain:
                    _log(f"[opensees] RSN {rsn} {nd}D {length:g} s: switching FPBearingPTV features on in dcfpb")
                    rows = compare.explain_case(ex, os_, model)
                    expl += rows
                    last = [r for r in rows if r["mode"] == "cumulative"][-1]
                    row.update(
                        d_all_switches_mm=last["d_mm"],
                        d_gap_all_switches=last["d_gap_to_opensees"],
                        T_gap_all_switches=last["T_rise_gap_to_opensees"],
                        F_nrmse_all_switches=last["F_nrmse"],
                    )
                main.append(row)
                print(
                    f"RSN {rsn} {nd}D {length:g} s: d {row['d_rel_err']:+.2%}  T rise {row['T_rise_rel_err']:+.2%}  "
                    f"F NRMSE {row['F_nrmse']:.2%}  dcfpb {row['t_dcfpb_s'] * 1e3:.1f} ms  "
                    f"OpenSees {row['t_opensees_s']:.2f} s  speedup x{row['speedup']:.0f}",
                    flush=True,
                )
    df = pd.DataFrame(main)
    cols = MAIN_COLUMNS + [c for c in EXTRA_COLUMNS if c in df.columns]
    return df[cols], pd.DataFrame(expl)


def add_kinematics_contrast(main: pd.DataFrame, catalogue_nc=None) -> pd.DataFrame:
    """Main table with the DCFP-kinematics columns filled in (dcfpb runs only, seconds)."""
    model = compare.comparison_model()
    rows = []
    for r in main.itertuples(index=False):
        ex = compare.excitation(int(r.record), int(r.dims), float(r.length_s), catalogue_nc=catalogue_nc)
        rows.append(compare.kinematics_contrast(ex, model))
    out = main.copy()
    for key in ("d_dcfpb_double_mm", "T_dcfpb_double_C"):
        out[key] = [row[key] for row in rows]
    cols = MAIN_COLUMNS + [c for c in EXTRA_COLUMNS if c in out.columns]
    return out[cols + [c for c in out.columns if c not in cols]]


def add_pendulum_nrmse(main: pd.DataFrame, catalogue_nc=None) -> pd.DataFrame:
    """Main table with ``pendulum_force_nrmse`` filled in (one OpenSees run per case)."""
    model = compare.comparison_model()
    values = []
    for r in main.itertuples(index=False):
        ex = compare.excitation(int(r.record), int(r.dims), float(r.length_s), catalogue_nc=catalogue_nc)
        values.append(compare.pendulum_force_nrmse(compare.run_opensees(ex, model), model))
    out = main.copy()
    out["pendulum_force_nrmse"] = values
    cols = MAIN_COLUMNS + [c for c in EXTRA_COLUMNS if c in out.columns]
    return out[cols + [c for c in out.columns if c not in cols]]


def study_meta(repeats: int, load_start: str, command: str) -> dict:
    """Machine and version facts for the report."""
    import numba

    from .opensees import _version

    return dict(
        machine=f"{platform.system()} {platform.machine()} ({platform.processor() or 'cpu'})",
        cpus=os.cpu_count(),
        load_start=load_start,
        load_end=load_average(),
        dcfpb=__version__,
        openseespy=_version(),
        numba=numba.__version__,
        python=platform.python_version(),
        repeats=repeats,
        created=_dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        command=command,
    )


def load_average() -> str:
    try:
        return "/".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover - not on this platform
        return "n/a"
