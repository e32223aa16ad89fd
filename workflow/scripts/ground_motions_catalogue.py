"""Rules build_catalogue / build_peer_catalogue / ingest_nga_west2_record: a ground-motion catalogue netCDF of
one source, or of one shipped NGA-West2 record (wildcard ``rsn``)."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.ground_motions.catalogue import catalogue_rows, write_catalogue
from dcfpb.ground_motions.stage import build_source, class_counts

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    source = snakemake.params.source
    rsns = [int(snakemake.wildcards.rsn)] if "rsn" in snakemake.wildcards.keys() else None
    what = f"{source} record RSN {rsns[0]}" if rsns else f"{source} ground-motion catalogue"
    log.info("building the %s", what)
    ds = build_source(cfg["ground_motions"], source, rsns)
    counts = class_counts(catalogue_rows(ds))
    log.info("%d records; per class: %s", ds.sizes.get("record", 0), counts)
    ds = stamp_dataset(
        ds, snakemake.rule, cfg, list(snakemake.input), action=f"built the {what}", output=snakemake.output[0]
    )
    # the catalogue's own writer (its encodings) inside the provenance writer (output hash)
    write_netcdf(ds, snakemake.output[0], writer=write_catalogue)
    log.info("wrote %s", snakemake.output[0])
