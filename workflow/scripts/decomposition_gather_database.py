"""Rule gather_decomposition_database: the section 3.7 database from its record chunks."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.decomposition.gather import gather_database
from dcfpb.decomposition.study import database_rows

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    sel = cfg["decomposition"]["database"]["records"]
    order = [rsn for rsn, _ in database_rows(list(snakemake.input.catalogues), None if sel == "all" else sel)]
    parts = [xr.load_dataset(p) for p in snakemake.input.chunks]
    ds = gather_database(parts, order)
    log.info("%d records x %d bearings from %d chunk(s)", ds.sizes["record"], ds.sizes["bis"], len(parts))
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"section 3.7 decomposition over the catalogue, gathered from {len(parts)} record chunk(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
