"""Rule plot_decomposition_set: Figs 3-26..3-33 from the Table 3-4 set."""

from dcfpb.audit.pipeline import load_datasets, script_logging
from dcfpb.audit.provenance import save_figure
from dcfpb.decomposition import figures as F
from dcfpb.decomposition.prediction import summary_of

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    st, fits, hist = load_datasets(snakemake.input, "set", "fits", "history")
    summary = summary_of(fits)
    figures = {
        "fig_3_26": F.fig_3_26(st, summary),
        "fig_3_27": F.fig_3_27(st, summary),
        "fig_3_28": F.fig_3_28(st),
        "fig_3_29": F.fig_3_29(hist),
        "fig_3_30": F.fig_3_30(st, summary),
        "fig_3_31": F.fig_3_31(st, summary),
        "fig_3_32": F.fig_3_32(st),
        "fig_3_33": F.fig_3_33(st, fits),
    }
    for key, fig in figures.items():
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
        log.info("wrote %s", snakemake.output[key])
