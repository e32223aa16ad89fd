"""Rule compare_opensees: dcfpb vs OpenSees FPBearingPTV, reports/opensees/opensees.{csv,md}."""

from pathlib import Path

from dcfpb.audit.pipeline import script_logging
from dcfpb.opensees.stage import compare_opensees

with script_logging(snakemake) as log:
    out_dir = Path(snakemake.output.csv).parent
    log.info("comparison %s -> %s", snakemake.params.cfg["opensees"], out_dir)
    for path in compare_opensees(snakemake.params.cfg, out_dir, rule=snakemake.rule):
        log.info("wrote %s", path)
