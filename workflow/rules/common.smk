# Shared set-up of the dcfpb workflow: config loading + validation, the thesis-output registry
# and the helpers every stage file uses.  This file defines no rules.
#
# Conventions for a stage file workflow/rules/<stage>.smk (see also the comment block at the top
# of each placeholder stage file):
#   * names of rules: snake_case verb_noun, e.g. simulate_spectra, plot_fig_4_11, write_gap_table;
#   * outputs: results/<stage>/*.nc (netCDF, written with dcfpb.audit.provenance.stamp_dataset +
#     write_netcdf), figures reports/figures/fig_X-Y.png, tables reports/tables/table_X-Y.csv
#     (+ .md twin, via dcfpb.audit.provenance.write_table);
#   * every rule has
#       log:       "logs/<stage>/<rule>.log"
#       benchmark: "benchmarks/<stage>/<rule>.tsv"
#       params:    cfg=config_subset("<stage>", "model", ...)   # every section the script reads
#                  code=code_version("dcfpb.<module>", ...)     # every dcfpb module it calls
#       conda:     ENV
#     and its script (workflow/scripts/<stage>_<what>.py) wraps its body in
#     `with dcfpb.audit.pipeline.script_logging(snakemake) as log:` and logs progress;
#   * a thesis figure/table is declared where it is produced, e.g.
#       output: fig=thesis_figure("fig_4-11", rule="plot_spectra_1d")
#     (or register_output(...) for a path you build yourself); rule `all` and
#     reports/index.md pick it up from the registry, nothing else needs editing.
#     Pass the producing rule's name positionally or keep `rule=` on the line of the call:
#     a line that starts with `rule` is parsed as a Snakemake rule definition.

import functools
import json
import os
from pathlib import Path

from jsonschema import ValidationError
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
from dcfpb.audit.code_hash import code_version as _dcfpb_code_version
from dcfpb.audit.thesis_index import load_thesis_items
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


# --------------------------------------------------------------------------- registry
THESIS_ITEMS_CSV = "data/raw/thesis_items.csv"
THESIS_ITEMS = {row["id"]: row for row in load_thesis_items(THESIS_ITEMS_CSV)}
THESIS_OUTPUTS = {}  # item id -> {"path", "rule", "caption", "note"}
EXTRA_OUTPUTS = {}  # name -> {"path", "rule", "caption"}: outputs that are no thesis item
_REGISTRY = {"frozen": False}


def _check_open(what):
    if _REGISTRY["frozen"]:
        raise WorkflowError(
            f"{what}: the output registry is closed (report.smk has been included); "
            "include your stage file before report.smk in the Snakefile"
        )


def register_output(item_id, path, rule, caption=None, note=None):
    """Declare that `rule` regenerates thesis item `item_id` (e.g. "fig_4-11") as `path`.

    Returns `path`, so it can be used inline in `output:`.  The item must exist in
    data/raw/thesis_items.csv; registering an item twice is an error.  `note` (optional) says
    how our version differs (record set, model curves only, ...); it is shown in reports/index.md.
    """
    _check_open(f"register_output({item_id!r})")
    if item_id not in THESIS_ITEMS:
        raise WorkflowError(f"register_output: unknown thesis item {item_id!r} (see {THESIS_ITEMS_CSV})")
    if item_id in THESIS_OUTPUTS:
        raise WorkflowError(f"register_output: {item_id} already registered by rule {THESIS_OUTPUTS[item_id]['rule']}")
    THESIS_OUTPUTS[item_id] = {
        "path": str(path),
        "rule": str(rule),
        "caption": caption or THESIS_ITEMS[item_id]["caption"],
        "note": note or "",
    }
    return path


def register_extra_output(name, path, rule, caption):
    """Declare a final output that is not a thesis item (gap table, availability report, ...).

    It is built by `rule all` and listed under "Other outputs" in reports/index.md.
    """
    _check_open(f"register_extra_output({name!r})")
    if name in EXTRA_OUTPUTS:
        raise WorkflowError(f"register_extra_output: {name} already registered")
    EXTRA_OUTPUTS[name] = {"path": str(path), "rule": str(rule), "caption": str(caption)}
    return path


def register_skipped_output(name, path, caption, reason):
    """Declare an optional stage's output that this installation does not build (e.g. openseespy absent).

    The default target leaves it out; reports/index.md lists it under "Other outputs" as skipped, with the reason.
    """
    _check_open(f"register_skipped_output({name!r})")
    if name in EXTRA_OUTPUTS:
        raise WorkflowError(f"register_skipped_output: {name} already registered")
    EXTRA_OUTPUTS[name] = {"path": str(path), "rule": "", "caption": str(caption), "skipped": str(reason)}
    return path


def figure_path(item_id):
    """reports/figures/<item_id>.png"""
    return f"reports/figures/{item_id}.png"


