"""The record catalogue: one netCDF dataset per source, read by every later stage.

Layout (``xarray.Dataset``):

* ``acc(record, component, time)``: ground acceleration, g, unscaled, at the record's
  native step ``dt_s``; ``component`` is ``["C1", "C2"]`` (C1 = larger PGV); ``time``
  is the sample index (time_s = index * dt_s[record]); the shorter component of a
  pair is zero-padded to the pair length ``npts`` (ground at rest after its end);
  samples past ``npts`` are NaN.
* coordinates on ``record`` (= RSN): source and site metadata, peak values per
  component, durations, orbit shape factor ``orbit_C`` of the ground-displacement
  orbit (eqs 3-1..3-3) and the classes of :mod:`dcfpb.ground_motions.classify`
  (strings, ``""`` where None).  Every variable has ``units`` and ``long_name``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import xarray as xr

from dcfpb import __version__
from dcfpb.bearing.intensity import (
    displacement_mm,
    order_components,
    peak_values,
    record_duration_s,
    significant_duration_s,
)
from dcfpb.bearing.orbit_shape import orbit_shape_factor
from dcfpb.ground_motions.classify import classify
from dcfpb.ground_motions.errors import GroundMotionInputError
from dcfpb.ground_motions.pairs import RawPair

COMPONENTS = ["C1", "C2"]

# name -> (units, long_name); per-record fields, then per-(record, component) fields
RECORD_FIELDS = {
    "source": ("1", "record source (fema_p695 | peer)"),
    "source_set": ("1", "FEMA P695 set or metadata CSV file"),
    "event": ("1", "earthquake name"),
    "year": ("1", "year of the earthquake (-1 unknown)"),
    "station": ("1", "recording station"),
    "M": ("1", "moment magnitude"),
    "mechanism": ("1", "fault mechanism as given by the source"),
    "Rjb_km": ("km", "Joyner-Boore distance"),
    "Rrup_km": ("km", "closest distance to the rupture plane"),
    "Vs30_m_s": ("m/s", "time-averaged shear-wave velocity of the top 30 m"),
    "nehrp_source": ("1", "NEHRP site class as given by the source"),
    "Tp_s": ("s", "velocity-pulse period (NaN: no pulse or not given)"),
    "pulse": ("1", "pulse record: 1 yes, 0 no, -1 not classified by the source"),
    "source_pga_max_g": ("g", "source's own PGA of the larger component"),
    "source_pgv_max_mm_s": ("mm/s", "source's own PGV of the larger component"),
    "note": ("1", "ingest note"),
    "dt_s": ("s", "sampling step"),
    "npts": ("1", "samples per component after zero-padding the shorter one"),
    "duration_s": ("s", "record length (npts - 1) * dt_s"),
    "orbit_C": ("1", "orbit shape factor C of the ground-displacement orbit (C1, C2), eqs 3-1..3-3"),
    "class": ("1", "main class NF65|NF70|NF75|SD|LD ('' = none, see class_reason)"),
    "class_reason": ("1", "why the record has its class"),
    "passes_filters": ("1", "1 if M and PGV-C1 pass the filters"),
    "distance_class": ("1", "NF|SD|LD from Rjb"),
    "nf_magnitude_band": ("1", "NF magnitude band"),
    "magnitude_band": ("1", "magnitude band of section 3.7"),
    "fault_class": ("1", "fault class SS|N|R"),
    "nehrp_class": ("1", "NEHRP site class from Vs30"),
}
COMPONENT_FIELDS = {
    "component_name": ("1", "component name in the source (file or orientation)"),
    "npts_native": ("1", "samples of the component before zero-padding"),
    "pga_g": ("g", "peak ground acceleration"),
    "pgv_mm_s": ("mm/s", "peak ground velocity (trapezoidal integration from rest)"),
    "pgd_mm": ("mm", "peak ground displacement (trapezoidal integration, baseline per attrs)"),
    "significant_duration_s": ("s", "5-95 % Arias-intensity duration"),
}
# key of each component field in catalogue_rows(), {c} = c1 | c2
ROW_KEYS = {
    "component_name": "component_name_{c}",
    "npts_native": "npts_native_{c}",
    "pga_g": "pga_{c}_g",
    "pgv_mm_s": "pgv_{c}_mm_s",
    "pgd_mm": "pgd_{c}_mm",
    "significant_duration_s": "significant_duration_{c}_s",
}


def record_row(pair: RawPair, cfg: dict) -> tuple[dict, np.ndarray]:
    """Metadata/derived values of one pair and its ``(2, npts)`` C1/C2 acceleration (g)."""
    c1, c2, swapped = order_components(pair.acc_a_g, pair.acc_b_g, pair.dt_s)
    names = (pair.name_b, pair.name_a) if swapped else (pair.name_a, pair.name_b)
    npts = max(c1.size, c2.size)
    acc = np.zeros((2, npts))
    acc[0, : c1.size], acc[1, : c2.size] = c1, c2
    row = pair.full_meta()
    peaks = [peak_values(a, pair.dt_s, cfg["pgd_baseline"]) for a in acc]
    disp = [displacement_mm(a, pair.dt_s, cfg["pgd_baseline"]) for a in acc]
    row.update(
        rsn=pair.rsn,
        dt_s=pair.dt_s,
        npts=npts,
        duration_s=record_duration_s(npts, pair.dt_s),
        orbit_C=orbit_shape_factor(disp[0], disp[1], cfg["orbit_inner_fraction"]),
        component_name=list(names),
        npts_native=[c1.size, c2.size],
        pga_g=[p["pga_g"] for p in peaks],
        pgv_mm_s=[p["pgv_mm_s"] for p in peaks],
        pgd_mm=[p["pgd_mm"] for p in peaks],
        significant_duration_s=[significant_duration_s(a, pair.dt_s) for a in acc],
    )
    row.update(classify(row["M"], row["Rjb_km"], row["pgv_mm_s"][0], row["Vs30_m_s"], row["mechanism"], cfg))
    return row, acc


def build_catalogue(pairs: list[RawPair], cfg: dict, attrs: dict | None = None) -> xr.Dataset:
    """Catalogue dataset of ``pairs`` (see module doc); ``attrs`` adds provenance attributes."""
    seen: dict[int, str] = {}
    for p in pairs:
        if p.rsn in seen:
            raise GroundMotionInputError(
                f"RSN {p.rsn} appears twice ({seen[p.rsn]} and {p.meta.get('source_set')}): "
                "expected each RSN once per catalogue"
            )
        seen[p.rsn] = str(p.meta.get("source_set"))
    built = [record_row(p, cfg) for p in pairs]
    n_time = max((acc.shape[1] for _, acc in built), default=0)
    acc = np.full((len(built), 2, n_time), np.nan)
    for i, (_, a) in enumerate(built):
        acc[i, :, : a.shape[1]] = a
    rows = [r for r, _ in built]
    coords = {
        "record": (
            "record",
            np.array([r["rsn"] for r in rows], dtype=np.int64),
            {"long_name": "PEER record sequence number (RSN)", "units": "1"},
        ),
        "component": ("component", COMPONENTS, {"long_name": "C1: larger-PGV component, C2: the other", "units": "1"}),
    }
    for name, (units, long_name) in RECORD_FIELDS.items():
        coords[name] = ("record", _column([r[name] for r in rows]), {"units": units, "long_name": long_name})
    for name, (units, long_name) in COMPONENT_FIELDS.items():
        coords[name] = (
            ("record", "component"),
            _column([r[name] for r in rows], 2),
            {"units": units, "long_name": long_name},
        )
    ds = xr.Dataset(
        {
            "acc": (
                ("record", "component", "time"),
                acc,
                {"units": "g", "long_name": "ground acceleration (unscaled); time_s = time index * dt_s"},
            )
        },
        coords=coords,
    )
    ds.attrs.update(
        {
            "title": "dcfpb ground-motion catalogue",
            "dcfpb_version": __version__,
            "integration": "velocity, displacement: cumulative trapezoidal integration from rest",
            "pgd_baseline": cfg["pgd_baseline"],
            "orbit_inner_fraction": cfg["orbit_inner_fraction"],
            "classification_config": json.dumps(
                {
                    k: cfg[k]
                    for k in (
                        "filters",
                        "distance_classes",
                        "nf_magnitude_bands",
                        "magnitude_bands",
                        "nehrp_vs30_m_s",
                        "mechanism_classes",
                    )
                }
            ),
        }
    )
    ds.attrs.update(attrs or {})
    return ds


def _check_mergeable(parts: list[xr.Dataset]) -> None:
    """GroundMotionInputError unless ``parts`` hold each RSN once and were built with one classification."""
    if not parts:
        raise GroundMotionInputError("no catalogue to merge: expected one or more records")
    seen: dict[int, int] = {}
    for i, part in enumerate(parts):
        for rsn in part["record"].values.tolist():
            if rsn in seen:
                raise GroundMotionInputError(f"RSN {rsn} is in parts {seen[rsn]} and {i}: expected each RSN once")
            seen[rsn] = i
    settings = ("classification_config", "pgd_baseline", "orbit_inner_fraction", "source")
    first = {k: parts[0].attrs.get(k) for k in settings}
    for part in parts[1:]:
        if {k: part.attrs.get(k) for k in settings} != first:
            raise GroundMotionInputError(
                f"catalogues to merge differ in {[k for k in settings if part.attrs.get(k) != first[k]]}: "
                "expected records of one source built with one ingest config"
            )


def _merged_metadata(parts: list[xr.Dataset]) -> xr.Dataset:
    """The record metadata of ``parts`` (no ``acc``) in one dataset, in RSN order, with the first part's attributes."""
    # read back, strings are fixed-width with the width in their encoding: as objects without it, the
    # catalogue's writer gives them the variable length of a built one (else the first part's width wins)
    meta = [
        _variable_length_strings(p.drop_vars("acc", errors="ignore").drop_encoding().drop_attrs(deep=False))
        for p in parts
    ]
    ds = xr.concat(meta, dim="record", data_vars="minimal", coords="different", compat="equals").sortby("record")
    ds.attrs = {k: v for k, v in parts[0].attrs.items() if not k.startswith("dcfpb_") and k != "history"}
    ds.attrs["dcfpb_version"] = __version__
    return ds


