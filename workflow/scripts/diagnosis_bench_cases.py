"""Rule benchmark_diagnosis_cases: one job's share of the benchmark cases (EMULATED) -> netCDF rows."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.diagnosis.stage import bench_chunk

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = bench_chunk(cfg, int(snakemake.wildcards.chunk), log)
    ds = stamp_dataset(ds, snakemake.rule, cfg, list(snakemake.input), action="EMULATED diagnosis benchmark cases")
    write_netcdf(ds, snakemake.output[0])
