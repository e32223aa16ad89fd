"""Rule emulate_lab_tests: thesis protocols on the virtual rig -> EMULATED measured-test files."""
from dcfpb.diagnosis.stage import emulate_lab
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_file

with script_logging(snakemake) as log:
    manifest = emulate_lab(snakemake.params.cfg, snakemake.output.tests, log)
    log.info("wrote %d EMULATED test files, planted %s", len(manifest["files"]), manifest["planted"])
    stamp_file(f"{snakemake.output.tests}/truth.json", snakemake.rule, snakemake.params.cfg, list(snakemake.input))
