"""Rule simulate_decomposition_history: histories of the four runs of one case (Fig 3-29)."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.decomposition.stage import bearing_from_config
from dcfpb.decomposition.study import case_histories, resolve_set_records

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    dec = cfg["decomposition"]
    case = dec["history_case"]
    present, missing = resolve_set_records([case["record"]], snakemake.input.table, list(snakemake.input.catalogues))
    if not present:
        raise ValueError(f"decomposition.history_case.record {case['record']}: {missing[0]['reason']}")
    ds = case_histories(
        present[0].record,
        float(case["pgv_mm_s"]),
        bearing_from_config(cfg["model"]),
        float(cfg["model"]["dt_s"]),
        float(dec["peak_window_Tb"]),
    )
    ds.attrs["label"] = present[0].label
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"four runs of {case['record']} at {case['pgv_mm_s']} mm/s (Fig 3-29)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
