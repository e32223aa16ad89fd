"""Work of the dependency stage's rules: config in, Datasets / tables / figures out.

``cfg`` is the rule's ``config_subset`` ({"dependency": ..., "model": ..., "friction": ...}; keys in
src/dcfpb/data/config.schema.yaml).  The scripts in workflow/scripts/dependency_*.py only read the
inputs, call one function here and write (with provenance) what it returns.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence

import pandas as pd
import xarray as xr

from ..audit.provenance.attributes import required_attr
from ..bearing.bearing_config import bearing_from_config
from ..bearing.mu0_source import mu0_source_from_config, mu0_source_of
from .appendix_a import duration_temperature_correlation, plot_fig_a_1, run_appendix_a, table_a_1
from .appendix_b import plot_appendix_b, run_appendix_b, table_b_1
from .study import (
    attach_availability,
    availability_frame,
    pick_hysteresis_record,
    plot_accuracy,
    plot_hysteresis,
    ratio_table,
    records_from_dataset,
    resolve_records,
    run_dependency_study,
)

LOG = logging.getLogger(__name__)


def _records(labels, table: str, catalogues: Sequence[str], log: logging.Logger):
    records = resolve_records(labels, table, list(catalogues))
    for r in records:
        log.info("record %s: %s (%s)", r.label, r.status, r.detail)
    return records


# --------------------------------------------------------------------------- section 2.5
def simulate_dependency_study(
    cfg: Mapping, table: str, catalogues: Sequence[str], log: logging.Logger = LOG
) -> xr.Dataset:
    """Section 2.5 runs (all / no velocity / no temperature) on the Table 2-4 records."""
    study = cfg["dependency"]["study"]
    records = _records(study["records"], table, catalogues, log)
    hyst = pick_hysteresis_record(records, study["hysteresis_records"])
    log.info("hysteresis record (Figs 2-38/2-39): %s", hyst)
    ds = run_dependency_study(
        records,
        study["pgv_mm_s"],
        bearing_from_config(cfg["model"]),
        study["models"],
        float(cfg["model"]["dt_s"]),
        hyst,
        study["hysteresis_model"],
        progress=log.info,
    )
    return attach_availability(ds, records)


def dependency_outputs(ds: xr.Dataset) -> tuple[dict, pd.DataFrame, str]:
    """({output key: figure} of Figs 2-36..2-39, the ratio table, its title)."""
    main = required_attr(ds, "hysteresis_model", "the model of the hysteresis figures")
    other = next((m for m in ds["model"].values if m != main), None)
    figs = {}
    for key, quantity in (("fig_force", "F_max_N"), ("fig_disp", "d_max_mm")):
        figs[key] = plot_accuracy(ds, quantity, model=main, compare_model=other)
    for key, variant in (("fig_hyst_v", "no_velocity"), ("fig_hyst_t", "no_temperature")):
        figs[key] = plot_hysteresis(ds, variant)
    title = (
        "Section 2.5: without a dependency / full model (ratio < 1: underestimates); "
        f"records {', '.join(map(str, ds['record'].values))}; unavailable: "
        f"{required_attr(ds, 'unavailable_records', 'the records not found') or 'none'}"
    )
    return figs, ratio_table(ds), title


# --------------------------------------------------------------------------- Appendix A
def simulate_appendix_a(cfg: Mapping, table: str, catalogues: Sequence[str], log: logging.Logger = LOG) -> xr.Dataset:
    """Table A-1 records, C1 scaled to PGV 750 mm/s, temperature and input energy."""
    study = cfg["dependency"]["appendix_a"]
    records = _records(study["records"], table, catalogues, log)
    ds = run_appendix_a(
        records,
        bearing_from_config(cfg["model"]),
        float(study["pgv_mm_s"]),
        study["models"],
        float(cfg["model"]["dt_s"]),
        float(study["history_step_s"]),
        study["strong"],
        progress=log.info,
    )
    return attach_availability(ds, records)


def appendix_a_outputs(ds: xr.Dataset, log: logging.Logger = LOG):
    """(Table A-1, its title, Fig A-1)."""
    table = table_a_1(ds, records_from_dataset(ds))
    corr = {str(m): duration_temperature_correlation(table, str(m)) for m in ds["model"].values}
    log.info("Pearson r(record duration, T_max): %s", corr)
    title = (
        "Table A-1: max contact temperature under C1 scaled to PGV 0.75 m/s (Spec. M); "
        "Pearson r(record duration, T_max) over the computed rows: "
        + ", ".join(f"{m} {r:.2f}" for m, r in corr.items())
    )
    return table, title, plot_fig_a_1(ds)


# --------------------------------------------------------------------------- Appendix B
def simulate_appendix_b(cfg: Mapping, table: str, catalogues: Sequence[str], log: logging.Logger = LOG) -> xr.Dataset:
    """Unscaled records, 1D (C1) vs 2D (C1 + C2); mu0 per slider from friction.mu0_source, the Table B-1
    model also run with the other source."""
    study = cfg["dependency"]["appendix_b"]
    records = _records(study["records"], table, catalogues, log)
    ds = run_appendix_b(
        records,
        bearing_from_config(cfg["model"]),
        study["phi_mm"],
        float(study["mu_n"]),
        float(study["Tb_s"]),
        study["models"],
        float(cfg["model"]["dt_s"]),
        study.get("grid_spacing_mm"),
        study.get("grid_extent_mm"),
        study["contact_shape"],
        float(study["history_step_s"]),
        progress=log.info,
        mu0_source=mu0_source_from_config(cfg),
        compare_model=study["table_model"] if study["table_model"] in study["models"] else None,
    )
    log.info(
        "mu0 (%s): %s",
        ds.attrs["mu0_source"],
        {f"phi{p:g}": [round(float(v), 5) for v in ds["mu0"].sel(phi=p).values] for p in ds["phi"].values},
    )
    off = int(ds["steps_off_grid"].sum())
    if off:
        log.warning("%d steps with the slider off the precise monitor grid: widen grid_extent_mm", off)
    return attach_availability(ds, records)


def appendix_b_outputs(cfg: Mapping, ds: xr.Dataset, log: logging.Logger = LOG):
    """(Table B-1 in long form, its title, the 1D/2D figure) for ``dependency.appendix_b.table_model``."""
    model = cfg["dependency"]["appendix_b"]["table_model"]
    if model not in ds["model"].values:
        raise ValueError(
            f"dependency.appendix_b.table_model {model!r}: expected one of appendix_b.models {list(ds['model'].values)}"
        )
    table = table_b_1(ds, records_from_dataset(ds), model)
    cooler = table[table["cooler_2d"].eq(True)] if "cooler_2d" in table else table.iloc[:0]
    log.info("cases where 2D is cooler than 1D: %s", cooler[["GM", "phi_mm"]].values.tolist())
    title = (
        f"Table B-1: max contact temperature, 1D (C1) vs 2D (C1 + C2), unscaled records, "
        f"{model} model, mu_n {ds.attrs['mu_n']}, Tb {ds.attrs['Tb_s']} s, 60 MPa; thesis (withheld) "
        "beside ours with mu0 from the thesis's published points (_thesis_mu0) and from our T05 "
        f"calibration (_calibrated_mu0); the other columns use mu0_source "
        f"{mu0_source_of(ds)}"
    )
    return table, title, plot_appendix_b(ds, model)


def appendix_b_case_figure(cfg: Mapping, ds: xr.Dataset, record: str, phi_mm: float):
    """Fig B-3 / B-4: the Appendix B layout of one record and slider (``dependency.appendix_b.table_model``)."""
    model = cfg["dependency"]["appendix_b"]["table_model"]
    if record not in ds["record"].values or float(phi_mm) not in ds["phi"].values:
        raise ValueError(
            f"Appendix B: {record} with phi {phi_mm:g} mm was not simulated (records {list(ds['record'].values)}, "
            f"sliders {list(ds['phi'].values)}): is it in the catalogues?"
        )
    return plot_appendix_b(ds, model, [(record, float(phi_mm))])


# --------------------------------------------------------------------------- records
def records_table(datasets: Mapping[str, xr.Dataset]) -> pd.DataFrame:
    """Which thesis records each study (dependency, appendix_a, appendix_b) found or missed."""
    frames = []
    for study, ds in datasets.items():
        frame = availability_frame(records_from_dataset(ds))
        frame.insert(0, "study", study)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)