def table_path(item_id):
    """reports/tables/<item_id>.csv (dcfpb.audit.provenance.write_table adds the .md twin)"""
    return f"reports/tables/{item_id}.csv"


def _chapter_category(item_id):
    ch = THESIS_ITEMS[item_id]["chapter"]
    return f"Appendix {ch}" if ch.isalpha() else f"Chapter {ch}"


def _report_labels(item_id, note):
    item = THESIS_ITEMS[item_id]
    kind = "Figure" if item["kind"] == "figure" else "Table"
    return {"item": f"{kind} {item['number']}", "thesis caption": item["caption"], "note": note or ""}


def thesis_figure(item_id, rule, note=None, caption=None):
    """Register thesis figure `item_id` and return its PNG path flagged for the HTML report."""
    path = register_output(item_id, figure_path(item_id), rule, caption=caption, note=note)
    return report(
        path,
        caption="../report/thesis_item.rst",
        category=_chapter_category(item_id),
        subcategory=THESIS_ITEMS[item_id]["section"],
        labels=_report_labels(item_id, note),
    )


def thesis_table(item_id, rule, note=None, caption=None):
    """Register thesis table `item_id` and return its CSV path flagged for the HTML report."""
    path = register_output(item_id, table_path(item_id), rule, caption=caption, note=note)
    return report(
        path,
        caption="../report/thesis_item.rst",
        category=_chapter_category(item_id),
        subcategory=THESIS_ITEMS[item_id]["section"],
        labels=_report_labels(item_id, note),
    )


# --------------------------------------------------------------------------- params helpers
# Keys that only say how a figure is drawn: the rules that compute leave them out of their params
# (config_subset(..., drop=PRESENTATION)), so editing a plot line reruns only the rules that draw.
PRESENTATION = ("spectra.plot_Tb_s", "spectra.plot_mu_n", "spectra.fig_4_2_mu_n")
# Keys that only say how the work is split into jobs: a whole section given to config_subset leaves them out,
# so that only the rules that name them ("section.key") rerun when they change.
SCHEDULING = ("spectra.record_chunks", "decomposition.database.record_chunks")


def config_subset(*sections, drop=()):
    """{section: config[section]} for the given top-level sections: pass as `params: cfg=...`.

    A rule reads only the sections it declares here, so editing another section never reruns it;
    "section.key" (or "section.key.subkey") takes just that key (several keys of one section merge);
    ``drop``: "section.key" entries the rule does not read (e.g. PRESENTATION), left out of its
    params so that editing them does not rerun it either; a whole section leaves out its SCHEDULING keys.
    """
    out = {}
    for entry in sections:
        path = entry.split(".")
        node = config
        for part in path:
            if not isinstance(node, dict) or part not in node:
                raise WorkflowError(f"config_subset: no config section or key {entry!r}")
            node = node[part]
        target = out
        for part in path[:-1]:
            target = target.setdefault(part, {})
        target[path[-1]] = node
        if len(path) == 1:
            drop = (*drop, *(k for k in SCHEDULING if k.partition(".")[0] == path[0]))
    for entry in drop:
        out = _without(out, entry.split("."))
    return out


def _without(tree, path):
    """``tree`` (nested dicts) without the key at ``path``, copying only the dicts on the way."""
    if not isinstance(tree, dict) or path[0] not in tree:
        return tree
    if len(path) == 1:
        return {k: v for k, v in tree.items() if k != path[0]}
    return {**tree, path[0]: _without(tree[path[0]], path[1:])}


def period_label(tb_s):
    """The `{tb}` wildcard of a spectra period job: the isolation period in s as the config writes it (6, 4.5)."""
    return f"{float(tb_s):g}"


def code_version(*modules, extra=()):
    """Short hash of the source of the given dcfpb modules and everything they import in dcfpb.

    Pass as `params: code=code_version("dcfpb.bearing.simulate")`: editing the model library then
    reruns exactly the rules whose modules import the edited file.  A package stands for all its
    modules; the writers (dcfpb.audit.provenance, dcfpb.audit.pipeline) are always included, since they format
    every table.  Modules that do not exist yet hash as "missing", so a rule reruns when its module
    lands.  tests/test_code_versions.py checks that every rule's code covers what its script imports.
    """
    return _dcfpb_code_version(*modules, "dcfpb.audit.provenance", "dcfpb.audit.pipeline", extra=extra)


# --------------------------------------------------------------------------- ground-motion catalogues
# The ground-motion catalogues every stage reads (built by workflow/rules/ground_motions.smk).
CATALOGUE = "results/ground_motions/catalogue.nc"  # the embedded FEMA P695 records, always built


