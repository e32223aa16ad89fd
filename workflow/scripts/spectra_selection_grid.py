"""Rule simulate_selection_grid: the fine mu_n grid of the Table 4-10 cells, both mu0 sources, both record sets."""

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import stamp_dataset, write_netcdf
from dcfpb.spectra.gather import gather_cube
from dcfpb.spectra.stage import simulate_selection_grid

with script_logging(snakemake) as log:
    cfg = snakemake.params.cfg
    # the Table 4-10 periods of both cubes: the cells the fine grid copies instead of running them again
    index = xr.load_dataset(snakemake.input.index)
    cubes = [
        gather_cube([xr.load_dataset(p) for p in files], index, cfg["spectra"]["precise_classes"])
        for files in (snakemake.input.cube, snakemake.input.other)
        if files
    ]
    ds = simulate_selection_grid(cfg, list(snakemake.input.catalogues), snakemake.threads, log, cubes)
    ds = stamp_dataset(
        ds,
        snakemake.rule,
        cfg,
        list(snakemake.input),
        action=f"fine mu_n selection grid of Table 4-10: {ds.attrs['n_runs']} SDOF runs in "
        f"{ds.attrs['runtime_s']:.1f} s on {snakemake.threads} thread(s)",
        output=snakemake.output[0],
    )
    write_netcdf(ds, snakemake.output[0])
