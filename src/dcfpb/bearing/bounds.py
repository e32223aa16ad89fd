"""Physical bounds of the study's input quantities: what is impossible, what is implausible.

One ``Bound`` per quantity: its unit, the hard limits (outside them the quantity cannot exist:
refused always) and the plausible range of a DCFP bearing and its ground motions (outside it the
value is almost surely given in another unit: refused naming that mistake unless the user
passes ``--allow-implausible``).  The CLI options use it (``dcfpb.cli.require_bound``); the
config schema's minimum/maximum of the same quantities are checked against it by the tests.

The plausible ranges are wide on purpose: the thesis study spans phi 100-600 mm, Tb 3-9 s,
mu_n 0.015-0.12, 60 MPa, 20 degC, PGV 200-1500 mm/s; the ranges admit every real bearing of that
kind and refuse the factor of 10^3 a unit slip makes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .constants import ABSOLUTE_ZERO_C


@dataclass(frozen=True)
class Bound:
    """``hard``: (lo, hi) exclusive limits; ``plausible``: (lo, hi) inclusive range; ``low`` /
    ``high``: the likely mistake behind a value below / above the plausible range."""

    quantity: str
    unit: str
    hard: tuple[float, float]
    plausible: tuple[float, float]
    low: str
    high: str
    low_included: bool = False
    """True when the lower hard limit is itself possible (a distance of 0 km: a site on the rupture)."""


INF = math.inf

BOUNDS: dict[str, Bound] = {
    b.quantity: b
    for b in (
        Bound("phi_mm", "mm", (0, INF), (20, 2000), "a diameter in cm or m", "a diameter in micrometres"),
        Bound("Rs_mm", "mm", (0, INF), (300, 60000), "a radius in m or cm", "a radius in micrometres"),
        Bound("Tb_s", "s", (0, INF), (1.5, 20), "the superstructure's period or a frequency in Hz", "a radius in mm"),
        # mu0 is the coefficient at 20 degC: the coldest plate, so above mu_n when the plate heats (Table 4-9
        # pairs mu_n 0.105 with mu0 0.319); mu_n is the heated response's nominal value
        Bound("mu0", "", (0, 1), (0.005, 0.6), "a friction coefficient in per mille", "a percentage: 7.5 % is 0.075"),
        Bound("mu_n", "", (0, 1), (0.005, 0.3), "a friction coefficient in per mille", "a percentage: 7.5 % is 0.075"),
        Bound("pressure_mpa", "MPa", (0, INF), (5, 150), "a pressure in GPa", "a pressure in kPa or kN/m2"),
        Bound("T0_c", "degC", (ABSOLUTE_ZERO_C, INF), (-50, 100), "a temperature in degF", "a temperature in K"),
        Bound("pgv_mm_s", "mm/s", (0, INF), (10, 5000), "a PGV in m/s: 0.75 m/s is 750 mm/s", "a PGV in um/s"),
        Bound("pga_g", "g", (-INF, INF), (0, 5), "", "accelerations in m/s2 or cm/s2"),
        Bound("dt_s", "s", (0, INF), (1e-5, 0.05), "a step in minutes", "a step in ms"),
        Bound("grid_spacing_mm", "mm", (0, INF), (1, 500), "a spacing in cm or m", "a spacing in micrometres"),
        # a measured bearing test (dcfpb.testing_format.measured): the thesis's tests run 60 MPa (30-90), 14.6-800
        # mm/s, +-10..440 mm, 85-250 s sampled at 100 Hz-1 kHz; real rigs reach ~2000 mm/s and +-1.5 m.  Time in
        # ms makes every step and the duration 1000 times longer and every velocity 1000 times slower.
        Bound(
            "test_velocity_mm_s",
            "mm/s",
            (0, INF),
            (1, 5000),
            "the time in ms labelled s (a test in ms moves 1000 times slower)",
            "the time in minutes or the displacement in micrometres",
        ),
        Bound("test_step_s", "s", (0, INF), (1e-6, 0.5), "the time in minutes or hours", "the time in ms labelled s"),
        Bound(
            "test_duration_s", "s", (0, INF), (0.01, 86400), "the time in minutes or hours", "the time in ms labelled s"
        ),
        Bound(
            "test_travel_mm",
            "mm",
            (0, INF),
            (1, 3000),
            "the displacement in m",
            "the displacement in micrometres, or in mm labelled m",
        ),
        Bound("test_load_kN", "kN", (0, INF), (0.1, 2e5), "a load in MN", "a load in N labelled kN"),
        # vertical load over the slider's area: wider than pressure_mpa (a design value) for low-load and
        # proof tests; above ~300 MPa every sliding material of a DCFP has long yielded
        Bound(
            "test_pressure_mpa",
            "MPa",
            (0, INF),
            (1, 300),
            "the load in MN, or the slider diameter in m",
            "the load in N labelled kN, or the slider diameter in cm",
        ),
        # a record's metadata (metadata.csv, PEER's _SearchResults.csv): NGA-West2 spans M 3-7.9, Vs30 ~90-2100 m/s,
        # distances 0 to ~1500 km, and PEER's scale factors are ~0.1-10
        Bound(
            "magnitude",
            "",
            (-INF, INF),
            (0, 10),
            "a placeholder such as -999 for a magnitude not known",
            "a seismic moment in N m or dyne cm rather than the moment magnitude",
        ),
        Bound("vs30_m_s", "m/s", (0, INF), (50, 5000), "a Vs30 in km/s", "a Vs30 in cm/s or mm/s"),
        # no two points of the earth are more than half its circumference (20 040 km) apart
        Bound("distance_km", "km", (0, 20040), (0, 2000), "", "a distance in m", low_included=True),
        Bound(
            "scale_factor",
            "",
            (0, INF),
            (0.01, 100),
            "the reciprocal of the factor",
            "a percentage or a target intensity rather than a factor",
        ),
    )
}
"""Quantity -> Bound; ``mu0`` (reference coefficient at 60 MPa, 400 mm/s, 20 degC) and ``mu_n`` (nominal
coefficient of a heated response, eq 3-4) have ranges of their own."""

MAX_STEPS = 50_000_000
"""Most time steps of one series (a float64 array of 400 MB; a run holds a few): checked before allocating."""


def check_steps(n_steps: float, what: str) -> None:
    """BoundError (always refused) if a series of ``n_steps`` steps would exceed MAX_STEPS; ``what`` says which
    input sets the count, e.g. "RSN1044 C2: 40 s at DT 1e-09 s"."""
    if not n_steps <= MAX_STEPS:  # NaN too
        raise BoundError(
            f"{what}: {_num(float(n_steps))} time steps, more than the {MAX_STEPS:_} one series may hold "
            f"(~{8 * float(n_steps) / 2**30:.3g} GiB): check the time step",
            implausible=False,
        )


MAX_MONITOR_POINTS = 1_000_000
"""Most monitor points of the precise heat model in one run (about 0.5 GB of plate state)."""


class BoundError(ValueError):
    """A value outside its bound; ``implausible`` when only the plausible range is left."""

    def __init__(self, message: str, implausible: bool):
        super().__init__(message)
        self.implausible = implausible


def _num(v: float) -> str:
    return f"{v:g}"


def check(
    name: str,
    quantity: str,
    value: float | None,
    allow_implausible: bool = False,
    override: str | None = "--allow-implausible",
) -> None:
    """BoundError naming ``name`` unless ``value`` (None: not given) lies within ``quantity``'s bounds.

    ``override``: the option that lets an implausible value through, named in the refusal (None: the
    input has no such option, e.g. a measured test's attribute).
    """
    if value is None:
        return
    b = BOUNDS[quantity]
    unit = f" {b.unit}" if b.unit else ""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise BoundError(f"{name} {value!r}: expected a finite number{' in ' + b.unit if b.unit else ''}", False)
    lo, hi = b.hard
    if not ((lo <= value) if b.low_included else (lo < value)) or not value < hi:
        if b.low_included:
            side = f"of at least {_num(lo)}{unit}" + ("" if hi == INF else f" and below {_num(hi)}{unit}")
        else:
            side = f"above {_num(lo)}{unit}" if hi == INF else f"between {_num(lo)} and {_num(hi)}{unit} (exclusive)"
        guess = b.high if value >= hi else ""  # at or below a lower hard limit no unit slip explains it
        raise BoundError(
            f"{name} {_num(value)}{unit}: impossible; expected a value {side}"
            + (f" (is it {guess}?)" if guess else ""),
            False,
        )
    plo, phi = b.plausible
    if plo <= value <= phi or allow_implausible:
        return
    guess = b.low if value < plo else b.high
    raise BoundError(
        f"{name} {_num(value)}{unit}: outside the plausible range {_num(plo)} to {_num(phi)}{unit}"
        + (f" (is it {guess}?)" if guess else "")
        + (f"; pass {override} to run it anyway" if override else ""),
        True,
    )


def check_geometry(phi_mm: float | None, Rs_mm: float | None, names: tuple[str, str] = ("--phi", "--Rs")) -> None:
    """BoundError unless the slider fits the plate: diameter phi below the radius Rs (mm).

    A slider as wide as the radius of its plate would cover a quarter of the sphere; DCFP
    bearings have phi / Rs below about 0.2.  ``names``: what the user set for phi and for Rs.
    """
    if phi_mm is None or Rs_mm is None:
        return
    if phi_mm >= Rs_mm:
        raise BoundError(
            f"{names[0]} {_num(phi_mm)} mm is not smaller than the plate radius {_num(Rs_mm)} mm ({names[1]}); "
            "expected a slider diameter well below the plate radius (phi/Rs < 0.2 in DCFP bearings; both in mm)",
            False,
        )


def check_monitor_points(spacing_mm: float, extent_mm: float, two_d: bool, name: str = "--grid-spacing") -> None:
    """BoundError if the precise model's monitor grid would exceed MAX_MONITOR_POINTS."""
    n = int(round(2 * extent_mm / spacing_mm)) + 1
    points = n * n if two_d else n
    if points > MAX_MONITOR_POINTS:
        need = 2 * extent_mm / (math.sqrt(MAX_MONITOR_POINTS) - 1 if two_d else MAX_MONITOR_POINTS - 1)
        raise BoundError(
            f"{name} {_num(spacing_mm)} mm gives {points} monitor points over +-{_num(extent_mm)} mm"
            f"{' in 2D' if two_d else ''}; expected at most {MAX_MONITOR_POINTS} (a spacing of at least "
            f"{need:.3g} mm)",
            False,
        )
