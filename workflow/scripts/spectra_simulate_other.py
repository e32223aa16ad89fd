"""Rule simulate_spectra_other_mu0: the cells Tables 4-9 and 4-10 need, with mu0 from the other mu0 source.

The cube of rule simulate_spectra is run with the configured ``friction.mu0_source``; this
smaller cube repeats the Tb rows of Table 4-10 (``design.table_Tb_s``) and Table 4-9
(``spectra.table_4_9.Tb_s``) with the other source's mu0, so both tables show the thesis,
thesis-mu0 and calibrated-mu0 values side by side.
"""

import dataclasses

import xarray as xr

from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.config import grid_from_config, spectra_options
from dcfpb.spectra.cube import compute_spectra
from dcfpb.spectra.friction_table import with_mu0_source
from dcfpb.spectra.records import class_records

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    opt = spectra_options(cfg)
    table = xr.load_dataset(snakemake.input.mu0)
    other = "calibrated" if table.attrs["mu0_source"] == "thesis" else "thesis"
    full = grid_from_config(cfg)
    tb = [float(t) for t in snakemake.params.tb_s if float(t) in full.Tb_s]
    models = tuple(m for m in full.models if m in snakemake.params.models)
    grid = dataclasses.replace(full, Tb_s=tuple(tb) or full.Tb_s[:1], models=models or full.models[:1])
    mu0 = with_mu0_source(table.sel(model=list(grid.models)), other)
    log.info(
        "mu0 source %s for Tb %s, models %s: mu0 = %s",
        other,
        list(grid.Tb_s),
        list(grid.models),
        {m: [round(float(v), 5) for v in mu0["mu0"].sel(model=m).values] for m in grid.models},
    )
    cr = class_records(list(snakemake.input.catalogues), opt["classes"], cfg.get("ingest"), opt["records_per_class"])
    ds = compute_spectra(
        cr,
        grid,
        opt["precise_classes"],
        threads=snakemake.threads,
        calibration=opt["mu0_calibration"],
        batch_size=int(opt["batch_size"]),
        mu0=mu0,
    )
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"spectra cells of Tables 4-9/4-10 with mu0 source {other}: {ds.attrs['n_runs']} SDOF "
        f"runs in {ds.attrs['runtime_s']} s on {ds.attrs['threads']} thread(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
