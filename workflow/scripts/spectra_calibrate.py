"""Rule calibrate_spectra_friction: mu0 for every mu_n of the grid (Table 4-7): thesis points and T05 calibration."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.bearing.mu0_source import mu0_source_from_config
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.friction_table import mu0_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    # no period enters mu0 (T05 runs on the slider alone, section 2.4.4): the rule does not read spectra.Tb_s
    grid = grid_from_config(cfg, Tb_s=(1.0,))
    calibration = spectra_options(cfg)["mu0_calibration"]
    source = mu0_source_from_config(cfg)
    ds = mu0_table(grid, calibration, source)
    log.info("mu0 source %s (used by the spectra runs)", source)
    log.info(
        "thesis points: mu0 = %s (%s)",
        [round(float(v), 5) for v in ds["mu0_thesis"].values],
        ", ".join(map(str, ds["mu0_thesis_basis"].values)),
    )
    for m in grid.models:
        log.info("%s: calibrated mu0 = %s", m, [round(float(v), 5) for v in ds["mu0_calibrated"].sel(model=m).values])
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"mu0 from mu_n: source {source} (thesis points and T05 calibration '{calibration}')",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
