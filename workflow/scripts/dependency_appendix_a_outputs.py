"""Rule write_appendix_a_outputs: Table A-1 (thesis beside ours) and Fig A-1."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure, write_table
from dcfpb.dependency.stage import appendix_a_outputs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    table, title, fig = appendix_a_outputs(ds, log)
    write_table(table, snakemake.output.table, snakemake.rule, cfg, inputs, title=title)
    save_figure(fig, snakemake.output.fig, snakemake.rule, cfg, inputs)
    plt.close(fig)
    log.info("wrote %s", ", ".join(map(str, snakemake.output)))
