"""Rule check_design_code: the code-format design check of the design example."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.code_check.stage import check_design_example, write_outputs

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    res = check_design_example(cfg, xr.load_dataset(snakemake.input.cube), list(snakemake.input.catalogues), log)
    write_outputs(res, snakemake.output, snakemake.rule, cfg, list(snakemake.input))
    log.info("code check: %s", "; ".join(f"{c['check']} {c['passed']}" for c in res["checks"]))
