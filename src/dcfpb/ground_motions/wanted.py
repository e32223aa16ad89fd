"""Which thesis records to download from PEER: the RSNs of the thesis tables missing from the catalogues.

Built on the availability rows (``dcfpb.ground_motions.availability``): a thesis record whose RSN
is known and is a PEER record, but that no catalogue holds, is wanted.  Each RSN is listed once,
with every thesis table (and its class, Tables 4-2..4-6) it would fill, and the whole list is
given as the comma-separated text the NGA-West2 search form's "RSN" field takes.
"""

from __future__ import annotations

from pathlib import Path

from dcfpb import thesis
from dcfpb.ground_motions.availability import THESIS_TABLES, availability_rows

TABLE_CHOICES = ("all", *THESIS_TABLES)


def thesis_tables_dir(configured: str | Path) -> Path:
    """The thesis tables folder: as configured (from the working directory or the project folder); the
    default ``src/dcfpb/data/thesis`` is the package data of ``dcfpb.thesis`` wherever the package is."""
    d = Path(configured)
    if d.is_dir() or d.is_absolute():
        return d
    in_project = Path(__file__).resolve().parents[3] / d
    if not in_project.is_dir() and d.parts[-3:] == thesis.DATA_DIR.parts[-3:]:
        return thesis.DATA_DIR
    return in_project


def wanted_records(records: list[dict], cfg: dict, tables: str = "all", cls: str | None = None) -> list[dict]:
    """Missing thesis records, one dict per RSN: rsn, earthquake, station, tables, classes (thesis order)."""
    rows = availability_rows(records, thesis_tables_dir(cfg["thesis_tables_dir"]), cfg)
    chosen = THESIS_TABLES if tables == "all" else (tables,)
    by_rsn: dict[int, dict] = {}
    for r in rows:
        if r["kind"] != "thesis_record" or r["status"] != "missing" or r["table"] not in chosen:
            continue
        if cls is not None and r["class"] != cls:
            continue
        w = by_rsn.setdefault(
            int(r["rsn"]),
            {"rsn": int(r["rsn"]), "earthquake": r["earthquake"], "station": r["station"], "tables": [], "classes": []},
        )
        if r["table"] not in w["tables"]:
            w["tables"].append(r["table"])
        if r["class"] and r["class"] not in w["classes"]:
            w["classes"].append(r["class"])
    return list(by_rsn.values())


def not_in_peer_records(records: list[dict], cfg: dict, tables: str = "all") -> list[dict]:
    """Thesis records that are no PEER record (the JMA records TSD, TIM of Tables 2-4 / 3-4), once each:
    id, earthquake, station, tables, why."""
    rows = availability_rows(records, thesis_tables_dir(cfg["thesis_tables_dir"]), cfg)
    chosen = THESIS_TABLES if tables == "all" else (tables,)
    out: dict[tuple, dict] = {}
    for r in rows:
        if r["kind"] == "thesis_record" and r["status"] == "not_in_peer" and r["table"] in chosen:
            o = out.setdefault(
                (r["earthquake"], r["station"]),
                {"id": r["thesis_id"], "earthquake": r["earthquake"], "station": r["station"], "tables": []},
            )
            if r["table"] not in o["tables"]:
                o["tables"].append(r["table"])
            o["why"] = "JMA / K-NET record, not in PEER NGA-West2; Tables " + ", ".join(o["tables"])
    return list(out.values())


def shipped_rows(cfg: dict) -> list[dict]:
    """Catalogue rows of the NGA-West2 thesis records shipped in ``ground_motions.nga_west2_dir``."""
    from dcfpb.ground_motions.catalogue import build_catalogue, catalogue_rows
    from dcfpb.ground_motions.nga_west2 import load_nga_west2_pairs

    pairs = load_nga_west2_pairs(cfg["nga_west2_dir"], thesis_tables_dir(cfg["thesis_tables_dir"]))
    return catalogue_rows(build_catalogue(pairs, cfg, {"source": "nga_west2"}))


def search_form_text(wanted: list[dict]) -> str:
    """The RSNs as the PEER NGA-West2 search form takes them: ``180,182,1044``."""
    return ",".join(str(w["rsn"]) for w in wanted)


def fills_text(w: dict) -> str:
    """``Table 4-6, Table 3-4; class LD`` for one wanted record."""
    text = ", ".join(f"Table {t}" for t in w["tables"])
    return text + (f"; class {', '.join(w['classes'])}" if w["classes"] else "")
