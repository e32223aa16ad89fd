"""Rule write_dependency_outputs: Figs 2-36..2-39 and the dependency ratio table."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure, write_table
from dcfpb.dependency.stage import dependency_outputs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    figs, table, title = dependency_outputs(ds)
    for key, fig in figs.items():
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
        plt.close(fig)
    write_table(table, snakemake.output.table, snakemake.rule, cfg, inputs, title=title)
    log.info("%d ratio rows; wrote %s", len(table), ", ".join(map(str, snakemake.output)))
