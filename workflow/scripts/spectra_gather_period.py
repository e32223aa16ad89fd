"""Rules gather_spectra_period / gather_spectra_period_other_mu0: one period's cube from its record chunks."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.periods import gather_chunks

with script_logging(snakemake) as log:
    index = xr.load_dataset(snakemake.input.index)
    parts = [xr.load_dataset(p) for p in snakemake.input.chunks]
    ds = gather_chunks(parts, index, snakemake.params.cfg["spectra"]["precise_classes"])
    log.info("gathered %d chunk(s): %d records", len(parts), ds.sizes["record"])
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        snakemake.params.cfg,
        list(snakemake.input),
        action=f"gathered the spectra cells of {len(parts)} record chunk(s) ({ds.attrs['n_runs']} SDOF runs)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
