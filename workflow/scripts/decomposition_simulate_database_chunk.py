"""Rule simulate_decomposition_chunk: the records of one record chunk as recorded x Table 3-5 bearings."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.decomposition.gather import empty_chunk
from dcfpb.decomposition.stage import variants_from_config
from dcfpb.decomposition.study import database_records, run_database

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    dec = cfg["decomposition"]
    sel = dec["database"]["records"]
    chunk, n_chunks = int(snakemake.wildcards.chunk), int(snakemake.params.chunks)
    records = database_records(list(snakemake.input.catalogues), None if sel == "all" else sel, chunk=(chunk, n_chunks))
    models = variants_from_config(cfg)
    log.info(
        "record chunk %d of %d: %d records x %d bearings (%s) on %d worker(s)",
        chunk,
        n_chunks,
        len(records),
        len(models),
        ", ".join(models),
        snakemake.threads,
    )
    if records:
        ds = run_database(
            records,
            models,
            float(cfg["model"]["dt_s"]),
            float(dec["peak_window_Tb"]),
            workers=snakemake.threads,
            progress=lambda i, n: log.info("record %d/%d done", i, n),
        )
    else:
        ds = empty_chunk(chunk, n_chunks)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"section 3.7 decomposition of record chunk {chunk} of {n_chunks} ({len(records)} records as recorded)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
