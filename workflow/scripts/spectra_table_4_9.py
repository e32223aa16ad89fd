"""Rule write_table_4_9: d_1D vs mu_n at Tb = 6 s for the NF65 records (thesis values withheld)."""
import pandas as pd
import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import write_table
from dcfpb.spectra.config import spectra_options
from dcfpb.spectra.tables import table_4_9

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    spec = spectra_options(cfg)["table_4_9"]
    cube = xr.load_dataset(snakemake.input.cube)
    thesis = pd.read_csv(snakemake.input.thesis_table)
    if "rsn" not in thesis.columns:
        raise ValueError(f"{snakemake.input.thesis_table}: expected an 'rsn' column")
    rsns = [int(r) for r in thesis["rsn"].dropna()]
    model = spectra_options(cfg)["histories"]["model"]
    df = table_4_9(cube, rsns, float(spec["Tb_s"]), model, spec["class"])
    write_table(df, snakemake.output.table, snakemake.rule, cfg, list(snakemake.input),
                title=f"Table 4-9 analogue: d_1D (mm) of the {spec['class']} records under various mu_n at "
                      f"Tb = {float(spec['Tb_s']):g} s ({model} model, unscaled records; thesis values withheld, "
                      "ours only)")
    log.info("Table 4-9: %d rows", len(df))
