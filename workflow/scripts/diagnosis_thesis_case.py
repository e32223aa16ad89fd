"""Rule write_thesis_case: diagnosis of the validation model against the thesis's experiment-derived values."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table, write_text
from dcfpb.diagnosis.studies.thesis_case_report import thesis_case_stage

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    res, md, table = thesis_case_stage(cfg, log)
    write_table(
        table,
        snakemake.output.table,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        title="Thesis values: baseline and calibrated candidate effects",
    )
    write_text(md, snakemake.output.md, snakemake.rule, cfg, list(snakemake.input))
