"""Appendix A (record duration vs contact temperature) and Appendix B (2D vs 1D temperature).

Appendix A: C1 of the Table A-1 records scaled to PGV 750 mm/s, Spec. M (phi 400, mu0 0.075,
Rs 4500 mm, 60 MPa); max contact temperature, temperature and input-energy histories, and the
"strong excitation duration" (``strong_excitation_windows``: where the input energy rises fast).

Appendix B: mu_n 0.045, Tb 6 s, 60 MPa, phi 100 and 400 mm, unscaled records: max contact
temperature under C1 alone (1D) and under C1 + C2 (2D), input energy, orbit, and the cumulated
contact area (``cumulated_contact_area_mm2``) that can make 2D cooler than 1D.  mu0 per slider
from ``dcfpb.calibration.mu0_for_mu_n``: the thesis's published points (phi100: Table 4-9,
mu_n 0.045 -> mu0 0.072; phi400: section 2.4.4's ratio 0.075/0.043, extrapolated) or our T05
calibration; Table B-1 shows the temperatures with both.

Energies in J, temperatures in degC, displacements in mm, time in s.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from ..calibration import MU0_SOURCES, model_for_mu_n, mu0_for_mu_n
from ..constants import DT_S
from ..ground_motions import scale_to_pgv
from ..model import BearingModel, radius_from_period
from ..simulate import simulate_sdof
from ..thesis import tables as thesis_tables
from .study import ThesisRecord

log = logging.getLogger(__name__)

WITHHELD = "withheld"

# The thesis's Appendix A/B values (dcfpb.thesis package data): Table A-1 as printed (GM, PGV m/s, distance
# to fault km, duration s; temperatures withheld), the strong excitation the Appendix A text states (about
# 5 s near fault, about 20 s for IVD, twice for TSD and TIM), Table B-1 (GM, class as printed) and the
# 2D-vs-1D relation of the Appendix B text ((GM, phi mm) -> "2D > 1D" / "2D < 1D").
THESIS_TABLE_A_1 = thesis_tables.table_a_1()
THESIS_A_STRONG_DURATION_S, THESIS_A_STRONG_WINDOWS = thesis_tables.appendix_a_strong_excitation()
THESIS_TABLE_B_1 = thesis_tables.table_b_1()
THESIS_B_RELATION = thesis_tables.appendix_b_relation()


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


# --------------------------------------------------------------------------- contact area
def contact_patch_side_mm(phi_mm: float) -> float:
    """Side of the equal-area square contact patch, sqrt(pi) phi / 2 (eq 2-19, Fig 2-29)."""
    return float(np.sqrt(np.pi) * phi_mm / 2.0)


def _densify(x: np.ndarray, y: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Insert points so consecutive positions are at most ``step`` apart (linear in between)."""
    seg = np.hypot(np.diff(x), np.diff(y))
    n = np.maximum(1, np.ceil(seg / step).astype(int))
    if n.size == 0 or n.max() == 1:
        return x, y
    s = np.concatenate(([0.0], np.cumsum(n)))
    q = np.arange(int(s[-1]) + 1)
    return np.interp(q, s, x), np.interp(q, s, y)


