"""Rule pick_selection_optima: the fine optima of Table 4-10 (class means over every record chunk's 1D runs)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.fine_chunks import pick_selection_optima
from dcfpb.spectra.fine_selection import optima_picks

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    parts = [xr.load_dataset(p) for p in snakemake.input.chunks]
    ds = pick_selection_optima(cfg, parts, xr.load_dataset(snakemake.input.index))
    for source, picked in optima_picks(ds).items():
        log.info("mu0 source %s: fine optima at mu_n %s", source, {c: sorted(m) for c, m in picked.items()})
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"fine optima of Table 4-10 from the 1D runs of {len(parts)} record chunk(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
