"""Rule simulate_appendix_a: Table A-1 records, C1 scaled to PGV 750 mm/s, temperature and input energy."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.dependency.stage import simulate_appendix_a

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = simulate_appendix_a(cfg, snakemake.input.table, snakemake.input.catalogues, log)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="appendix A: record duration vs contact temperature",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
