"""Rule simulate_response_models: section 3.5.2 2D response analyses with the three models (Figs 3-23/3-24)."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.validation.stage import response_runs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds = response_runs(cfg, data_dir=snakemake.params.data_dir, catalogues=list(snakemake.input.catalogues), log=log)
    log.info("%d response runs; unavailable: %s", ds.sizes.get("run", 0), ds.attrs.get("unavailable", ""))
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="2D response analyses of the Table 3-4 records with three friction models",
    )
    write_netcdf(ds, snakemake.output[0])