def cumulated_contact_area_mm2(x_mm, y_mm, phi_mm: float, shape: str = "square", cell_mm: float | None = None) -> float:
    """Area (mm^2) of plate ever covered by the slider whose centre moved along (x, y), plate coordinates.

    shape "square": the axis-aligned equal-area square of side sqrt(pi) phi / 2 that the heat
    model uses (eq 2-19); "circle": the disc of diameter phi.  Raster estimate: the path is
    densified to ``cell_mm`` steps (default phi / 100), centres snap to cells, and a cell counts
    when its centre lies in the patch around a snapped centre (error ~ cell / patch size).
    For a DCFP bearing the plate coordinates are half the bearing displacement.
    """
    if shape not in ("square", "circle"):
        raise ValueError(f"shape {shape!r}: expected 'square' or 'circle'")
    if phi_mm <= 0:
        raise ValueError(f"phi_mm: expected a positive slider diameter, got {phi_mm}")
    x = np.asarray(x_mm, dtype=float).ravel()
    y = np.zeros_like(x) if y_mm is None else np.asarray(y_mm, dtype=float).ravel()
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size == 0:
        return 0.0
    h = float(cell_mm or phi_mm / 100.0)
    x, y = _densify(x, y, h)
    ix = np.rint(x / h).astype(np.int64)
    iy = np.rint(y / h).astype(np.int64)
    half = contact_patch_side_mm(phi_mm) / 2.0 if shape == "square" else phi_mm / 2.0
    r = int(np.floor(half / h + 1e-9))
    ox, oy = ix.min() - r, iy.min() - r
    grid = np.zeros((int(ix.max() - ox + r + 1), int(iy.max() - oy + r + 1)), dtype=bool)
    grid[ix - ox, iy - oy] = True
    if shape == "square":
        from scipy.ndimage import maximum_filter1d

        size = 2 * r + 1
        g = maximum_filter1d(grid.astype(np.uint8), size, axis=0, mode="constant")
        covered = maximum_filter1d(g, size, axis=1, mode="constant") > 0
    else:
        from scipy.signal import fftconvolve

        k = np.arange(-r, r + 1)
        disc = (k[:, None] ** 2 + k[None, :] ** 2) * h * h <= half * half + 1e-9
        covered = fftconvolve(grid.astype(float), disc.astype(float), mode="same") > 0.5
    return float(covered.sum() * h * h)


