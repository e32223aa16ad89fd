"""Effect catalogue of the diagnosis: switchable model features with 0-2 fitted parameters each.

``Settings`` is everything the diagnosis model can vary; each ``Effect``
names the ``Settings`` fields it owns, their value when the effect is off
(what the design model assumes) and the parameters fitted when it is a
candidate.  Fixed effect names: temperature, velocity, pressure,
coupling, heat_resolution, heat_partition, static_friction, wear,
rig_inertia_friction, sensor_lag, initial_temperature.

How each is realised with the library hooks (``dcfpb.bearing.simulate.simulate_orbit``):

* temperature / velocity / pressure: factor strength s of eqs 2-4..2-6
  (``dcfpb.testing_format.laws``; s = 0 switches the dependency off);
* coupling: weight w of the run with the circular yield surface (Fig 3-10a)
  against the per-axis run (Fig 3-10b), forces blended (2D tests only);
* heat_resolution: weight w of the precise-model run (monitor line/grid,
  section 2.4.2) against the simplified one (plate-centre point);
* heat_partition: ``BearingModel.heat_partition`` (shape ``temperature``: also
  ``heat_partition_per_100c``, the share changing with the contact temperature);
* initial_temperature: offset added to the recorded T0 (``T0_c``);
* static_friction: ``mu_factor`` = 1 + A exp(-s / L), s the imposed travel
  since the start or the last reversal (params A, L in mm; shape ``long``: L from 100 mm to 2 m);
* wear: ``mu_factor`` = 1 + r S, S the accumulated travel of the specimen in m
  (earlier tests of the sequence by ``order`` + this one; param r per m); shape
  ``stepwise``: S the travel before the test only (mu constant within a test);
* rig_inertia_friction: measured force = bearing force + M a + F_m v/|v|
  (platen inertia and machine friction not removed, eq 2-3; params M in t, F_m in kN);
* sensor_lag: the thermocouple reads the temperature at depth z below the
  sliding surface at the plate centre (finite-thickness conduction when the
  test gives plate_thickness_mm; param z in mm), not the contact temperature.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .effect_names import EFFECT_NAMES


@dataclass(frozen=True)
class Settings:
    """Every feature of the diagnosis model (units in the names); see the module docstring."""

    temperature: float = 1.0
    velocity: float = 1.0
    pressure: float = 1.0
    coupling: float = 1.0
    heat_resolution: float = 0.0
    heat_partition: float = 1.0
    heat_partition_per_100c: float = 0.0
    T0_offset_c: float = 0.0
    breakaway: float = 0.0
    breakaway_travel_mm: float = 10.0
    wear_per_m: float = 0.0
    wear_stepwise: bool = False
    platen_mass_t: float = 0.0
    machine_friction_kN: float = 0.0
    sensor_depth_mm: float = 0.0

    def replace(self, **kw) -> Settings:
        return dataclasses.replace(self, **kw)

    def model_key(self) -> tuple:
        """The fields that need a new library run (measurement-side ones excluded), rounded for caching.

        A field that does not act (the decay length of a zero breakaway, the wear law of zero wear) is left
        out, so settings that run the same model share one run.  Kept on the (frozen) instance: a fit asks
        for it on every prediction.
        """
        key = self.__dict__.get("_model_key")
        if key is not None:
            return key
        key = tuple(
            round(float(v), 12)
            for v in (
                self.temperature,
                self.velocity,
                self.pressure,
                self.heat_partition,
                self.T0_offset_c,
                self.breakaway,
                self.breakaway_travel_mm if self.breakaway != 0.0 else 0.0,
                self.wear_per_m,
                self.heat_partition_per_100c,
                float(self.wear_stepwise) if self.wear_per_m != 0.0 else 0.0,
            )
        )
        self.__dict__["_model_key"] = key  # not a field: equality, hashing and replace() do not see it
        return key


@dataclass(frozen=True)
class Param:
    """One fitted parameter: the Settings field it sets, bounds, log-spaced search, unit."""

    name: str
    field: str
    lo: float
    hi: float
    unit: str = "1"
    log: bool = False


@dataclass(frozen=True)
class Shape:
    """An alternative form of an effect: Settings fields it fixes and, when they differ, its own parameters."""

    name: str
    description: str
    fixed: dict
    params: tuple[Param, ...] | None = None


@dataclass(frozen=True)
class Effect:
    """A catalogue effect: its Settings fields when off, its fitted parameters and what it needs."""

    name: str
    off: dict
    params: tuple[Param, ...]
    description: str
    needs_2d: bool = False
    needs_sensor: bool = False
    needs_dependencies: bool = False
    shape: str = "default"
    shapes: tuple[Shape, ...] = ()
    fixed: dict = dataclasses.field(default_factory=dict)

    def is_on(self, settings: Settings) -> bool:
        return any(getattr(settings, f) != v for f, v in self.off.items())

    def apply(self, settings: Settings, values) -> Settings:
        values = list(values)
        if len(values) != len(self.params):
            raise ValueError(f"effect {self.name}: expected {len(self.params)} parameter(s), got {len(values)}")
        fields = {p.field: float(v) for p, v in zip(self.params, values, strict=False)}
        return settings.replace(**self.fixed, **fields)

    def switch_off(self, settings: Settings) -> Settings:
        return settings.replace(**self.off)


CATALOGUE: dict[str, Effect] = {
    e.name: e
    for e in (
        Effect(
            "temperature",
            {"temperature": 0.0},
            (Param("strength", "temperature", 0.0, 2.0),),
            "temperature dependency beta(T) of eq 2-6, strength s (beta**s)",
            needs_dependencies=True,
        ),
        # velocity strength <= 1.8 ~ 1/0.55 keeps alpha(0) = 1 - 0.55 s >= 0 (mu never negative at reversals)
        Effect(
            "velocity",
            {"velocity": 0.0},
            (Param("strength", "velocity", 0.0, 1.8),),
            "velocity dependency alpha(v) of eq 2-5, strength s (1 - s (1 - alpha))",
            needs_dependencies=True,
        ),
        Effect(
            "pressure",
            {"pressure": 0.0},
            (Param("strength", "pressure", 0.0, 2.0),),
            "pressure dependency gamma(sigma) of eq 2-4, strength s (1 + s (gamma - 1))",
            needs_dependencies=True,
        ),
        Effect(
            "coupling",
            {"coupling": 0.0},
            (Param("weight", "coupling", 0.0, 1.0),),
            "bidirectional (circular) yield surface, Fig 3-10a; weight against per-axis friction",
            needs_2d=True,
        ),
        Effect(
            "heat_resolution",
            {"heat_resolution": 0.0},
            (Param("weight_precise", "heat_resolution", 0.0, 1.0),),
            "precise heat model (mean over covered monitor points) instead of the plate-centre point",
            needs_dependencies=True,
        ),
        Effect(
            "heat_partition",
            {"heat_partition": 1.0},
            (Param("fraction", "heat_partition", 0.05, 1.0),),
            "fraction of the frictional heat entering the steel plate",
            shape="constant",
            shapes=(
                Shape(
                    "temperature",
                    "fraction of the frictional heat entering the steel plate, changing linearly with the contact "
                    "temperature (f (1 + k (T - T0) / 100 degC))",
                    {},
                    (
                        Param("fraction", "heat_partition", 0.05, 1.0),
                        Param("per_100C", "heat_partition_per_100c", -0.8, 0.8, "1/(100 degC)"),
                    ),
                ),
            ),
        ),
        Effect(
            "static_friction",
            {"breakaway": 0.0},
            (
                Param("peak", "breakaway", 0.0, 2.0),
                Param("decay_mm", "breakaway_travel_mm", 1.0, 100.0, "mm", log=True),
            ),
            "breakaway peak 1 + A exp(-s/L) at the start and after each reversal (s: travel since)",
            shape="short",
            shapes=(
                Shape(
                    "long",
                    "breakaway excess 1 + A exp(-s/L) decaying over 0.1-2 m after the start and each reversal",
                    {},
                    (
                        Param("peak", "breakaway", 0.0, 2.0),
                        Param("decay_mm", "breakaway_travel_mm", 100.0, 2000.0, "mm", log=True),
                    ),
                ),
            ),
        ),
        Effect(
            "wear",
            {"wear_per_m": 0.0},
            (Param("per_m", "wear_per_m", -0.1, 0.1, "1/m"),),
            "mu drifting linearly with the specimen's accumulated travel across the sequence",
            shape="continuous",
            shapes=(
                Shape(
                    "stepwise",
                    "mu stepping between tests with the specimen's travel before each test (constant within a test)",
                    {"wear_stepwise": True},
                ),
            ),
        ),
        Effect(
            "rig_inertia_friction",
            {"platen_mass_t": 0.0, "machine_friction_kN": 0.0},
            (
                Param("platen_mass_t", "platen_mass_t", -60.0, 60.0, "t"),
                Param("machine_friction_kN", "machine_friction_kN", -30.0, 30.0, "kN"),
            ),
            "platen inertia M a and machine friction F_m sign(v) left in the measured force (eq 2-3)",
        ),
        Effect(
            "sensor_lag",
            {"sensor_depth_mm": 0.0},
            (Param("depth_mm", "sensor_depth_mm", 0.2, 60.0, "mm", log=True),),
            "thermocouple at depth z behind the sliding surface (finite-thickness conduction)",
            needs_sensor=True,
        ),
        Effect(
            "initial_temperature",
            {"T0_offset_c": 0.0},
            (Param("offset_C", "T0_offset_c", -40.0, 60.0, "degC"),),
            "initial plate temperature T0 offset from the recorded value",
        ),
    )
}
assert tuple(CATALOGUE) == EFFECT_NAMES
assert all(s.name != e.shape for e in CATALOGUE.values() for s in e.shapes)


def shaped(name: str, shape: str | None = None) -> Effect:
    """Catalogue effect ``name`` in one of its shapes (None or its default shape: the catalogue entry itself)."""
    e = CATALOGUE[name]
    if shape is None or shape == e.shape:
        return e
    for alt in e.shapes:
        if alt.name == shape:
            return dataclasses.replace(
                e, shape=alt.name, params=alt.params or e.params, fixed=alt.fixed, description=alt.description
            )
    raise ValueError(f"effect {name}: unknown shape {shape!r}; expected one of {shape_names(name)}")


def shape_names(name: str) -> list[str]:
    """Every shape of catalogue effect ``name``, its default first."""
    e = CATALOGUE[name]
    return [e.shape] + [s.name for s in e.shapes]
