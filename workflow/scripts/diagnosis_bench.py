"""Rule benchmark_diagnosis: the benchmark's cases gathered -> confusion matrix, rates, netCDF (EMULATED)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf, write_table, write_text
from dcfpb.diagnosis.stage import bench_gather, bench_markdown

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    rows, summary, conf, ds = bench_gather([xr.load_dataset(p) for p in snakemake.input.cases])
    inputs = list(snakemake.input)
    ds = stamp_dataset(ds, snakemake.rule, cfg, inputs, action="EMULATED diagnosis benchmark")
    write_netcdf(ds, snakemake.output.nc)
    write_table(
        conf,
        snakemake.output.confusion,
        snakemake.rule,
        cfg,
        inputs,
        title="EMULATED benchmark: planted x claimed top effect (counts)",
    )
    write_text(bench_markdown(rows, summary, conf), snakemake.output.md, snakemake.rule, cfg, inputs)
    log.info(
        "correct top %.2f, shrink where correct %.2f, null no-claim %.2f",
        summary["correct_top_rate"],
        summary["shrink_where_correct_mean"],
        summary["null_no_claim_rate"],
    )
