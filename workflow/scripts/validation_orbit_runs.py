"""Rule simulate_orbits: Table 3-1/3-2 orbits (circle, ellipse, response orbits) x friction models."""

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.validation.runs import netcdf_encoding
from dcfpb.validation.stage import orbit_runs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    ds, field = orbit_runs(
        cfg, data_dir=snakemake.params.data_dir, catalogues=list(snakemake.input.catalogues), log=log
    )
    inputs = list(snakemake.input)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        inputs,
        action="generated the Table 3-1/3-2 orbits and ran them with three friction models",
    )
    write_netcdf(ds, snakemake.output.runs, encoding=netcdf_encoding(ds))
    write_netcdf(
        stamp_dataset(
            field, snakemake.rule, cfg, inputs, action="monitor-point temperature snapshots of the field orbit"
        ),
        snakemake.output.field,
    )
