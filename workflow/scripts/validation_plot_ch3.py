"""Rule plot_validation_ch3: chapter-3 figures from the orbit and response runs (model curves only)."""

import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.validation.figure_list import output_key
from dcfpb.validation.figures import chapter3_figures

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with (
        xr.open_dataset(snakemake.input.orbits) as orb,
        xr.open_dataset(snakemake.input.field) as fld,
        xr.open_dataset(snakemake.input.response) as resp,
    ):
        orb, fld, resp = orb.load(), fld.load(), resp.load()
    for number, make in chapter3_figures(orb, fld, resp, cfg["validation"]["response"]).items():
        path = snakemake.output[output_key(number)]
        fig = make()
        save_figure(fig, path, snakemake.rule, cfg, inputs)
        plt.close(fig)
        log.info("wrote %s", path)
