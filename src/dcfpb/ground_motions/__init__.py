"""Ground-motion ingestion and classification (thesis sections 3.7.2 and 4.2).

Public API::

    from dcfpb.ground_motions import load_record, scale_to_pgv, Record
    rec = load_record(1111)                     # embedded FEMA P695 set (cached), or load_record(1111, "x.nc")
    f, a1, a2 = scale_to_pgv(rec, 500.0)        # C1 PGV -> 500 mm/s, same factor on C2

Units: acceleration g, velocity mm/s, displacement mm, time s.
"""

# the function shares its module's name: bound here, else importing the module would shadow it
from dcfpb.ground_motions.classify import classify

# what each public name is, imported on first use: a job that reads one catalogue does not import every reader
_PUBLIC = {
    "peak_values": "dcfpb.bearing.intensity",
    "resample": "dcfpb.bearing.intensity",
    "orbit_shape_factor": "dcfpb.bearing.orbit_shape",
    "AT2FormatError": "dcfpb.ground_motions.at2",
    "read_at2": "dcfpb.ground_motions.at2",
    "merge_config": "dcfpb.ground_motions.config",
    "GroundMotionInputError": "dcfpb.ground_motions.errors",
    "Record": "dcfpb.ground_motions.record",
    "get_catalogue": "dcfpb.ground_motions.record",
    "load_record": "dcfpb.ground_motions.record",
    "resample_record": "dcfpb.ground_motions.record",
    "scale_to_pgv": "dcfpb.ground_motions.record",
    "scale_pair": "dcfpb.ground_motions.scaling",
    "DEFAULT_CONFIG": "dcfpb.ground_motions.config",  # the schema's ingest defaults, read on first use
}


def __getattr__(name: str):
    if name in _PUBLIC:
        import importlib

        return getattr(importlib.import_module(_PUBLIC[name]), name)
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
