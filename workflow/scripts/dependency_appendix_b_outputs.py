"""Rule write_appendix_b_outputs: Table B-1 (long form, thesis beside ours) and the 1D/2D figure."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure, write_table
from dcfpb.dependency.stage import appendix_b_outputs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    table, title, fig = appendix_b_outputs(cfg, ds, log)
    write_table(table, snakemake.output.table, snakemake.rule, cfg, inputs, title=title)
    save_figure(fig, snakemake.output.fig, snakemake.rule, cfg, inputs)
    plt.close(fig)
    log.info("wrote %s", ", ".join(map(str, snakemake.output)))
