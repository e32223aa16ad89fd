"""Measured-test format: reader with clear errors, writer (atomic), one ``MeasuredTest`` per test.

A test is a netCDF file (or a CSV file + JSON sidecar, or one netCDF with a
``test`` dimension holding several tests, NaN-padded).  Variables along
``time`` (s): ``ux``, ``uy`` (mm, imposed displacement of the upper plate
relative to the lower), ``Fx``, ``Fy`` (kN, measured horizontal force),
``N`` (kN, vertical load), optional ``T_sensor`` (degC) and
``sensor_depth_mm`` (scalar).  Attributes: ``slider_diameter_mm``,
``Rs_mm``, ``T0_C``, ``specimen``, ``test_id``, optional ``order`` (position
in the test sequence) and ``mu0``.  A 1D test has ``uy = Fy = 0``.
Emulated files (``dcfpb lab``) carry ``emulated = 1`` and a ``source``
saying so.

Units given in a ``units`` attribute are honoured for the obvious
alternatives (N for kN, m for mm) and rejected otherwise.

A test whose numbers cannot be a sliding test in these units is refused naming the likely unit mistake,
through ``dcfpb.bearing.bounds``: the sampling step, duration and peak slider velocity (time in ms), the
peak displacement (in mm labelled m; beyond the plate radius ``Rs_mm``), the force ratio, the vertical load
and the contact pressure over the slider's area.  Only regular files are opened (a FIFO is refused by name).
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REQUIRED_SERIES = {
    "ux": "imposed displacement x in mm",
    "uy": "imposed displacement y in mm (zeros for a 1D test)",
    "Fx": "measured horizontal force x in kN",
    "Fy": "measured horizontal force y in kN (zeros for a 1D test)",
    "N": "vertical load in kN",
}
OPTIONAL_SERIES = {"T_sensor": "sensor temperature in degC"}
REQUIRED_ATTRS = ("test_id",)
ATTRS = ("slider_diameter_mm", "Rs_mm", "T0_C", "specimen", "test_id", "order", "mu0")
_UNIT_SCALE = {
    "mm": {"mm": 1.0, "m": 1000.0},
    "kN": {"kN": 1.0, "kn": 1.0, "N": 1e-3},
    "degC": {"degC": 1.0, "°C": 1.0, "C": 1.0, "celsius": 1.0, "degree_Celsius": 1.0},
    "s": {"s": 1.0, "seconds": 1.0},
}
_EXPECTED_UNIT = {"time": "s", "ux": "mm", "uy": "mm", "Fx": "kN", "Fy": "kN", "N": "kN", "T_sensor": "degC"}
MIN_SAMPLES = 10


class MeasuredTestError(ValueError):
    """A measured-test file does not follow the format (message names file, field and expectation)."""


@dataclass
class MeasuredTest:
    """One displacement-controlled bearing test (measured or emulated); units in the names."""

    test_id: str
    time_s: np.ndarray
    ux_mm: np.ndarray
    uy_mm: np.ndarray
    Fx_kN: np.ndarray
    Fy_kN: np.ndarray
    N_kN: np.ndarray
    slider_diameter_mm: float | None = None
    Rs_mm: float | None = None
    T0_C: float | None = None
    specimen: str = ""
    T_sensor_C: np.ndarray | None = None
    sensor_depth_mm: float | None = None
    order: int | None = None
    mu0: float | None = None
    attrs: dict = field(default_factory=dict)
    source_path: str = ""

    @property
    def n(self) -> int:
        return int(self.time_s.size)

    @property
    def dt_s(self) -> float:
        return float(np.median(np.diff(self.time_s)))

    @property
    def is_2d(self) -> bool:
        return bool(np.any(self.uy_mm != 0.0) or np.any(self.Fy_kN != 0.0))

    @property
    def emulated(self) -> bool:
        return bool(int(self.attrs.get("emulated", 0)))

    def label(self) -> str:
        return f"{self.specimen + ' ' if self.specimen else ''}{self.test_id}"


# --------------------------------------------------------------------------- reading
def _fail(path, what: str) -> MeasuredTestError:
    return MeasuredTestError(f"{path}: {what}")


def _convert(path, name: str, values: np.ndarray, units: str | None) -> np.ndarray:
    expected = _EXPECTED_UNIT[name]
    if units is None or units == "":
        return values
    table = _UNIT_SCALE[expected]
    if units not in table:
        raise _fail(path, f"variable {name!r} has units {units!r}; expected {expected!r} (or one of {sorted(table)})")
    return values * table[units]


def _kind(mode: int) -> str:
    """What a file that is no regular file is, for a message."""
    for test, name in (
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISSOCK, "a socket"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
    ):
        if test(mode):
            return name
    return "not a plain file"


def _regular(path, what: str = "a test file (.nc, or .csv with its .json sidecar)") -> None:
    """MeasuredTestError unless ``path`` (links followed) is a regular file: a FIFO would block the read forever."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise MeasuredTestError(f"{path}: no such file or directory") from None
    except OSError as exc:
        raise MeasuredTestError(f"{path}: cannot read ({exc.strerror or exc}); expected {what}") from None
    if not stat.S_ISREG(mode):
        raise MeasuredTestError(f"{path}: not a regular file ({_kind(mode)}); expected {what}")


