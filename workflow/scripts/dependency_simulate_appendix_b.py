"""Rule simulate_appendix_b: unscaled records, 1D (C1) vs 2D (C1 + C2), phi 100 / 400, mu_n 0.045, Tb 6 s.

mu0 per slider from friction.mu0_source; the Table B-1 model is also run with the other source."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.dependency.stage import simulate_appendix_b

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = simulate_appendix_b(cfg, snakemake.input.table, snakemake.input.catalogues, log)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="appendix B: 1D vs 2D contact temperature",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
