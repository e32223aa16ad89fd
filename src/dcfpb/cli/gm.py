"""``dcfpb gm``: list, show, ingest and report ground-motion records; list the thesis records to download."""

from __future__ import annotations

import json
import math
import os

from dcfpb.cli import UserError, require_distinct, require_output, require_unique


def register(subparsers) -> None:
    p = subparsers.add_parser("gm", help="ground-motion records: list, show, ingest, availability, wanted")
    sub = p.add_subparsers(dest="gm_command", required=True)

    q = sub.add_parser("list", help="list records with their class")
    q.add_argument("--class", dest="cls", metavar="CLASS", help="only records of this class (NF65, NF70, NF75, SD, LD)")
    q.add_argument("--json", action="store_true", help="JSON list of objects instead of a table")
    q.add_argument(
        "--catalogue", action="append", metavar="NC", help="catalogue netCDF (repeatable; default: embedded FEMA P695)"
    )
    q.add_argument(
        "--config", metavar="YAML", help="pipeline config; its 'ground_motions:' part sets the class boundaries"
    )
    q.set_defaults(func=cmd_list)

    q = sub.add_parser("show", help="metadata and peak values of one record")
    q.add_argument("rsn", type=int, metavar="RSN")
    q.add_argument("--catalogue", metavar="NC", help="catalogue netCDF (default: embedded FEMA P695)")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_show)

    q = sub.add_parser("ingest", help="build a catalogue netCDF from one source")
    q.add_argument("--source", choices=["fema_p695", "nga_west2", "peer"], default="fema_p695")
    q.add_argument(
        "--peer-dir",
        metavar="DIR",
        help="folder of PEER downloads as delivered (_SearchResults.csv + "
        "AT2 files, or the .zip; several side by side) or of AT2 files + metadata CSV; or one PEER .zip "
        "(default data/raw/peer)",
    )
    q.add_argument(
        "--metadata",
        metavar="CSV",
        help="metadata CSV name or path, used instead of the downloads' "
        "_SearchResults.csv when present (default metadata.csv in the folder)",
    )
    q.add_argument(
        "--apply-scale-factor",
        action="store_true",
        help="multiply each PEER record by its download's Scale Factor (default: as recorded)",
    )
    q.add_argument("--config", metavar="YAML", help="pipeline config; its 'ground_motions:' part is used")
    q.add_argument("--out", required=True, metavar="NC", help="catalogue netCDF to write (missing folders are created)")
    q.set_defaults(func=cmd_ingest)

    q = sub.add_parser("availability", help="availability report of the thesis records (markdown + CSV)")
    q.add_argument("--catalogue", action="append", required=True, metavar="NC")
    q.add_argument("--thesis-dir", metavar="DIR", help="folder of thesis_table_*.csv (default src/dcfpb/data/thesis)")
    q.add_argument("--config", metavar="YAML")
    q.add_argument("--md", required=True, metavar="OUT_MD")
    q.add_argument("--csv", required=True, metavar="OUT_CSV")
    q.set_defaults(func=cmd_availability)

    from dcfpb.ground_motions.wanted import TABLE_CHOICES

    q = sub.add_parser(
        "wanted", help="thesis records missing from the catalogues, as the RSN list PEER's NGA-West2 search form takes"
    )
    q.add_argument("--table", choices=TABLE_CHOICES, default="all", help="only the records of this thesis table")
    q.add_argument(
        "--class",
        dest="cls",
        metavar="CLASS",
        help="only the records of this class's thesis table (NF65, NF70, NF75, SD, LD: Tables 4-2..4-6)",
    )
    q.add_argument(
        "--catalogue",
        action="append",
        metavar="NC",
        help="a catalogue you already have besides the embedded FEMA P695 set, e.g. "
        "results/ground_motions/catalogue_peer.nc (repeatable)",
    )
    q.add_argument("--config", metavar="YAML", help="pipeline config; its 'ground_motions:' part is used")
    q.add_argument("--json", action="store_true", help="JSON object instead of text")
    q.set_defaults(func=cmd_wanted)


