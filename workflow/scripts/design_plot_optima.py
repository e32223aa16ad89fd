"""Rule plot_optimum_designs: Figs 4-27 (NF magnitude classes), 4-28 (d2D/d1D vs magnitude), 4-29 (distance)."""
import pandas as pd

from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure
from dcfpb.spectra.plots import plot_magnitude_effect, plot_optima
from dcfpb.spectra.tables import table_4_10_for_source

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    table = table_4_10_for_source(pd.read_csv(snakemake.input[0]))  # ours with the configured mu0 source
    inputs = list(snakemake.input)
    save_figure(plot_optima(table, ["NF65", "NF70", "NF75"], "Optimum selection under different magnitude"),
                snakemake.output.fig_4_27, snakemake.rule, cfg, inputs)
    save_figure(plot_magnitude_effect(table), snakemake.output.fig_4_28, snakemake.rule, cfg, inputs)
    save_figure(plot_optima(table, ["NF65", "SD", "LD"], "Optimum selection under various distance-to-fault"),
                snakemake.output.fig_4_29, snakemake.rule, cfg, inputs)
    log.info("Figs 4-27..4-29 from %d rows", len(table))