def catalogue_path(source):
    """results/ground_motions/catalogue.nc for the embedded set, results/ground_motions/catalogue_<source>.nc otherwise."""
    return CATALOGUE if source == "fema_p695" else f"results/ground_motions/catalogue_{source}.nc"


def catalogue_paths():
    """One catalogue per configured ingest source; the embedded set first and always included."""
    paths = [catalogue_path(s) for s in config["ground_motions"]["sources"]]
    return [CATALOGUE] + [p for p in paths if p != CATALOGUE]


def workflow_relative(path):
    """``path`` relative to the workflow folder when it lies inside it (package data of src/dcfpb), so a
    copied or moved project keeps its outputs up to date; other paths stay absolute."""
    p = Path(path).resolve()
    try:
        return str(p.relative_to(Path(workflow.basedir).resolve()))
    except ValueError:
        return str(p)


def peer_input_files():
    """The user-supplied PEER folder's files (AT2 + metadata), so adding a record reruns its ingest.

    Only when peer is an ingest source; the folder is walked without following links to folders (a link
    to itself would make the walk endless), and only regular files count.
    """
    if "peer" not in config["ground_motions"]["sources"]:
        return []
    out = []
    for root, dirs, files in os.walk(config["ground_motions"]["peer_dir"], followlinks=False):
        dirs.sort()
        out += [os.path.join(root, f) for f in sorted(files) if Path(root, f).is_file()]
    return out


# --------------------------------------------------------------------------- records as DAG items
# The shipped NGA-West2 records are ingested one per job (results/ground_motions/records/nga_west2/RSN<n>.nc), so an
# edited record reruns its own job and the jobs that read it; a rule that reads named records takes the
# files that can hold them (record_holders), not the whole catalogues.
def nga_west2_record(rsn):
    """The one-record catalogue of a shipped NGA-West2 record."""
    return f"results/ground_motions/records/nga_west2/RSN{int(rsn)}.nc"


def nga_west2_rsns():
    """RSNs the shipped NGA-West2 folder lists (SOURCES.csv), ascending; none when the source is not ingested."""
    if "nga_west2" not in config["ground_motions"]["sources"]:
        return []
    from dcfpb.ground_motions.errors import GroundMotionInputError
    from dcfpb.ground_motions.nga_west2 import project_dir, read_sources

    try:
        return sorted(read_sources(project_dir(config["ground_motions"]["nga_west2_dir"])))
    except GroundMotionInputError as exc:
        raise WorkflowError(f"ValidationError: ground_motions.nga_west2_dir: {exc}") from None


NGA_WEST2_RSNS = nga_west2_rsns()


def nga_west2_record_files(wildcards):
    """SOURCES.csv, the two AT2 files of record ``wildcards.rsn`` and the thesis tables of its metadata."""
    from dcfpb.ground_motions.nga_west2 import input_files

    cfg = config["ground_motions"]
    return [str(f) for f in input_files(cfg["nga_west2_dir"], cfg["thesis_tables_dir"], [int(wildcards.rsn)])]


def record_holders(rsns):
    """The catalogues a job looks up records ``rsns`` in, first holder first (as CATALOGUES): the embedded
    FEMA P695 set, the one-record files of those that are shipped NGA-West2 records, the PEER catalogue."""
    wanted = {int(r) for r in rsns}
    out = [CATALOGUE] + [nga_west2_record(r) for r in NGA_WEST2_RSNS if r in wanted]
    if "peer" in config["ground_motions"]["sources"]:
        out.append(catalogue_path("peer"))
    return out


def _thesis_abbreviations():
    """{thesis abbreviation: RSN} of the record tables that name records (Tables 2-4 and 3-4)."""
    from dcfpb.ground_motions.wanted import thesis_tables_dir

    folder = thesis_tables_dir(config["ground_motions"]["thesis_tables_dir"])
    out = {}
    for table in ("3-4", "2-4"):
        for row in _table_rows(folder / f"thesis_table_{table}.csv"):
            text = (row.get("rsn") or row.get("rsn_guess") or "").strip()
            if text.isdigit():
                out.setdefault(row["abv"], int(text))
    return out


def _table_rows(path):
    import csv

    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def table_record_holders(*tables):
    """record_holders of the records thesis tables ``tables`` (CSV) name in their rsn / rsn_guess columns."""
    rsns = []
    for path in tables:
        for row in _table_rows(path):
            rsns += [int(row[k]) for k in ("rsn", "rsn_guess") if (row.get(k) or "").strip().isdigit()]
    return record_holders(rsns)


def named_record_holders(*labels):
    """record_holders of records named as the config names them: thesis abbreviations ("NCC"), "RSN<n>" or n."""
    abbreviations = _thesis_abbreviations()
    rsns = []
    for label in labels:
        text = str(label).strip()
        if text.upper().startswith("RSN") and text[3:].strip().isdigit():
            rsns.append(int(text[3:]))
        elif text.isdigit():
            rsns.append(int(text))
        elif text in abbreviations:
            rsns.append(abbreviations[text])
    return record_holders(rsns)


