"""Records of each ground-motion class, read from the ingestion stage's catalogues (section 4.2).

Two record sets per class (config ``spectra.record_set``), kept side by side:

* ``thesis_tables``: the records of the class's thesis table (Tables 4-2 NF65, 4-3 NF70, 4-4 NF75,
  4-5 SD, 4-6 LD; ``ground_motions.thesis_class_tables``) that a catalogue holds, whatever class our
  classifier gives them; the table's other records are listed as missing;
* ``classified``: every catalogue record our classifier puts in the class.

Classes come from the catalogue (``dcfpb.ground_motions``): nothing is
reclassified or invented here; a class without records is reported with the
ground_motions stage's reason.  Records are used unscaled.  A record in both sets is one
record of the cube (simulated once).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from ..ground_motions.availability import empty_reason
from ..ground_motions.catalogue import catalogue_rows
from ..ground_motions.chunks import record_chunk
from ..ground_motions.config import merge_config
from ..ground_motions.record import get_catalogue, load_record
from ..thesis import read_thesis_table

log = logging.getLogger(__name__)

META_KEYS = (
    "event",
    "station",
    "M",
    "Rjb_km",
    "Tp_s",
    "pulse",
    "pgv_c1_mm_s",
    "pgv_c2_mm_s",
    "pgd_c1_mm",
    "duration_s",
    "source",
)


RECORD_SETS = ("thesis_tables", "classified")
"""Record sets of a class: the present records of its thesis table, or every record our classifier puts in it."""


@dataclass
class ClassRecords:
    """Records per class and record set.

    ``members[cls]`` (set ``classified``) and ``thesis_members[cls]`` (set ``thesis_tables``) list
    (rsn, catalogue path, metadata row); ``empty[cls]`` says why a class has no classified record;
    ``thesis_rsns[cls]`` are the RSNs the class's thesis table lists (present or not).
    """

    members: dict = field(default_factory=dict)
    empty: dict = field(default_factory=dict)
    thesis_members: dict = field(default_factory=dict)
    thesis_rsns: dict = field(default_factory=dict)

    def records(self) -> list[tuple]:
        """Every record once, (rsn, path, meta, classified class or '', thesis-table class or ''):
        the classified members in class order, then the thesis-table records not among them."""
        out: dict[int, list] = {}
        for cls, members in self.members.items():
            for rsn, path, meta in members:
                out.setdefault(rsn, [rsn, path, meta, cls, ""])
        for cls, members in self.thesis_members.items():
            for rsn, path, meta in members:
                out.setdefault(rsn, [rsn, path, meta, "", ""])[4] = cls
        return [tuple(v) for v in out.values()]

    def rsns(self) -> list[int]:
        return [r[0] for r in self.records()]

    def thesis_missing(self, cls: str) -> list[int]:
        """RSNs of the class's thesis table that no catalogue holds."""
        present = {rsn for rsn, _, _ in self.thesis_members.get(cls, [])}
        return [r for r in self.thesis_rsns.get(cls, []) if r not in present]


def thesis_class_rsns(ingest_cfg: dict | None = None, tables_dir: str | Path | None = None) -> dict[str, list[int]]:
    """RSNs of each class's thesis table (Tables 4-2..4-6 by ``ground_motions.thesis_class_tables``), in table order."""
    from ..ground_motions.wanted import thesis_tables_dir

    cfg = merge_config(ingest_cfg)
    folder = Path(tables_dir) if tables_dir is not None else thesis_tables_dir(cfg["thesis_tables_dir"])
    out: dict[str, list[int]] = {}
    for name, cls in cfg["thesis_class_tables"].items():
        rows = read_thesis_table(folder / name)
        out[cls] = [int(r["rsn"]) for r in rows if r.get("rsn", "").isdigit()]
    return out


def first_holders(catalogues, warn: bool = False) -> tuple[list[dict], dict[int, str | None]]:
    """(metadata rows of every record once, {RSN: catalogue path}) from the catalogue netCDFs in order, the first
    catalogue winning on a repeated RSN (``warn``: log each repeat); a path of None is the embedded set."""
    rows, where = [], {}
    for path in catalogues:
        ds = get_catalogue(path)  # metadata (cached per file), not the histories
        for row in catalogue_rows(ds):
            if row["rsn"] in where:
                if warn:
                    log.warning("RSN %s is in more than one catalogue; using %s", row["rsn"], where[row["rsn"]])
                continue
            where[row["rsn"]] = None if path is None else str(path)
            rows.append(row)
    return rows, where


