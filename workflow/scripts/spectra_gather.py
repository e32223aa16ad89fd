"""Rules gather_spectra / gather_spectra_other_mu0: the (period, record chunk) cells -> one cube over the periods."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.gather import gather_cube

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    index = xr.load_dataset(snakemake.input.index)
    parts = [xr.load_dataset(p) for p in snakemake.input.chunks]
    ds = gather_cube(parts, index, cfg["spectra"]["precise_classes"])
    log.info("Tb %s s: %d SDOF runs in %s s", ds["Tb_s"].values.tolist(), ds.attrs["n_runs"], ds.attrs["runtime_s"])
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"spectra cube gathered from {len(parts)} (period, record chunk) part(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
