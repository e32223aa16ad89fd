"""Rule simulate_decomposition_set: Table 3-4 records x PGV, the four runs of Fig 3-25 each."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.decomposition.stage import bearing_from_config
from dcfpb.decomposition.study import resolve_set_records, run_record_set

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    dec = cfg["decomposition"]
    present, missing = resolve_set_records(dec["records"], snakemake.input.table, list(snakemake.input.catalogues))
    log.info("records present: %s", ", ".join(f"{r.label} (RSN {r.record.rsn})" for r in present) or "none")
    for m in missing:
        log.info("record %s unavailable: %s", m["label"], m["reason"])
    ds = run_record_set(
        present,
        dec["pgv_mm_s"],
        bearing_from_config(cfg["model"]),
        float(cfg["model"]["dt_s"]),
        float(dec["peak_window_Tb"]),
        workers=snakemake.threads,
        unavailable=missing,
        progress=lambda i, n: log.info("record %d/%d done", i, n),
    )
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="section 3.5 decomposition d1D/dVxy/dTxy/d2D (eqs 3-17..3-22)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
