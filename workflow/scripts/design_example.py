"""Rule write_design_example: the worked example of section 4.7.1 (NF65, d_1D <= 400 mm, Ts 0.5 s, H/B 2)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_text
from dcfpb.design.stage import design_example

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    text, summary = design_example(cfg, xr.load_dataset(snakemake.input[0]))
    write_text(text, snakemake.output[0], snakemake.rule, cfg, list(snakemake.input))
    log.info(summary)
