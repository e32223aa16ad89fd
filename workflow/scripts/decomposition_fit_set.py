"""Rule fit_decomposition_set: LSM factors, eqs 3-24/3-28/3-29 fits and the Fig 3-33 predictions."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.decomposition.prediction import set_fits, summary_of
from dcfpb.decomposition.stage import bearing_from_config
from dcfpb.decomposition.study import load_first

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    with xr.open_dataset(snakemake.input.set) as ds:
        ds = ds.load()
    cats = list(snakemake.input.catalogues)
    records = [load_first(int(r), cats) for r in ds["record"].values]
    fits = set_fits(
        ds, records, bearing_from_config(cfg["model"]), float(cfg["decomposition"]["mu_n"]), float(cfg["model"]["dt_s"])
    )
    for k, v in summary_of(fits).items():
        log.info("%s = %.4g", k, v)
    fits = stamp_dataset(
        fits,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action="section 3.5-3.6 LSM factors, eqs 3-24/3-28/3-29 fits, Fig 3-33 predictions",
        output=snakemake.output[0],
    )
    write_netcdf(fits, snakemake.output[0])
    log.info("wrote %s", snakemake.output[0])
