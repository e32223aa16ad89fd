"""Rule simulate_dependency_study: section 2.5 runs (all / no velocity / no temperature) on the Table 2-4 records."""
from dcfpb.dependency_study import (attach_availability, bearing_from_config, pick_hysteresis_record,
                                    resolve_records, run_dependency_study)
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    study = cfg["chapter2"]["dependency"]
    records = resolve_records(study["records"], snakemake.input.table, list(snakemake.input.catalogues))
    for r in records:
        log.info("record %s: %s (%s)", r.label, r.status, r.detail)
    hyst = pick_hysteresis_record(records, study["hysteresis_records"])
    log.info("hysteresis record (Figs 2-38/2-39): %s", hyst)
    ds = run_dependency_study(records, study["pgv_mm_s"], bearing_from_config(cfg["model"]), study["models"],
                              float(cfg["model"]["dt_s"]), hyst, study["hysteresis_model"], progress=log.info)
    ds = attach_availability(ds, records)
    ds = stamp_dataset(ds, snakemake.rule, cfg, list(snakemake.input),
                       action="section 2.5 dependency study (eqs 2-7, 2-23, 2-24)", output=snakemake.output[0])
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
