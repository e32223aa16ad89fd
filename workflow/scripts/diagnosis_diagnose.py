"""Rule diagnose_lab_tests: dcfpb diagnose on the EMULATED thesis-protocol tests."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.diagnosis.stage import diagnose_lab

with script_logging(snakemake) as log:
    out = diagnose_lab(
        snakemake.params.cfg, snakemake.input.tests, snakemake.output.report, snakemake.output.json, snakemake.rule, log
    )
    log.info("verdict %s, top effect %s (gap before %.4g)", out["verdict"], out["top_effect"], out["gap_before"]["gap"])
