"""Ground-motion ingestion and classification (thesis sections 3.7.2 and 4.2).

Public API::

    from dcfpb.ground_motions import load_record, scale_to_pgv, Record
    rec = load_record(1111)                     # embedded FEMA P695 set (cached), or load_record(1111, "x.nc")
    f, a1, a2 = scale_to_pgv(rec, 500.0)        # C1 PGV -> 500 mm/s, same factor on C2

Units: acceleration g, velocity mm/s, displacement mm, time s.
"""

from dcfpb.bearing.intensity import peak_values, resample
from dcfpb.bearing.orbit_shape import orbit_shape_factor
from dcfpb.ground_motions.at2 import AT2FormatError, read_at2
from dcfpb.ground_motions.classify import classify
from dcfpb.ground_motions.config import merge_config
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.record import Record, get_catalogue, load_record, resample_record, scale_to_pgv
from dcfpb.ground_motions.scaling import scale_pair


def __getattr__(name: str):
    # the schema's ingest defaults are read on first use, not when the package is imported
    if name == "DEFAULT_CONFIG":
        from dcfpb.ground_motions import config

        return config.DEFAULT_CONFIG
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "AT2FormatError",
    "DEFAULT_CONFIG",
    "GroundMotionInputError",
    "Record",
    "classify",
    "get_catalogue",
    "load_record",
    "merge_config",
    "orbit_shape_factor",
    "peak_values",
    "read_at2",
    "resample",
    "resample_record",
    "scale_pair",
    "scale_to_pgv",
]
