"""Rule emulate_lab_tests: thesis protocols on the virtual rig -> EMULATED measured-test files."""

from pathlib import Path

import xarray as xr

from dcfpb.audit.pipeline import script_logging
from dcfpb.audit.provenance import atomic_directory, stamp_dataset, stamp_file, write_netcdf
from dcfpb.diagnosis.stage import emulate_lab

with script_logging(snakemake) as log, atomic_directory(snakemake.output.tests) as tmp:
    # the folder is filled in a hidden temporary folder that replaces the output when complete
    final = Path(snakemake.output.tests)
    manifest = emulate_lab(snakemake.params.cfg, tmp, log)
    log.info("wrote %d EMULATED test files, planted %s", len(manifest["files"]), manifest["planted"])
    inputs = list(snakemake.input)
    for name in manifest["files"]:
        with xr.open_dataset(tmp / name) as ds:
            ds = ds.load()
        # each emulated test file carries its own provenance, like every other netCDF of the pipeline
        write_netcdf(
            stamp_dataset(
                ds,
                snakemake.rule,
                snakemake.params.cfg,
                inputs,
                action=f"emulated test {name} on the virtual rig",
                output=final / name,
            ),
            tmp / name,
        )
    stamp_file(tmp / "truth.json", snakemake.rule, snakemake.params.cfg, inputs, output=final / "truth.json")
