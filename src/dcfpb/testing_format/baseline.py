"""Baseline model of a diagnosis, read from YAML (or a dict), with clear errors.

Keys::

    model: simplified | precise | constant      # friction/heat model
    mu0: 0.075          # reference friction coefficient (60 MPa, 400 mm/s, 20 degC); or
    mu_n: 0.043         # nominal mu_n, converted to mu0 by the T05 calibration (eq 4-1) per slider size
    phi: 400            # slider diameter, mm -- only if the test files lack slider_diameter_mm
    Rs: 4500            # plate radius, mm     -- only if the test files lack Rs_mm
    law: thesis         # friction law set (bearing.friction.LAWS) or a law file of dcfpb fit (relative to this file)
    effects: {heat_partition: false, ...}       # any catalogue name; others take the library defaults
    dt_max_s: 0.005     # analysis step: measured step, subdivided until <= dt_max_s
    temperature_weight: 1.0                     # weight of the sensor-temperature channel in the gap

Absent keys take the defaults of ``diagnosis.baseline`` in the config schema (the values shown above).
mu0 falls back to the law file's fitted mu0, then to the tests' ``mu0``
attribute, when neither mu0 nor mu_n is given.  ``model: precise`` switches ``heat_resolution`` on unless
``effects`` says otherwise; ``model: constant`` is mu = mu0 (or mu_n) with no
dependencies, so the dependency effects are then not applicable.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from ..audit.config_schema import defaults_of
from ..bearing.bounds import BoundError, check
from ..bearing.friction import LAWS, FrictionLaw
from ..bearing.law_file import LawFileError, is_law_file, law_record, open_law
from .effect_names import DEFAULT_ON, EFFECT_NAMES
from .effects import CATALOGUE, Settings

KEYS = ("model", "mu0", "mu_n", "phi", "Rs", "law", "effects", "dt_max_s", "temperature_weight")


class BaselineError(ValueError):
    """Bad baseline configuration (message names the file and key)."""


@dataclass(frozen=True, kw_only=True)
class Baseline:
    """Resolved baseline: model kind, friction, geometry fallbacks and the on/off state of every effect
    (built by :func:`baseline_from_dict`, which takes the absent keys' defaults from the schema)."""

    model: str
    mu0: float | None = None
    mu_n: float | None = None
    phi_mm: float | None = None
    Rs_mm: float | None = None
    law: str | FrictionLaw
    effects: dict = field(default_factory=dict)
    dt_max_s: float
    temperature_weight: float
    source: str = "<dict>"
    law_file: str | None = None
    """The law file ``law`` was read from (resolved relative to the baseline file), or None for a law name."""

    def settings(self) -> Settings:
        """Settings of the baseline: each effect at its 'on' value (strength/weight 1) or switched off."""
        s = Settings(heat_resolution=1.0 if self.effects.get("heat_resolution") else 0.0)
        for name in DEFAULT_ON:
            if not self.effects[name]:
                s = CATALOGUE[name].switch_off(s)
        return s

    def candidates(self) -> list[str]:
        return [n for n in EFFECT_NAMES if not self.effects[n]]

    def describe(self) -> dict:
        law = law_record(self.law) if isinstance(self.law, FrictionLaw) else {"law": self.law}
        return {
            "model": self.model,
            "mu0": self.mu0,
            "mu_n": self.mu_n,
            "phi_mm": self.phi_mm,
            "Rs_mm": self.Rs_mm,
            **law,
            "effects": dict(self.effects),
            "dt_max_s": self.dt_max_s,
            "temperature_weight": self.temperature_weight,
            "source": self.source,
        }


# baseline keys that are quantities of dcfpb.bearing.bounds: a baseline file has no --allow-implausible, so a value
# outside the plausible range (almost surely another unit) is refused
BOUNDED = {"mu0": "mu0", "mu_n": "mu_n", "phi": "phi_mm", "Rs": "Rs_mm", "dt_max_s": "dt_s"}


def _number(src, key, val, positive=True):
    if isinstance(val, bool):
        raise BaselineError(f"{src}: {key}={val!r}: expected a number")
    try:
        out = float(val)
    except (TypeError, ValueError, OverflowError):
        raise BaselineError(f"{src}: {key}={val!r}: expected a number") from None
    if not math.isfinite(out) or (positive and out <= 0) or (not positive and out < 0):
        raise BaselineError(f"{src}: {key}={val!r}: expected a {'positive' if positive else 'non-negative'} number")
    if key in BOUNDED:
        try:
            check(f"{src}: {key}", BOUNDED[key], out, override=None)
        except BoundError as exc:
            raise BaselineError(str(exc)) from None
    return out


def baseline_from_dict(cfg: dict, src: str = "<baseline>") -> Baseline:
    """Validate a baseline mapping (see the module docstring)."""
    if not isinstance(cfg, dict):
        raise BaselineError(f"{src}: expected a mapping of baseline keys {KEYS}")
    unknown = sorted(set(cfg) - set(KEYS))
    if unknown:
        raise BaselineError(f"{src}: unknown key(s) {unknown}; expected some of {list(KEYS)}")
    cfg = {**defaults_of("diagnosis.baseline"), **cfg}
    model = cfg["model"]
    if model not in ("simplified", "precise", "constant"):
        raise BaselineError(f"{src}: model={model!r}: expected simplified, precise or constant")
    if cfg.get("mu0") is not None and cfg.get("mu_n") is not None:
        raise BaselineError(f"{src}: give mu0 or mu_n, not both")
    mu0 = _number(src, "mu0", cfg["mu0"]) if cfg.get("mu0") is not None else None
    mu_n = _number(src, "mu_n", cfg["mu_n"]) if cfg.get("mu_n") is not None else None
    law = cfg["law"]
    law_file = None
    if not isinstance(law, str) or not law:
        raise BaselineError(f"{src}: law={law!r}: expected one of {sorted(LAWS)} or a law file path")
    if is_law_file(law):
        path = Path(law) if Path(law).is_absolute() or src.startswith("<") else Path(src).parent / law
        law_file = str(path)
        heat_model = "precise" if model == "precise" or (cfg.get("effects") or {}).get("heat_resolution") else model
        try:
            law, lf = open_law(path, (heat_model,), "the baseline model")
        except LawFileError as exc:
            raise BaselineError(f"{src}: law: {exc}") from None
        if mu0 is None and mu_n is None and lf.mu0 is not None:
            mu0 = _number(f"{src}: law {path}", "mu0", lf.mu0)  # fitted together with the law's coefficients
    eff = cfg.get("effects") or {}
    if not isinstance(eff, dict):
        raise BaselineError(f"{src}: effects: expected a mapping {{effect: true|false}}")
    bad = sorted(set(eff) - set(EFFECT_NAMES))
    if bad:
        raise BaselineError(f"{src}: effects: unknown effect(s) {bad}; expected names from {list(EFFECT_NAMES)}")
    for k, v in eff.items():
        if not isinstance(v, bool):
            raise BaselineError(f"{src}: effects.{k}={v!r}: expected true or false")
    resolved = {n: (n in DEFAULT_ON) for n in EFFECT_NAMES}
    resolved["heat_resolution"] = model == "precise"
    resolved.update(eff)
    if model == "constant":
        for n in ("temperature", "velocity", "pressure", "heat_resolution"):
            if eff.get(n):
                raise BaselineError(f"{src}: effects.{n}: true is impossible with model: constant (mu = mu0)")
            resolved[n] = False
    if model != "constant":
        model = "precise" if resolved["heat_resolution"] else "simplified"
    return Baseline(
        model=model,
        mu0=mu0,
        mu_n=mu_n,
        phi_mm=_number(src, "phi", cfg["phi"]) if cfg.get("phi") is not None else None,
        Rs_mm=_number(src, "Rs", cfg["Rs"]) if cfg.get("Rs") is not None else None,
        law=law,
        effects=resolved,
        dt_max_s=_number(src, "dt_max_s", cfg["dt_max_s"]),
        temperature_weight=_number(src, "temperature_weight", cfg["temperature_weight"], positive=False),
        source=src,
        law_file=law_file,
    )


def load_baseline(path_or_cfg) -> Baseline:
    """Baseline from a YAML file path or a mapping."""
    if isinstance(path_or_cfg, dict):
        return baseline_from_dict(path_or_cfg)
    from ..audit.safe_yaml import YAMLInputError, load

    path = Path(os.fspath(path_or_cfg))
    if not path.is_file():
        raise BaselineError(f"{path}: baseline file not found")
    try:
        cfg = load(path)
    except YAMLInputError as exc:
        raise BaselineError(str(exc)) from None
    return baseline_from_dict(cfg or {}, str(path))