def plate_coordinates(ux_mm, uy_mm, model: BearingModel) -> tuple[np.ndarray, np.ndarray]:
    """Slider centre on each plate (mm): d / 2 for a DCFP bearing, d for a single surface."""
    return np.asarray(ux_mm) / model.surfaces, np.asarray(uy_mm) / model.surfaces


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
    scalars = {
        k: np.full(shape, np.nan)
        for k in (
            "T_max_C",
            "t_T_max_s",
            "E_input_J",
            "d_max_mm",
            "strong_duration_s",
            "strong_span_s",
            "n_windows",
            "t05_s",
            "t95_s",
        )
    }
    factor = np.full(len(present), np.nan)
    windows, t_hist, e_hist = {}, {}, {}
    for i, rec in enumerate(present):
        f, c1, _ = scale_to_pgv(rec.record, float(pgv_mm_s))
        factor[i] = f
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
        if progress:
            progress(f"appendix A {rec.label}: T_max {scalars['T_max_C'][i].round(1).tolist()} degC")
    n = max(v.size for v in t_hist.values())
    nw = max(1, max(len(w) for w in windows.values()))
    ws, we = np.full((*shape, nw), np.nan), np.full((*shape, nw), np.nan)
    for (i, k), win in windows.items():
        for w, (a, b) in enumerate(win):
            ws[i, k, w], we[i, k, w] = a, b
    units = {  # name -> (units, long_name)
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
    step = max(1, int(round(history_step_s / dt_s))) * dt_s
    out = xr.Dataset(
        {k: (("record", "model"), v, {"units": units[k][0], "long_name": units[k][1]}) for k, v in scalars.items()},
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
    fig.suptitle(f"C1 scaled to PGV {ds.attrs.get('pgv_mm_s', 750):.0f} mm/s, Spec. M", fontsize=10)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- Appendix B
def appendix_b_bearing(
    phi_mm: float, mu_n: float, Tb_s: float, model: str, base: BearingModel, mu0_source: str = "thesis", **grid
) -> BearingModel:
    """Bearing of Appendix B: slider phi_mm, Rs from Tb (eq 4-2), mu0 for mu_n from ``mu0_source``
    (``dcfpb.calibration.mu0_for_mu_n``: thesis points of Table 4-9 / section 2.4.4, or T05 calibration)."""
    kw = {k: v for k, v in grid.items() if v is not None}
    return model_for_mu_n(
        mu_n,
        mu0_source=mu0_source,
        phi_mm=phi_mm,
        Rs_mm=radius_from_period(Tb_s),
        model=model,
        pressure_mpa=base.pressure_mpa,
        T0_c=base.T0_c,
        law=base.law,
        **kw,
    )


def _thesis_mu0_or_reason(mu_n: float, phi_mm: float):
    """(Mu0, "") from the thesis points, or (None, reason) where they give no mu0 for this slider."""
    try:
        return mu0_for_mu_n(mu_n, phi_mm, "thesis"), ""
    except ValueError as exc:
        return None, str(exc)


def run_appendix_b(
    records: Sequence[ThesisRecord],
    base: BearingModel,
    phi_mm: Sequence[float] = (100.0, 400.0),
    mu_n: float = 0.045,
    Tb_s: float = 6.0,
    models: Sequence[str] = ("precise", "simplified"),
    dt_s: float = DT_S,
    grid_spacing_mm: float | None = None,
    grid_extent_mm: float | None = None,
    contact_shape: str = "square",
    history_step_s: float = 0.01,
    progress: Callable[[str], None] | None = None,
    mu0_source: str = "thesis",
    compare_model: str | None = None,
) -> xr.Dataset:
    """Unscaled records, 1D (C1) and 2D (C1 + C2): T_max, input energy, orbit and cumulated contact area.

    Dims: record, phi, model, dims ("1D", "2D") (+ time for the histories).  ``grid_*`` set the
    precise model's monitor grid for both 1D and 2D (None: library defaults, 5 mm 1D / 25 mm 2D).
    mu0 per slider from ``mu0_source``; with ``compare_model`` (one of ``models``, the model of
    Table B-1) that model is also run with the other source, and ``T_max_C_by_source`` /
    ``mu0_by_source`` (dim ``mu0_source``) hold both, for Table B-1's side by side.
    """
    present = [r for r in records if r.present]
    if not present:
        raise ValueError("appendix B: none of the requested records is available")
    if mu0_source not in MU0_SOURCES:
        raise ValueError(f"mu0 source {mu0_source!r}: expected one of {', '.join(MU0_SOURCES)}")
    if compare_model is not None and compare_model not in models:
        raise ValueError(f"compare_model {compare_model!r}: expected one of the run models {list(models)}")
    phis = [float(p) for p in phi_mm]
    shape = (len(present), len(phis), len(models), 2)
    keys = ("T_max_C", "E_input_J", "d_max_mm", "contact_area_mm2", "steps_off_grid")
    sc = {k: np.full(shape, np.nan) for k in keys}
    mu0 = np.full((len(phis), len(models)), np.nan)
    thesis = [_thesis_mu0_or_reason(mu_n, phi) for phi in phis]
    for phi, (r0, why) in zip(phis, thesis, strict=False):
        if r0 is None and mu0_source == "thesis":
            raise ValueError(f"appendix B phi {phi:g} mm, mu_n {mu_n:g}, mu0 source 'thesis': {why}")
    hist = {k: {} for k in ("ux", "uy", "T", "E_input")}
    for p, phi in enumerate(phis):
        for k, name in enumerate(models):
            m = appendix_b_bearing(
                phi, mu_n, Tb_s, name, base, mu0_source, grid_spacing_mm=grid_spacing_mm, grid_extent_mm=grid_extent_mm
            )
            mu0[p, k] = m.mu0
            for i, rec in enumerate(present):
                r = rec.record
                for d, ag_y in enumerate((None, r.acc_c2_g)):
                    ds = simulate_sdof(r.acc_c1_g, ag_y, r.dt_s, m, dt_s=dt_s)
                    ux, uy = ds["ux"].values, ds["uy"].values
                    idx = (i, p, k, d)
                    sc["T_max_C"][idx] = ds.attrs["T_max_C"]
                    sc["E_input_J"][idx] = delivered_energy(ds["E_input"].values)[-1]
                    sc["d_max_mm"][idx] = ds.attrs["d_max_mm"]
                    sc["steps_off_grid"][idx] = ds.attrs["steps_off_monitor_grid"]
                    px, py = plate_coordinates(ux, uy, m)
                    sc["contact_area_mm2"][idx] = cumulated_contact_area_mm2(px, py, phi, contact_shape)
                    for key, val in (("ux", ux), ("uy", uy), ("T", ds["T"].values), ("E_input", ds["E_input"].values)):
                        hist[key][idx] = _subsample(val, dt_s, history_step_s)
                if progress:
                    progress(
                        f"appendix B {rec.label} phi {phi:.0f} {name}: T_max 1D/2D "
                        f"{sc['T_max_C'][i, p, k, 0]:.1f}/{sc['T_max_C'][i, p, k, 1]:.1f} degC"
                    )
    n = max(v.size for v in hist["T"].values())
    step = max(1, int(round(history_step_s / dt_s))) * dt_s
    units = {  # name -> (units, long_name); contact_area_mm2's long_name is set below
        "T_max_C": ("degC", "max effective contact temperature"),
        "E_input_J": ("J", "earthquake input energy at the end of the record"),
        "d_max_mm": ("mm", "max |bearing displacement|"),
        "contact_area_mm2": ("mm2", "cumulated contact area on one plate"),
        "steps_off_grid": ("1", "steps with the slider off the monitor grid"),
    }
    dims = ("record", "phi", "model", "dims")
    out = xr.Dataset(
        {k: (dims, v, {"units": units[k][0], "long_name": units[k][1]}) for k, v in sc.items()},
        coords={
            "record": [r.label for r in present],
            "rsn": ("record", [r.rsn for r in present], {"units": "1", "long_name": "PEER record sequence number"}),
            "phi": ("phi", phis, {"units": "mm", "long_name": "slider diameter"}),
            "model": list(models),
            "dims": ["1D", "2D"],
            "time": ("time", np.arange(n) * step, {"units": "s", "long_name": "time of the stored history"}),
        },
    )
    out["contact_area_mm2"].attrs["long_name"] = f"cumulated contact area on one plate ({contact_shape} patch)"
    long = {
        "ux": ("mm", "bearing displacement x (C1)"),
        "uy": ("mm", "bearing displacement y (C2)"),
        "T": ("degC", "effective contact temperature"),
        "E_input": ("J", "earthquake input energy"),
    }
    for key, (u, ln) in long.items():
        out[f"hist_{key}"] = ((*dims, "time"), _stack(hist[key], shape, n), {"units": u, "long_name": ln})
    out["mu0"] = (("phi", "model"), mu0, {"units": "1", "long_name": f"mu0 for mu_n {mu_n}, source {mu0_source!r}"})
    out["mu0_thesis_extrapolated"] = (
        "phi",
        np.array([bool(r0 is not None and r0.extrapolated) for r0, _ in thesis]),
        {"units": "1", "long_name": "thesis-source mu0 outside the published points (proportional / extended)"},
    )
    out["mu0_thesis_basis"] = (
        "phi",
        [r0.basis if r0 is not None else f"refused: {why}" for r0, why in thesis],
        {"long_name": "how the thesis points give mu0 for this slider"},
    )
    if compare_model is not None:
        out = out.merge(
            _compare_sources(
                present,
                base,
                phis,
                mu_n,
                Tb_s,
                compare_model,
                mu0_source,
                thesis,
                sc,
                list(models).index(compare_model),
                dt_s,
                grid_spacing_mm,
                grid_extent_mm,
                progress,
            )
        )
    out.attrs.update(
        mu_n=mu_n,
        Tb_s=Tb_s,
        Rs_mm=radius_from_period(Tb_s),
        pressure_mpa=base.pressure_mpa,
        dt_s=dt_s,
        contact_shape=contact_shape,
        mu0_source=mu0_source,
        compare_model=compare_model or "",
        grid_spacing_mm=-1.0 if grid_spacing_mm is None else grid_spacing_mm,
        unavailable_records=", ".join(f"{r.label} ({r.status})" for r in records if not r.present),
    )
    return out


def _compare_sources(
    present, base, phis, mu_n, Tb_s, model, mu0_source, thesis, sc, k, dt_s, grid_spacing_mm, grid_extent_mm, progress
) -> xr.Dataset:
    """T_max (1D, 2D) of ``model`` with mu0 from both sources: the configured runs copied, the other source run here."""
    T = np.full((len(present), len(phis), len(MU0_SOURCES), 2), np.nan)
    mu0 = np.full((len(phis), len(MU0_SOURCES)), np.nan)
    for p, phi in enumerate(phis):
        for j, source in enumerate(MU0_SOURCES):
            if source == mu0_source:
                T[:, p, j, :] = sc["T_max_C"][:, p, k, :]
            elif source == "thesis" and thesis[p][0] is None:
                continue  # no published mu0 for this slider: left NaN, the basis says why
            m = appendix_b_bearing(
                phi, mu_n, Tb_s, model, base, source, grid_spacing_mm=grid_spacing_mm, grid_extent_mm=grid_extent_mm
            )
            mu0[p, j] = m.mu0
            if source == mu0_source:
                continue
            for i, rec in enumerate(present):
                r = rec.record
                for d, ag_y in enumerate((None, r.acc_c2_g)):
                    T[i, p, j, d] = simulate_sdof(r.acc_c1_g, ag_y, r.dt_s, m, dt_s=dt_s).attrs["T_max_C"]
                if progress:
                    progress(
                        f"appendix B {rec.label} phi {phi:.0f} {model}, mu0 source {source} (mu0 {m.mu0:.4g}): "
                        f"T_max 1D/2D {T[i, p, j, 0]:.1f}/{T[i, p, j, 1]:.1f} degC"
                    )
    return xr.Dataset(
        {
            "T_max_C_by_source": (
                ("record", "phi", "mu0_source", "dims"),
                T,
                {"units": "degC", "long_name": f"max contact temperature, {model} model, mu0 from each source"},
            ),
            "mu0_by_source": (
                ("phi", "mu0_source"),
                mu0,
                {"units": "1", "long_name": f"mu0 for mu_n {mu_n} by source"},
            ),
        },
        coords={
            "record": [r.label for r in present],
            "phi": phis,
            "mu0_source": list(MU0_SOURCES),
            "dims": ["1D", "2D"],
        },
    )


def table_b_1(ds: xr.Dataset | None, records: Sequence[ThesisRecord], model: str) -> pd.DataFrame:
    """Table B-1 in long form: one row per record x slider, 1D vs 2D, thesis beside (withheld).

    Temperatures side by side: ``thesis_T_*`` (printed: withheld), ``T_*_C_thesis_mu0`` (mu0 from
    the thesis's published points, ``mu0_extrapolated_thesis_mu0`` where it lies beyond them) and
    ``T_*_C_calibrated_mu0`` (our T05 calibration), with each mu0.  The other columns (relation,
    energies, areas, ...) are those of the configured ``mu0_source``.  ``cooler_2d`` flags
    T_2D < T_1D; ``E_input_increase_pct`` and ``contact_area_ratio`` are the two conditions
    Appendix B names (small energy increase, contact area rarely repeated).
    """
    by_label = {r.label: r for r in records}
    phis = list(ds["phi"].values) if ds is not None else [100.0, 400.0]
    rows = []
    labels = [lab for lab, _ in THESIS_TABLE_B_1] + [r.label for r in records if r.label not in dict(THESIS_TABLE_B_1)]
    classes = dict(THESIS_TABLE_B_1)
    for label in labels:
        rec = by_label.get(label)
        here = ds is not None and label in ds["record"].values
        for phi in phis:
            row = {
                "GM": label,
                "thesis_class": classes.get(label, ""),
                "phi_mm": float(phi),
                "model": model,
                "status": rec.status if rec else "not requested",
                "thesis_T_1D_C": WITHHELD if label in classes else "",
                "thesis_T_2D_C": WITHHELD if label in classes else "",
                "thesis_relation": THESIS_B_RELATION.get((label, int(phi)), "not stated"),
            }
            if here:
                s = ds.sel(record=label, phi=phi, model=model)
                t1, t2 = float(s["T_max_C"].sel(dims="1D")), float(s["T_max_C"].sel(dims="2D"))
                row.update(_b_1_by_source(ds, label, phi, model, t1, t2))
                e1, e2 = float(s["E_input_J"].sel(dims="1D")), float(s["E_input_J"].sel(dims="2D"))
                a1, a2 = float(s["contact_area_mm2"].sel(dims="1D")), float(s["contact_area_mm2"].sel(dims="2D"))
                ours = "2D > 1D" if t2 > t1 else "2D < 1D"
                row.update(
                    relation=ours,
                    cooler_2d=bool(t2 < t1),
                    agrees_with_thesis=(
                        ""
                        if row["thesis_relation"] == "not stated"
                        else ("yes" if ours == row["thesis_relation"] else "no")
                    ),
                    E_input_1D_kJ=e1 * 1e-3,
                    E_input_2D_kJ=e2 * 1e-3,
                    E_input_increase_pct=100 * (e2 / e1 - 1) if e1 > 0 else np.nan,
                    d_max_1D_mm=float(s["d_max_mm"].sel(dims="1D")),
                    d_max_2D_mm=float(s["d_max_mm"].sel(dims="2D")),
                    contact_area_1D_m2=a1 * 1e-6,
                    contact_area_2D_m2=a2 * 1e-6,
                    contact_area_ratio=a2 / a1 if a1 > 0 else np.nan,
                    note="",
                )
            else:
                row["note"] = rec.detail if rec else ""
            rows.append(row)
    return pd.DataFrame(rows)


def _b_1_by_source(ds: xr.Dataset, label: str, phi: float, model: str, t1: float, t2: float) -> dict:
    """Table B-1 columns of both mu0 sources for one record and slider (NaN for a source not run)."""
    configured = ds.attrs.get("mu0_source", "calibrated")
    out = {"mu0_source": configured}
    for source in MU0_SOURCES:
        suffix = f"{source}_mu0"
        if source == configured:
            vals = (t1, t2, float(ds["mu0"].sel(phi=phi, model=model)))
        elif "T_max_C_by_source" in ds and ds.attrs.get("compare_model") == model:
            c = ds["T_max_C_by_source"].sel(record=label, phi=phi, mu0_source=source)
            vals = (
                float(c.sel(dims="1D")),
                float(c.sel(dims="2D")),
                float(ds["mu0_by_source"].sel(phi=phi, mu0_source=source)),
            )
        else:
            vals = (np.nan, np.nan, np.nan)
        out.update({f"T_1D_C_{suffix}": vals[0], f"T_2D_C_{suffix}": vals[1], f"mu0_{suffix}": vals[2]})
    ext = ds["mu0_thesis_extrapolated"].sel(phi=phi) if "mu0_thesis_extrapolated" in ds else False
    out["mu0_extrapolated_thesis_mu0"] = bool(ext)
    return out


def plot_appendix_b(ds: xr.Dataset, model: str):
    """Figs B-1..B-4 layout for the records we have: (a) orbit, (b) temperature, (c) input energy, 1D vs 2D."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cases = [(r, p) for r in ds["record"].values for p in ds["phi"].values]
    fig, axes = plt.subplots(len(cases), 3, figsize=(13, 3.3 * len(cases)), squeeze=False)
    t = ds["time"].values
    for row, (rec, phi) in enumerate(cases):
        s = ds.sel(record=rec, phi=phi, model=model)
        a_orbit, a_t, a_e = axes[row]
        for d, colour in (("1D", "tab:blue"), ("2D", "tab:red")):
            h = s.sel(dims=d)
            ok = np.isfinite(h["hist_T"].values)
            a_orbit.plot(h["hist_ux"].values[ok], h["hist_uy"].values[ok], color=colour, lw=0.7, label=d)
            a_t.plot(
                t[ok], h["hist_T"].values[ok], color=colour, lw=0.8, label=f"{d}: max {float(h['T_max_C']):.0f} degC"
            )
            a_e.plot(
                t[ok],
                h["hist_E_input"].values[ok] * 1e-3,
                color=colour,
                lw=0.8,
                label=f"{d}: contact area {float(h['contact_area_mm2']) * 1e-6:.3g} m2",
            )
        a_orbit.set_aspect("equal", adjustable="datalim")
        a_orbit.set_xlabel("x, C1 (mm)")
        a_orbit.set_ylabel("y, C2 (mm)")
        a_orbit.set_title(f"(a) {rec}-phi{phi:.0f}: response orbit", fontsize=9)
        a_t.set_xlabel("time (s)")
        a_t.set_ylabel("T (degC)")
        a_t.set_title("(b) contact temperature", fontsize=9)
        a_e.set_xlabel("time (s)")
        a_e.set_ylabel("input energy (kJ)")
        a_e.set_title("(c) seismic input energy", fontsize=9)
        for ax in (a_orbit, a_t, a_e):
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
    fig.suptitle(
        f"Appendix B ({model} model, mu_n {ds.attrs.get('mu_n')}, mu0 from the "
        f"{'thesis points' if ds.attrs.get('mu0_source') == 'thesis' else 'T05 calibration'}, "
        f"Tb {ds.attrs.get('Tb_s')} s, unscaled)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
