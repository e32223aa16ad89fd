"""Rule simulate_histories: d(t) of NF65 pulse records for Figs 4-8/4-9 (mu_n varies) and 4-10 (Tb varies)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.stage import simulate_histories

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    mu0 = xr.load_dataset(snakemake.input.mu0)
    for key, rsn, ds in simulate_histories(cfg, mu0, snakemake.input.catalogues, log):
        out = snakemake.output[key]
        ds = stamp_dataset(
            ds, snakemake.rule, cfg, list(snakemake.input), action=f"{key} histories, RSN {rsn}", output=out
        )
        write_netcdf(ds, out)
