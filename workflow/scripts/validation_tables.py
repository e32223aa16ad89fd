"""Rule write_validation_tables: Tables 2-2/2-3 re-derived from the protocols, 3-1/3-2 orbit inputs, 3-3 C factors."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table
from dcfpb.validation.stage import orbit_table, protocol_table, shape_factor_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    dd = snakemake.params.data_dir
    out = snakemake.output
    inputs = list(snakemake.input)
    write_table(
        protocol_table("2-2", dd),
        out.table_2_2,
        snakemake.rule,
        cfg,
        inputs,
        title="Table 2-2 (dependency test): listed values beside the generated protocols",
    )
    write_table(
        protocol_table("2-3", dd),
        out.table_2_3,
        snakemake.rule,
        cfg,
        inputs,
        title="Table 2-3 (ASCE test): listed values beside the generated protocols and their travel",
    )
    with xr.open_dataset(snakemake.input.orbits) as orbits:
        for spec, path in (("M", out.table_3_1), ("L", out.table_3_2)):
            write_table(
                orbit_table(orbits, spec),
                path,
                snakemake.rule,
                cfg,
                inputs,
                title=f"Table 3-{1 if spec == 'M' else 2} (orbit inputs, Spec. {spec}): thesis vs generated orbits",
            )
    write_table(
        shape_factor_table(),
        out.table_3_3,
        snakemake.rule,
        cfg,
        inputs,
        title="Table 3-3: circular degree factor C of a circle, an ellipse and a line (eqs 3-1..3-3)",
    )
    log.info("tables written")
