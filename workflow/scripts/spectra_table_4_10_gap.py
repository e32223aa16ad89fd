"""Rule write_table_4_10_gap: each input or choice behind the Table 4-10 gap, measured per filled row."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table, write_text
from dcfpb.spectra.stage import write_table_4_10_gap

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    res, md = write_table_4_10_gap(
        cfg, xr.load_dataset(snakemake.input.fine), list(snakemake.input.catalogues), snakemake.threads, log
    )
    inputs = list(snakemake.input)
    write_table(
        res["table"],
        snakemake.output.table,
        snakemake.rule,
        cfg,
        inputs,
        title="Table 4-10 gap: class means and selected mu_n per row and factor (reference: thesis_tables, "
        "thesis mu0, C1, mean, utopia rule on the fine grid), the thesis's values beside",
    )
    write_text(md, snakemake.output.md, snakemake.rule, cfg, inputs)
    log.info("selection rule chosen on the NF rows: %s", res["chosen"])