def _where(i: int, lines) -> str:
    """Position of sample ``i`` (0-based index): ``lines[i]`` (e.g. 'line 7' of a CSV file), else 'sample i'."""
    return lines[i] if lines is not None else f"sample {i}"


def _series(path, name: str, values, units, n: int | None, lines=None) -> np.ndarray:
    raw = np.asarray(values).ravel()
    try:
        arr = raw.astype(np.float64)
    except (TypeError, ValueError, OverflowError):  # overflow: an integer beyond float
        i = next((k for k, v in enumerate(raw) if not _is_number(v)), 0)
        raise _fail(
            path,
            f"variable {name!r}: {_where(i, lines)}: {raw[i]!r} is not a number; expected "
            f"{REQUIRED_SERIES.get(name, OPTIONAL_SERIES.get(name, 'a number'))}",
        ) from None
    if n is not None and arr.size != n:
        raise _fail(path, f"variable {name!r} has {arr.size} values; expected {n} (one per time sample)")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        first = "" if lines is not None else "; sample 0 is the first"
        raise _fail(path, f"variable {name!r}: {_where(bad[0], lines)} is not finite ({float(arr[bad[0]])!r}{first})")
    return _convert(path, name, arr, units)


def _is_number(value) -> bool:
    try:
        float(value)
    except (TypeError, ValueError, OverflowError):
        return False
    return True


def _check_time(path, t: np.ndarray, lines=None) -> None:
    if t.size < MIN_SAMPLES:
        raise _fail(path, f"'time' has {t.size} samples; expected at least {MIN_SAMPLES}")
    if not math.isfinite(float(t[-1]) - float(t[0])):  # each time finite, their difference beyond float
        raise _fail(path, f"'time' runs from {t[0]:g} to {t[-1]:g}: no test lasts that long; expected times in s")
    d = np.diff(t)
    if np.any(d <= 0):
        i = int(np.flatnonzero(d <= 0)[0])
        raise _fail(
            path,
            f"'time' must increase strictly (s); {_where(i + 1, lines)} ({t[i + 1]}) <= {_where(i, lines)} ({t[i]})",
        )
    dt = float(np.median(d))
    if np.max(np.abs(d - dt)) > 0.01 * dt:
        i = int(np.argmax(np.abs(d - dt)))
        step = f"step {i}" if lines is None else f"the step from {lines[i]} to {lines[i + 1]}"
        raise _fail(path, f"'time' must be uniformly sampled; {step} is {d[i]:.6g} s vs median {dt:.6g} s")


def _attr(path, attrs: dict, name: str, kind, required: bool = False):
    if name not in attrs or attrs[name] is None or (isinstance(attrs[name], float) and math.isnan(attrs[name])):
        if required:
            raise _fail(path, f"attribute {name!r} missing (expected {kind.__name__})")
        return None
    val = attrs[name]
    if isinstance(val, np.ndarray):
        val = val.item() if val.size == 1 else val
    if kind is float and isinstance(val, (bool, np.bool_)):
        raise _fail(path, f"attribute {name!r}={val!r}: expected a number, not true/false")
    try:
        out = kind(val)
    except OverflowError:
        raise _fail(path, f"attribute {name!r}={val!r:.40}: expected a finite number") from None
    except (TypeError, ValueError):
        raise _fail(path, f"attribute {name!r}={val!r}: expected {kind.__name__}") from None
    if kind is float and not math.isfinite(out):
        raise _fail(path, f"attribute {name!r}={val!r}: expected a finite number")
    return out


