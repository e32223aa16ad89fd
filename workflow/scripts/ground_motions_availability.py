"""Rule write_availability: which thesis records are in the catalogues, which records fill each class."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_file
from dcfpb.ground_motions.stage import run_availability

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    catalogues = list(snakemake.input.catalogues)
    rows = run_availability(cfg["ground_motions"], catalogues, snakemake.output.md, snakemake.output.csv)
    inputs = [*catalogues, *snakemake.input.thesis_tables]
    for out in (snakemake.output.md, snakemake.output.csv):
        stamp_file(out, snakemake.rule, cfg, inputs)
    empty = sorted({r["class"] for r in rows if r.get("kind") == "class_empty"})
    log.info("%d availability rows; empty classes: %s", len(rows), ", ".join(empty) or "none")
