"""Checkpoint index_spectra_records: the cube's records (both record sets), their classes and record chunks."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.records import class_records, record_index

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = cfg["spectra"]
    catalogues = list(snakemake.input.catalogues)
    cr = class_records(catalogues, opt["classes"], cfg["ground_motions"], opt["records_per_class"])
    for cls, why in cr.empty.items():
        log.warning("%s: EMPTY, %s", cls, why)
    ds = record_index(cr, opt["classes"], opt["record_chunks"])
    log.info("%d records in %d chunk(s)", ds.sizes["record"], len(set(ds["record_chunk"].values.tolist())))
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"indexed the {ds.sizes['record']} records of the spectra cube into {opt['record_chunks']} chunk(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
