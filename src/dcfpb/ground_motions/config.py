"""Defaults of the ingest stage (config key ``ingest:``) and band look-up.

Interval rules (one rule per band group, set by ``closed``):

* ``closed: right`` -> ``lo < x <= hi`` (distance, Vs30): the thesis writes
  NF = Rjb <= 10 km, SD = 10 km < Rjb <= 30 km, LD = 30 km < Rjb (section 3.7.1).
* ``closed: left``  -> ``lo <= x < hi`` (magnitude): a record on a boundary goes
  to the *upper* band, e.g. M = 7.0 -> NF70; Table 4-3 lists the M 7.0 Darfield
  records under NF70.

``null`` bounds are open-ended.  The filters are inclusive: M >= M_min and
PGV-C1 >= pgv_c1_min_mm_s (Table 4-6 keeps RSN 832 at PGV-C1 0.20 m/s).
"""

from __future__ import annotations

import copy
from typing import Any

DEFAULT_CONFIG: dict[str, Any] = {
    "sources": ["fema_p695", "nga_west2"],
    "nga_west2_dir": "data/raw/nga_west2",
    "fema_sets": ["farfield", "nearfield_pulse", "nearfield_no_pulse"],
    "peer_dir": "data/raw/peer",
    "peer_metadata": "metadata.csv",
    "peer_apply_scale_factor": False,
    "thesis_tables_dir": "src/dcfpb/data/thesis",
    "filters": {"M_min": 6.5, "pgv_c1_min_mm_s": 200.0},
    "distance_classes": {
        "closed": "right",
        "bands": {"NF": [None, 10.0], "SD": [10.0, 30.0], "LD": [30.0, None]},
    },
    "nf_magnitude_bands": {
        "closed": "left",
        "bands": {"NF65": [6.5, 7.0], "NF70": [7.0, 7.5], "NF75": [7.5, 8.0]},
    },
    "magnitude_bands": {
        "closed": "left",
        "bands": {"6.5-7.0": [6.5, 7.0], "7.0-7.5": [7.0, 7.5], "7.5+": [7.5, None]},
    },
    "nehrp_vs30_m_s": {
        "closed": "right",
        "bands": {"A/B": [760.0, None], "C": [360.0, 760.0], "D": [180.0, 360.0], "E": [None, 180.0]},
    },
    "mechanism_classes": {
        "strike slip": "SS",
        "normal": "N",
        "normal oblique": "N",
        "reverse": "R",
        "reverse oblique": "R",
        "thrust": "R",
    },
    "orbit_inner_fraction": 0.2,
    "pgd_baseline": "none",
    "thesis_class_tables": {
        "thesis_table_4-2.csv": "NF65",
        "thesis_table_4-3.csv": "NF70",
        "thesis_table_4-4.csv": "NF75",
        "thesis_table_4-5.csv": "SD",
        "thesis_table_4-6.csv": "LD",
    },
}


BAND_GROUPS = ("distance_classes", "nf_magnitude_bands", "magnitude_bands", "nehrp_vs30_m_s")


def band_problem(cfg: dict) -> str | None:
    """The first band of an ingest config whose bounds are not ``lo < hi`` (None: every band is ordered).

    A band [10, 0] contains no value: every record would silently stay without a class.
    """
    for group in BAND_GROUPS:
        bands = ((cfg or {}).get(group) or {}).get("bands") or {}
        if not isinstance(bands, dict):
            continue
        for name, pair in bands.items():
            if not isinstance(pair, (list, tuple)) or len(pair) != 2:
                continue
            lo, hi = pair
            if isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and not lo < hi:
                return f"ingest.{group}.bands.{name}: [{lo}, {hi}] is empty; expected [lo, hi] with lo < hi"
    return None


def merge_config(cfg: dict | None) -> dict:
    """Return DEFAULT_CONFIG deep-updated with ``cfg`` (whole config or its ``ingest`` part)."""
    cfg = dict(cfg or {})
    if "ingest" in cfg:  # a whole pipeline config: only its ingest part applies
        cfg = dict(cfg["ingest"] or {})
    out = copy.deepcopy(DEFAULT_CONFIG)
    _deep_update(out, cfg)
    return out


def _deep_update(dst: dict, src: dict) -> None:
    for key, val in src.items():
        # band tables are replaced whole so a user can drop a band
        if isinstance(val, dict) and isinstance(dst.get(key), dict) and key != "bands":
            _deep_update(dst[key], val)
        else:
            dst[key] = copy.deepcopy(val)


def in_band(x: float, lo: float | None, hi: float | None, closed: str) -> bool:
    """True if x lies in the band; ``closed`` is ``"left"`` (lo <= x < hi) or ``"right"`` (lo < x <= hi)."""
    if x is None or x != x:  # NaN never falls in a band
        return False
    if closed == "left":
        return (lo is None or x >= lo) and (hi is None or x < hi)
    if closed == "right":
        return (lo is None or x > lo) and (hi is None or x <= hi)
    raise ValueError(f"band rule 'closed' must be 'left' or 'right', got {closed!r}")


def band_of(x: float, group: dict) -> str | None:
    """Name of the first band of ``group`` (``{"closed":..., "bands":{name:[lo,hi]}}``) containing x."""
    for name, (lo, hi) in group["bands"].items():
        if in_band(x, lo, hi, group["closed"]):
            return name
    return None


def band_text(name: str, group: dict) -> str:
    """Interval of band ``name`` as text, e.g. '[7.0, 7.5)' or '(10.0, 30.0]'."""
    lo, hi = group["bands"][name]
    left = "[" if group["closed"] == "left" and lo is not None else "("
    right = "]" if group["closed"] == "right" and hi is not None else ")"
    return f"{left}{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}{right}"
