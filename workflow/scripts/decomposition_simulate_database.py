"""Rule simulate_decomposition_database: every catalogue record as recorded x Table 3-5 bearings."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.decomposition.stage import variants_from_config
from dcfpb.decomposition.study import database_records, run_database

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    dec = cfg["decomposition"]
    sel = dec["database"]["records"]
    records = database_records(list(snakemake.input.catalogues), None if sel == "all" else sel)
    models = variants_from_config(cfg)
    log.info(
        "%d records x %d bearings (%s) on %d worker(s)", len(records), len(models), ", ".join(models), snakemake.threads
    )
    ds = run_database(
        records,
        models,
        float(cfg["model"]["dt_s"]),
        float(dec["peak_window_Tb"]),
        workers=snakemake.threads,
        progress=lambda i, n: log.info("record %d/%d done", i, n),
    )
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="section 3.7 decomposition over the catalogue (records as recorded)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