def _flag(path, attrs: dict, name: str) -> int | None:
    """An attribute that is 1 or 0 (true/false), or None if not given (absent, None, NaN)."""
    val = attrs.get(name)
    if isinstance(val, np.ndarray) and val.size == 1:
        val = val.item()
    if val is None or (isinstance(val, float) and math.isnan(val)):
        return None
    if isinstance(val, (bool, int, float, np.bool_, np.integer, np.floating)) and val in (0, 1):
        return int(val)
    raise _fail(path, f"attribute {name!r}={val!r}: expected 1 (true) or 0 (false)")


def _build(path, arrays: dict, units: dict, attrs: dict, lines=None) -> MeasuredTest:
    """One test from its arrays; ``lines`` (CSV only) names where each sample is in the file ('line 7')."""
    if "time" not in arrays:
        raise _fail(path, "variable 'time' missing (expected sample times in s)")
    t = _series(path, "time", arrays["time"], units.get("time"), None, lines)
    _check_time(path, t, lines)
    n = t.size
    data = {}
    for name, what in REQUIRED_SERIES.items():
        if name not in arrays:
            raise _fail(path, f"variable {name!r} missing (expected {what}, one value per time sample)")
        data[name] = _series(path, name, arrays[name], units.get(name), n, lines)
    tsens = None
    if "T_sensor" in arrays and arrays["T_sensor"] is not None:
        tsens = _series(path, "T_sensor", arrays["T_sensor"], units.get("T_sensor"), n, lines)
    if np.any(data["N"] <= 0):
        raise _fail(path, "variable 'N' must be a positive vertical load in kN (compression positive)")
    depth = _attr(path, attrs, "sensor_depth_mm", float)
    if depth is not None and depth < 0:
        raise _fail(path, f"sensor_depth_mm={depth}: expected a depth >= 0 mm")
    test_id = _attr(path, attrs, "test_id", str, required=True)
    phi = _attr(path, attrs, "slider_diameter_mm", float)
    rs = _attr(path, attrs, "Rs_mm", float)
    for nm, v in (("slider_diameter_mm", phi), ("Rs_mm", rs)):
        if v is not None and v <= 0:
            raise _fail(path, f"attribute {nm!r}={v}: expected a positive length in mm")
    order = attrs.get("order")
    if order is not None and not (isinstance(order, float) and math.isnan(order)):
        try:
            order = int(order)
        except (TypeError, ValueError, OverflowError):
            raise _fail(path, f"attribute 'order'={order!r}: expected an integer position in the sequence") from None
    else:
        order = None
    extra = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in attrs.items() if k not in ATTRS}
    emulated = _flag(path, extra, "emulated")
    extra.pop("emulated", None)
    if emulated is not None:
        extra["emulated"] = emulated
    _check_plausible(
        path,
        data,
        _attr(path, attrs, "T0_C", float),
        {"slider_diameter_mm": phi, "Rs_mm": rs, "mu0": _attr(path, attrs, "mu0", float)},
        t,
        lines,
    )
    return MeasuredTest(
        test_id=test_id,
        time_s=t - t[0],
        ux_mm=data["ux"],
        uy_mm=data["uy"],
        Fx_kN=data["Fx"],
        Fy_kN=data["Fy"],
        N_kN=data["N"],
        slider_diameter_mm=phi,
        Rs_mm=rs,
        T0_C=_attr(path, attrs, "T0_C", float),
        specimen=str(attrs.get("specimen", "") or ""),
        T_sensor_C=tsens,
        sensor_depth_mm=depth,
        order=order,
        mu0=_attr(path, attrs, "mu0", float),
        attrs=extra,
        source_path=str(path),
    )


# A displacement-controlled sliding test moves the slider by millimetres to hundreds of millimetres;
# below this peak the record is more likely in metres than a test at all (dcfpb.bearing.bounds "test_travel_mm").
MIN_PEAK_DISPLACEMENT_MM = 1.0
# Horizontal force of a friction pendulum over its vertical load: mu + u/R, below about 0.5 in any
# real test and below 2 for any mu < 1 and u < R; a factor 1000 (N labelled kN) is far outside.
FORCE_RATIO_RANGE = (0.002, 2.0)
VELOCITY_WINDOW_S = 0.02
"""The slider velocity is taken over ~20 ms (never less than one step): sensor noise of a sample rate of
10 kHz would otherwise read as metres per second, while a sine test's peak loses < 0.1 %."""


ATTR_BOUNDS = {"slider_diameter_mm": "phi_mm", "Rs_mm": "Rs_mm", "mu0": "mu0"}  # attribute -> dcfpb.bearing.bounds


