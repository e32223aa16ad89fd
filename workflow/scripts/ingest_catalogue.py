"""Rules build_catalogue / build_peer_catalogue: one ground-motion catalogue netCDF per source."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.ground_motions.catalogue import catalogue_rows, write_catalogue
from dcfpb.ground_motions.stage import build_source, class_counts

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    source = snakemake.params.source
    log.info("building the %s catalogue", source)
    ds = build_source(cfg["ingest"], source)
    counts = class_counts(catalogue_rows(ds))
    log.info("%d records; per class: %s", ds.sizes.get("record", 0), counts)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"built the {source} ground-motion catalogue",
        output=snakemake.output[0],
    )
    # the catalogue's own writer (its encodings) inside the provenance writer (output hash)
    write_netcdf(ds, snakemake.output[0], writer=write_catalogue)
    log.info("wrote %s", snakemake.output[0])
