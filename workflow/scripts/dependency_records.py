"""Rule write_dependency_records: which thesis records each chapter 2.5 / appendix study found or missed."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table
from dcfpb.dependency.stage import records_table

with script_logging(snakemake) as log:
    datasets = {}
    for study in ("dependency", "appendix_a", "appendix_b"):
        with xr.open_dataset(snakemake.input[study]) as ds:
            datasets[study] = ds.load()
    table = records_table(datasets)
    write_table(
        table,
        snakemake.output[0],
        snakemake.rule,
        snakemake.params.cfg,
        list(snakemake.input),
        title="Chapter 2.5 / Appendices A-B: thesis records found in the catalogues or unavailable",
    )
    log.info("%d rows, %d unavailable", len(table), int((table.status != "present").sum()))
