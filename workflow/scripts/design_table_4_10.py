"""Rule select_optimum_designs: Table 4-10 by the utopia-distance rule, thesis row beside ours."""
import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import write_table
from dcfpb.spectra.config import design_options
from dcfpb.spectra.selection import RULE
from dcfpb.spectra.stats import class_spectra
from dcfpb.spectra.tables import table_4_10

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = design_options(cfg)
    cube = xr.load_dataset(snakemake.input.cube)
    other = xr.load_dataset(snakemake.input.other)
    cs = class_spectra(cube, opt["model"])
    df = table_4_10(cs, opt["table_Tb_s"], other=class_spectra(other, opt["model"]))
    write_table(df, snakemake.output.table, snakemake.rule, cfg, list(snakemake.input),
                title=f"Table 4-10: optimum Tb, mu_n and class-mean response: thesis (_thesis), ours with mu0 from the "
                      f"thesis's published points (_thesis_mu0) and ours with our T05 calibration (_calibrated_mu0), "
                      f"{opt['model']} model, FEMA P695 records of each class; figures use mu0_source "
                      f"{cs.attrs['mu0_source']}. Rule: {RULE}")
    for _, r in df.iterrows():
        log.info("%s Tb %g: mu_n %s with thesis mu0, %s calibrated (thesis %s)", r["class"], r["Tb_s"],
                 r["mu_n_thesis_mu0"], r["mu_n_calibrated_mu0"], r["mu_n_thesis"])
