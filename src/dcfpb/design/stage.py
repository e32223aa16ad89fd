"""Work of the design stage's rules (workflow/rules/design.smk): config + spectra in, tables / figures / text out.

``cfg`` is the rule's ``config_subset("design")``; ``dcfpb.spectra.config.design_options`` fills its
defaults.  The scripts in workflow/scripts/design_*.py only read the inputs and write the outputs.
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import pandas as pd
import xarray as xr

from ..audit.precision import published_json
from ..bearing.mu0_source import mu0_source_of
from ..spectra.config import design_options, spectra_options
from ..spectra.fine_selection import source_slice
from ..spectra.plots import plot_magnitude_effect, plot_optima
from ..spectra.records import RECORD_SETS
from ..spectra.stats import class_spectra
from ..spectra.tables import table_4_10, table_4_10_for_source, thesis_cell_leave_one_out
from .preliminary import design_summary, json_ready, preliminary_design


def table_4_10_spectra(cube: xr.Dataset, other: xr.Dataset, model: str, fine: xr.Dataset | None = None):
    """({(record_set, mu0_source): class spectra} of the cube grid, the same of the fine grid or None).

    ``cube`` is run with the configured mu0 source, ``other`` with the other one (Table 4-10 Tb rows);
    every record set is read from each (the cubes hold the records of both sets).
    """
    cubes = {mu0_source_of(cube): cube}
    cubes.setdefault(mu0_source_of(other), other)
    spectra, fine_cs = {}, {} if fine is not None else None
    for rs in RECORD_SETS:
        for src in ("thesis", "calibrated"):
            if src in cubes:
                spectra[(rs, src)] = class_spectra(cubes[src], model, record_set=rs)
            if fine is not None and src in fine["mu0_source"].values:
                fine_cs[(rs, src)] = class_spectra(source_slice(fine, src), model, record_set=rs)
    return spectra, fine_cs


def select_optimum_designs(
    cfg: Mapping, cube: xr.Dataset, other: xr.Dataset, fine: xr.Dataset | None = None
) -> tuple[pd.DataFrame, str]:
    """Table 4-10 (long form) by the utopia-distance rule: every record set x mu0 source, grid and fine
    optima, the class means at the thesis's cells and the thesis's values beside; (table, title)."""
    opt = design_options(cfg)
    record_set = spectra_options(cfg)["record_set"]
    spectra, fine_cs = table_4_10_spectra(cube, other, opt["model"], fine)
    selection = spectra_options(cfg)["selection_mu_n"]
    configured = (record_set, mu0_source_of(cube))
    df = table_4_10(spectra, opt["table_Tb_s"], fine=fine_cs, selection_mu_n=selection, configured=configured)
    if fine is not None and "thesis" in fine["mu0_source"].values:
        th = source_slice(fine, "thesis")
        classes = [str(c) for c in th["class_name"].values]
        df.attrs["leave_one_out"] = thesis_cell_leave_one_out(th, record_set, opt["model"], classes, opt["table_Tb_s"])
    title = (
        f"Table 4-10: optimum Tb, mu_n and class-mean response per record set (thesis_tables: the present "
        f"records of Tables 4-2..4-6; classified: every record our classifier puts in the class) and mu0 "
        f"source (thesis points / our T05 calibration), {opt['model']} model, unscaled records; the "
        f"thesis's values in the *_thesis columns. Figures use record set {record_set}, mu0 source "
        f"{configured[1]}"
    )
    return df, title


def optimum_design_figures(table_4_10_csv: pd.DataFrame) -> dict:
    """{output key: figure} of Figs 4-27 (NF magnitude classes), 4-28 (d2D/d1D vs magnitude), 4-29 (distance)."""
    table = table_4_10_for_source(table_4_10_csv)  # ours with the configured mu0 source
    return {
        "fig_4_27": plot_optima(table, ["NF65", "NF70", "NF75"], "Optimum selection under different magnitude"),
        "fig_4_28": plot_magnitude_effect(table),
        "fig_4_29": plot_optima(table, ["NF65", "SD", "LD"], "Optimum selection under various distance-to-fault"),
    }


def design_example(cfg: Mapping, cube: xr.Dataset) -> tuple[str, str]:
    """The worked example of section 4.7.1 as Markdown, once per record set, and its summary (both sets)."""
    opt = design_options(cfg)
    ex = opt["example"]
    sections, summaries, results = [], [], {}
    for rs in RECORD_SETS:
        cs = class_spectra(cube, opt["model"], record_set=rs)
        if ex["class"] in [str(c) for c in cs["class_name"].values] and int(
            cs["n_records"].sel(class_name=ex["class"])
        ):
            res = preliminary_design(cs, ex["class"], float(ex["d_max_mm"]), float(ex["Ts_s"]), float(ex["aspect"]))
            res["record_set"] = rs
            summary = design_summary(res)
        else:
            res = {
                "class": ex["class"],
                "record_set": rs,
                "optimum": None,
                "reason": "class not in the spectra or empty",
            }
            summary = f"class {ex['class']}: not in the spectra or empty"
        results[rs] = res
        summaries.append(f"[{rs}] {summary}")
        sections.append(f"## Record set {rs}\n\n```\n{summary}\n```\n")
    text = (
        "# Preliminary design, worked example of section 4.7.1\n\n"
        f"`dcfpb design --class {ex['class']} --d-max {ex['d_max_mm']:g} --Ts {ex['Ts_s']:g} "
        f"--aspect {ex['aspect']:g} [--record-set thesis_tables|classified]`\n\n"
        "Thesis: Tb between 2 s and 6 s for NF65 with d_1D < 400 mm (Ts 0.5 s, H/B 2).\n\n"
        "Record sets: thesis_tables = the present records of the class's thesis table (Tables 4-2..4-6); "
        "classified = every catalogue record our classifier puts in the class.\n\n"
        + "\n".join(sections)
        + "\n```json\n"
        + json.dumps(published_json(json_ready(results), table="design_example"), indent=2)
        + "\n```\n"
    )
    return text, "\n".join(summaries)
