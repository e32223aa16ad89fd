"""What ignoring a friction dependency does to the 1D earthquake response (thesis section 2.5).

Rigid mass on a DCFP bearing (Fig 2-34, eqs 2-20..2-22) under C1 of the Table 2-4 records
scaled to a PGV (250/500/750/1000 mm/s), three friction models compared:

* ``all``            mu = mu0 gamma(sigma) alpha(v) beta(T)   (eq 2-7)
* ``no_velocity``    mu = mu0 gamma(sigma) * 1 * beta(T)      (eq 2-23)
* ``no_temperature`` mu = mu0 gamma(sigma) alpha(v) * 1       (eq 2-24)

The heat is still computed when beta is off (it just no longer feeds back into mu), so
``T_max_C`` of ``no_temperature`` is the temperature the bearing would reach with a
temperature-blind friction coefficient.

Accuracy measures (Figs 2-36/2-37): ``d_max_mm`` = max |d| and ``F_max_N`` = max |F| of the
total bearing force N d/(2 Rs) + Ff (the thesis's "restoring force").  Ratios are
value(without a dependency) / value(all dependencies): < 1 means ignoring the dependency
underestimates.

Records come from ``dcfpb.ground_motions`` (extra catalogues first, then the embedded FEMA P695
set); a thesis record none of them holds is reported as unavailable, never replaced silently.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .. import thesis
from ..audit.provenance.attributes import required_attr
from ..bearing.constants import DT_S
from ..bearing.model import BearingModel
from ..bearing.simulate import simulate_sdof
from ..ground_motions import Record, load_record, scale_to_pgv

log = logging.getLogger(__name__)

VARIANTS = ("all", "no_velocity", "no_temperature")
"""Friction models of section 2.5.3: eq 2-7, eq 2-23 (alpha = 1), eq 2-24 (beta = 1)."""

QUANTITIES = {"d_max_mm": "max displacement", "F_max_N": "max restoring force"}

THESIS_TABLE_2_4 = str(thesis.path("thesis_table_2-4.csv"))
"""Table 2-4 (the chapter-2 records: abbreviation -> RSN), package data of ``dcfpb.thesis``."""

# Comparable numbers the thesis states in sections 2.5.3-2.5.5 (precise model), from dcfpb/data/thesis/section_2-5.csv.
THESIS_NO_T_DISPLACEMENT_RATIO = thesis.value("section_2-5", "no_T_displacement_ratio")
"""Section 2.5.4: ignoring temperature underestimates max displacement 'by an average of 20 %'."""
THESIS_JKB_PGV_MM_S = thesis.value("section_2-5", "jkb_pgv_mm_s")
THESIS_JKB_D_ALL_MM = thesis.value("section_2-5", "jkb_d_all_mm")
THESIS_JKB_D_NO_T_MM = thesis.value("section_2-5", "jkb_d_no_T_mm")
"""Section 2.5.5 / Fig 2-39: JKB at PGV 1.0 m/s, precise model: max displacement (mm) with and without temperature."""


# --------------------------------------------------------------------------- records
@dataclass
class ThesisRecord:
    """A record the thesis names, resolved against the catalogues.

    label: thesis abbreviation ("KNA") or "RSN<n>"; status: "present", "not_in_peer"
    (K-NET/JMA record), "missing" (PEER record in no catalogue); record: the
    ``dcfpb.ground_motions.Record`` when present.
    """

    label: str
    rsn: int | None
    status: str
    detail: str
    record: Record | None = None
    source: str = ""

    @property
    def present(self) -> bool:
        return self.record is not None


def _lookup(rsn: int, catalogues: Sequence[str | Path]) -> tuple[Record | None, str]:
    """First catalogue holding ``rsn`` (the embedded FEMA P695 set when ``catalogues`` is empty)."""
    for cat in catalogues or [None]:
        if cat is not None and not Path(cat).is_file():
            raise FileNotFoundError(f"{cat}: ground-motion catalogue not found (expected a dcfpb gm ingest netCDF)")
        try:
            return load_record(rsn, None if cat is None else str(cat)), str(cat or "embedded FEMA P695")
        except ValueError:
            continue
    return None, ""


def resolve_records(
    labels: Iterable[str], table_csv: str | Path = THESIS_TABLE_2_4, catalogues: Sequence[str | Path] = ()
) -> list[ThesisRecord]:
    """Resolve thesis record labels ("KNA", ..., or "RSN180") in the catalogues, in the order given.

    Abbreviations are looked up in ``table_csv`` (Table 2-4: columns abv, peer_record,
    rsn_guess, note); a label that is neither an abbreviation there nor "RSN<n>" is an error.
    ``catalogues``: catalogue netCDFs searched in order (the pipeline's ground-motion catalogues); empty
    means the embedded FEMA P695 set with the default ingest config.
    """
    table = thesis.read_thesis_table(table_csv, key="abv")
    where = ", ".join(map(str, catalogues)) or "the embedded FEMA P695 set"
    out = []
    for label in labels:
        m = re.fullmatch(r"RSN\s*(\d+)", str(label).strip(), flags=re.IGNORECASE)
        if m:
            rsn, row = int(m.group(1)), {}
        elif label in table:
            row = table[label]
            if row.get("peer_record") == "no":
                out.append(ThesisRecord(label, None, "not_in_peer", row.get("note") or "not a PEER record"))
                continue
            text = row.get("rsn") or row.get("rsn_guess") or ""
            rsn = int(text) if text.isdigit() else None
            if rsn is None:
                out.append(ThesisRecord(label, None, "missing", "no PEER RSN identified in " + str(table_csv)))
                continue
        else:
            raise ValueError(
                f"record {label!r}: expected an abbreviation of {table_csv} ({', '.join(table)}) or 'RSN<number>'"
            )
        rec, source = _lookup(rsn, catalogues)
        if rec is None:
            out.append(ThesisRecord(label, rsn, "missing", f"RSN {rsn} is in none of: {where}"))
        else:
            meta = rec.metadata
            detail = f"{meta.get('event', '')} / {meta.get('station', '')}, PGV-C1 {rec.pgv_c1_mm_s:.0f} mm/s"
            out.append(ThesisRecord(label, rsn, "present", detail, rec, source))
    return out


def availability_frame(records: Sequence[ThesisRecord]) -> pd.DataFrame:
    """One row per thesis record: label, RSN, status, source, detail."""
    return pd.DataFrame(
        [
            {
                "record": r.label,
                "rsn": r.rsn if r.rsn is not None else "",
                "status": r.status,
                "source": r.source,
                "detail": r.detail,
            }
            for r in records
        ]
    )


def attach_availability(ds: xr.Dataset, records: Sequence[ThesisRecord]) -> xr.Dataset:
    """Store label / RSN / status / source / detail of every requested record (dim ``requested``)."""
    return ds.assign(
        requested_label=("requested", [r.label for r in records]),
        requested_rsn=(
            "requested",
            [r.rsn if r.rsn is not None else -1 for r in records],
            {"units": "1", "long_name": "PEER record sequence number of the requested record (-1: none)"},
        ),
        requested_status=("requested", [r.status for r in records]),
        requested_source=("requested", [r.source for r in records]),
        requested_detail=("requested", [r.detail for r in records]),
    )


def records_from_dataset(ds: xr.Dataset) -> list[ThesisRecord]:
    """The requested records stored by ``attach_availability`` (without their accelerations)."""
    if "requested_label" not in ds:
        return []
    return [
        ThesisRecord(str(lab), None if int(rsn) < 0 else int(rsn), str(st), str(det), None, str(src))
        for lab, rsn, st, src, det in zip(
            ds["requested_label"].values,
            ds["requested_rsn"].values,
            ds["requested_status"].values,
            ds["requested_source"].values,
            ds["requested_detail"].values,
            strict=False,
        )
    ]


def pick_hysteresis_record(records: Sequence[ThesisRecord], candidates: Sequence[str]) -> str | None:
    """First of ``candidates`` that is present among ``records`` (Figs 2-38/2-39 use JKB, else a stand-in)."""
    present = {r.label for r in records if r.present}
    return next((c for c in candidates if c in present), None)


# --------------------------------------------------------------------------- runs
def dependency_variants(base: BearingModel) -> dict[str, BearingModel]:
    """The three friction models of section 2.5.3: eq 2-7 (all), eq 2-23 (alpha=1), eq 2-24 (beta=1)."""
    return {
        "all": base,
        "no_velocity": base.replace(velocity_dep=False),
        "no_temperature": base.replace(temperature_dep=False),
    }


def peak_response(ds: xr.Dataset) -> dict[str, float]:
    """max |d| (mm), max |F| (N), max T (degC) and monitor-grid misses of one simulate_sdof run."""
    return {
        "d_max_mm": float(ds.attrs["d_max_mm"]),
        "F_max_N": float(ds.attrs["F_max_N"]),
        "T_max_C": float(ds.attrs["T_max_C"]),
        "steps_off_grid": int(ds.attrs["steps_off_monitor_grid"]),
    }


def _target_pgvs(records, present, pgv_mm_s, models, hysteresis_record, hysteresis_model) -> np.ndarray:
    """The target PGVs (mm/s) once the study's inputs are checked: records present, PGVs positive."""
    if hysteresis_record is not None and hysteresis_model not in models:
        raise ValueError(f"hysteresis_model {hysteresis_model!r}: expected one of the models run {list(models)}")
    if not present:
        raise ValueError(
            "dependency study: none of the requested records is available "
            f"({', '.join(f'{r.label}: {r.status}' for r in records)})"
        )
    pgv = np.asarray(pgv_mm_s, dtype=float)
    if pgv.size == 0 or np.any(pgv <= 0):
        raise ValueError(f"pgv_mm_s: expected positive target PGVs in mm/s, got {list(pgv_mm_s)}")
    return pgv


def _run_peaks(present, pgv, base, models, dt_s, hysteresis_record, hysteresis_model, progress):
    """(peaks, C1 scale factors, hysteresis histories) of every record x PGV x model x variant (section 2.5.2)."""
    shape = (len(present), pgv.size, len(models), len(VARIANTS))
    peaks = {k: np.full(shape, np.nan) for k in ("d_max_mm", "F_max_N", "T_max_C", "steps_off_grid")}
    factor = np.full(shape[:2], np.nan)
    hyst = {}
    for i, rec in enumerate(present):
        for j, target in enumerate(pgv):
            f, c1, _ = scale_to_pgv(rec.record, float(target))
            factor[i, j] = f
            for k, name in enumerate(models):
                for v, (variant, m) in enumerate(dependency_variants(base.replace(model=name)).items()):
                    ds = simulate_sdof(c1, None, rec.record.dt_s, m, dt_s=dt_s)
                    for key, val in peak_response(ds).items():
                        peaks[key][i, j, k, v] = val
                    if rec.label == hysteresis_record and name == hysteresis_model:
                        hyst[(j, variant)] = (ds["ux"].values, ds["Fx"].values)
            if progress:
                progress(f"{rec.label} PGV {target:.0f} mm/s done (factor {f:.3f})")
    return peaks, factor, hyst


def _peaks_dataset(present, pgv, models, peaks: dict, factor) -> xr.Dataset:
    """The peaks and scale factors as a Dataset with dims (record, pgv, model, variant)."""
    dims = ("record", "pgv", "model", "variant")
    return xr.Dataset(
        {
            "d_max_mm": (dims, peaks["d_max_mm"], {"units": "mm", "long_name": "max |bearing displacement|"}),
            "F_max_N": (dims, peaks["F_max_N"], {"units": "N", "long_name": "max |restoring force N d/(2Rs) + Ff|"}),
            "T_max_C": (dims, peaks["T_max_C"], {"units": "degC", "long_name": "max effective contact temperature"}),
            "steps_off_grid": (
                dims,
                peaks["steps_off_grid"],
                {"units": "1", "long_name": "steps with the slider off the monitor grid"},
            ),
            "scale_factor": (("record", "pgv"), factor, {"units": "1", "long_name": "amplitude factor on C1"}),
        },
        coords={
            "record": ("record", [r.label for r in present]),
            "rsn": ("record", [r.rsn for r in present], {"units": "1", "long_name": "PEER record sequence number"}),
            "pgv": ("pgv", pgv, {"units": "mm/s", "long_name": "target PGV of C1"}),
            "model": ("model", list(models)),
            "variant": ("variant", list(VARIANTS), {"long_name": "friction model: eq 2-7 / 2-23 / 2-24"}),
        },
    )


def _with_hysteresis(out: xr.Dataset, hyst: dict, pgv, dt_s: float) -> xr.Dataset:
    """The force-displacement histories of Figs 2-38/2-39 added over (pgv, variant, hyst_time), NaN-padded."""
    n = max(len(u) for u, _ in hyst.values())
    ux = np.full((pgv.size, len(VARIANTS), n), np.nan)
    fx = np.full_like(ux, np.nan)
    for (j, variant), (u, f_) in hyst.items():
        v = VARIANTS.index(variant)
        ux[j, v, : u.size], fx[j, v, : f_.size] = u, f_
    out["hyst_ux_mm"] = (("pgv", "variant", "hyst_time"), ux, {"units": "mm", "long_name": "bearing displacement"})
    out["hyst_Fx_N"] = (("pgv", "variant", "hyst_time"), fx, {"units": "N", "long_name": "restoring force"})
    return out.assign_coords(
        hyst_time=("hyst_time", np.arange(n) * dt_s, {"units": "s", "long_name": "time of the hysteresis history"})
    )


def run_dependency_study(
    records: Sequence[ThesisRecord],
    pgv_mm_s: Sequence[float],
    base: BearingModel,
    models: Sequence[str] = ("precise", "simplified"),
    dt_s: float = DT_S,
    hysteresis_record: str | None = None,
    hysteresis_model: str = "precise",
    progress: Callable[[str], None] | None = None,
) -> xr.Dataset:
    """Peaks of every record x PGV x model x variant (section 2.5.2), C1 scaled to each PGV.

    ``base`` fixes the bearing (phi 400, Rs 4500 mm, mu0 0.075, 60 MPa in the thesis); its
    ``model`` is replaced by each of ``models``.  With ``hysteresis_record`` (a present
    label) the force-displacement histories of that record under ``hysteresis_model`` are
    kept for Figs 2-38/2-39.  Returns a Dataset with dims (record, pgv, model, variant).
    """
    present = [r for r in records if r.present]
    pgv = _target_pgvs(records, present, pgv_mm_s, models, hysteresis_record, hysteresis_model)
    peaks, factor, hyst = _run_peaks(present, pgv, base, models, dt_s, hysteresis_record, hysteresis_model, progress)
    out = _peaks_dataset(present, pgv, models, peaks, factor)
    if hyst:
        out = _with_hysteresis(out, hyst, pgv, dt_s)
        out.attrs.update(hysteresis_record=hysteresis_record, hysteresis_model=hysteresis_model)
    out.attrs.update(
        {f"bearing_{k}": (int(v) if isinstance(v, bool) else v) for k, v in base.describe().items() if k != "model"}
    )
    out.attrs.update(
        dt_s=dt_s, unavailable_records=", ".join(f"{r.label} ({r.status})" for r in records if not r.present)
    )
    return out


# --------------------------------------------------------------------------- ratios
def dependency_ratios(ds: xr.Dataset) -> xr.Dataset:
    """value(variant) / value(all) for d_max_mm and F_max_N (dims record, pgv, model, variant)."""
    return xr.Dataset({q: ds[q] / ds[q].sel(variant="all") for q in QUANTITIES})


def _pgv_groups(pgv: np.ndarray) -> list[tuple[str, np.ndarray]]:
    groups = [(f"{p / 1000:g}", pgv == p) for p in pgv]
    groups.append(("all", np.ones(pgv.size, bool)))
    below = pgv < 500.0
    if below.any() and (~below).any():
        groups += [("<0.5", below), (">=0.5", ~below)]
    return groups


def _claim(model: str, variant: str, quantity: str, group: str, stats: dict, table: pd.DataFrame | None):
    """(thesis_statement, thesis_value, gap, claim_holds) for one row; empty when the thesis says nothing."""
    if model != "precise":
        return "", "", "", ""
    if variant == "no_temperature" and quantity == "d_max_mm" and group == "all":
        val = THESIS_NO_T_DISPLACEMENT_RATIO
        return (
            "sec 2.5.4: ignoring temperature underestimates the max displacement by about 20 % on average",
            f"{val:.2f}",
            f"{stats['mean_ratio'] - val:+.3f}",
            "yes" if stats["mean_ratio"] < 1 else "no",
        )
    if variant == "no_temperature" and quantity == "F_max_N" and group != "all" and group[0].isdigit():
        return (
            "sec 2.5.3: ignoring temperature overestimates the max restoring force at any PGV",
            "> 1",
            "",
            "yes" if stats["mean_ratio"] > 1 else "no",
        )
    if variant == "no_velocity" and quantity == "d_max_mm" and group == "<0.5" and table is not None:
        above = table[
            (table.model == model)
            & (table.variant == variant)
            & (table.quantity == quantity)
            & (table.pgv_m_s == ">=0.5")
        ]
        holds = ""
        if len(above):
            holds = "yes" if stats["mean_abs_error_pct"] > float(above.mean_abs_error_pct.iloc[0]) else "no"
        return (
            "sec 2.5.4: ignoring velocity matters mainly below PGV 0.5 m/s "
            "(mean |ratio-1| below 0.5 m/s > at >= 0.5 m/s)",
            "",
            "",
            holds,
        )
    if variant == "no_velocity" and quantity == "F_max_N" and group == "all":
        return (
            "sec 2.5.3: ignoring velocity tends to overestimate the max restoring force, error small",
            "> 1, small",
            "",
            "yes" if stats["mean_ratio"] >= 1 else "no",
        )
    return "", "", "", ""


def ratio_table(ds: xr.Dataset) -> pd.DataFrame:
    """Mean/min/max ratio and mean |ratio - 1| per model x variant x quantity x PGV group, thesis beside.

    PGV groups: each target PGV (m/s), "all", and "<0.5" / ">=0.5" m/s.  A final row compares
    the hysteresis record at PGV 1.0 m/s with the thesis's JKB 261 mm vs 185 mm (Fig 2-39).
    """
    ratios = dependency_ratios(ds)
    pgv = ds["pgv"].values
    rows = []
    for model in ds["model"].values:
        for variant in VARIANTS[1:]:
            for q in QUANTITIES:
                r = ratios[q].sel(model=model, variant=variant).values  # (record, pgv)
                for group, mask in _pgv_groups(pgv):
                    vals = r[:, mask].ravel()
                    vals = vals[np.isfinite(vals)]
                    if not vals.size:
                        continue
                    rows.append(
                        {
                            "model": str(model),
                            "variant": variant,
                            "quantity": q,
                            "pgv_m_s": group,
                            "records": ",".join(map(str, ds["record"].values)),
                            "n_cases": int(vals.size),
                            "mean_ratio": float(vals.mean()),
                            "min_ratio": float(vals.min()),
                            "max_ratio": float(vals.max()),
                            "mean_abs_error_pct": float(100 * np.abs(vals - 1).mean()),
                        }
                    )
    table = pd.DataFrame(rows)
    claims = [_claim(r["model"], r["variant"], r["quantity"], r["pgv_m_s"], r, table) for r in rows]
    columns = ("thesis_statement", "thesis_value", "gap", "claim_holds")
    for col, vals in zip(columns, zip(*claims, strict=False), strict=False):
        table[col] = list(vals)
    jkb = jkb_comparison(ds)
    if jkb is not None:
        table = pd.concat([table, pd.DataFrame([jkb])], ignore_index=True)
    return table


def jkb_comparison(ds: xr.Dataset) -> dict | None:
    """Row comparing our hysteresis record at PGV 1.0 m/s with the thesis's JKB (261 vs 185 mm), or None."""
    label = ds.attrs.get("hysteresis_record")
    model = required_attr(ds, "hysteresis_model", "the model of the hysteresis figures")
    if not label or THESIS_JKB_PGV_MM_S not in ds["pgv"].values or model not in ds["model"].values:
        return None
    sel = ds["d_max_mm"].sel(record=label, pgv=THESIS_JKB_PGV_MM_S, model=model)
    d_all, d_not = float(sel.sel(variant="all")), float(sel.sel(variant="no_temperature"))
    thesis = THESIS_JKB_D_NO_T_MM / THESIS_JKB_D_ALL_MM
    sub = "" if label == "JKB" else f" (JKB not available; {label} shown instead)"
    return {
        "model": model,
        "variant": "no_temperature",
        "quantity": "d_max_mm",
        "pgv_m_s": "1",
        "records": label + sub,
        "n_cases": 1,
        "mean_ratio": d_not / d_all,
        "min_ratio": d_not / d_all,
        "max_ratio": d_not / d_all,
        "mean_abs_error_pct": 100 * abs(d_not / d_all - 1),
        "thesis_statement": (
            f"sec 2.5.5 / Fig 2-39, JKB PGV 1.0 m/s: {THESIS_JKB_D_ALL_MM:.0f} mm (all) vs "
            f"{THESIS_JKB_D_NO_T_MM:.0f} mm (no temperature); ours {d_all:.0f} vs {d_not:.0f} mm"
        ),
        "thesis_value": f"{thesis:.3f}",
        "gap": f"{d_not / d_all - thesis:+.3f}",
        "claim_holds": "yes" if d_not < d_all else "no",
    }


# --------------------------------------------------------------------------- figures
PGV_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def plot_accuracy(ds: xr.Dataset, quantity: str, model: str = "precise", compare_model: str | None = "simplified"):
    """Figs 2-36 (F_max_N) / 2-37 (d_max_mm): model without a dependency vs full model.

    (a) ratio to the full model per PGV for both variants, (b) without velocity, (c) without
    temperature vs the full model, one marker per record x PGV (hollow: ``compare_model``).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if quantity not in QUANTITIES:
        raise ValueError(f"quantity {quantity!r}: expected one of {list(QUANTITIES)}")
    scale, unit = (1e-3, "kN") if quantity == "F_max_N" else (1.0, "mm")
    ratios = dependency_ratios(ds)[quantity]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.6))
    pgv = ds["pgv"].values
    ax = axes[0]
    for v, marker in (("no_velocity", "o"), ("no_temperature", "s")):
        r = ratios.sel(model=model, variant=v).values
        for j, p in enumerate(pgv):
            ax.scatter(
                np.full(r.shape[0], p / 1000),
                r[:, j],
                marker=marker,
                color=PGV_COLOURS[j % 6],
                label=v.replace("_", " ") if j == 0 else None,
                edgecolor="k",
                linewidth=0.4,
            )
        ax.plot(pgv / 1000, np.nanmean(r, axis=0), "k-" if v == "no_velocity" else "k--", lw=1)
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xlabel("PGV of C1 (m/s)")
    ax.set_ylabel(f"{QUANTITIES[quantity]}: without / with dependency")
    ax.set_title(f"(a) ratio to the full model ({model}; line = mean)")
    ax.legend(fontsize=8)
    for ax, v, title in (
        (axes[1], "no_velocity", "(b) without velocity dependency (eq 2-23)"),
        (axes[2], "no_temperature", "(c) without temperature dependency (eq 2-24)"),
    ):
        hi = 0.0
        for mdl, hollow in ((model, False), (compare_model, True)):
            if mdl is None or mdl not in ds["model"].values:
                continue
            full = ds[quantity].sel(model=mdl, variant="all").values * scale
            part = ds[quantity].sel(model=mdl, variant=v).values * scale
            hi = max(hi, np.nanmax(full), np.nanmax(part))
            for j, p in enumerate(pgv):
                c = PGV_COLOURS[j % 6]
                ax.scatter(
                    full[:, j],
                    part[:, j],
                    marker="o",
                    s=28,
                    facecolor="none" if hollow else c,
                    edgecolor=c if hollow else "k",
                    linewidth=0.8,
                    label=f"PGV {p / 1000:g} m/s" + (f" ({mdl})" if hollow else ""),
                )
        ax.plot([0, 1.05 * hi], [0, 1.05 * hi], color="0.4", lw=0.8)
        ax.set_xlim(0, 1.05 * hi)
        ax.set_ylim(0, 1.05 * hi)
        ax.set_xlabel(f"{QUANTITIES[quantity]}, all dependencies ({unit})")
        ax.set_ylabel(f"{QUANTITIES[quantity]}, {v.replace('_', ' ')} ({unit})")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=7)
    fig.suptitle(
        f"Records: {', '.join(map(str, ds['record'].values))} (filled: {model}"
        + (f", hollow: {compare_model})" if compare_model in ds["model"].values else ")"),
        fontsize=10,
    )
    fig.tight_layout()
    return fig


def plot_hysteresis(ds: xr.Dataset, variant: str):
    """Figs 2-38 (no_velocity) / 2-39 (no_temperature): F-d loops of the hysteresis record per PGV."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if "hyst_ux_mm" not in ds:  # no candidate record available: say so instead of drawing nothing
        fig, ax = plt.subplots(figsize=(6, 2))
        ax.axis("off")
        ax.text(
            0.5,
            0.5,
            "no hysteresis record available\n(none of dependency.study.hysteresis_records is in the catalogues)",
            ha="center",
            va="center",
        )
        return fig
    pgv = ds["pgv"].values
    ncol = min(4, pgv.size)
    nrow = int(np.ceil(pgv.size / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol, 3.4 * nrow), squeeze=False)
    label = ds.attrs.get("hysteresis_record")
    for j, p in enumerate(pgv):
        ax = axes.flat[j]
        for v, style in (
            ("all", dict(color="tab:blue", lw=0.9, label="all dependencies (eq 2-7)")),
            (
                variant,
                dict(
                    color="tab:red",
                    lw=0.9,
                    ls="--",
                    label=variant.replace("_", " ") + (" (eq 2-23)" if variant == "no_velocity" else " (eq 2-24)"),
                ),
            ),
        ):
            u = ds["hyst_ux_mm"].sel(pgv=p, variant=v).values
            f = ds["hyst_Fx_N"].sel(pgv=p, variant=v).values * 1e-3
            ax.plot(u, f, **style)
        ax.set_title(f"{label}, PGV {p / 1000:g} m/s", fontsize=10)
        ax.set_xlabel("displacement (mm)")
        ax.set_ylabel("restoring force (kN)")
        ax.grid(alpha=0.3)
        if j == 0:
            ax.legend(fontsize=7)
    for ax in list(axes.flat)[pgv.size :]:
        ax.set_visible(False)
    fig.suptitle(
        f"{required_attr(ds, 'hysteresis_model', 'the model of the hysteresis figures')} model; "
        + ("JKB is not available, " + str(label) + " shown instead" if label != "JKB" else "JKB"),
        fontsize=10,
    )
    fig.tight_layout()
    return fig