def thesis_record_tables():
    """src/dcfpb/data/thesis/thesis_table_<n>.csv of the record tables the availability report reads."""
    from dcfpb.ground_motions.availability import THESIS_TABLES

    folder = config["ground_motions"]["thesis_tables_dir"]
    return [f"{folder}/thesis_table_{t}.csv" for t in THESIS_TABLES]


# --------------------------------------------------------------------------- spectra record chunks
# Input functions of the spectra chunk jobs (workflow/rules/spectra.smk): they read the record index that the
# checkpoint index_spectra_records wrote, so a chunk job's records are known once it has run.
@functools.lru_cache(maxsize=4)
def _load_spectra_index(path, mtime_ns):
    import xarray as xr

    return xr.load_dataset(path)


def spectra_index():
    """The record index the checkpoint wrote (the cube's records, classes and chunks)."""
    path = checkpoints.index_spectra_records.get().output[0]
    return _load_spectra_index(path, os.stat(path).st_mtime_ns)


def spectra_chunk_members(wildcards):
    """[RSN, class, thesis-table class] of the records of chunk ``wildcards.chunk``."""
    from dcfpb.spectra.records import chunk_members

    return [list(m) for m in chunk_members(spectra_index(), int(wildcards.chunk))]


def spectra_chunk_records(wildcards):
    """The catalogues that hold chunk ``wildcards.chunk``'s records (record_holders)."""
    return record_holders([m[0] for m in spectra_chunk_members(wildcards)])


def spectra_chunk_files(pattern, periods):
    """Input function: ``pattern`` of every (period in ``periods``, chunk the record index uses)."""

    def files(wildcards):
        chunks = sorted({int(c) for c in spectra_index()["record_chunk"].values}) or [0]
        return expand(pattern, tb=periods, chunk=chunks)

    return files


@functools.lru_cache(maxsize=4)
def _load_selection_index(path, mtime_ns):
    from dcfpb.spectra.records import selection_index, table_4_10_classes

    classes = table_4_10_classes(spectra_options(config)["classes"])
    return selection_index(_load_spectra_index(path, mtime_ns), classes)


def _selection_index():
    """The fine selection grid's record index: the spectra index's records of the Table 4-10 classes (made once
    per index file: every selection chunk job's input functions and params read it)."""
    path = checkpoints.index_spectra_records.get().output[0]
    return _load_selection_index(path, os.stat(path).st_mtime_ns)


def selection_chunk_members(wildcards):
    """[RSN, class, thesis-table class] of the fine selection grid's records in chunk ``wildcards.chunk``."""
    from dcfpb.spectra.records import chunk_members

    return [list(m) for m in chunk_members(_selection_index(), int(wildcards.chunk))]


def selection_chunk_records(wildcards):
    """The catalogues that hold the fine selection grid's records of chunk ``wildcards.chunk``."""
    return record_holders([m[0] for m in selection_chunk_members(wildcards)])


def selection_classes(wildcards):
    """The Table 4-10 classes with a record in either set: the fine grid holds their thesis cells."""
    from dcfpb.spectra.records import present_classes

    return present_classes(_selection_index())


def selection_chunk_files(pattern):
    """Input function: ``pattern`` of every chunk that holds a record of the fine selection grid."""

    def files(wildcards):
        return expand(pattern, chunk=sorted({int(c) for c in _selection_index()["record_chunk"].values}))

    return files


# --------------------------------------------------------------------------- decomposition database chunks
def _database_selection():
    """The RSNs decomposition.database.records names (None: every catalogue record)."""
    sel = config["decomposition"]["database"]["records"]
    return None if sel == "all" else [int(r) for r in sel]


def database_chunks():
    """The record chunks of the section 3.7 database: all of them, or those of the RSNs it names."""
    from dcfpb.ground_motions.chunks import record_chunk

    n = int(config["decomposition"]["database"]["record_chunks"])
    sel = _database_selection()
    return list(range(n)) if sel is None else sorted({record_chunk(r, n) for r in sel})


def database_chunk_holders(wildcards):
    """The catalogues that can hold the database records of chunk ``wildcards.chunk`` (record_holders)."""
    from dcfpb.ground_motions.chunks import record_chunk

    n = int(config["decomposition"]["database"]["record_chunks"])
    sel = _database_selection()
    rsns = NGA_WEST2_RSNS if sel is None else sel
    return record_holders([r for r in rsns if record_chunk(r, n) == int(wildcards.chunk)])


def database_holders():
    """The catalogues the gathered database's record order comes from."""
    sel = _database_selection()
    return CATALOGUES if sel is None else record_holders(sel)
