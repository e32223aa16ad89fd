"""Rule complete_selection_chunk: one record chunk of the fine selection grid with its 2D and eta_T runs at the
fine optima."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.cell_store import open_store, store_note
from dcfpb.spectra.fine_chunks import complete_selection_chunk
from dcfpb.spectra.fine_selection import optima_picks

with script_logging(snakemake) as log:
    store = open_store()
    cfg = snakemake.params.cfg
    members = [tuple(m) for m in snakemake.params.members]
    part = xr.load_dataset(snakemake.input.part)
    optima = xr.load_dataset(snakemake.input.optima)
    log.info("fine optima: %s", {s: {c: sorted(m) for c, m in p.items()} for s, p in optima_picks(optima).items()})
    ds = complete_selection_chunk(
        cfg, list(snakemake.input.catalogues), members, part, optima, snakemake.threads, store
    )
    runs = int(ds.attrs["n_runs"]) - int(part.attrs["n_runs"])
    log.info("record chunk %s: %d 2D / eta_T runs at the fine optima", snakemake.wildcards.chunk, runs)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"fine mu_n selection grid of Table 4-10, record chunk {snakemake.wildcards.chunk}: {runs} 2D and "
        f"eta_T SDOF runs at the fine optima on {snakemake.threads} thread(s){store_note(store)}",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
