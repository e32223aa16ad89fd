"""Rule simulate_selection_chunk: the 1D runs of the fine selection grid of Table 4-10 for one record chunk."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.cell_store import open_store, store_note
from dcfpb.spectra.fine_chunks import simulate_selection_chunk
from dcfpb.spectra.gather import gather_periods

with script_logging(snakemake) as log:
    store = open_store()
    cfg = snakemake.params.cfg
    members = [tuple(m) for m in snakemake.params.members]
    # the chunk's cells of both spectra cubes at the Table 4-10 periods: the fine grid copies what they hold
    cubes = [
        gather_periods([xr.load_dataset(p) for p in files])
        for files in (snakemake.input.cube, snakemake.input.other)
        if files
    ]
    ds = simulate_selection_chunk(
        cfg, list(snakemake.input.catalogues), members, snakemake.params.classes, snakemake.threads, log, cubes, store
    )
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"fine mu_n selection grid of Table 4-10, record chunk {snakemake.wildcards.chunk} ({len(members)} "
        f"records), 1D: {ds.attrs['n_runs']} SDOF runs in {ds.attrs['runtime_s']:.1f} s on {snakemake.threads} "
        f"thread(s){store_note(store)}",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
