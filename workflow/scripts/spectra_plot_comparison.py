"""Rule plot_model_comparison: Figs 4-4 / 4-5, simplified vs precise model spectra under one class."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.spectra.config import spectra_options
from dcfpb.spectra.plots import plot_model_comparison
from dcfpb.spectra.stats import class_spectra

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = spectra_options(cfg)
    cls = snakemake.params.cls
    cube = xr.load_dataset(snakemake.input[0])
    rs = opt["record_set"]
    cs_s, cs_p = class_spectra(cube, "simplified", record_set=rs), class_spectra(cube, "precise", record_set=rs)
    for quantity, out in (("a", snakemake.output.fig_4_4), ("d", snakemake.output.fig_4_5)):
        fig = plot_model_comparison(cs_s, cs_p, cls, quantity, opt["plot_Tb_s"], opt["plot_mu_n"])
        save_figure(fig, out, snakemake.rule, cfg, list(snakemake.input))
    gap = (cs_p["d_1d_mm"] / cs_s["d_1d_mm"] - 1).sel(class_name=cls)
    log.info("%s: precise / simplified - 1 of mean d_1D: min %.3f, max %.3f", cls, float(gap.min()), float(gap.max()))
