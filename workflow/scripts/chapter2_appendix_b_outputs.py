"""Rule write_appendix_b_outputs: Table B-1 (long form, thesis beside ours) and the 1D/2D figure."""
import matplotlib.pyplot as plt
import xarray as xr

from dcfpb.appendices import plot_appendix_b, table_b_1
from dcfpb.dependency_study import records_from_dataset
from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure, write_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    model = cfg["chapter2"]["appendix_b"]["table_model"]
    inputs = list(snakemake.input)
    with xr.open_dataset(snakemake.input[0]) as ds:
        ds = ds.load()
    if model not in ds["model"].values:
        raise ValueError(f"chapter2.appendix_b.table_model {model!r}: expected one of "
                         f"appendix_b.models {list(ds['model'].values)}")
    table = table_b_1(ds, records_from_dataset(ds), model)
    cooler = table[table["cooler_2d"].eq(True)] if "cooler_2d" in table else table.iloc[:0]
    log.info("cases where 2D is cooler than 1D: %s", cooler[["GM", "phi_mm"]].values.tolist())
    write_table(table, snakemake.output.table, snakemake.rule, cfg, inputs,
                title=f"Table B-1: max contact temperature, 1D (C1) vs 2D (C1 + C2), unscaled records, "
                      f"{model} model, mu_n {ds.attrs['mu_n']}, Tb {ds.attrs['Tb_s']} s, 60 MPa; thesis (withheld) "
                      "beside ours with mu0 from the thesis's published points (_thesis_mu0) and from our T05 "
                      f"calibration (_calibrated_mu0); the other columns use mu0_source "
                      f"{ds.attrs.get('mu0_source', 'calibrated')}")
    fig = plot_appendix_b(ds, model)
    save_figure(fig, snakemake.output.fig, snakemake.rule, cfg, inputs)
    plt.close(fig)
    log.info("wrote %s", ", ".join(map(str, snakemake.output)))
