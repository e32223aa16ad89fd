# The study's config: loaded, read again strictly, validated against the schema and checked for
# physically impossible values before any job is planned; handed to every job for its provenance.

import os
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

from dcfpb.bearing.bounds import BoundError, check_geometry
from dcfpb.audit.config_errors import config_error_line, non_finite_key
from dcfpb.audit.config_schema import SCHEMA_DISPLAY, schema_path
from dcfpb.ground_motions.config import band_problem
from dcfpb.lab.generate import plant_config
from dcfpb.lab.rig import RigConfig
from dcfpb.bearing.law_file import LawFileError, is_law_file, open_law
from dcfpb.bearing.model import radius_from_period
from dcfpb.spectra.config import spectra_options
from dcfpb.audit.provenance import export_config_source
from dcfpb.audit.safe_yaml import YAMLInputError
from dcfpb.audit.safe_yaml import load as load_strict_yaml

min_version("8.0")

# One BLAS thread per job (jobs inherit this process's environment).  Snakemake already runs one
# job per core; BLAS threads on top spin against the other job, and a threaded dot product sums
# in an order that depends on the thread count, so the last digits would depend on the machine.
for _blas_threads in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_blas_threads, "1")


configfile: "config/config.yaml"


# Snakemake's YAML reader keeps the last of two equal keys and expands anchors/aliases (nested
# aliases blow a few lines up into gigabytes once the config is walked): read every config file
# again with the strict reader first, then refuse NaN/inf (also from --config), which the
# schema's minimum/maximum let through.
for _f in dict.fromkeys([*map(str, workflow.configfiles), *map(str, workflow.config_settings.configfiles)]):
    if Path(_f).is_file():
        try:
            load_strict_yaml(_f)
        except YAMLInputError as _exc:
            raise WorkflowError(f"ValidationError: config file {_exc}") from None
_key = non_finite_key(config)
if _key is not None:
    raise WorkflowError(f"ValidationError: config key {_key}: not a finite number; expected one")

# A config that fails the schema stops the workflow with one line naming the key (jsonschema's
# own message would append the whole schema and config).
try:
    validate(config, str(schema_path()))
except WorkflowError as _exc:
    _line = config_error_line(config, schema_path())
    if _line is None:
        raise
    raise WorkflowError(f"ValidationError: {_line} ({SCHEMA_DISPLAY})") from None
_band = band_problem(config["ground_motions"])
if _band is not None:
    raise WorkflowError(f"ValidationError: config {_band}")
# Checked before the DAG is built, not first by a running job -- a planted value the virtual rig cannot
# take (NaN forces) and a slider not smaller than its plate radius.
try:
    plant_config(RigConfig(), config["diagnosis"]["lab"]["plant"])
except ValueError as _exc:
    raise WorkflowError(f"ValidationError: config diagnosis.lab.{_exc}") from None
try:
    check_geometry(config["model"]["phi_mm"], config["model"]["Rs_mm"], ("model.phi_mm", "model.Rs_mm"))
    _spectra_tb = min(config["spectra"]["Tb_s"])
    check_geometry(
        config["spectra"]["phi_mm"],
        radius_from_period(_spectra_tb),
        ("spectra.phi_mm", f"spectra.Tb_s {_spectra_tb:g} s"),
    )
except BoundError as _exc:
    raise WorkflowError(f"ValidationError: config {_exc}") from None

# model.law may name a law file (written by `dcfpb fit`): the rules that read it take it as an input,
# so an edit of the file reruns exactly them.  The thesis's published mu0 points belong to its own
# law, so another law needs the calibrated mu_n -> mu0 conversion.
LAW_INPUT = []
_law = config["model"]["law"]
if is_law_file(_law):
    try:
        open_law(_law, spectra_options(config)["models"], "spectra.models")
    except LawFileError as _exc:
        raise WorkflowError(f"ValidationError: config model.law: {_exc}") from None
    LAW_INPUT = [_law]
if _law != "thesis" and config["friction"]["mu0_source"] == "thesis":
    raise WorkflowError(
        f"ValidationError: config friction.mu0_source: thesis: the thesis's published mu0 points belong to the "
        f"thesis law, and model.law is {_law!r}; set friction.mu0_source: calibrated"
    )

# Every provenance record names the config files (in Snakemake's merge order: the configfile
# directive, then --configfile, then --config values) so `dcfpb provenance --verify` can load
# the config again and compare the sections a rule used.
_cli_configfiles = [str(f) for f in workflow.config_settings.configfiles]
_directive_configfiles = (
    []
    if workflow.config_settings.replace_workflow_config
    else [str(f) for f in workflow.configfiles if str(f) not in _cli_configfiles]
)
export_config_source(_directive_configfiles + _cli_configfiles, dict(workflow.config_settings.config), config)

# One small conda env for every rule (lint requirement; `--use-conda` is optional, the default
# run uses the installed package).
ENV = "../envs/dcfpb.yaml"
