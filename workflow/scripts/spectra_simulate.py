"""Rule simulate_spectra: the whole mu_n x Tb grid for every class (1D, 2D, eta_T), one netCDF cube."""

import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.cube import compute_spectra
from dcfpb.spectra.records import class_records

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = spectra_options(cfg)
    grid = grid_from_config(cfg)
    cr = class_records(list(snakemake.input.catalogues), opt["classes"], cfg.get("ingest"), opt["records_per_class"])
    for cls, members in cr.members.items():
        log.info("%s: %d records (%s)", cls, len(members), ", ".join(str(r) for r, _, _ in members))
    for cls, why in cr.empty.items():
        log.warning("%s: EMPTY, %s", cls, why)
    ds = compute_spectra(
        cr,
        grid,
        opt["precise_classes"],
        threads=snakemake.threads,
        calibration=opt["mu0_calibration"],
        batch_size=int(opt["batch_size"]),
        mu0=xr.load_dataset(snakemake.input.mu0),
    )
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"spectra grid: {ds.attrs['n_runs']} SDOF runs (eqs 2-22, 3-11..3-16, 3-18) in "
        f"{ds.attrs['runtime_s']} s on {ds.attrs['threads']} thread(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
