"""Rule simulate_dependency_study: section 2.5 runs (all / no velocity / no temperature) on the Table 2-4 records."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.dependency.stage import simulate_dependency_study

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = simulate_dependency_study(cfg, snakemake.input.table, snakemake.input.catalogues, log)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="section 2.5 dependency study (eqs 2-7, 2-23, 2-24)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
