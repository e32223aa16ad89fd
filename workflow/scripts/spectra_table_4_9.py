"""Rule write_table_4_9: d_1D vs mu_n at Tb = 6 s for the NF65 records, with mu0 from each source.

The thesis prints Table 4-9's mu0 row (shown) and withholds its d_1D values."""

import pandas as pd
import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table
from dcfpb.spectra.config import spectra_options
from dcfpb.spectra.tables import table_4_9

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    spec = spectra_options(cfg)["table_4_9"]
    cube = xr.load_dataset(snakemake.input.cube)
    other = xr.load_dataset(snakemake.input.other)
    thesis = pd.read_csv(snakemake.input.thesis_table)
    if "rsn" not in thesis.columns:
        raise ValueError(f"{snakemake.input.thesis_table}: expected an 'rsn' column")
    rsns = [int(r) for r in thesis["rsn"].dropna()]
    model = spectra_options(cfg)["histories"]["model"]
    df = table_4_9(cube, rsns, float(spec["Tb_s"]), model, spec["class"], other=other)
    write_table(
        df,
        snakemake.output.table,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        title=f"Table 4-9 analogue: d_1D (mm) of the {spec['class']} records under various mu_n at "
        f"Tb = {float(spec['Tb_s']):g} s ({model} model, unscaled records). Rows: the thesis's printed "
        "mu0 (Table 4-9), then per record d_1D with mu0 from the thesis's published points "
        "(mu0_source thesis) and from our T05 calibration (calibrated); the thesis d_1D values are "
        f"withheld. Figures and Table 4-10 use mu0_source {cube.attrs.get('mu0_source', 'calibrated')}",
    )
    log.info("Table 4-9: %d rows", len(df))
