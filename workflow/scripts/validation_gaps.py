"""Rule write_validation_gaps: thesis-vs-model table (reports/tables/validation_gaps.csv + .md)."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import write_table
from dcfpb.thesis.lab_tests import load_thesis_values
from dcfpb.validation.gaps import gap_table, implied_mu0, t0_reference_runs
from dcfpb.validation.stage import protocol_table

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    dd = snakemake.params.data_dir
    ref20 = t0_reference_runs(cfg, dd)  # at the thesis's reference 20 degC
    mu0_needed = implied_mu0(float(cfg["validation"]["spec_m"]["mu_n"]))
    with (
        xr.open_dataset(snakemake.input.lab) as lab,
        xr.open_dataset(snakemake.input.orbits) as orbits,
        xr.open_dataset(snakemake.input.response) as response,
    ):
        df = gap_table(
            load_thesis_values(dd),
            lab.load(),
            ref20,
            orbits.load(),
            response.load(),
            protocol_table("2-3", dd),
            mu0_needed,
        )
    write_table(
        df,
        snakemake.output.csv,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        title="Validation gaps: thesis values vs the model (precise / simplified / constant), chapters 2-3",
    )
    log.info("%d comparison rows", len(df))
