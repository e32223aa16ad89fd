"""Rule write_design_example: the worked example of section 4.7.1 (NF65, d_1D <= 400 mm, Ts 0.5 s, H/B 2)."""
import json

import xarray as xr

from dcfpb.design import design_summary, json_ready, preliminary_design
from dcfpb.pipeline import script_logging
from dcfpb.provenance import write_text
from dcfpb.spectra.config import design_options
from dcfpb.spectra.stats import class_spectra

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = design_options(cfg)
    ex = opt["example"]
    cube = xr.load_dataset(snakemake.input[0])
    cs = class_spectra(cube, opt["model"])
    inputs = list(snakemake.input)
    if ex["class"] in [str(c) for c in cs["class_name"].values] and int(cs["n_records"].sel(class_name=ex["class"])):
        res = preliminary_design(cs, ex["class"], float(ex["d_max_mm"]), float(ex["Ts_s"]), float(ex["aspect"]))
        summary = design_summary(res)
    else:
        res = {"class": ex["class"], "optimum": None, "reason": "class not in the spectra or empty"}
        summary = f"class {ex['class']}: not in the spectra or empty"
    text = ("# Preliminary design, worked example of section 4.7.1\n\n"
            f"`dcfpb design --class {ex['class']} --d-max {ex['d_max_mm']:g} --Ts {ex['Ts_s']:g} "
            f"--aspect {ex['aspect']:g}`\n\n"
            "Thesis: Tb between 2 s and 6 s for NF65 with d_1D < 400 mm (Ts 0.5 s, H/B 2).\n\n"
            "```\n" + summary + "\n```\n\n```json\n" + json.dumps(json_ready(res), indent=2) + "\n```\n")
    write_text(text, snakemake.output[0], snakemake.rule, cfg, inputs)
    log.info(summary)
