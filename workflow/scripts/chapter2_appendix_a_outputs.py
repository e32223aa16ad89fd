"""Rule write_appendix_a_outputs: Table A-1 (thesis beside ours) and Fig A-1."""
import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.appendices import duration_temperature_correlation, plot_fig_a_1, table_a_1
from dcfpb.dependency_study import records_from_dataset
from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure, write_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    table = table_a_1(ds, records_from_dataset(ds))
    corr = {str(m): duration_temperature_correlation(table, str(m)) for m in ds["model"].values}
    log.info("Pearson r(record duration, T_max): %s", corr)
    write_table(table, snakemake.output.table, snakemake.rule, cfg, inputs,
                title="Table A-1: max contact temperature under C1 scaled to PGV 0.75 m/s (Spec. M); "
                      "Pearson r(record duration, T_max) over the computed rows: "
                      + ", ".join(f"{m} {r:.2f}" for m, r in corr.items()))
    fig = plot_fig_a_1(ds)
    save_figure(fig, snakemake.output.fig, snakemake.rule, cfg, inputs)
    plt.close(fig)
    log.info("wrote %s", ", ".join(map(str, snakemake.output)))
