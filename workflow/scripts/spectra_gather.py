"""Rules gather_spectra / gather_spectra_other_mu0: the one-period spectra cubes -> one cube over the periods."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.periods import gather_periods

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = gather_periods([xr.load_dataset(p) for p in snakemake.input.periods])
    log.info("Tb %s s: %d SDOF runs in %s s", ds["Tb_s"].values.tolist(), ds.attrs["n_runs"], ds.attrs["runtime_s"])
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"spectra cube gathered from {len(snakemake.input.periods)} period(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
