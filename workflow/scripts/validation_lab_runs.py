"""Rule simulate_lab_tests: Tables 2-2 / 2-3 sine tests x specimens x friction models (dcfpb.validation.stage)."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.validation.runs import netcdf_encoding
from dcfpb.validation.stage import lab_runs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = lab_runs(cfg, data_dir=snakemake.params.data_dir, log=log)
    log.info("%d laboratory runs", ds.sizes["run"])
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="re-ran the Table 2-2/2-3 protocols with the precise/simplified/constant models",
    )
    write_netcdf(ds, snakemake.output[0], encoding=netcdf_encoding(ds))
