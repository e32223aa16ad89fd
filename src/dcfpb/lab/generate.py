"""Generate emulated measured-test files: protocols x virtual rig -> measured-test format (EMULATED).

``plant`` names catalogue effects and strengths; ``PLANTS`` maps each
catalogue effect and strength label (weak / medium / strong) to the rig
setting that plants it; a number instead of a label sets the rig field
directly.  The truth (rig configuration, what was planted) goes to a
separate ``truth.json`` that the diagnosis never reads.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np

from ..audit.provenance import OutputPathError, atomic_directory, atomic_target
from ..testing_format.effect_names import DEFAULT_ON, EFFECT_NAMES
from ..testing_format.measured import MeasuredTest, write_test
from .protocols import LabProtocol
from .rig import EMULATED_NOTE, RigConfig, _recording_stride, run_rig, strength_value

TRUTH = "truth.json"
"""The file of a bench folder that records what was planted (the diagnosis never reads it)."""
MAX_TRUTH_BYTES = 2**20
"""Largest truth.json read to recognise an earlier bench (one is a few kB)."""

# effect -> (rig field, {strength label: value}); for default-on effects the strength is how much of the
# dependency the rig has while the baseline lacks it entirely.
PLANTS: dict[str, tuple[str, dict[str, float]]] = {
    "temperature": ("temperature", {"weak": 0.35, "medium": 0.65, "strong": 1.0}),
    "velocity": ("velocity", {"weak": 0.35, "medium": 0.65, "strong": 1.0}),
    "pressure": ("pressure", {"weak": 0.35, "medium": 0.65, "strong": 1.0}),
    "coupling": ("coupling", {"weak": 0.35, "medium": 0.65, "strong": 1.0}),
    "heat_resolution": ("heat_resolution", {"weak": 0.35, "medium": 0.65, "strong": 1.0}),
    "heat_partition": ("heat_partition", {"weak": 0.8, "medium": 0.6, "strong": 0.4}),
    "static_friction": ("breakaway", {"weak": 0.15, "medium": 0.35, "strong": 0.7}),
    "wear": ("wear_per_m", {"weak": -0.01, "medium": -0.02, "strong": -0.04}),
    "rig_inertia_friction": ("platen_mass_t", {"weak": 4.0, "medium": 10.0, "strong": 25.0}),
    "sensor_lag": ("sensor_depth_mm", {"weak": 3.0, "medium": 8.0, "strong": 20.0}),
    "initial_temperature": ("T0_offset_c", {"weak": 8.0, "medium": 16.0, "strong": 32.0}),
}
# the values a rig field can take when planted as a number (outside them the rig computes nonsense:
# wear below -1/wear_scale_m, 20 m, makes mu negative and the forces NaN); (lo, hi) inclusive
PLANT_LIMITS: dict[str, tuple[float, float, str]] = {
    "temperature": (0.0, 1.0, "a weight of the temperature dependency"),
    "velocity": (0.0, 1.0, "a weight of the velocity dependency"),
    "pressure": (0.0, 1.0, "a weight of the pressure dependency"),
    "coupling": (0.0, 1.0, "a weight of the 2D coupling"),
    "heat_resolution": (0.0, 1.0, "a weight of the patch-mean temperature"),
    "heat_partition": (0.01, 1.0, "a fraction of the heat entering the plates"),
    "static_friction": (0.0, 5.0, "static/kinetic - 1"),
    "wear": (-0.049, 0.05, "a relative change of mu per metre of travel"),
    "rig_inertia_friction": (0.0, 500.0, "a residual platen mass in t"),
    "sensor_lag": (0.0, 100.0, "a thermocouple depth in mm"),
    "initial_temperature": (-100.0, 100.0, "a T0 offset in degC"),
}
STRENGTHS = ("weak", "medium", "strong")
# machine friction planted together with the platen inertia, kN per tonne of residual mass
MACHINE_FRICTION_KN_PER_T = 0.4
assert tuple(PLANTS) == EFFECT_NAMES == tuple(PLANT_LIMITS)


def plant_config(base: RigConfig, plant: dict) -> RigConfig:
    """Rig configuration with the planted effects {effect: strength label or rig-field value}."""
    changes = {}
    for effect, strength in plant.items():
        if effect not in PLANTS:
            raise ValueError(f"unknown effect {effect!r} to plant; expected one of {list(PLANTS)}")
        field, levels = PLANTS[effect]
        value = strength_value(f"plant {effect}", strength, levels)
        lo, hi, what = PLANT_LIMITS[effect]
        if not (math.isfinite(value) and lo <= value <= hi):
            raise ValueError(
                f"plant {effect}={strength!r}: expected {', '.join(levels)} or {what} within {lo:g} to {hi:g}"
            )
        changes[field] = value
        if effect == "rig_inertia_friction":
            changes["machine_friction_kN"] = MACHINE_FRICTION_KN_PER_T * value
    return base.replace(**changes)


def baseline_lacking(plant: dict) -> dict:
    """Baseline effects switches for a diagnosis that lacks the planted effects (default-on ones switched off)."""
    return {e: False for e in plant if e in DEFAULT_ON}


def run_protocols(
    protocols: list[LabProtocol],
    cfg: RigConfig,
    specimen: str,
    seed: int = 0,
    record_dt_s: float = 0.004,
    record_sensor_depth: bool = False,
    log=None,
) -> list[MeasuredTest]:
    """Run protocols in order on the rig; the accumulated travel (wear) runs on within each group."""
    travel: dict[str, float] = {}
    out = []
    for k, p in enumerate(protocols):
        s0 = travel.get(p.group, 0.0)
        test, truth = run_rig(
            p.t_s,
            p.ux_mm,
            p.uy_mm,
            cfg,
            pressure_mpa=p.pressure_mpa,
            T0_recorded_c=p.T0_c,
            s0_mm=s0,
            test_id=p.test_id,
            specimen=specimen,
            order=k,
            seed=seed + 7919 * k,
            record_dt_s=record_dt_s,
            record_sensor_depth=record_sensor_depth,
            extra_attrs={"protocol_note": p.note, "sequence_group": p.group},
            return_truth=True,
        )
        travel[p.group] = truth["travel_end_mm"]
        if log is not None:
            log.info(
                "rig %s: %d samples, F max %.1f kN, T_sensor max %.1f degC",
                p.test_id,
                test.n,
                float(np.abs(test.Fx_kN).max()),
                float(np.max(test.T_sensor_C)),
            )
        out.append(test)
    return out


def check_record_dt(protocols: list[LabProtocol], record_dt_s: float | None) -> None:
    """ValueError (``record_dt_s=...: must be a multiple of the rig step``) unless every protocol can be
    recorded every ``record_dt_s``; run before the rig (``run_protocols`` would fail on the first such test)."""
    for p in protocols:
        _recording_stride(np.asarray(p.t_s, dtype=float), record_dt_s)


def bench_files(tests: list[MeasuredTest]) -> list[str]:
    """File names of a bench: one netCDF per test (``<specimen>_<test id>.nc``)."""
    return [
        f"{t.specimen + '_' if t.specimen else ''}{t.test_id}.nc".replace("/", "-").replace(" ", "_") for t in tests
    ]


def _previous_bench(folder: Path) -> set[str] | None:
    """The entries of a bench folder ``write_lab`` wrote (truth.json, the files it lists, their provenance
    sidecars), or None if ``folder`` holds no readable truth.json of an EMULATED bench."""
    path = folder / TRUTH
    try:  # a regular file of a sensible size only: a FIFO would block the read, a huge file is no bench's
        if not path.is_file() or path.stat().st_size > MAX_TRUTH_BYTES:
            return None
        truth = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError):
        return None
    if not (isinstance(truth, dict) and truth.get("emulated") is True and isinstance(truth.get("files"), list)):
        return None
    names = {TRUTH, *(f for f in truth["files"] if isinstance(f, str) and "/" not in f)}
    return names | {f"{n}.provenance.json" for n in names}


def check_bench_folder(out_dir, label: str = "output") -> None:
    """OutputPathError unless ``out_dir`` may take a bench: absent, an empty folder, or a bench folder an
    earlier ``write_lab`` wrote (truth.json and the files it lists, nothing else: replaced as a whole).

    Any other non-empty folder is refused: its files would be lost (or, mixed with the new tests, read as
    one bench with a truth.json that lists only some of them).
    """
    out = Path(out_dir)
    if not out.is_dir():
        return  # absent (a file there is refused by the directory writer)
    try:
        entries = sorted(os.listdir(out))
    except OSError as exc:
        raise OutputPathError(f"{label} {out_dir}: cannot list it ({exc.strerror or exc})") from None
    if not entries:
        return
    known = _previous_bench(out)
    other = [e for e in entries if known is None or e not in known or not (out / e).is_file()]
    if other:
        shown = ", ".join(other[:3]) + (f" and {len(other) - 3} more" if len(other) > 3 else "")
        what = "holds files no dcfpb lab bench holds" if known is not None else f"is not empty and has no bench {TRUTH}"
        raise OutputPathError(
            f"{label} {out_dir}: {what} ({shown}); expected a new or empty folder, or the folder of an earlier "
            "dcfpb lab run (replaced as a whole)"
        )


def write_lab(tests: list[MeasuredTest], out_dir, cfg: RigConfig, plant: dict, extra: dict | None = None) -> dict:
    """Write one netCDF per test and truth.json into out_dir as a whole; returns the manifest.

    The folder is filled in a hidden temporary folder beside it that takes its place when complete
    (``atomic_directory``): a full disk or a kill leaves the previous folder (or none), never part of a
    bench.  ``out_dir`` must pass ``check_bench_folder`` (OutputPathError otherwise, before anything is
    written): an earlier bench there is replaced as a whole, never mixed with the new tests.
    """
    out = Path(out_dir)
    check_bench_folder(out)
    files = bench_files(tests)
    manifest = {
        "emulated": True,
        "note": EMULATED_NOTE,
        "files": files,
        "planted": plant,
        "rig": {k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in cfg.__dict__.items()},
    }
    manifest.update(extra or {})
    with atomic_directory(out) as tmp:
        for t, name in zip(tests, files, strict=True):
            write_test(t, tmp / name)
        with atomic_target(tmp / TRUTH, "w") as fh:
            fh.write(json.dumps(manifest, indent=2, sort_keys=True, allow_nan=False) + "\n")
    return manifest