def class_records(
    catalogues, classes, ingest_cfg: dict | None = None, records_per_class: int | None = None
) -> ClassRecords:
    """Members of each class in ``classes`` from the catalogue netCDFs (first catalogue wins on a repeated RSN).

    A catalogue path of None means the embedded FEMA P695 set.  records_per_class: keep only the
    first N records (by RSN) of each class, for quick test runs.
    """
    cfg = merge_config(ingest_cfg)
    rows, where = first_holders(catalogues, warn=True)
    out = ClassRecords()
    by_rsn = {r["rsn"]: r for r in rows}
    for cls, table_rsns in thesis_class_rsns(ingest_cfg).items():
        if cls not in classes:
            continue
        out.thesis_rsns[cls] = table_rsns
        mine = sorted((by_rsn[r] for r in table_rsns if r in by_rsn), key=lambda r: r["rsn"])
        if records_per_class is not None:
            mine = mine[:records_per_class]
        if mine:
            out.thesis_members[cls] = [(r["rsn"], where[r["rsn"]], {k: r.get(k) for k in META_KEYS}) for r in mine]
    for cls in classes:
        mine = sorted((r for r in rows if r["class"] == cls), key=lambda r: r["rsn"])
        if records_per_class is not None:
            mine = mine[:records_per_class]
        if not mine:
            out.empty[cls] = empty_reason(cls, rows, cfg)
            continue
        out.members[cls] = [(r["rsn"], where[r["rsn"]], {k: r.get(k) for k in META_KEYS}) for r in mine]
    return out


def load_pairs(cr: ClassRecords):
    """[(rsn, classified class or '', Record)] of ``cr.records()`` (each record once), unscaled."""
    return [(rsn, cls, load_record(rsn, path)) for rsn, path, _, cls, _ in cr.records()]


def class_names(cr: ClassRecords) -> list[str]:
    """The cube's classes: those with classified records, the empty ones, then those with thesis-table records only."""
    classes = list(cr.members) + list(cr.empty)
    return classes + [c for c in cr.thesis_members if c not in classes]


def class_variables(cr: ClassRecords, classes: list) -> dict:
    """Per class: records classified, records of its thesis table present / listed / missing, why it is empty."""
    return {
        "n_records": (
            "class_name",
            np.array([len(cr.members.get(c, [])) for c in classes]),
            {"units": "1", "long_name": "records in the class"},
        ),
        "n_records_thesis_tables": (
            "class_name",
            np.array([len(cr.thesis_members.get(c, [])) for c in classes]),
            {
                "units": "1",
                "long_name": "records of the class's thesis table present in the catalogues (record set thesis_tables)",
            },
        ),
        "n_thesis_table": (
            "class_name",
            np.array([len(cr.thesis_rsns.get(c, [])) for c in classes]),
            {"units": "1", "long_name": "records the class's thesis table lists (Tables 4-2..4-6)"},
        ),
        "thesis_records_missing": (
            "class_name",
            [" ".join(str(r) for r in cr.thesis_missing(c)) for c in classes],
            {"long_name": "RSNs of the class's thesis table missing from the catalogues"},
        ),
        "class_note": (
            "class_name",
            [cr.empty.get(c, "") for c in classes],
            {"long_name": "why the class is empty ('' if it has records)"},
        ),
    }