def _with_histories(meta: xr.Dataset, series, acc_attrs: dict) -> xr.Dataset:
    """``meta`` with ``acc`` filled from ``series``: (RSNs, their (n, 2, time) histories) one part at a time, into
    one array padded with NaN past each record's ``npts`` (the memory of the result, not of every part besides)."""
    rows = {rsn: i for i, rsn in enumerate(meta["record"].values.tolist())}
    acc = np.full((meta.sizes["record"], len(COMPONENTS), int(meta["npts"].max())), np.nan)
    for rsns, histories in series:
        for rsn, npts, history in zip(rsns, meta["npts"].sel(record=rsns).values.tolist(), histories, strict=True):
            acc[rows[rsn], :, :npts] = history[:, :npts]
    return meta.assign(acc=(("record", "component", "time"), acc, acc_attrs))


def merge_catalogues(parts: list[xr.Dataset]) -> xr.Dataset:
    """One catalogue of the records of ``parts`` (catalogues of one source, e.g. one per record), in RSN order.

    Equal to ``build_catalogue`` over all their pairs: ``acc`` is padded with NaN past each record's
    ``npts``, the attributes are the first part's (without its provenance).  GroundMotionInputError for
    an RSN in two parts or parts built with different classification settings.
    """
    _check_mergeable(parts)
    series = ((p["record"].values.tolist(), p["acc"].values) for p in parts)
    return _with_histories(_merged_metadata(parts), series, dict(parts[0]["acc"].attrs))


