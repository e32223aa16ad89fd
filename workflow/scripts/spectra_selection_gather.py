"""Rule gather_selection_grid: the fine selection grid of Table 4-10 from its record chunks."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.gather import gather_selection
from dcfpb.spectra.records import selection_index, table_4_10_classes

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    index = selection_index(xr.load_dataset(snakemake.input.index), table_4_10_classes(cfg["spectra"]["classes"]))
    parts = [xr.load_dataset(p) for p in snakemake.input.chunks]
    ds = gather_selection(parts, index)
    log.info("%d records, %d SDOF runs in %s s", ds.sizes["record"], ds.attrs["n_runs"], ds.attrs["runtime_s"])
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"fine mu_n selection grid of Table 4-10 gathered from {len(parts)} record chunk(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
