"""Rule write_reproduction_gap: our T05 calibration (section 2.4.4) against the thesis's own analysis values."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table, write_text
from dcfpb.diagnosis.studies.reproduction_gap import reproduction_gap_stage

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    res, md, table = reproduction_gap_stage(log)
    write_table(
        table,
        snakemake.output.table,
        snakemake.rule,
        cfg,
        [],
        title="T05 calibration: thesis analysis values, baseline and fitted candidate variants",
    )
    write_text(md, snakemake.output.md, snakemake.rule, cfg, [])
