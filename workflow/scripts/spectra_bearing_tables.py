"""Rule write_spectra_bearing_tables: Table 4-7 (our mu0), Table 4-8 (Rs by eq 4-2) and Fig 4-2 (mu_n definition)."""
import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import save_figure, write_table
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.histories import plot_t05, t05_history
from dcfpb.spectra.tables import table_4_7, table_4_8

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    grid = grid_from_config(cfg)
    opt = spectra_options(cfg)
    inputs = list(snakemake.input)
    mu0 = xr.load_dataset(snakemake.input.mu0)
    write_table(table_4_7(mu0), snakemake.output.table_4_7, snakemake.rule, cfg, inputs,
                title=f"Table 4-7 analogue: mu0 of the phi{grid.phi_mm:g} bearing for each mu_n "
                      f"(ours, T05 calibration '{mu0.attrs['mu0_calibration']}'; thesis mu0 values withheld)")
    write_table(table_4_8(grid.Tb_s), snakemake.output.table_4_8, snakemake.rule, cfg, inputs,
                title="Table 4-8: Rs by eq 4-2 (ours g = 9806.65 mm/s^2; thesis g = 9.8 m/s^2) and 15 % x 2Rs")
    model = opt["histories"]["model"]
    h = t05_history(grid, mu0, float(opt["fig_4_2_mu_n"]), model)
    save_figure(plot_t05(h), snakemake.output.fig_4_2, snakemake.rule, cfg, inputs)
    log.info("Tables 4-7, 4-8 and Fig 4-2 written")
