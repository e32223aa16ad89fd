"""Rules build_catalogue / ingest_nga_west2_record / ingest_peer_chunk: a ground-motion catalogue netCDF of
one source, of one shipped NGA-West2 record (wildcard ``rsn``) or of one chunk of PEER records (``chunk``)."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.ground_motions.catalogue import catalogue_rows, write_catalogue
from dcfpb.ground_motions.stage import build_source, class_counts

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    source = snakemake.params.source
    keys = snakemake.wildcards.keys()
    rsns = [int(snakemake.wildcards.rsn)] if "rsn" in keys else None
    chunk = (int(snakemake.wildcards.chunk), int(snakemake.params.n_chunks)) if "chunk" in keys else None
    what = (
        f"{source} record RSN {rsns[0]}"
        if rsns
        else f"{source} record chunk {chunk[0]} of {chunk[1]}"
        if chunk
        else f"{source} ground-motion catalogue"
    )
    log.info("building the %s", what)
    ds = build_source(cfg["ground_motions"], source, rsns, chunk)
    counts = class_counts(catalogue_rows(ds))
    log.info("%d records; per class: %s", ds.sizes.get("record", 0), counts)
    ds = stamp_dataset(
        ds, snakemake.rule, cfg, list(snakemake.input), action=f"built the {what}", output=snakemake.output[0]
    )
    # the catalogue's own writer (its encodings) inside the provenance writer (output hash)
    write_netcdf(ds, snakemake.output[0], writer=write_catalogue)
    log.info("wrote %s", snakemake.output[0])
