"""Rule write_report_index: reports/index.md + reports/index.csv from the thesis-item list and the registry."""

import json

import pandas as pd

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table, write_text
from dcfpb.audit.thesis_index import build_index, load_thesis_items

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    registry = json.loads(snakemake.params.registry)
    items = load_thesis_items(snakemake.input.thesis_items)
    log.info(
        "%d thesis items, %d registered outputs, %d other outputs",
        len(items),
        len(registry["thesis"]),
        len(registry["extra"]),
    )
    md, rows = build_index(
        items, registry["thesis"], registry["extra"], relative_to="reports", title=cfg["report"]["title"]
    )
    inputs = [snakemake.input.thesis_items, *snakemake.input.outputs]
    write_text(md, snakemake.output.md, snakemake.rule, cfg, inputs)
    write_table(pd.DataFrame(rows), snakemake.output.csv, snakemake.rule, cfg, inputs, markdown=False)
    states = pd.DataFrame(rows)["state"].value_counts().to_dict()
    log.info("wrote %s: %s", snakemake.output.md, states)