def _config(path: str | None) -> dict:
    """``{"ground_motions": ...}`` of the ``--config`` file (a pipeline config or that part), checked as the pipeline's.

    Strict YAML (``dcfpb.audit.safe_yaml``), the ground_motions schema of ``dcfpb.ground_motions`` (the one the
    workflow validates too) and ordered bands; UserError naming the file and key otherwise.
    """
    if path is None:
        return {}
    from dcfpb.audit.config_errors import config_error_line
    from dcfpb.audit.safe_yaml import YAMLInputError, load
    from dcfpb.audit.stages import STAGE_NAMES
    from dcfpb.ground_motions.config import band_problem

    if path == "" or not os.path.isfile(path):
        what = "is a directory" if path and os.path.isdir(path) else "not found"
        raise UserError(f"--config {path}: {what}; expected a YAML config file")
    try:
        data = load(path)
    except YAMLInputError as exc:
        raise UserError(f"--config {exc}") from None
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise UserError(f"--config {path}: expected a YAML mapping at the top level")
    # a pipeline config (any of its sections present) gives its ingest part; else the mapping is that part
    whole = bool(set(data) & {*STAGE_NAMES, "model", "friction", "report"})
    ingest = (data.get("ground_motions") or {}) if whole else data
    if not isinstance(ingest, dict):
        raise UserError(f"--config {path}: ingest: expected a mapping of ingest keys")
    line = config_error_line({"ground_motions": ingest}, _ingest_schema())
    if line:
        raise UserError(f"--config {path}: {line}")
    problem = band_problem(ingest)
    if problem:
        raise UserError(f"--config {path}: {problem}")
    return {"ground_motions": ingest}


def _ingest_schema():
    """The schema of a config holding only ``ground_motions:``: that section of the pipeline schema."""
    from dcfpb.audit.config_schema import section_schema

    return section_schema("ground_motions")


def _guard(fn, *args, **kw):
    from dcfpb.ground_motions.errors import GroundMotionInputError

    try:
        return fn(*args, **kw)
    except GroundMotionInputError as exc:
        raise UserError(str(exc)) from None


def _rows(catalogues: list[str] | None, cfg: dict) -> list[dict]:
    from dcfpb.ground_motions.catalogue import catalogue_rows
    from dcfpb.ground_motions.classify import reclassify
    from dcfpb.ground_motions.config import merge_config
    from dcfpb.ground_motions.record import get_catalogue

    rows = []
    for nc in catalogues or [None]:
        rows.extend(catalogue_rows(_guard(get_catalogue, nc)))
    return reclassify(rows, merge_config(cfg)) if cfg else rows


def _clean(v):
    return None if isinstance(v, float) and math.isnan(v) else v


def list_objects(rows: list[dict]) -> list[dict]:
    """The JSON objects of ``dcfpb gm list --json``."""
    keys = (
        "rsn",
        "class",
        "event",
        "station",
        "M",
        "Rjb_km",
        "pgv_c1_mm_s",
        "pgv_c2_mm_s",
        "mechanism",
        "fault_class",
        "Vs30_m_s",
        "nehrp_class",
        "distance_class",
        "source_set",
        "class_reason",
    )
    return [{k: _clean(r[k]) for k in keys} for r in rows]


def cmd_list(args) -> int:
    from dcfpb.ground_motions.classify import main_classes
    from dcfpb.ground_motions.config import merge_config

    require_unique("--catalogue", args.catalogue)
    cfg = _config(args.config)
    rows = _rows(args.catalogue, cfg)
    if args.cls:
        valid = main_classes(merge_config(cfg))
        if args.cls not in valid:
            raise UserError(f"--class {args.cls!r}: expected one of {', '.join(valid)}")
        rows = [r for r in rows if r["class"] == args.cls]
    if args.json:
        print(json.dumps(list_objects(rows), indent=1))
        return 0
    print(
        f"{'RSN':>6} {'class':<6} {'M':>4} {'Rjb_km':>6} {'Vs30':>5} {'PGV1_mm_s':>9} {'PGV2_mm_s':>9}  event / station"
    )
    for r in rows:
        print(
            f"{r['rsn']:>6} {r['class'] or '-':<6} {r['M']:>4.1f} {r['Rjb_km']:>6.1f} {r['Vs30_m_s']:>5.0f} "
            f"{r['pgv_c1_mm_s']:>9.0f} {r['pgv_c2_mm_s']:>9.0f}  {r['event']} / {r['station']}"
        )
    print(f"{len(rows)} records")
    return 0


def cmd_show(args) -> int:
    from dcfpb.ground_motions.record import load_record

    try:
        rec = _guard(load_record, args.rsn, args.catalogue)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    meta = {k: _clean(v) for k, v in rec.metadata.items()}
    if args.json:
        print(json.dumps(meta, indent=1))
        return 0
    for k, v in meta.items():
        print(f"{k:24s} {v:.4g}" if isinstance(v, float) else f"{k:24s} {v}")
    return 0


