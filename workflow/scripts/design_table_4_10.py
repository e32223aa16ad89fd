"""Rule select_optimum_designs: Table 4-10 by the utopia-distance rule, thesis row beside ours."""

import xarray as xr

from dcfpb.design.stage import select_optimum_designs
from dcfpb.pipeline import script_logging
from dcfpb.provenance import write_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    df, title = select_optimum_designs(
        cfg, xr.load_dataset(snakemake.input.cube), xr.load_dataset(snakemake.input.other)
    )
    write_table(df, snakemake.output.table, snakemake.rule, cfg, list(snakemake.input), title=title)
    for _, r in df.iterrows():
        log.info(
            "%s Tb %g: mu_n %s with thesis mu0, %s calibrated (thesis %s)",
            r["class"],
            r["Tb_s"],
            r["mu_n_thesis_mu0"],
            r["mu_n_calibrated_mu0"],
            r["mu_n_thesis"],
        )
