"""Records of each ground-motion class, read from the ingestion stage's catalogues (section 4.2).

Classes come from the catalogue (``dcfpb.ground_motions``): nothing is
reclassified or invented here; a class without records is reported with the
ingest stage's reason (LD is empty in FEMA P695).  Records are used unscaled.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

from ..ground_motions.availability import empty_reason
from ..ground_motions.catalogue import catalogue_rows, open_catalogue
from ..ground_motions.config import merge_config
from ..ground_motions.record import get_catalogue, load_record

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


@dataclass
class ClassRecords:
    """Records per class: ``members[cls]`` lists (rsn, catalogue path, metadata row); ``empty[cls]`` the reason."""

    members: dict = field(default_factory=dict)
    empty: dict = field(default_factory=dict)

    def rsns(self) -> list[int]:
        return [rsn for cls in self.members for rsn, _, _ in self.members[cls]]


def class_records(
    catalogues, classes, ingest_cfg: dict | None = None, records_per_class: int | None = None
) -> ClassRecords:
    """Members of each class in ``classes`` from the catalogue netCDFs (first catalogue wins on a repeated RSN).

    A catalogue path of None means the embedded FEMA P695 set.  records_per_class: keep only the
    first N records (by RSN) of each class, for quick test runs.
    """
    cfg = merge_config(ingest_cfg)
    rows, where, seen = [], {}, set()
    for path in catalogues:
        ds = get_catalogue(None) if path is None else open_catalogue(path)
        for row in catalogue_rows(ds):
            if row["rsn"] in seen:
                log.warning("RSN %s is in more than one catalogue; using %s", row["rsn"], where[row["rsn"]])
                continue
            seen.add(row["rsn"])
            where[row["rsn"]] = None if path is None else str(path)
            rows.append(row)
    out = ClassRecords()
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
    """[(rsn, class, Record)] in class order, unscaled."""
    return [(rsn, cls, load_record(rsn, path)) for cls in cr.members for rsn, path, _ in cr.members[cls]]
