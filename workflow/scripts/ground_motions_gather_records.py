"""Rules build_nga_west2_catalogue / build_peer_catalogue: the one-record catalogues of the shipped NGA-West2
records, or the chunk catalogues of the PEER records, gathered into one catalogue of the source."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.ground_motions.catalogue import catalogue_rows, gather_catalogues, write_catalogue
from dcfpb.ground_motions.stage import class_counts

with script_logging(snakemake) as log:
    parts = list(snakemake.input.records)
    ds = gather_catalogues(parts)  # one part's histories in memory at a time
    log.info("%d records; per class: %s", ds.sizes["record"], class_counts(catalogue_rows(ds)))
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        snakemake.params.cfg,
        list(snakemake.input),
        action=f"gathered {len(parts)} catalogues of one source",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0], writer=write_catalogue)
    log.info("wrote %s", snakemake.output[0])
