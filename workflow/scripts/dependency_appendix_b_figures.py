"""Rule plot_appendix_b_rsn180: Figs B-3 and B-4, the Appendix B layout of RSN 180 (phi100 and phi400 sliders)."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.dependency.stage import appendix_b_case_figure

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    for key, phi in (("fig_b_3", 100.0), ("fig_b_4", 400.0)):
        fig = appendix_b_case_figure(cfg, ds, "RSN180", phi)
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
        plt.close(fig)
    log.info("Figs B-3, B-4 of RSN 180")
