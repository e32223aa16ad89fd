"""Rule plot_optimum_designs: Figs 4-27 (NF magnitude classes), 4-28 (d2D/d1D vs magnitude), 4-29 (distance)."""

import pandas as pd

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.design.stage import optimum_design_figures

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    table = pd.read_csv(snakemake.input[0])
    inputs = list(snakemake.input)
    for key, fig in optimum_design_figures(table).items():
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
    log.info("Figs 4-27..4-29 from %d rows", len(table))
