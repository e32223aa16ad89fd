"""Rule plot_validation_ch2: chapter-2 figures from the laboratory runs (model curves only)."""
import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure
from dcfpb.validation import figures as F

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input.lab) as lab:
        lab = lab.load()
    o = snakemake.output
    makers = {
        o.fig_2_12: lambda: F.fig_2_12(lab), o.fig_2_13: F.fig_2_13, o.fig_2_14: F.fig_2_14,
        o.fig_2_16: lambda: F.fig_2_16(lab), o.fig_2_17: lambda: F.fig_2_17(lab),
        o.fig_2_20: lambda: F.fig_2_20(lab), o.fig_2_21: lambda: F.fig_2_21(lab),
        o.fig_2_22: lambda: F.fig_velocity_dependency(lab, "phi200"),
        o.fig_2_23: lambda: F.fig_pressure_dependency(lab, "phi200", True),
        o.fig_2_24: lambda: F.fig_pressure_dependency(lab, "phi200", False),
        o.fig_2_25: lambda: F.fig_velocity_dependency(lab, "phi400"),
        o.fig_2_26: lambda: F.fig_pressure_dependency(lab, "phi400", True),
        o.fig_2_27: lambda: F.fig_pressure_dependency(lab, "phi400", False),
        o.fig_2_29: F.fig_2_29, o.fig_2_30: lambda: F.fig_2_30(lab),
        o.fig_2_31: lambda: F.fig_2_31(lab), o.fig_2_33: lambda: F.fig_2_33(lab),
    }
    for path, make in makers.items():
        fig = make()
        save_figure(fig, path, snakemake.rule, cfg, inputs)
        plt.close(fig)
        log.info("wrote %s", path)
