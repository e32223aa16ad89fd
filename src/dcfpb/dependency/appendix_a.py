"""Appendix A: record duration vs contact temperature (Table A-1, Fig A-1).

C1 of the Table A-1 records scaled to PGV 750 mm/s, Spec. M (phi 400, mu0 0.075, Rs 4500 mm,
60 MPa); max contact temperature, temperature and input-energy histories, and the "strong
excitation duration" (``strong_excitation_windows``: where the input energy rises fast).

Energies in J, temperatures in degC, displacements in mm, time in s.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.constants import DT_S
from ..bearing.model import BearingModel
from ..bearing.simulate import simulate_sdof
from ..ground_motions import scale_to_pgv
from ..thesis import tables as thesis_tables
from .study import ThesisRecord

log = logging.getLogger(__name__)

WITHHELD = "withheld"

# The thesis's Appendix A values (dcfpb.thesis package data): Table A-1 as printed (GM, PGV m/s, distance
# to fault km, duration s; temperatures withheld) and the strong excitation the Appendix A text states
# (about 5 s near fault, about 20 s for IVD, twice for TSD and TIM).
THESIS_TABLE_A_1 = thesis_tables.table_a_1()
THESIS_A_STRONG_DURATION_S, THESIS_A_STRONG_WINDOWS = thesis_tables.appendix_a_strong_excitation()


# --------------------------------------------------------------------------- energy windows
def delivered_energy(e_input_j) -> np.ndarray:
    """Running maximum of the input-energy history (J): the energy delivered so far.

    The relative input energy -m ag du dips whenever the pendulum hands stored energy back to
    the ground; its running maximum is monotone, which the window rules below need.
    """
    e = np.asarray(e_input_j, dtype=float)
    return np.maximum.accumulate(np.where(np.isfinite(e), e, -np.inf)) if e.size else e


def energy_fraction_window(t_s, e_input_j, lo: float = 0.05, hi: float = 0.95) -> tuple[float, float]:
    """(t_lo, t_hi), s: first times the delivered energy reaches lo and hi of its final value.

    The energy analogue of the 5-95 % significant duration (Trifunac-Brady on Arias intensity).
    Returns (nan, nan) for a history that never delivers energy.
    """
    if not 0 <= lo < hi <= 1:
        raise ValueError(f"energy fractions: expected 0 <= lo < hi <= 1, got lo={lo}, hi={hi}")
    t = np.asarray(t_s, dtype=float)
    e = delivered_energy(e_input_j)
    e = np.maximum(e - max(e[0], 0.0), 0.0) if e.size else e
    if not e.size or not e[-1] > 0:
        return float("nan"), float("nan")
    frac = e / e[-1]
    return float(t[np.argmax(frac >= lo)]), float(t[np.argmax(frac >= hi)])


def strong_excitation_windows(
    t_s, e_input_j, smooth_s: float = 1.0, rate_fraction: float = 0.25, merge_gap_s: float = 2.0
) -> list[tuple[float, float]]:
    """The "strong excitation duration" of Appendix A / Fig A-1: where the input energy rises fast.

    Rule: rate(t) = [E(t + w/2) - E(t - w/2)] / w of the delivered energy E (running max of
    E_input), w = ``smooth_s``; strong where rate >= ``rate_fraction`` x its peak; intervals
    separated by less than ``merge_gap_s`` merge.  Returns [(start_s, end_s), ...] in time
    order (empty if no energy is delivered).  Several windows = several energy bursts (the
    thesis's TSD/TIM "happens twice").
    """
    if smooth_s <= 0 or not 0 < rate_fraction <= 1 or merge_gap_s < 0:
        raise ValueError(
            f"strong-duration rule: expected smooth_s > 0, 0 < rate_fraction <= 1, merge_gap_s >= 0; "
            f"got {smooth_s}, {rate_fraction}, {merge_gap_s}"
        )
    t = np.asarray(t_s, dtype=float)
    e = delivered_energy(e_input_j)
    if t.size < 2 or t.size != e.size:
        raise ValueError(f"time and energy histories: expected equal lengths >= 2, got {t.size} and {e.size}")
    if not np.isfinite(e[-1]) or e[-1] <= e[0]:
        return []
    half = 0.5 * smooth_s
    rate = (np.interp(t + half, t, e) - np.interp(t - half, t, e)) / smooth_s
    strong = rate >= rate_fraction * rate.max()
    edges = np.flatnonzero(np.diff(np.concatenate(([0], strong.astype(np.int8), [0]))))
    windows: list[list[float]] = []
    for a, b in zip(edges[::2], edges[1::2], strict=False):
        start, end = float(t[a]), float(t[b - 1])
        if windows and start - windows[-1][1] < merge_gap_s:
            windows[-1][1] = end
        else:
            windows.append([start, end])
    return [(a, b) for a, b in windows]


# --------------------------------------------------------------------------- helpers
def _subsample(values: np.ndarray, dt_s: float, step_s: float) -> np.ndarray:
    k = max(1, int(round(step_s / dt_s)))
    return np.asarray(values)[::k]


def _stack(series: dict, shape: tuple, n: int) -> np.ndarray:
    out = np.full((*shape, n), np.nan)
    for idx, v in series.items():
        out[idx][: v.size] = v
    return out


# --------------------------------------------------------------------------- Appendix A
_A_SCALARS = {  # name -> (units, long_name) of the results per record x model
    "T_max_C": ("degC", "max effective contact temperature"),
    "t_T_max_s": ("s", "time of the max temperature"),
    "E_input_J": ("J", "earthquake input energy at the end of the record"),
    "d_max_mm": ("mm", "max |bearing displacement|"),
    "strong_duration_s": ("s", "total length of the strong excitation windows"),
    "strong_span_s": ("s", "first window start to last window end"),
    "n_windows": ("1", "number of strong excitation windows"),
    "t05_s": ("s", "time of 5 % of the input energy"),
    "t95_s": ("s", "time of 95 % of the input energy"),
}


def _run_models(c1, rec, base, models, dt_s, history_step_s, strong, i, scalars, windows, t_hist, e_hist) -> None:
    """Record ``i``'s scaled C1 under every model: T_max, input energy, strong and 5-95 % windows, histories."""
    for k, name in enumerate(models):
        ds = simulate_sdof(c1, None, rec.record.dt_s, base.replace(model=name), dt_s=dt_s)
        t, temp, e = ds["time"].values, ds["T"].values, ds["E_input"].values
        win = strong_excitation_windows(t, e, **strong)
        t05, t95 = energy_fraction_window(t, e)
        scalars["T_max_C"][i, k] = np.nanmax(temp)
        scalars["t_T_max_s"][i, k] = t[np.nanargmax(temp)]
        scalars["E_input_J"][i, k] = delivered_energy(e)[-1]
        scalars["d_max_mm"][i, k] = ds.attrs["d_max_mm"]
        scalars["strong_duration_s"][i, k] = sum(b - a for a, b in win)
        scalars["strong_span_s"][i, k] = (win[-1][1] - win[0][0]) if win else 0.0
        scalars["n_windows"][i, k] = len(win)
        scalars["t05_s"][i, k], scalars["t95_s"][i, k] = t05, t95
        windows[(i, k)] = win
        t_hist[(i, k)] = _subsample(temp, dt_s, history_step_s)
        e_hist[(i, k)] = _subsample(e, dt_s, history_step_s)


def _window_arrays(windows: dict, shape: tuple) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends) of the strong excitation windows, (record, model, window), NaN-padded."""
    nw = max(1, max(len(w) for w in windows.values()))
    ws, we = np.full((*shape, nw), np.nan), np.full((*shape, nw), np.nan)
    for (i, k), win in windows.items():
        for w, (a, b) in enumerate(win):
            ws[i, k, w], we[i, k, w] = a, b
    return ws, we


def _appendix_a_dataset(present, models, scalars, t_hist, e_hist, windows, factor, dt_s, history_step_s):
    """The Table A-1 results (record, model), the T / E_input histories (+ time) and the windows (+ window)."""
    shape = (len(present), len(models))
    n = max(v.size for v in t_hist.values())
    ws, we = _window_arrays(windows, shape)
    step = max(1, int(round(history_step_s / dt_s))) * dt_s
    out = xr.Dataset(
        {
            k: (("record", "model"), v, {"units": _A_SCALARS[k][0], "long_name": _A_SCALARS[k][1]})
            for k, v in scalars.items()
        },
        coords={
            "record": [r.label for r in present],
            "rsn": ("record", [r.rsn for r in present], {"units": "1", "long_name": "PEER record sequence number"}),
            "model": list(models),
            "time": ("time", np.arange(n) * step, {"units": "s", "long_name": "time of the stored history"}),
        },
    )
    out["T"] = (
        ("record", "model", "time"),
        _stack(t_hist, shape, n),
        {"units": "degC", "long_name": "effective contact temperature"},
    )
    out["E_input"] = (
        ("record", "model", "time"),
        _stack(e_hist, shape, n),
        {"units": "J", "long_name": "earthquake input energy"},
    )
    out["strong_start_s"] = (("record", "model", "window"), ws, {"units": "s", "long_name": "start of the window"})
    out["strong_end_s"] = (("record", "model", "window"), we, {"units": "s", "long_name": "end of the window"})
    out["scale_factor"] = ("record", factor, {"units": "1", "long_name": "amplitude factor on C1"})
    out["record_duration_s"] = (
        "record",
        [(r.record.acc_c1_g.size - 1) * r.record.dt_s for r in present],
        {"units": "s", "long_name": "length of the record"},
    )
    out["distance_km"] = (
        "record",
        [float(r.record.metadata.get("Rjb_km", np.nan)) for r in present],
        {"units": "km", "long_name": "Joyner-Boore distance (catalogue)"},
    )
    return out


def run_appendix_a(
    records: Sequence[ThesisRecord],
    base: BearingModel,
    pgv_mm_s: float = 750.0,
    models: Sequence[str] = ("simplified", "precise"),
    dt_s: float = DT_S,
    history_step_s: float = 0.01,
    strong: dict | None = None,
    progress: Callable[[str], None] | None = None,
) -> xr.Dataset:
    """Max contact temperature and T / input-energy histories under C1 scaled to ``pgv_mm_s`` (Table A-1).

    ``strong``: keyword arguments of ``strong_excitation_windows``.  Histories are kept every
    ``history_step_s`` (NaN after a record ends).  Dims: record, model (+ time, window).
    """
    present = [r for r in records if r.present]
    if not present:
        raise ValueError("appendix A: none of the requested records is available")
    strong = dict(strong or {})
    shape = (len(present), len(models))
    scalars = {k: np.full(shape, np.nan) for k in _A_SCALARS}
    factor = np.full(len(present), np.nan)
    windows, t_hist, e_hist = {}, {}, {}
    for i, rec in enumerate(present):
        f, c1, _ = scale_to_pgv(rec.record, float(pgv_mm_s))
        factor[i] = f
        _run_models(c1, rec, base, models, dt_s, history_step_s, strong, i, scalars, windows, t_hist, e_hist)
        if progress:
            progress(f"appendix A {rec.label}: T_max {scalars['T_max_C'][i].round(1).tolist()} degC")
    out = _appendix_a_dataset(present, models, scalars, t_hist, e_hist, windows, factor, dt_s, history_step_s)
    out.attrs.update(
        {f"bearing_{k}": (int(v) if isinstance(v, bool) else v) for k, v in base.describe().items() if k != "model"}
    )
    out.attrs.update(
        pgv_mm_s=float(pgv_mm_s),
        dt_s=dt_s,
        strong_rule=(
            "rate of delivered input energy over a centred window smooth_s >= rate_fraction "
            "x peak rate; gaps < merge_gap_s merged"
        ),
        **{f"strong_{k}": v for k, v in strong.items()},
        unavailable_records=", ".join(f"{r.label} ({r.status})" for r in records if not r.present),
    )
    return out


def table_a_1(ds: xr.Dataset | None, records: Sequence[ThesisRecord]) -> pd.DataFrame:
    """Table A-1 with the thesis columns beside ours (thesis temperatures show as withheld).

    Also the strong excitation duration the Appendix A text gives (about 5 s near fault, about
    20 s for IVD, two bursts for TSD/TIM) beside ours and the gap (ours - thesis, s).
    """
    by_label = {r.label: r for r in records}
    models = list(ds["model"].values) if ds is not None else []
    rows = []
    thesis_rows = list(THESIS_TABLE_A_1)
    known = {gm for gm, *_ in thesis_rows}
    thesis_rows += [(r.label, "", "", "") for r in records if r.label not in known]
    for gm, pgv, dist, dur in thesis_rows:
        rec = by_label.get(gm)
        row = {
            "GM": f"{gm}-C1",
            "thesis_pgv_m_s": pgv,
            "thesis_distance_km": dist,
            "thesis_duration_s": dur,
            "thesis_T_max_C": WITHHELD if gm in known else "",
            "status": rec.status if rec else "not requested",
            "rsn": rec.rsn if rec and rec.rsn is not None else "",
        }
        row["thesis_strong_duration_s"] = THESIS_A_STRONG_DURATION_S.get(gm, np.nan)
        row["thesis_strong_windows"] = THESIS_A_STRONG_WINDOWS.get(gm, 1 if gm in THESIS_A_STRONG_DURATION_S else "")
        here = ds is not None and gm in ds["record"].values
        row["catalogue_distance_km"] = float(ds["distance_km"].sel(record=gm)) if here else np.nan
        row["record_duration_s"] = float(ds["record_duration_s"].sel(record=gm)) if here else np.nan
        for m in models:
            sel = ds.sel(record=gm, model=m) if here else None
            row[f"T_max_C_{m}"] = float(sel["T_max_C"]) if here else np.nan
            row[f"strong_duration_s_{m}"] = float(sel["strong_duration_s"]) if here else np.nan
            row[f"strong_duration_gap_s_{m}"] = row[f"strong_duration_s_{m}"] - row["thesis_strong_duration_s"]
            row[f"strong_span_s_{m}"] = float(sel["strong_span_s"]) if here else np.nan
            row[f"n_strong_windows_{m}"] = int(sel["n_windows"]) if here else ""
            row[f"D5_95_s_{m}"] = float(sel["t95_s"] - sel["t05_s"]) if here else np.nan
        if not here:
            row["note"] = rec.detail if rec else ""
        else:
            row["note"] = ""
        rows.append(row)
    return pd.DataFrame(rows)


def duration_temperature_correlation(table: pd.DataFrame, model: str) -> float:
    """Pearson r between record length and T_max over the computed rows (nan with < 3 rows)."""
    col = f"T_max_C_{model}"
    sub = table[["record_duration_s", col]].dropna() if col in table else pd.DataFrame()
    if len(sub) < 3:
        return float("nan")
    return float(np.corrcoef(sub["record_duration_s"], sub[col])[0, 1])


def plot_fig_a_1(ds: xr.Dataset):
    """Fig A-1: temperature (orange) and input energy (blue) histories, strong excitation shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    recs = list(ds["record"].values)
    models = list(ds["model"].values)
    ncol = 2 if len(recs) > 1 else 1
    nrow = int(np.ceil(len(recs) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.5 * ncol, 3.0 * nrow), squeeze=False)
    t = ds["time"].values
    for n, rec in enumerate(recs):
        ax = axes.flat[n]
        ax2 = ax.twinx()
        first = ds.sel(record=rec, model=models[0])
        e = first["E_input"].values
        end = np.flatnonzero(np.isfinite(e)).max() + 1
        ax2.plot(t[:end], e[:end] * 1e-3, color="tab:blue", lw=1.0, label=f"input energy ({models[0]})")
        for m, ls in zip(models, ("-", "--", ":"), strict=False):
            ax.plot(
                t[:end],
                ds["T"].sel(record=rec, model=m).values[:end],
                color="tab:orange",
                ls=ls,
                lw=1.0,
                label=f"temperature ({m})",
            )
        for a, b in zip(first["strong_start_s"].values, first["strong_end_s"].values, strict=False):
            if np.isfinite(a):
                ax.axvspan(a, b, color="0.85", zorder=0)
        ax.set_zorder(ax2.get_zorder() + 1)
        ax.patch.set_visible(False)
        ax.set_title(f"{rec}-C1 (strong excitation {float(first['strong_duration_s']):.1f} s shaded)", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("T (degC)", color="tab:orange")
        ax2.set_ylabel("input energy (kJ)", color="tab:blue")
        if n == 0:
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = ax2.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="center right")
    for ax in list(axes.flat)[len(recs) :]:
        ax.set_visible(False)
    pgv = float(required_attr(ds, "pgv_mm_s", "the PGV C1 was scaled to, mm/s"))
    fig.suptitle(f"C1 scaled to PGV {pgv:.0f} mm/s, Spec. M", fontsize=10)
    fig.tight_layout()
    return fig