def _check_plausible(
    path, data: dict, T0_C: float | None, bounded: dict | None = None, t: np.ndarray | None = None, lines=None
) -> None:
    """Refuse a test whose numbers cannot be a sliding test in the stated units (mm, kN, degC, s).

    ``bounded``: {attribute: value} of the attributes that are quantities of ``dcfpb.bearing.bounds`` (``ATTR_BOUNDS``).
    ``t``: the sample times (s; validated by ``_check_time``): the sampling step, the duration and the slider's
    peak velocity are checked against ``dcfpb.bearing.bounds`` too (time in ms slows a test 1000 times).
    Then the peak displacement (beyond the plate radius ``Rs_mm``, a DCFP cannot travel), the vertical load and
    the contact pressure (load over the slider's area, when ``slider_diameter_mm`` is given).
    """
    from ..bearing.bounds import BoundError, check

    def bound(name: str, quantity: str, value: float) -> None:
        try:  # a measured test has no --allow-implausible: its own numbers say another unit
            check(name, quantity, value, override=None)
        except BoundError as exc:
            raise _fail(path, str(exc)) from None

    bounded = bounded or {}
    if T0_C is not None:
        bound(f"attribute 'T0_C'={T0_C:g}", "T0_c", T0_C)
    for name, value in bounded.items():
        bound(f"attribute {name!r}", ATTR_BOUNDS[name], value)  # geometry in m or mu0 in per cent
    peak_u = float(max(np.max(np.abs(data["ux"])), np.max(np.abs(data["uy"]))))
    if peak_u == 0.0:
        raise _fail(path, "no imposed motion: 'ux' and 'uy' are zero throughout; expected the slider's displacement")
    if peak_u < MIN_PEAK_DISPLACEMENT_MM:
        raise _fail(
            path,
            f"peak displacement {peak_u:.3g} mm is below {MIN_PEAK_DISPLACEMENT_MM:g} mm: is the displacement "
            "in m? expected 'ux', 'uy' in mm",
        )
    rs = bounded.get("Rs_mm")
    if rs is not None and peak_u > rs:
        raise _fail(
            path,
            f"peak displacement {peak_u:.4g} mm is beyond the plate radius Rs_mm {rs:g} mm, which no friction "
            "pendulum can travel: is the displacement in micrometres, or in mm labelled m? expected 'ux', 'uy' in mm",
        )
    bound("peak displacement of 'ux', 'uy'", "test_travel_mm", peak_u)
    ratio = float(max(np.max(np.abs(data["Fx"])), np.max(np.abs(data["Fy"]))) / np.median(data["N"]))
    lo, hi = FORCE_RATIO_RANGE
    if ratio > hi:
        raise _fail(
            path,
            f"peak horizontal force is {ratio:.3g} times the vertical load (a friction pendulum stays below "
            f"{hi:g}): are the forces in N labelled kN? expected 'Fx', 'Fy' and 'N' all in kN",
        )
    if ratio < lo:
        raise _fail(
            path,
            f"peak horizontal force is {ratio:.2g} of the vertical load (below {lo:g}): is 'N' in N labelled kN? "
            "expected 'Fx', 'Fy' and 'N' all in kN",
        )
    if t is not None:
        _check_rates(path, data, t, lines, bound)
    load = float(np.median(data["N"]))
    phi = bounded.get("slider_diameter_mm")
    if phi is not None:
        pressure = 1e3 * load / (math.pi * phi**2 / 4.0)  # kN over mm2 -> N/mm2 = MPa
        bound(
            f"contact pressure (median 'N' {load:.4g} kN over the area of slider_diameter_mm {phi:g} mm)",
            "test_pressure_mpa",
            pressure,
        )
    bound("median vertical load 'N'", "test_load_kN", load)


def _check_rates(path, data: dict, t: np.ndarray, lines, bound) -> None:
    """Sampling step, duration and peak slider velocity of a test within ``dcfpb.bearing.bounds`` (time in s)."""
    from ..bearing.bounds import BOUNDS

    dt = float(np.median(np.diff(t)))
    bound("'time' sampling step", "test_step_s", dt)
    bound("'time' duration (last minus first sample)", "test_duration_s", float(t[-1]) - float(t[0]))
    k = int(min(t.size - 1, max(1, round(VELOCITY_WINDOW_S / dt))))
    du = np.hypot(data["ux"][k:] - data["ux"][:-k], data["uy"][k:] - data["uy"][:-k])
    speed = du / (t[k:] - t[:-k])
    i = int(np.argmax(speed))
    peak = float(speed[i])
    if peak == 0.0:
        raise _fail(path, "no imposed motion: 'ux' and 'uy' never change; expected the slider's displacement")
    name = "peak slider velocity"
    if peak > BOUNDS["test_velocity_mm_s"].plausible[1]:
        name += f" (from {_where(i, lines)} to {_where(i + k, lines)})"
    bound(name, "test_velocity_mm_s", peak)


