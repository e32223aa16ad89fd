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
from pathlib import Path

import numpy as np

from ..audit.provenance import atomic_target
from ..testing_format.effect_names import DEFAULT_ON, EFFECT_NAMES
from ..testing_format.measured import MeasuredTest, write_test
from .protocols import LabProtocol
from .rig import EMULATED_NOTE, RigConfig, run_rig, strength_value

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


def write_lab(tests: list[MeasuredTest], out_dir, cfg: RigConfig, plant: dict, extra: dict | None = None) -> dict:
    """Write one netCDF per test and truth.json into out_dir; returns the manifest."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for t in tests:
        name = f"{t.specimen + '_' if t.specimen else ''}{t.test_id}.nc".replace("/", "-").replace(" ", "_")
        write_test(t, out / name)
        files.append(name)
    manifest = {
        "emulated": True,
        "note": EMULATED_NOTE,
        "files": files,
        "planted": plant,
        "rig": {k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in cfg.__dict__.items()},
    }
    manifest.update(extra or {})
    with atomic_target(out / "truth.json", "w") as fh:
        fh.write(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    return manifest
