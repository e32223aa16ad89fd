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
    cube = xr.load_dataset(snakemake.input[0])
    cs = class_spectra(cube, opt["model"])
    df = table_4_10(cs, opt["table_Tb_s"])
    write_table(df, snakemake.output.table, snakemake.rule, cfg, list(snakemake.input),
                title=f"Table 4-10: optimum Tb, mu_n and class-mean response, ours ({opt['model']} model, "
                      f"FEMA P695 records of each class) vs thesis (_thesis columns). Rule: {RULE}")
    for _, r in df.iterrows():
        log.info("%s Tb %g: mu_n %s (thesis %s), %s", r["class"], r["Tb_s"], r["mu_n"], r["mu_n_thesis"], r["status"])
