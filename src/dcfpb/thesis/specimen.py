"""The thesis's study bearing (Spec. M and IS-0.075-6-400): the defaults of every bearing model."""

from __future__ import annotations

from dataclasses import dataclass

from .files import path, read_thesis_table

SPECIMEN_CSV = "specimen.csv"


@dataclass(frozen=True)
class Specimen:
    """Spec. M / the base bearing IS-0.075-6-400 as the thesis publishes it (``dcfpb/data/thesis/specimen.csv``).

    phi_mm: slider diameter (mm, Table 2-1 phi400, Table 3-5); Rs_mm: radius of each concave plate
    (mm, section 3.2.1, Table 3-5); mu0: reference friction coefficient of eq 2-7 (section 2.4.2,
    Fig 2-30); mu_n: nominal friction coefficient (section 2.4.4, eq 4-1); pressure_mpa: reference
    pressure of eq 2-7 and of the tests (MPa); T0_c: reference temperature of eq 2-7 (degC).
    """

    phi_mm: float
    Rs_mm: float
    mu0: float
    mu_n: float
    pressure_mpa: float
    T0_c: float


def load_specimen(file=None) -> Specimen:
    """The study bearing from ``specimen.csv`` (rows id, value); ThesisDataError names a missing or bad value."""
    from .files import ThesisDataError

    p = file or path(SPECIMEN_CSV)
    table = read_thesis_table(p, required=("id", "value", "unit"), key="id")
    values = {}
    for name in Specimen.__dataclass_fields__:
        if name not in table:
            raise ThesisDataError(f"{p}: no row {name!r}; expected rows {', '.join(Specimen.__dataclass_fields__)}")
        try:
            values[name] = float(table[name]["value"])
        except ValueError:
            raise ThesisDataError(f"{p}: {name}: {table[name]['value']!r} is not a number") from None
        if not values[name] > 0:
            raise ThesisDataError(f"{p}: {name}: {values[name]!r}, expected a positive number")
    return Specimen(**values)


SPECIMEN = load_specimen()
"""The study bearing; ``dcfpb.bearing.model.BearingModel``'s defaults."""
