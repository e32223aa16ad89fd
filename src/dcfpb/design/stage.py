"""Work of the design stage's rules (workflow/rules/design.smk): config + spectra in, tables / figures / text out.

``cfg`` is the rule's ``config_subset("design")``; ``dcfpb.spectra.config.design_options`` fills its
defaults.  The scripts in workflow/scripts/design_*.py only read the inputs and write the outputs.
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import pandas as pd
import xarray as xr

from ..precision import published_json
from ..spectra.config import design_options
from ..spectra.plots import plot_magnitude_effect, plot_optima
from ..spectra.selection import RULE
from ..spectra.stats import class_spectra
from ..spectra.tables import table_4_10, table_4_10_for_source
from .preliminary import design_summary, json_ready, preliminary_design


def select_optimum_designs(cfg: Mapping, cube: xr.Dataset, other: xr.Dataset) -> tuple[pd.DataFrame, str]:
    """Table 4-10 by the utopia-distance rule, the thesis row beside ours with each mu0 source; (table, title)."""
    opt = design_options(cfg)
    cs = class_spectra(cube, opt["model"])
    df = table_4_10(cs, opt["table_Tb_s"], other=class_spectra(other, opt["model"]))
    title = (
        f"Table 4-10: optimum Tb, mu_n and class-mean response: thesis (_thesis), ours with mu0 from the "
        f"thesis's published points (_thesis_mu0) and ours with our T05 calibration (_calibrated_mu0), "
        f"{opt['model']} model, FEMA P695 records of each class; figures use mu0_source "
        f"{cs.attrs['mu0_source']}. Rule: {RULE}"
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
    """The worked example of section 4.7.1 as Markdown, and its one-paragraph summary."""
    opt = design_options(cfg)
    ex = opt["example"]
    cs = class_spectra(cube, opt["model"])
    if ex["class"] in [str(c) for c in cs["class_name"].values] and int(cs["n_records"].sel(class_name=ex["class"])):
        res = preliminary_design(cs, ex["class"], float(ex["d_max_mm"]), float(ex["Ts_s"]), float(ex["aspect"]))
        summary = design_summary(res)
    else:
        res = {"class": ex["class"], "optimum": None, "reason": "class not in the spectra or empty"}
        summary = f"class {ex['class']}: not in the spectra or empty"
    text = (
        "# Preliminary design, worked example of section 4.7.1\n\n"
        f"`dcfpb design --class {ex['class']} --d-max {ex['d_max_mm']:g} --Ts {ex['Ts_s']:g} "
        f"--aspect {ex['aspect']:g}`\n\n"
        "Thesis: Tb between 2 s and 6 s for NF65 with d_1D < 400 mm (Ts 0.5 s, H/B 2).\n\n"
        "```\n"
        + summary
        + "\n```\n\n```json\n"
        + json.dumps(published_json(json_ready(res), table="design_example"), indent=2)
        + "\n```\n"
    )
    return text, summary
