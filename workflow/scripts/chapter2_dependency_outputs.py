"""Rule write_dependency_outputs: Figs 2-36..2-39 and the dependency ratio table."""
import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.dependency_study import plot_accuracy, plot_hysteresis, ratio_table
from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure, write_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    main = ds.attrs.get("hysteresis_model", "precise")
    other = next((m for m in ds["model"].values if m != main), None)
    for key, quantity in (("fig_force", "F_max_N"), ("fig_disp", "d_max_mm")):
        fig = plot_accuracy(ds, quantity, model=main, compare_model=other)
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
        plt.close(fig)
    for key, variant in (("fig_hyst_v", "no_velocity"), ("fig_hyst_t", "no_temperature")):
        fig = plot_hysteresis(ds, variant)
        save_figure(fig, snakemake.output[key], snakemake.rule, cfg, inputs)
        plt.close(fig)
    table = ratio_table(ds)
    write_table(table, snakemake.output.table, snakemake.rule, cfg, inputs,
                title="Section 2.5: without a dependency / full model (ratio < 1: underestimates); "
                      f"records {', '.join(map(str, ds['record'].values))}; unavailable: "
                      f"{ds.attrs.get('unavailable_records') or 'none'}")
    log.info("%d ratio rows; wrote %s", len(table), ", ".join(map(str, snakemake.output)))
