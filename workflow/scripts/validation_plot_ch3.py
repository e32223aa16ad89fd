"""Rule plot_validation_ch3: chapter-3 figures from the orbit and response runs (model curves only)."""
import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure
from dcfpb.validation import figures as F

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input.orbits) as orb, xr.open_dataset(snakemake.input.field) as fld, \
            xr.open_dataset(snakemake.input.response) as resp:
        orb, fld, resp = orb.load(), fld.load(), resp.load()
    r = cfg["validation"]["response"]
    o = snakemake.output
    makers = {
        o.fig_3_2: lambda: F.fig_3_2(orb), o.fig_3_3: lambda: F.fig_3_3(orb), o.fig_3_4: F.fig_3_4,
        o.fig_3_7: lambda: F.fig_field(fld, 0, "Position 1"), o.fig_3_8: lambda: F.fig_field(fld, 1, "Position 2"),
        o.fig_3_9: F.fig_3_9,
        o.fig_3_11: lambda: F.fig_force_displacement(orb, ["M1", "M2"], "Fig 3-11: Spec. M under artificial graphics"),
        o.fig_3_12: lambda: F.fig_force_displacement(orb, ["L1", "L2"], "Fig 3-12: Spec. L under artificial graphics"),
        o.fig_3_13: lambda: F.fig_force_history(orb, "M1", "Fig 3-13: longitudinal force, Spec. M, circular orbit"),
        o.fig_3_14: lambda: F.fig_force_history(orb, "L1", "Fig 3-14: longitudinal force, Spec. L, circular orbit"),
        o.fig_3_15: lambda: F.fig_force_displacement(orb, ["M3", "M4", "M5", "M6", "M7"],
                                                     "Fig 3-15: Spec. M under earthquake response orbits"),
        o.fig_3_16: lambda: F.fig_force_displacement(orb, ["L3", "L4", "L5", "L6", "L7"],
                                                     "Fig 3-16: Spec. L under earthquake response orbits"),
        o.fig_3_17: lambda: F.fig_force_history(orb, "M5", "Fig 3-17: longitudinal force, Spec. M, KNA-M orbit"),
        o.fig_3_18: lambda: F.fig_force_history(orb, "L5", "Fig 3-18: longitudinal force, Spec. L, KNA-L orbit"),
        o.fig_3_19: lambda: F.fig_3_19(orb), o.fig_3_20: lambda: F.fig_3_20(orb),
        o.fig_3_23: lambda: F.fig_3_23(resp),
        o.fig_3_24: lambda: F.fig_3_24(resp, r.get("history_record", "NCC"), float(r.get("history_pgv_mm_s", 750))),
    }
    for path, make in makers.items():
        fig = make()
        save_figure(fig, path, snakemake.rule, cfg, inputs)
        plt.close(fig)
        log.info("wrote %s", path)
