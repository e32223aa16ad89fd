"""Rule write_spectra_bearing_tables: Table 4-7 (mu0 per mu_n: printed, thesis points, T05), Table 4-8 (Rs by eq 4-2)
and Fig 4-2 (mu_n definition)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import save_figure, write_table
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.histories import plot_t05, t05_history
from dcfpb.spectra.tables import table_4_7, table_4_8

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    grid = grid_from_config(cfg)
    opt = spectra_options(cfg)
    inputs = list(snakemake.input)
    mu0 = xr.load_dataset(snakemake.input.mu0)
    write_table(
        table_4_7(mu0),
        snakemake.output.table_4_7,
        snakemake.rule,
        cfg,
        inputs,
        title=f"Table 4-7 analogue: mu0 of the phi{grid.phi_mm:g} bearing for each mu_n: printed by the "
        "thesis (mu0_thesis, Table 4-9's mu0 row; Table 4-7 is not printed as text), from the thesis's "
        "published points (mu0_thesis_mu0; thesis_mu0_basis says published / interpolated / "
        f"extrapolated) and by our T05 calibration '{mu0.attrs['mu0_calibration']}' "
        "(mu0_calibrated_mu0_<model>), with the mu_n our T05 run gives with each; the spectra use "
        f"mu0_source {mu0.attrs.get('mu0_source', 'calibrated')}",
    )
    write_table(
        table_4_8(grid.Tb_s),
        snakemake.output.table_4_8,
        snakemake.rule,
        cfg,
        inputs,
        title="Table 4-8: Rs by eq 4-2 (ours g = 9806.65 mm/s^2; thesis g = 9.8 m/s^2) and 15 % x 2Rs",
    )
    model = opt["histories"]["model"]
    h = t05_history(grid, mu0, float(opt["fig_4_2_mu_n"]), model)
    save_figure(plot_t05(h), snakemake.output.fig_4_2, snakemake.rule, cfg, inputs)
    log.info("Tables 4-7, 4-8 and Fig 4-2 written")