SOURCE_LABELS = {"peer": "--peer-dir", "nga_west2": "--source nga_west2", "fema_p695": "--source fema_p695"}
"""The option that chose the files a source reads (named when an output is one of them)."""


def cmd_ingest(args) -> int:
    from dcfpb.ground_motions.config import merge_config
    from dcfpb.ground_motions.stage import source_inputs

    require_output("--out", args.out)
    cfg = _config(args.config)
    ingest = dict(cfg.get("ground_motions", cfg))
    if args.peer_dir:
        ingest["peer_dir"] = args.peer_dir
    if args.metadata:
        ingest["peer_metadata"] = args.metadata
    if args.apply_scale_factor:
        ingest["peer_apply_scale_factor"] = True
    inputs = [("--config", args.config)]
    if args.source == "peer":
        merged = merge_config(ingest)
        peer_dir, metadata = str(merged["peer_dir"]), str(merged["peer_metadata"])
        inputs += [
            ("--peer-dir", peer_dir),
            ("--metadata", metadata),
            ("--metadata", os.path.join(peer_dir, metadata)),
        ]
    # every file the chosen source's readers will open (records, metadata, thesis tables, package data)
    inputs += [(SOURCE_LABELS[args.source], p) for _, p in _guard(source_inputs, ingest, args.source)]
    require_distinct([("--out", args.out)], inputs)
    from dcfpb.ground_motions.stage import run_ingest

    counts = _guard(run_ingest, ingest, args.out, args.source)
    print(f"wrote {args.out}: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    return 0


def cmd_wanted(args) -> int:
    from dcfpb.ground_motions.classify import main_classes
    from dcfpb.ground_motions.config import merge_config
    from dcfpb.ground_motions.wanted import (
        fills_text,
        not_in_peer_records,
        search_form_text,
        shipped_rows,
        wanted_records,
    )

    require_unique("--catalogue", args.catalogue)
    cfg = merge_config(_config(args.config).get("ground_motions", {}))
    if args.cls and args.cls not in main_classes(cfg):
        raise UserError(f"--class {args.cls!r}: expected one of {', '.join(main_classes(cfg))}")
    rows = _rows([None, *(args.catalogue or [])], cfg)
    if "nga_west2" in cfg["sources"]:  # the thesis records shipped with the project
        rows += _guard(shipped_rows, cfg)
    wanted = _guard(wanted_records, rows, cfg, args.table, args.cls)
    others = _guard(not_in_peer_records, rows, cfg, args.table)
    form = search_form_text(wanted)
    if args.json:
        print(json.dumps({"rsn_list": form, "records": wanted, "not_in_peer": others}, indent=1))
        return 0
    scope = ("all thesis tables" if args.table == "all" else f"Table {args.table}") + (
        f", class {args.cls}" if args.cls else ""
    )
    not_peer = "; ".join(f"{o['id']} ({o['earthquake']}, {o['station']}: {o['why']})" for o in others)
    if not wanted:
        print(f"No thesis record of {scope} is missing from the catalogues.")
        if others:
            print(f"Not PEER records (not available here): {not_peer}")
        return 0
    print(f"{len(wanted)} thesis records of {scope} are missing from the catalogues.")
    print("Paste into the 'RSN' field of the PEER NGA-West2 search form, download (unscaled), and put the")
    print("download (folder or .zip) into data/raw/peer/ with 'peer' in ground_motions.sources:")
    print()
    print(form)
    print()
    print(f"{'RSN':>6}  {'fills':32s}  earthquake / station")
    for w in wanted:
        print(f"{w['rsn']:>6}  {fills_text(w):32s}  {w['earthquake']} / {w['station']}")
    if others:
        print()
        print(f"Not PEER records (not available from PEER): {not_peer}")
    return 0


def cmd_availability(args) -> int:
    from dcfpb.ground_motions.config import merge_config
    from dcfpb.ground_motions.stage import run_availability

    require_output("--md", args.md)
    require_output("--csv", args.csv)
    require_unique("--catalogue", args.catalogue)
    cfg = _config(args.config)
    ingest = dict(cfg.get("ground_motions", cfg))
    if args.thesis_dir:
        ingest["thesis_tables_dir"] = args.thesis_dir
    tables = str(merge_config(ingest)["thesis_tables_dir"])
    require_distinct(
        [("--md", args.md), ("--csv", args.csv)],
        [*(("--catalogue", c) for c in args.catalogue), ("--thesis-dir", tables), ("--config", args.config)],
    )
    _guard(run_availability, ingest, args.catalogue, args.md, args.csv)
    print(f"wrote {args.md} and {args.csv}")
    return 0