def _read_netcdf(path: Path) -> list[MeasuredTest]:
    import xarray as xr

    _regular(path)  # the netCDF library would block on a FIFO, deaf to SIGTERM
    try:
        ds = xr.open_dataset(path, decode_times=False, engine="netcdf4")
    except Exception as exc:  # netCDF4/HDF5 raise many types
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc).splitlines()[0]
        raise _fail(
            path, f"cannot be read as netCDF ({reason}); expected a test file in the measured-test format"
        ) from None
    with ds:
        ds = ds.load()
    if "test" in ds.dims:
        return [_from_dataset(path, ds.isel(test=i), f"{path}[test={i}]", multi=True) for i in range(ds.sizes["test"])]
    return [_from_dataset(path, ds, str(path), multi=False)]


def _from_dataset(path: Path, ds, where: str, multi: bool) -> MeasuredTest:
    attrs = dict(ds.attrs)
    for name in ATTRS + ("sensor_depth_mm",):
        if name in ds.variables and ds[name].ndim == 0:
            v = ds[name].values
            attrs[name] = v.item() if hasattr(v, "item") else v
    arrays, units = {}, {}
    for name in ("time",) + tuple(REQUIRED_SERIES) + tuple(OPTIONAL_SERIES):
        if name in ds.variables and ds[name].ndim == 1:
            arrays[name] = ds[name].values
            units[name] = ds[name].attrs.get("units")
    if multi and "time" in arrays:
        keep = np.isfinite(np.asarray(arrays["time"], dtype=float))
        arrays = {k: np.asarray(v, dtype=float)[keep] for k, v in arrays.items()}
    if "T_sensor" in arrays and np.all(~np.isfinite(arrays["T_sensor"])):
        arrays.pop("T_sensor")
    return _build(where, arrays, units, attrs)


class _NonFinite(ValueError):
    """A number of a JSON sidecar that is not finite (Infinity, 1e400)."""


def _json_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise _NonFinite(text)
    return value


def _json_constant(name: str):
    """NaN (Python's json writes it, JSON has none) means a value not given, as in netCDF; Infinity is refused."""
    if name == "NaN":
        return None
    raise _NonFinite(name)


def sidecar_paths(path: str | os.PathLike) -> list[Path]:
    """The JSON sidecar names of the CSV test ``path``, in the order the reader looks for them:
    ``T01.json``, then ``T01.csv.json``."""
    p = Path(path)
    return [p.with_suffix(".json"), p.with_name(p.name + ".json")]


def _read_csv(path: Path) -> list[MeasuredTest]:
    import pandas as pd

    _regular(path)
    side = sidecar_paths(path)
    meta_path = next((p for p in side if p.exists()), None)
    if meta_path is not None:
        _regular(meta_path, "the test's JSON sidecar (a regular file)")
    if meta_path is None:
        raise _fail(path, f"CSV needs a JSON sidecar with the attributes ({side[0].name} or {side[1].name})")
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"), parse_float=_json_float, parse_constant=_json_constant)
    except UnicodeDecodeError as exc:
        raise _fail(meta_path, f"not UTF-8 text (byte {exc.start}); expected a JSON object in UTF-8") from None
    except _NonFinite as exc:
        raise _fail(meta_path, f"{exc.args[0][:40]!r} is not a finite number; expected a JSON number") from None
    except json.JSONDecodeError as exc:
        raise _fail(meta_path, f"not valid JSON ({exc})") from None
    except ValueError:  # int() refuses a number of more digits than sys.get_int_max_str_digits()
        raise _fail(meta_path, "not valid JSON (an integer of thousands of digits); expected attributes") from None
    except RecursionError:
        raise _fail(meta_path, "not valid JSON (arrays or objects nested too deep); expected attributes") from None
    if not isinstance(meta, dict):
        raise _fail(meta_path, "expected a JSON object of attributes")
    raw_units = meta.get("units", {})
    if not isinstance(raw_units, dict) or not all(isinstance(v, str) for v in raw_units.values()):
        raise _fail(
            meta_path,
            f"'units' is {raw_units!r}; expected an object of variable name to unit text, e.g. "
            '{"Fx": "kN", "ux": "mm"}',
        )
    try:
        df = pd.read_csv(path)
    except Exception as exc:
        reason = " ".join(str(exc).split())  # pandas ends some messages with a line break
        raise _fail(path, f"cannot be read as CSV ({type(exc).__name__}: {reason})") from None
    units = dict(raw_units)
    arrays = {c: df[c].to_numpy() for c in df.columns if c in _EXPECTED_UNIT}
    # 1-based file line of each data row (pandas skips blank lines; the header is the first non-blank one)
    # lines as pandas counts them (LF, CR LF or CR; str.splitlines would also break at a form feed or \u2028)
    text = re.split(r"\r\n|\r|\n", path.read_text(encoding="utf-8", errors="replace"))
    lines = [f"line {k}" for k, line in enumerate(text, 1) if line.strip()][1:]
    if len(lines) != len(df):
        lines = [f"data row {k} (after the header)" for k in range(1, len(df) + 1)]
    return [_build(path, arrays, units, meta, lines)]


