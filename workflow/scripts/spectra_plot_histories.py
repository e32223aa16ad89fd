"""Rule plot_histories: Fig 4-8 (ground displacement), 4-9 (d(t) over mu_n), 4-10 (d(t) over Tb)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.spectra.histories import plot_displacement_histories, plot_ground_displacement

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    h9 = xr.load_dataset(snakemake.input.fig_4_9)
    h10 = xr.load_dataset(snakemake.input.fig_4_10)
    save_figure(plot_ground_displacement(h9), snakemake.output.fig_4_8, snakemake.rule, cfg, list(snakemake.input))
    save_figure(
        plot_displacement_histories(h9, "mu_n"), snakemake.output.fig_4_9, snakemake.rule, cfg, list(snakemake.input)
    )
    save_figure(
        plot_displacement_histories(h10, "Tb_s"), snakemake.output.fig_4_10, snakemake.rule, cfg, list(snakemake.input)
    )
    log.info("Figs 4-8 (RSN %s), 4-9 (RSN %s), 4-10 (RSN %s)", h9.attrs["rsn"], h9.attrs["rsn"], h10.attrs["rsn"])
