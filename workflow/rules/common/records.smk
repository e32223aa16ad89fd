# Records as DAG items: the ground-motion catalogues, the one-record files of the shipped NGA-West2
# records, and the files a job that reads named records takes as inputs.

import os
from pathlib import Path

from snakemake.exceptions import WorkflowError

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


def peer_chunk(chunk):
    """The catalogue of the PEER records of record chunk ``chunk`` (``ground_motions.peer_chunks``)."""
    return f"results/ground_motions/records/peer/chunk_{int(chunk)}.nc"


def peer_chunks():
    """The PEER record chunks that hold a record, from the validated metadata rows (no AT2 file is read):
    a PEER folder that cannot be read stops the workflow here, before any job runs."""
    if "peer" not in config["ground_motions"]["sources"]:
        return []
    from dcfpb.ground_motions.chunks import record_chunk
    from dcfpb.ground_motions.errors import GroundMotionInputError
    from dcfpb.ground_motions.peer import record_numbers

    cfg = config["ground_motions"]
    try:
        rsns = record_numbers(cfg["peer_dir"], cfg["peer_metadata"], cfg["mechanism_classes"])
    except GroundMotionInputError as exc:
        raise WorkflowError(f"ValidationError: ground_motions.peer_dir: {exc}") from None
    return sorted({record_chunk(r, cfg["peer_chunks"]) for r in rsns})


PEER_CHUNKS = peer_chunks()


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
