"""Rule plot_spectra_<class>: Figs 4-11.. (1D spectra), 4-16.. (2D/1D), 4-21.. (eta_T) of one class."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.spectra.config import design_options, spectra_options
from dcfpb.spectra.plots import plot_ratio_spectra, plot_spectra_1d
from dcfpb.spectra.stats import class_spectra
from dcfpb.spectra.tables import optimum_rows

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = spectra_options(cfg)
    cls = snakemake.params.cls
    cube = xr.load_dataset(snakemake.input[0])
    model = design_options(cfg)["model"]
    cs = class_spectra(cube, model, record_set=opt["record_set"])
    inputs = list(snakemake.input)
    c = cs.sel(class_name=cls)
    if int(c["n_records"]) == 0:
        reason = str(cube["class_note"].sel(class_name=cls).values)
        log.warning("%s is empty (%s): the figures say so", cls, reason)
        for out in (snakemake.output.fig_1d, snakemake.output.fig_2d, snakemake.output.fig_txy):
            fig, ax = plt.subplots(figsize=(6, 2))
            ax.axis("off")
            ax.text(0.5, 0.5, f"{cls}: no records in the catalogues\n{reason}", ha="center", va="center", wrap=True)
            save_figure(fig, out, snakemake.rule, cfg, inputs)
    else:
        optima = optimum_rows(cs, cs["Tb_s"].values, [cls])
        tb, mu = opt["plot_Tb_s"], opt["plot_mu_n"]
        save_figure(plot_spectra_1d(cs, cls, tb, mu, optima), snakemake.output.fig_1d, snakemake.rule, cfg, inputs)
        save_figure(
            plot_ratio_spectra(cs, cls, "2d", tb, mu, optima), snakemake.output.fig_2d, snakemake.rule, cfg, inputs
        )
        save_figure(
            plot_ratio_spectra(cs, cls, "txy", tb, mu, optima), snakemake.output.fig_txy, snakemake.rule, cfg, inputs
        )
        log.info(
            "%s (%s): %d records; optima %s",
            cls,
            opt["record_set"],
            int(c["n_records"]),
            [(r.Tb_s, r.mu_n) for r in optima.itertuples()],
        )