# --------------------------------------------------------------------------- records as units of work
def record_index(cr: ClassRecords, classes: Sequence[str], n_chunks: int) -> xr.Dataset:
    """The cube's records in cube order with their classes and chunk, and the per-class counts (``class_name``).

    Written by the spectra stage's record index; the chunk jobs read their members from it, the gather
    rebuilds the cube's record order and class variables from it.
    """
    records = cr.records()
    rsns = np.array([r[0] for r in records], dtype=np.int64)
    names = class_names(cr)
    ds = xr.Dataset(
        class_variables(cr, names),
        coords={
            "record": ("record", rsns, {"units": "1", "long_name": "PEER record sequence number (RSN)"}),
            "cls": ("record", [r[3] for r in records], {"long_name": "class by our classifier ('' = none run)"}),
            "thesis_cls": ("record", [r[4] for r in records], {"long_name": "class whose thesis table lists it"}),
            "holder": ("record", [str(r[1] or "") for r in records], {"long_name": "catalogue that holds it"}),
            "record_chunk": (
                "record",
                np.array([record_chunk(r, n_chunks) for r in rsns], dtype=np.int64),
                {"units": "1", "long_name": "chunk of the jobs that simulate it (hash of the RSN)"},
            ),
            "class_name": ("class_name", names, {"long_name": "ground-motion classes requested"}),
        },
    )
    ds.attrs.update(
        title="dcfpb spectra records: the cube's records, their classes and chunks",
        record_chunks=int(n_chunks),
        classes=",".join(classes),
        empty_classes=",".join(cr.empty),
    )
    return ds


def chunk_members(index: xr.Dataset, chunk: int) -> list[tuple[int, str, str]]:
    """(RSN, class, thesis-table class) of the index's records in ``chunk``, in cube order."""
    pick = index["record_chunk"].values == int(chunk)
    return [
        (int(r), str(c), str(t))
        for r, c, t in zip(
            index["record"].values[pick], index["cls"].values[pick], index["thesis_cls"].values[pick], strict=True
        )
    ]


def members_records(catalogues, members: Sequence[tuple[int, str, str]]) -> ClassRecords:
    """ClassRecords whose ``records()`` are exactly ``members`` ((RSN, class, thesis-table class), from the record
    index), looked up in ``catalogues`` (first holder wins, as ``class_records``); class counts are not set.

    ValueError naming the RSNs no catalogue holds."""
    rows, where = first_holders(catalogues)
    by_rsn = {r["rsn"]: r for r in rows}
    absent = [rsn for rsn, _, _ in members if rsn not in where]
    if absent:
        raise ValueError(f"RSN {absent} of the record index: in none of {list(catalogues)}")
    out = ClassRecords()
    for rsn, cls, thesis_cls in members:
        entry = (rsn, where[rsn], {k: by_rsn[rsn].get(k) for k in META_KEYS})
        if cls:
            out.members.setdefault(cls, []).append(entry)
        if thesis_cls:
            out.thesis_members.setdefault(thesis_cls, []).append(entry)
        if not cls and not thesis_cls:
            raise ValueError(f"RSN {rsn}: in no class and no thesis table: not a record of the cube")
    return out


def table_4_10_classes(classes: Sequence[str]) -> list[str]:
    """``classes`` (``spectra.classes``) that Table 4-10 has, in their order: the fine selection grid's classes."""
    from ..thesis.values import rows

    have = {r["class"] for r in rows("4-10")}
    return [c for c in classes if c in have]


def selection_index(index: xr.Dataset, classes: Sequence[str]) -> xr.Dataset:
    """The record index of the fine selection grid: the records of ``index`` in a class of ``classes`` (the
    Table 4-10 classes) by either record set, their class in the other set blanked if it is not one of them;
    the class variables of those classes only.  The grid's chunk jobs read their members from it."""
    keep = set(classes)
    cls = np.array([c if c in keep else "" for c in index["cls"].values.tolist()], dtype=object)
    thesis = np.array([c if c in keep else "" for c in index["thesis_cls"].values.tolist()], dtype=object)
    pick = (cls != "") | (thesis != "")
    out = index.isel(record=np.flatnonzero(pick))
    out = out.assign_coords(
        cls=("record", cls[pick].tolist(), index["cls"].attrs),
        thesis_cls=("record", thesis[pick].tolist(), index["thesis_cls"].attrs),
    )
    out = out.sel(class_name=[c for c in index["class_name"].values.tolist() if c in keep])
    out.attrs.update(
        {k: ",".join(c for c in str(index.attrs[k]).split(",") if c in keep) for k in ("classes", "empty_classes")}
    )
    return out


def present_classes(index: xr.Dataset) -> list[str]:
    """Classes of a record index with a record in either set: those whose thesis cells the fine grid holds."""
    counts = index["n_records"].values + index["n_records_thesis_tables"].values
    return [str(c) for c, n in zip(index["class_name"].values, counts, strict=True) if n > 0]
