"""Rule plot_record_histories: Figs 4-6 and 4-7, the ground velocity and displacement of RSN 180."""

import matplotlib.pyplot as plt

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.ground_motions.history_figure import record_history_figures

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    velocity, displacement = record_history_figures(int(snakemake.params.rsn), snakemake.input.catalogue)
    for fig, path in ((velocity, snakemake.output.fig_4_6), (displacement, snakemake.output.fig_4_7)):
        save_figure(fig, path, snakemake.rule, cfg, inputs)
        plt.close(fig)
    log.info("Figs 4-6, 4-7 of RSN %s", snakemake.params.rsn)
