"""Appendix B: 2D vs 1D contact temperature (Table B-1).

mu_n 0.045, Tb 6 s, 60 MPa, phi 100 and 400 mm, unscaled records: max contact temperature under
C1 alone (1D) and under C1 + C2 (2D), input energy, orbit, and the cumulated contact area
(``cumulated_contact_area_mm2``) that can make 2D cooler than 1D.  mu0 per slider from
``dcfpb.bearing.mu0_source.mu0_for_mu_n``: the thesis's published points (phi100: Table 4-9, mu_n 0.045
-> mu0 0.072; phi400: section 2.4.4's ratio 0.075/0.043, extrapolated) or our T05 calibration;
Table B-1 shows the temperatures with both.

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
from ..bearing.model import BearingModel, radius_from_period
from ..bearing.mu0_source import MU0_SOURCES, model_for_mu_n, mu0_for_mu_n, mu0_source_of
from ..bearing.simulate import simulate_sdof
from ..thesis import tables as thesis_tables
from .appendix_a import WITHHELD, _stack, _subsample, delivered_energy
from .study import ThesisRecord

log = logging.getLogger(__name__)

# The thesis's Appendix B values (dcfpb.thesis package data): Table B-1 (GM, class as printed) and the
# 2D-vs-1D relation of the Appendix B text ((GM, phi mm) -> "2D > 1D" / "2D < 1D").
THESIS_TABLE_B_1 = thesis_tables.table_b_1()
THESIS_B_RELATION = thesis_tables.appendix_b_relation()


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


# --------------------------------------------------------------------------- Appendix B
def appendix_b_bearing(
    phi_mm: float, mu_n: float, Tb_s: float, model: str, base: BearingModel, mu0_source: str = "thesis", **grid
) -> BearingModel:
    """Bearing of Appendix B: slider phi_mm, Rs from Tb (eq 4-2), mu0 for mu_n from ``mu0_source``
    (``dcfpb.bearing.mu0_source.mu0_for_mu_n``: thesis points of Table 4-9 / section 2.4.4, or T05 calibration)."""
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


_B_SCALARS = {  # name -> (units, long_name) of the peaks per record x slider x model x dims
    "T_max_C": ("degC", "max effective contact temperature"),
    "E_input_J": ("J", "earthquake input energy at the end of the record"),
    "d_max_mm": ("mm", "max |bearing displacement|"),
    "contact_area_mm2": ("mm2", "cumulated contact area on one plate"),
    "steps_off_grid": ("1", "steps with the slider off the monitor grid"),
}
_B_HISTORIES = {  # name -> (units, long_name) of the stored histories (hist_<name>)
    "ux": ("mm", "bearing displacement x (C1)"),
    "uy": ("mm", "bearing displacement y (C2)"),
    "T": ("degC", "effective contact temperature"),
    "E_input": ("J", "earthquake input energy"),
}


def _present_records(records, models, mu0_source: str, compare_model) -> list:
    """The records found in the catalogues; ValueError for none, an unknown mu0 source or a compare model not run."""
    present = [r for r in records if r.present]
    if not present:
        raise ValueError("appendix B: none of the requested records is available")
    if mu0_source not in MU0_SOURCES:
        raise ValueError(f"mu0 source {mu0_source!r}: expected one of {', '.join(MU0_SOURCES)}")
    if compare_model is not None and compare_model not in models:
        raise ValueError(f"compare_model {compare_model!r}: expected one of the run models {list(models)}")
    return present


def _thesis_mu0s(phis, mu_n: float, mu0_source: str) -> list:
    """(Mu0 or None, reason) per slider from the thesis points; ValueError where the configured source needs it."""
    thesis = [_thesis_mu0_or_reason(mu_n, phi) for phi in phis]
    for phi, (r0, why) in zip(phis, thesis, strict=False):
        if r0 is None and mu0_source == "thesis":
            raise ValueError(f"appendix B phi {phi:g} mm, mu_n {mu_n:g}, mu0 source 'thesis': {why}")
    return thesis


def _run_record(r, m: BearingModel, phi: float, idx3, dt_s, contact_shape, history_step_s, sc, hist) -> None:
    """One record on one bearing, 1D and 2D: peaks, input energy, contact area and histories, at ``idx3``."""
    for d, ag_y in enumerate((None, r.acc_c2_g)):
        ds = simulate_sdof(r.acc_c1_g, ag_y, r.dt_s, m, dt_s=dt_s)
        ux, uy = ds["ux"].values, ds["uy"].values
        idx = (*idx3, d)
        sc["T_max_C"][idx] = ds.attrs["T_max_C"]
        sc["E_input_J"][idx] = delivered_energy(ds["E_input"].values)[-1]
        sc["d_max_mm"][idx] = ds.attrs["d_max_mm"]
        sc["steps_off_grid"][idx] = ds.attrs["steps_off_monitor_grid"]
        px, py = plate_coordinates(ux, uy, m)
        sc["contact_area_mm2"][idx] = cumulated_contact_area_mm2(px, py, phi, contact_shape)
        for key, val in (("ux", ux), ("uy", uy), ("T", ds["T"].values), ("E_input", ds["E_input"].values)):
            hist[key][idx] = _subsample(val, dt_s, history_step_s)


def _run_cases(
    present, base, phis, models, mu_n, Tb_s, mu0_source, dt_s, grid, contact_shape, history_step_s, progress
):
    """Every record x slider x model, 1D and 2D: (scalars, mu0 (phi, model), histories); ``grid``: monitor grid."""
    shape = (len(present), len(phis), len(models), 2)
    sc = {k: np.full(shape, np.nan) for k in _B_SCALARS}
    mu0 = np.full((len(phis), len(models)), np.nan)
    hist = {k: {} for k in _B_HISTORIES}
    for p, phi in enumerate(phis):
        for k, name in enumerate(models):
            m = appendix_b_bearing(phi, mu_n, Tb_s, name, base, mu0_source, **grid)
            mu0[p, k] = m.mu0
            for i, rec in enumerate(present):
                _run_record(rec.record, m, phi, (i, p, k), dt_s, contact_shape, history_step_s, sc, hist)
                if progress:
                    progress(
                        f"appendix B {rec.label} phi {phi:.0f} {name}: T_max 1D/2D "
                        f"{sc['T_max_C'][i, p, k, 0]:.1f}/{sc['T_max_C'][i, p, k, 1]:.1f} degC"
                    )
    return sc, mu0, hist


def _appendix_b_dataset(present, phis, models, sc, hist, dt_s, history_step_s, contact_shape) -> xr.Dataset:
    """The scalars (record, phi, model, dims) and the histories (+ time) with units and long names."""
    shape = (len(present), len(phis), len(models), 2)
    n = max(v.size for v in hist["T"].values())
    step = max(1, int(round(history_step_s / dt_s))) * dt_s
    dims = ("record", "phi", "model", "dims")
    out = xr.Dataset(
        {k: (dims, v, {"units": _B_SCALARS[k][0], "long_name": _B_SCALARS[k][1]}) for k, v in sc.items()},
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
    for key, (u, ln) in _B_HISTORIES.items():
        out[f"hist_{key}"] = ((*dims, "time"), _stack(hist[key], shape, n), {"units": u, "long_name": ln})
    return out


def _add_mu0(out: xr.Dataset, mu0, thesis, mu_n: float, mu0_source: str) -> None:
    """In place: the mu0 the runs used, and whether / how the thesis points give one per slider."""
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


def run_appendix_b(
    records: Sequence[ThesisRecord],
    base: BearingModel,
    phi_mm: Sequence[float],
    mu_n: float,
    Tb_s: float,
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
    present = _present_records(records, models, mu0_source, compare_model)
    phis = [float(p) for p in phi_mm]
    thesis = _thesis_mu0s(phis, mu_n, mu0_source)
    grid = dict(grid_spacing_mm=grid_spacing_mm, grid_extent_mm=grid_extent_mm)
    sc, mu0, hist = _run_cases(
        present, base, phis, models, mu_n, Tb_s, mu0_source, dt_s, grid, contact_shape, history_step_s, progress
    )
    out = _appendix_b_dataset(present, phis, models, sc, hist, dt_s, history_step_s, contact_shape)
    _add_mu0(out, mu0, thesis, mu_n, mu0_source)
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
    configured = mu0_source_of(ds)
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


def plot_appendix_b(ds: xr.Dataset, model: str, cases=None):
    """Figs B-1..B-4 layout: (a) orbit, (b) temperature, (c) input energy, 1D vs 2D, one row per (record, phi)
    of ``cases`` (default: every record and slider of ``ds``; Fig B-3 is [("RSN180", 100)])."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if cases is None:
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
        f"Appendix B ({model} model, mu_n {required_attr(ds, 'mu_n', 'the nominal friction coefficient')}, mu0 "
        f"from the {'thesis points' if mu0_source_of(ds) == 'thesis' else 'T05 calibration'}, "
        f"Tb {required_attr(ds, 'Tb_s', 'the isolation period (s)')} s, unscaled)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
