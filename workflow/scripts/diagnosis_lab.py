"""Rule emulate_lab_tests: thesis protocols on the virtual rig -> EMULATED measured-test files."""
from pathlib import Path

import xarray as xr

from dcfpb.diagnosis.stage import emulate_lab
from dcfpb.pipeline import script_logging
from dcfpb.provenance import stamp_dataset, stamp_file, write_netcdf

with script_logging(snakemake) as log:
    manifest = emulate_lab(snakemake.params.cfg, snakemake.output.tests, log)
    log.info("wrote %d EMULATED test files, planted %s", len(manifest["files"]), manifest["planted"])
    inputs = list(snakemake.input)
    for name in manifest["files"]:
        path = Path(snakemake.output.tests) / name
        with xr.open_dataset(path) as ds:
            ds = ds.load()
        # each emulated test file carries its own provenance, like every other netCDF of the pipeline
        write_netcdf(stamp_dataset(ds, snakemake.rule, snakemake.params.cfg, inputs,
                                   action=f"emulated test {name} on the virtual rig", output=path), path)
    stamp_file(f"{snakemake.output.tests}/truth.json", snakemake.rule, snakemake.params.cfg, inputs)
