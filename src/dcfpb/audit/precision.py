"""The precision of every published number: one declaration for the tables under ``reports/``.

A table column names its quantity and unit last (``d_1d_mm``, ``T_max_C_precise``, ``a_1d_g``,
``Tb_s``, ``E_input_1D_kJ``); the first rule of ``RULES`` whose table and column patterns match
decides how the table writer prints the column and how ``dcfpb.audit.report_check`` compares a fresh
run with the published one. netCDF intermediates keep full float64: only what a person reads is
rounded, and it is rounded to what the quantity carries, not to what float64 happens to hold
(``322.7 mm``, not ``322.68087738689667``), so the published text does not depend on the CPU or
library build that computed it.

Comparison (``Precision.tolerance``): two printed values agree when they differ by at most one
unit of the last digit the precision keeps (a rounding that can go either way on another machine)
or, for optimiser outputs, by the stated relative/absolute tolerance. Identifiers, counts and grid
cells (``exact``) must print the same text.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = [
    "Precision",
    "RULES",
    "cell_columns",
    "format_cell",
    "format_number",
    "precision_for",
    "published_frame",
    "published_json",
    "significant_digits",
]


@dataclass(frozen=True)
class Precision:
    """How a quantity is printed and compared.

    ``decimals``: fixed places in the column's unit (0.1 mm -> 1); ``sig``: significant digits;
    ``integer``: printed without a fraction; ``exact``: any change fails the check (counts,
    identifiers, grid cells such as an optimum's mu_n and Tb); ``rel_tol``/``abs_tol``: the
    agreement an optimiser's tolerance supports, used instead of the last-digit rule when larger.
    """

    quantity: str
    decimals: int | None = None
    sig: int | None = None
    integer: bool = False
    exact: bool = False
    rel_tol: float = 0.0
    abs_tol: float = 0.0

    def places(self, value: float) -> int:
        """Decimal places printed for ``value`` (negative: rounded to tens, hundreds, ...)."""
        if self.integer:
            return 0
        if self.decimals is not None:
            return self.decimals
        if value == 0 or not math.isfinite(value):
            return max((self.sig or 1) - 1, 1)
        return (self.sig or 4) - 1 - math.floor(math.log10(abs(value)))

    def format(self, value: float) -> str:
        """``value`` as published: rounded to its places, trailing zeros of the fraction dropped."""
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return ""
        value = float(value)
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        d = self.places(value)
        x = round(value, d)
        if d <= 0:
            return str(int(x)) if abs(x) < 1e16 else f"{x:.{max(self.sig or 4, 1) - 1}e}"
        text = f"{x:.{d}f}".rstrip("0")
        text = text + "0" if text.endswith(".") else text
        return "0.0" if text in ("-0.0", "-0") else text

    def tolerance(self, a: float, b: float) -> float:
        """Largest |a - b| of two printed values that still agree (0 for an exact quantity)."""
        if self.exact:
            return 0.0
        unit = 10.0 ** -self.places(max(abs(a), abs(b)))
        return max(unit, self.rel_tol * max(abs(a), abs(b)), self.abs_tol) * (1 + 1e-9)


LENGTH = Precision("length, mm (0.1 mm)", decimals=1)
VELOCITY = Precision("velocity, mm/s (0.1 mm/s)", decimals=1)
TEMPERATURE = Precision("temperature, degC (0.1 degC)", decimals=1)
TIME = Precision("time or period, s (1 ms)", decimals=3)
ACCELERATION = Precision("acceleration, g (4 significant digits)", sig=4)
FRICTION = Precision("friction coefficient (4 significant digits)", sig=4)
RATIO = Precision("ratio or dimensionless factor (4 significant digits)", sig=4)
PERCENT = Precision("percentage (3 significant digits)", sig=3)
GAP = Precision("relative gap (3 significant digits)", sig=3)
PHYSICAL = Precision("energy, area, distance, pressure (4 significant digits)", sig=4)
THESIS = Precision("value as the thesis prints it (up to 6 significant digits)", sig=6)
COUNT = Precision("count or identifier", integer=True, exact=True)
GRID_CELL = Precision("grid value of the study (a changed cell fails)", sig=4, exact=True)
# Nelder-Mead / bounded scalar searches of the diagnosis stop at xatol = 1e-3 .. 2e-3 of a
# parameter's range; a different machine's rounding can end the search elsewhere inside that box
# (6.5e-3 relative was seen on one CPU), so such values are printed with 3 digits and agree within
# 2 % or 0.01 absolute (for fractions such as a shrinkage near zero).
OPTIMISED = Precision(
    "value found by an optimiser (3 significant digits; 2 % or 0.01)", sig=3, rel_tol=0.02, abs_tol=0.01
)
# The residual displacement of a sliding bearing is where a stick-slip history ends: moving every
# acceleration of the records by one unit in the last place (``dcfpb.audit.machine --perturb``) moved
# one record's residual of the code-check suite from 57.0 to 46.8 mm (18 %), the suite mean 4.3 %, and
# another CPU (Zen 3 against Zen 5) the mean 1.5 %; the peak displacements moved 0.03 %.  So a residual
# is printed with 2 digits and agrees within 20 % or 1 mm.
RESIDUAL = Precision(
    "residual displacement, mm (path-sensitive: 2 significant digits; 20 % or 1 mm)", sig=2, rel_tol=0.2, abs_tol=1.0
)
DEFAULT = RATIO

_THESIS_VALUE = r"(^|_)(thesis|listed)(?!_mu0)(_|$)"  # a thesis value, not "computed with the thesis's mu0"

# (table-name pattern or None for any table, column-name pattern, precision); first match wins.
# The table name is the output's file name without suffix (``table_4-10``, ``bench``).
RULES: tuple[tuple[str | None, str, Precision], ...] = (
    (r"^(bench|diagnosis_bench_.*|lab_diagnosis)$", r"(shrink|gap_before|params|correction)|^$", OPTIMISED),
    (None, r"^(rsn|RSN|case|n|count|planted_rank)$|^n_|_count$|^n_strong_windows", COUNT),
    (None, r"_pct(_|$)", PERCENT),
    (None, r"^(relative_gap|rel_error)$|(^|_)gap(_(constant|precise|simplified))?$|^gap_", GAP),
    (None, r"^extra_travel_", RATIO),  # derived from the listed values, not one of them
    (None, _THESIS_VALUE, THESIS),
    (None, r"^mu_n_T05", FRICTION),
    (None, r"^(Tb_s|phi_mm|mu_n|mu_n_(thesis_mu0|calibrated_mu0|grid|fine|selected)(_.*)?)$", GRID_CELL),
    (None, r"(^|_)residual(_|\b)", RESIDUAL),
    (None, r"_mm_s(_|$)", VELOCITY),
    (None, r"_mm(_|$)", LENGTH),
    (None, r"_(C|c|degC)(_|$)|^T_T05", TEMPERATURE),
    (None, r"_s(_|$)", TIME),
    (None, r"_g(_|$)", ACCELERATION),
    (None, r"_(kJ|J|m2|km|m|m_s|mpa|MPa|kN|N)(_|$)", PHYSICAL),
    (None, r"^mu", FRICTION),
)


def precision_for(column: str | None, table: str | None = None) -> Precision:
    """The precision of ``column`` in the table named ``table`` (``DEFAULT`` when no rule matches)."""
    col = "" if column is None else str(column)
    for table_pat, col_pat, prec in RULES:
        if table_pat is not None and (table is None or not re.search(table_pat, table)):
            continue
        if re.search(col_pat, col):
            return prec
    return DEFAULT


def free_text_precision(table: str | None) -> Precision | None:
    """The tolerance of the decimals in a report's free text, where a rule of that table declares one.

    A rule whose column pattern matches the empty name speaks for the text outside its tables
    (e.g. the benchmark's rates, means of optimiser outputs); elsewhere free text has none.
    """
    if table is None:
        return None
    for table_pat, col_pat, prec in RULES:
        if table_pat is not None and re.search(table_pat, table) and re.search(col_pat, ""):
            return prec
    return None


def format_number(value: Any, column: str | None, table: str | None = None) -> str:
    """A number of ``column`` as the table writer prints it."""
    return precision_for(column, table).format(value)


def format_cell(value: Any, column: str | None, table: str | None = None) -> str:
    """Any cell as published: floats at their column's precision (inside dicts/lists too), text as is."""
    if _missing(value):
        return ""
    if hasattr(value, "item") and not isinstance(value, (str, bytes)) and getattr(value, "ndim", 0) == 0:
        value = value.item()
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return format_number(value, column, table)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, Mapping):
        inner = ", ".join(f"{k!r}: {_inner(v, str(k), column, table)}" for k, v in value.items())
        return "{" + inner + "}"
    if isinstance(value, (list, tuple)):
        inner = ", ".join(_inner(v, column, column, table) for v in value)
        return (
            ("[" + inner + "]") if isinstance(value, list) else ("(" + inner + ("," if len(value) == 1 else "") + ")")
        )
    return str(value)


def _missing(v: Any) -> bool:
    """None, NaN, pd.NA or NaT: a scalar published as an empty cell."""
    if v is None:
        return True
    if isinstance(v, (str, bytes, Mapping, list, tuple)):
        return False
    try:
        import pandas as pd

        return bool(pd.isna(v))
    except (TypeError, ValueError):
        return False


def _inner(v: Any, key: str | None, column: str | None, table: str | None) -> str:
    """A value inside a dict/list cell: the cell's column decides when it is an optimiser's output."""
    if isinstance(v, str):
        return repr(v)
    prec = precision_for(column, table)
    if isinstance(v, float) and prec is DEFAULT:
        prec = precision_for(key, table)
    if isinstance(v, float):
        return prec.format(v)
    return format_cell(v, column, table)


def cell_columns(header, row) -> list[str]:
    """The column each cell of ``row`` is published under: its header's, except in a long table (columns
    ``quantity`` and ``value``), where the value takes the precision of its row's quantity
    (``residual_lower_mm``, ``mu_upper``).  A row whose length differs from the header's keeps the header."""
    names = [str(h) for h in header]
    if "quantity" in names and "value" in names and len(row) == len(names):
        names[names.index("value")] = str(row[names.index("quantity")])
    return names


def published_frame(df, table: str | None = None):
    """``df`` as text at the published precision: every cell a string ('' for a missing value)."""
    import pandas as pd

    frame = df.reset_index() if any(n is not None for n in df.index.names) else df
    header = [str(c) for c in frame.columns]
    rows = [
        [format_cell(v, c, table) for v, c in zip(row, cell_columns(header, row), strict=True)]
        for row in frame.itertuples(index=False, name=None)
    ]
    return pd.DataFrame(rows, columns=frame.columns, index=frame.index, dtype=object)


def significant_digits(token: str) -> int:
    """Significant digits a printed number shows (trailing zeros of an integer do not count)."""
    t = token.lstrip("+-").lower().split("e")[0]
    if "." in t:
        digits = t.replace(".", "").lstrip("0")
        return len(digits) if digits else 1
    return len(t.strip("0")) or 1


def published_json(obj: Any, table: str | None = None, key: str | None = None) -> Any:
    """``obj`` (dicts, lists, numbers) with each float rounded to the precision of its key, for JSON."""
    if isinstance(obj, Mapping):
        return {k: published_json(v, table, str(k)) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [published_json(v, table, key) for v in obj]
    if isinstance(obj, float) and not isinstance(obj, bool) and math.isfinite(obj):
        prec = precision_for(key, table)
        return round(obj, prec.places(obj))
    return obj
