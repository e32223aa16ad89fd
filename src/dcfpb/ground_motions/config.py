"""The ground_motions stage's config (key ``ground_motions:``; defaults in the pipeline schema) and band look-up.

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

import functools
import math
from typing import Any

from dcfpb.audit.config_schema import fill_defaults


@functools.cache
def _default_config() -> dict[str, Any]:
    return fill_defaults("ground_motions", {})


def __getattr__(name: str):
    # DEFAULT_CONFIG, the ``ingest`` section as the schema fills it, is read on first use, not at import
    if name == "DEFAULT_CONFIG":
        return _default_config()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


BAND_GROUPS = ("distance_classes", "nf_magnitude_bands", "magnitude_bands", "nehrp_vs30_m_s")


def _bound(value, missing: float) -> float | None:
    """A band limit as a number (``None``, open-ended: ``missing``); None for what is no number."""
    if value is None:
        return missing
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def band_problem(cfg: dict) -> str | None:
    """The first problem of an ingest config's bands (None: every band is ordered and no two overlap).

    A band [10, 0] contains no value: every record would silently stay without a class.  Two bands of
    one group that overlap (NF65 [6.5, 7.2] beside NF70 [7.0, 7.5]) would send a record of the overlap
    (M 7.0) silently to the first of them; bands that only touch ([6.5, 7.0] and [7.0, 7.5]) are fine:
    the group's ``closed`` rule puts the shared limit in one of them.
    """
    for group in BAND_GROUPS:
        bands = ((cfg or {}).get(group) or {}).get("bands") or {}
        if not isinstance(bands, dict):
            continue
        seen: list[tuple[str, float, float, list]] = []
        for name, pair in bands.items():
            if not isinstance(pair, (list, tuple)) or len(pair) != 2:
                continue
            lo, hi = pair
            if isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and not lo < hi:
                return f"ground_motions.{group}.bands.{name}: [{lo}, {hi}] is empty; expected [lo, hi] with lo < hi"
            a, b = _bound(lo, -math.inf), _bound(hi, math.inf)
            if a is None or b is None or not a < b:
                continue
            for other, c, d, other_pair in seen:
                if max(a, c) < min(b, d):
                    return (
                        f"ground_motions.{group}.bands: {other} {_pair_text(other_pair)} and {name} {_pair_text(pair)} "
                        "overlap; expected bands that at most touch (a record in both would go to the first, "
                        "silently)"
                    )
            seen.append((name, a, b, list(pair)))
    return None


def _pair_text(pair) -> str:
    return "[" + ", ".join("null" if v is None else f"{v}" for v in pair) + "]"


def merge_config(cfg: dict | None) -> dict:
    """``cfg`` (whole config or its ``ingest`` part) with the schema defaults filled in, as the workflow does.

    A key given replaces its default whole (a band table, ``mechanism_classes``); nested sections such
    as ``filters`` keep the defaults of their keys not given.  ValueError names a key that does not
    match the schema.
    """
    cfg = dict(cfg or {})
    if "ground_motions" in cfg:  # a whole pipeline config: only its ingest part applies
        cfg = dict(cfg["ground_motions"] or {})
    return fill_defaults("ground_motions", cfg)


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
