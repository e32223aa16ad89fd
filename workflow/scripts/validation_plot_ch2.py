"""Rule plot_validation_ch2: chapter-2 figures from the laboratory runs (model curves only)."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.validation.figure_list import output_key
from dcfpb.validation.figures import chapter2_figures

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input.lab) as lab:
        lab = lab.load()
    for number, make in chapter2_figures(lab).items():
        path = snakemake.output[output_key(number)]
        fig = make()
        save_figure(fig, path, snakemake.rule, cfg, inputs)
        plt.close(fig)
        log.info("wrote %s", path)