def gather_catalogues(paths: list[str | Path]) -> xr.Dataset:
    """``merge_catalogues`` of the catalogue files at ``paths``, reading one file's histories at a time: a
    thousand records gather in the memory of the result."""
    parts = [open_catalogue(p, series=False) for p in paths]
    _check_mergeable(parts)
    with xr.open_dataset(paths[0], engine="netcdf4") as first:  # the attributes as xarray decodes them
        acc_attrs = dict(first["acc"].attrs)

    def series():
        for path, part in zip(paths, parts, strict=True):
            yield part["record"].values.tolist(), _read_acc(path, slice(None), slice(None), "acceleration histories")

    return _with_histories(_merged_metadata(parts), series(), acc_attrs)


def _variable_length_strings(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with every fixed-width string variable (numpy ``<U``) as Python strings (object), as built."""
    fixed = [name for name, var in ds.variables.items() if var.dtype.kind == "U"]
    return ds.assign({name: ds[name].astype(object) for name in fixed if name not in ds.dims})


def _column(values: list, width: int | None = None) -> np.ndarray:
    flat = [v for row in values for v in row] if width else values
    sample = next((v for v in flat if v is not None), "")
    if isinstance(sample, (bool, np.bool_)):
        arr = np.array([int(bool(v)) for v in flat], dtype=np.int8)
    elif isinstance(sample, (int, np.integer)):
        arr = np.array(flat, dtype=np.int64)
    elif isinstance(sample, (float, np.floating)):
        arr = np.array([np.nan if v is None else v for v in flat], dtype=np.float64)
    else:
        arr = np.array(["" if v is None else str(v) for v in flat], dtype=object)
    return arr.reshape(-1, width) if width else arr


def write_catalogue(ds: xr.Dataset, path: str | Path) -> None:
    """Write ds to netCDF atomically (``dcfpb.audit.provenance.atomic_target``: temp file in the same folder)."""
    from dcfpb.audit.provenance import atomic_target

    encoding = {"acc": {"zlib": True, "complevel": 4}}
    if "acc" in ds.variables and ds["acc"].ndim == 3 and all(ds["acc"].shape):
        # one record a chunk: reading a record decompresses its own history, not its neighbours' (read_series)
        encoding["acc"]["chunksizes"] = (1, *ds["acc"].shape[1:])
    for name, var in ds.variables.items():
        if var.dtype == object:
            encoding[name] = {"dtype": str}
    with atomic_target(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)


def chmod_default(path: str | Path) -> None:
    """Give a mkstemp file (mode 0600) the mode a plain open() would: 0666 less the umask."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o666 & ~umask)


def open_catalogue(path: str | Path, series: bool = True) -> xr.Dataset:
    """Load a catalogue written by :func:`write_catalogue` into memory (file closed afterwards).

    series=False leaves the acceleration histories (``acc``) in the file: a job that reads a few records of a
    large catalogue reads them with ``read_series``, not every record's history.
    """
    path = Path(path)
    if not path.is_file():
        raise GroundMotionInputError(
            f"{path}: catalogue not found: expected a netCDF file written by "
            "'dcfpb gm ingest' (or the ingest pipeline step)"
        )
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            missing = [v for v in ("acc", "dt_s", "npts", "class", "pgv_mm_s") if v not in ds.variables]
            ds = (ds if series else ds.drop_vars("acc", errors="ignore")).load()
    except (OSError, ValueError) as exc:
        raise GroundMotionInputError(f"{path}: not a readable netCDF catalogue ({exc})") from exc
    if missing:
        raise GroundMotionInputError(f"{path}: not a dcfpb ground-motion catalogue: missing {missing}")
    return ds


def read_series(path: str | Path, index: int, npts: int) -> np.ndarray:
    """The two acceleration components (g) of the record at position ``index`` of catalogue ``path``, its first
    ``npts`` samples: (2, npts), read from the file alone."""
    return _read_acc(path, int(index), slice(0, int(npts)), f"record {index}: acceleration history")


def _read_acc(path: str | Path, index, time, what: str) -> np.ndarray:
    """``acc[index, :, time]`` (g) of catalogue ``path`` as float64; GroundMotionInputError naming ``what``."""
    import netCDF4

    try:
        with netCDF4.Dataset(path) as nc:
            return np.asarray(np.ma.getdata(nc["acc"][index, :, time]), dtype=np.float64)
    except (OSError, ValueError, KeyError, IndexError) as exc:
        raise GroundMotionInputError(f"{path}: {what} unreadable ({exc})") from exc


def catalogue_rows(ds: xr.Dataset) -> list[dict]:
    """Per-record metadata as plain dicts (no time series); '' classes become None.

    Each variable is read once as a column (a job over a few records of a catalogue of thousands reads every
    row, so the per-row cost is the job's cost)."""
    columns = {"rsn": _scalars(ds["record"].values)}
    for name in RECORD_FIELDS:
        if name in ds.variables:
            columns[name] = _scalars(ds[name].values)
    for name in COMPONENT_FIELDS:
        if name in ds.variables:
            values = ds[name].values
            for j, comp in enumerate(COMPONENTS):
                columns[ROW_KEYS[name].format(c=comp.lower())] = _scalars(values[:, j])
    keys = list(columns)
    rows = [dict(zip(keys, values, strict=True)) for values in zip(*columns.values(), strict=True)]
    for row in rows:
        for key in ("class", "distance_class", "nf_magnitude_band", "magnitude_band", "fault_class", "nehrp_class"):
            row[key] = row.get(key) or None
        row["passes_filters"] = bool(row.get("passes_filters"))
    return rows


def _scalars(values: np.ndarray) -> list:
    """A column as Python scalars: floats, ints, else text."""
    if values.dtype.kind == "f":
        return values.astype(float).tolist()
    if values.dtype.kind in "iub":
        return values.astype(int).tolist()
    return [str(v) for v in values.tolist()]
