"""Rule calibrate_spectra_friction: mu0 for every mu_n of the grid (T05 protocol, eq 4-1, Table 4-7)."""
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.friction_table import mu0_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    grid = grid_from_config(cfg)
    calibration = spectra_options(cfg)["mu0_calibration"]
    ds = mu0_table(grid, calibration)
    for m in grid.models:
        log.info("%s: mu0 = %s", m, [round(float(v), 5) for v in ds["mu0"].sel(model=m).values])
    ds = stamp_dataset(ds, snakemake.rule, cfg, [], action=f"mu0 from mu_n on T05 ({calibration})",
                       output=snakemake.output[0])
    write_netcdf(ds, snakemake.output[0])