def _files(paths) -> list[Path]:
    """The test files named or held by ``paths``: regular files only, each checked before anything opens it.

    A FIFO, socket or device (named, or named ``*.nc`` / ``*.csv`` in a folder) is refused by name: opening it
    would block forever (the netCDF library even ignores SIGTERM there).
    """
    out = []
    for p in paths:
        p = Path(p)
        if p.is_dir():
            found = sorted(q for q in p.iterdir() if q.suffix.lower() in (".nc", ".csv"))
            if not found:
                raise MeasuredTestError(f"{p}: directory holds no .nc or .csv test files")
            for q in found:
                _regular(q)
            out.extend(found)
        else:
            _regular(p)
            out.append(p)
    return out


def load_tests(paths) -> list[MeasuredTest]:
    """Read measured tests from files/directories (netCDF, or CSV + JSON sidecar); sorted by order, id."""
    tests: list[MeasuredTest] = []
    for f in _files([paths] if isinstance(paths, (str, os.PathLike)) else paths):
        if f.suffix.lower() == ".nc":
            tests.extend(_read_netcdf(f))
        elif f.suffix.lower() == ".csv":
            tests.extend(_read_csv(f))
        else:
            raise MeasuredTestError(f"{f}: unknown file type {f.suffix!r}; expected .nc or .csv (+ .json)")
    seen = {}
    for t in tests:
        if t.test_id in seen:
            raise MeasuredTestError(
                f"{t.source_path}: test_id {t.test_id!r} also in {seen[t.test_id]}; ids must be unique"
            )
        seen[t.test_id] = t.source_path
    if not tests:
        raise MeasuredTestError("no tests given")
    return sorted(tests, key=lambda t: (t.order if t.order is not None else 10**9, t.test_id))


# --------------------------------------------------------------------------- writing
def to_dataset(test: MeasuredTest):
    """xarray.Dataset of one test in the measured-test format."""
    import xarray as xr

    series = {
        "ux": (test.ux_mm, "mm", "imposed displacement of the upper plate relative to the lower, x"),
        "uy": (test.uy_mm, "mm", "imposed displacement of the upper plate relative to the lower, y"),
        "Fx": (test.Fx_kN, "kN", "measured horizontal force, x"),
        "Fy": (test.Fy_kN, "kN", "measured horizontal force, y"),
        "N": (test.N_kN, "kN", "vertical load"),
    }
    if test.T_sensor_C is not None:
        series["T_sensor"] = (test.T_sensor_C, "degC", "sensor (thermocouple) temperature")
    ds = xr.Dataset(
        {
            k: ("time", np.asarray(v, dtype=np.float64), {"units": u, "long_name": ln})
            for k, (v, u, ln) in series.items()
        },
        coords={"time": ("time", np.asarray(test.time_s, dtype=np.float64), {"units": "s", "long_name": "time"})},
    )
    attrs = {k: v for k, v in test.attrs.items() if isinstance(v, (str, int, float, np.integer, np.floating))}
    for name in ATTRS:
        v = getattr(test, name)
        if v is not None:
            attrs[name] = v
    if test.sensor_depth_mm is not None:
        attrs["sensor_depth_mm"] = float(test.sensor_depth_mm)
    ds.attrs.update(attrs)
    return ds


def write_test(test: MeasuredTest, path: str | os.PathLike) -> Path:
    """Write one test as netCDF, atomically (temporary file + os.replace)."""
    from dcfpb.audit.provenance import write_netcdf

    return write_netcdf(to_dataset(test), path)
