"""Rule simulate_appendix_a: Table A-1 records, C1 scaled to PGV 750 mm/s, temperature and input energy."""
from dcfpb.appendices import run_appendix_a
from dcfpb.dependency_study import attach_availability, bearing_from_config, resolve_records
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    study = cfg["chapter2"]["appendix_a"]
    records = resolve_records(study["records"], snakemake.input.table, list(snakemake.input.catalogues))
    for r in records:
        log.info("record %s: %s (%s)", r.label, r.status, r.detail)
    ds = run_appendix_a(records, bearing_from_config(cfg["model"]), float(study["pgv_mm_s"]), study["models"],
                        float(cfg["model"]["dt_s"]), float(study["history_step_s"]), study["strong"],
                        progress=log.info)
    ds = attach_availability(ds, records)
    ds = stamp_dataset(ds, snakemake.rule, cfg, list(snakemake.input),
                       action="appendix A: record duration vs contact temperature", output=snakemake.output[0])
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
