"""The thesis's published values are data (dcfpb.thesis), never typed into src/; T05 has one implementation."""

from __future__ import annotations

import csv
import io
import math
import re
import tokenize
from decimal import Decimal
from pathlib import Path

import pytest

from dcfpb import thesis
from dcfpb.bearing.model import BearingModel
from dcfpb.thesis.tables import table_4_8, table_4_10

SRC = Path(__file__).resolve().parents[1] / "src" / "dcfpb"

SPECIMEN_LITERALS = (4500.0, 0.075, 0.043, 0.013)
"""Rs (mm), mu0 and mu_n of Spec. M (dcfpb.thesis.SPECIMEN, specimen.csv) and mu_n = mu0 of Spec. L
(thesis_validation_values.csv): published with fewer than 3 significant digits, scanned by name."""

ALLOWED_DIRS = ("thesis",)
"""Where a thesis number may be written in code: the thesis package (it holds none today; the
model defaults of dcfpb.bearing.model and dcfpb.bearing.constants are bound to SPECIMEN)."""

COINCIDENCES = {
    ("decomposition/figures.py", 1.08): "axis head-room factor of a 1:1 plot",
    ("decomposition/figures.py", 1.02): "upper y limit of a cumulative-probability axis",
    ("lab/rig.py", 1.25): "ratio of the synthetic rig's two vertical frequencies",
}
"""Numbers in code equal to a published value by chance (not that value): (file, number) -> what it is."""

TEXT_COLUMNS = {"note", "source", "meaning", "reference", "section", "figure", "quantity", "specimen", "test", "point"}


def _significant_digits(text: str) -> int:
    return len(Decimal(text).normalize().as_tuple().digits)


def published_numbers(data_dir: Path = thesis.DATA_DIR, min_digits: int = 3) -> dict[float, str]:
    """Published numbers of ``min_digits`` or more significant digits -> where they are printed.

    The record tables (``thesis_table_*``: event metadata) are left out.  By default only distinctive
    numbers: shorter ones (0.05, 1.1, 20) are too common in code to be told apart from a thesis value,
    unless bound to a thesis quantity's name (``values_bound_to_quantities``).
    """
    out: dict[float, str] = {}
    for f in sorted(data_dir.glob("*.csv")):
        if f.name.startswith("thesis_table_"):
            continue
        for row in csv.DictReader(open(f, encoding="utf-8")):
            for col, text in row.items():
                text = (text or "").strip()
                if col in TEXT_COLUMNS or not re.fullmatch(r"-?\d+(\.\d+)?", text):
                    continue
                if _significant_digits(text) >= min_digits:
                    out.setdefault(float(text), f"{f.name} ({col})")
    return out


def number_literals(root: Path):
    """(file relative to ``root``, token, value, the token's line) of every numeric literal of the library's
    code outside ALLOWED_DIRS.  Only NUMBER tokens: a value quoted in a docstring, comment or message is
    documentation."""
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if rel.split("/")[0] in ALLOWED_DIRS:
            continue
        text = path.read_text(encoding="utf-8")
        lines = text.splitlines()
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type != tokenize.NUMBER:
                continue
            try:
                x = float(tok.string.replace("_", ""))
            except ValueError:  # complex or hex literal
                continue
            yield rel, tok, x, lines[tok.start[0] - 1]


def with_specimen_literals(numbers: dict[float, str]) -> dict[float, str]:
    """``numbers`` and the short Spec. M/L values (SPECIMEN_LITERALS), each -> where it is published."""
    return {**{v: "dcfpb.thesis.SPECIMEN / validation values" for v in SPECIMEN_LITERALS}, **numbers}


def typed_in_values(root: Path, numbers: dict[float, str]) -> list[str]:
    """'file:line: literal (where the thesis prints it)' for every numeric literal of a thesis value."""
    wanted = with_specimen_literals(numbers)
    return [
        f"{rel}:{tok.start[0]}: {tok.string} ({wanted[x]})"
        for rel, tok, x, _ in number_literals(root)
        if x in wanted and (rel, x) not in COINCIDENCES
    ]


QUANTITY_NAMES = ("mu0", "mu_n", "Rs_mm", "phi_mm", "Tb_s", "T0_c", "pressure_mpa", "pgv_mm_s")
"""Names of thesis quantities: a literal bound to one of them is read as that quantity, however short."""

_BOUND_TO = re.compile(r"\b(" + "|".join(QUANTITY_NAMES) + r")\s*(?::[^=,()]*)?=\s*\(?$")


def values_bound_to_quantities(root: Path, numbers) -> list[str]:
    """'file:line: name = literal' where a literal equal to a thesis number is bound to a thesis quantity's
    name (an assignment, a default or a keyword argument): 2-digit values too (mu_n 0.045, Tb 6)."""
    hits = []
    for rel, tok, x, line in number_literals(root):
        m = _BOUND_TO.search(line[: tok.start[1]])
        if m and x in numbers:
            hits.append(f"{rel}:{tok.start[0]}: {m.group(1)} = {tok.string}")
    return hits


def test_no_thesis_quantity_takes_a_typed_in_thesis_value():
    hits = values_bound_to_quantities(SRC, published_numbers(min_digits=1))
    assert not hits, "thesis values bound to thesis quantities in code (read them from the data):\n" + "\n".join(hits)


def test_the_quantity_scan_finds_short_values_by_their_name(tmp_path):
    (tmp_path / "stage.py").write_text(
        "def run(mu_n: float = 0.045, Tb_s=6.0, n=6.0):\n"
        "    return bearing(phi_mm=100.0, dt=0.01)\n"
        "SCALE = 0.045  # not a thesis quantity by name\n",
        encoding="utf-8",
    )
    hits = values_bound_to_quantities(tmp_path, published_numbers(min_digits=1))
    assert [h.split(": ", 1)[1] for h in hits] == ["mu_n = 0.045", "Tb_s = 6.0", "phi_mm = 100.0"]


def test_no_thesis_value_is_typed_into_the_library():
    hits = typed_in_values(SRC, published_numbers())
    assert not hits, "thesis values typed into code (read them through dcfpb.thesis):\n" + "\n".join(hits)


def test_the_scan_finds_a_typed_in_value_and_ignores_quoted_ones(tmp_path):
    (tmp_path / "stage.py").write_text(
        '"""Spec. M: Rs 4500 mm, mu0 0.075 (quoted: documentation)."""\n'
        "RS_MM = 4500.0  # a typed-in specimen value\n"
        "RATIO = 1.29\n"
        "OTHER = 1.2900001\n"
        'NOTE = "d2D/d1D 1.29"  # 1.29 in a comment\n',
        encoding="utf-8",
    )
    (tmp_path / "thesis").mkdir()
    (tmp_path / "thesis" / "home.py").write_text("RS_MM = 4500.0\n", encoding="utf-8")
    hits = typed_in_values(tmp_path, published_numbers())
    assert [h.split(" (")[0] for h in hits] == ["stage.py:2: 4500.0", "stage.py:3: 1.29"]
    assert "table_4-10.csv" in hits[1] or "sections_3-5_3-6.csv" in hits[1]


def test_coincidences_are_still_there():
    """A listed coincidence that is gone from the code must leave the list (it would hide a value)."""
    for (rel, x), _ in COINCIDENCES.items():
        numbers = {
            float(t.string)
            for t in tokenize.generate_tokens(io.StringIO((SRC / rel).read_text(encoding="utf-8")).readline)
            if t.type == tokenize.NUMBER and re.fullmatch(r"[\d.]+", t.string)
        }
        assert x in numbers, f"{rel}: {x} is no longer in the code; remove it from COINCIDENCES"


def test_model_defaults_are_the_specimen_and_agree_with_the_other_files():
    s = thesis.SPECIMEN
    b = BearingModel()
    assert (b.phi_mm, b.Rs_mm, b.mu0, b.pressure_mpa, b.T0_c) == (s.phi_mm, s.Rs_mm, s.mu0, s.pressure_mpa, s.T0_c)
    # the same published values in the validation values and the mu_n -> mu0 points
    assert s.mu0 == thesis.value("validation", "mu0_spec_m") and s.mu_n == thesis.value("validation", "mu_n_spec_m")
    phi400 = [r for r in thesis.rows("4-9") if float(r["phi_mm"]) == s.phi_mm]
    assert [(float(r["mu_n"]), float(r["mu0"])) for r in phi400] == [(s.mu_n, s.mu0)]
    t05 = thesis.rows("2-2", key="test")["T05"]
    assert float(t05["pressure_mpa"]) == s.pressure_mpa


def test_table_4_8_is_eq_4_2_with_the_thesis_g():
    """Table 4-8: Rs = g (Tb / 2 pi)^2 / 2 with g = 9800 mm/s^2, limit = 15 % of 2 Rs, printed to the mm."""
    rows = table_4_8()
    assert sorted(rows) == list(range(3, 10))
    for tb, (rs, limit) in rows.items():
        assert abs(rs - 9800.0 * (tb / (2 * math.pi)) ** 2 / 2) < 1.0
        assert abs(limit - 0.15 * 2 * rs) < 1.0


def test_table_4_10_rows_and_printed_gaps():
    cols = ("mu_n", "d_1d_mm", "a_1d_g", "d2d_d1d", "a2d_a1d", "dtxy_d1d", "atxy_a1d")
    t = table_4_10(cols)
    assert sorted(t) == ["LD", "NF65", "NF70", "NF75", "SD"]
    assert all(sorted(by_tb) == [3, 6, 9] for by_tb in t.values())
    assert t["LD"][6] is None and t["LD"][9] is None
    for cls, by_tb in t.items():
        rows = [by_tb[tb] for tb in (3, 6, 9) if by_tb[tb] is not None]
        # as printed: a longer period takes a lower optimum mu_n, and adding C2 never lowers the mean d
        assert all(a[0] > b[0] for a, b in zip(rows, rows[1:], strict=False)), cls
        assert all(0 < r[0] < 0.2 and r[3] >= 1.0 for r in rows), cls
    assert thesis.table("4-10").shape[0] == 15


def test_accessors_name_the_file_and_what_was_expected(tmp_path):
    with pytest.raises(thesis.ThesisDataError, match=r"section_2-5.csv: no value 'nope'; expected one of"):
        thesis.value("section_2-5", "nope")
    with pytest.raises(thesis.ThesisDataError, match=r"thesis table '9-9': not published data here"):
        thesis.table("9-9")
    bad = tmp_path / "t.csv"
    bad.write_text("abv,rsn\nKNA,1111\nKNA,1112\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"t.csv: line 3, field 'abv': 'KNA' empty or repeated"):
        thesis.read_thesis_table(bad, key="abv")
    with pytest.raises(KeyError, match="t.csv: missing column"):
        thesis.read_thesis_table(bad, required=("abv", "pgv_m_s"), error=KeyError)
    with pytest.raises(thesis.ThesisDataError, match="nope.csv: file not found"):
        thesis.read_thesis_table(tmp_path / "nope.csv")


def test_specimen_file_is_checked(tmp_path):
    f = tmp_path / "specimen.csv"
    f.write_text("id,value,unit\nphi_mm,400,mm\nRs_mm,-1,mm\n", encoding="utf-8")
    with pytest.raises(thesis.ThesisDataError, match="Rs_mm: -1.0, expected a positive number"):
        thesis.load_specimen(f)
    f.write_text("id,value,unit\nphi_mm,400,mm\n", encoding="utf-8")
    with pytest.raises(thesis.ThesisDataError, match="no row 'Rs_mm'"):
        thesis.load_specimen(f)


def test_one_t05_protocol_read_from_table_2_2():
    from dcfpb.bearing import calibration
    from dcfpb.bearing.t05 import mu_at_points, t05_protocol

    p = t05_protocol()
    row = thesis.rows("2-2", key="test")["T05"]
    assert (p.amplitude_mm, p.velocity_mm_s, p.cycles) == tuple(
        float(row[k]) for k in ("amplitude_mm", "velocity_mm_s", "cycles")
    )
    assert math.isclose(p.period_s, 2 * math.pi * p.amplitude_mm / p.velocity_mm_s)
    times = p.point_times_s()
    assert math.isclose(times["e"], 2.5 * p.period_s) and math.isclose(times["f"], 3.0 * p.period_s)
    assert calibration.mu_at_points is mu_at_points  # the calibration's is this one


def test_mu_at_points_is_mu0_for_constant_friction_and_ignores_the_bearing_pressure():
    from dcfpb.bearing.t05 import mu_at_points

    const = mu_at_points(BearingModel(model="constant", mu0=0.05), ("e", "f"))
    assert const == pytest.approx({"e": 0.05, "f": 0.05}, rel=1e-12)
    # mu_n is defined at the T05 pressure of Table 2-2, whatever pressure the bearing carries
    assert mu_at_points(BearingModel(pressure_mpa=30.0)) == mu_at_points(BearingModel())


def test_rules_that_read_thesis_values_rerun_when_a_value_changes(tmp_path, monkeypatch):
    """The code version of a rule covers the thesis's package data when its code reads dcfpb.thesis."""
    from dcfpb.audit import code_hash

    files, _ = code_hash.module_closure("dcfpb.thesis")
    assert thesis.path("specimen.csv") in code_hash.data_files(files)
    assert code_hash.data_files(code_hash.module_closure("dcfpb.bearing.friction")[0]) == []  # reads no thesis value
    value_file = tmp_path / "table_4-10.csv"
    monkeypatch.setattr(code_hash, "data_files", lambda files: [value_file])
    value_file.write_text("class,Tb_s,mu_n\nNF65,3,0.09\n", encoding="utf-8")
    before = code_hash.code_version("dcfpb.thesis")
    value_file.write_text("class,Tb_s,mu_n\nNF65,3,0.08\n", encoding="utf-8")
    assert code_hash.code_version("dcfpb.thesis") != before


def test_the_thesis_numbers_in_the_default_config_are_the_thesis_data():
    """config/config.yaml types Spec. M and Spec. L values in for readability: each must equal the thesis data."""
    import yaml

    cfg = yaml.safe_load((SRC.parents[1] / "config" / "config.yaml").read_text(encoding="utf-8"))
    s = thesis.SPECIMEN
    model = cfg["model"]
    assert (model["phi_mm"], model["Rs_mm"], model["mu0"], model["pressure_mpa"], model["T0_c"]) == (
        s.phi_mm,
        s.Rs_mm,
        s.mu0,
        s.pressure_mpa,
        s.T0_c,
    )
    v = cfg["validation"]
    for spec in ("m", "l"):
        got = v[f"spec_{spec}"]
        assert got["mu0"] == thesis.value("validation", f"mu0_spec_{spec}"), spec
        assert got["mu_n"] == thesis.value("validation", f"mu_n_spec_{spec}"), spec
        assert got["phi_mm"] == s.phi_mm, spec  # Spec. L's slider is taken as Spec. M's (assumed, see config)
    assert cfg["decomposition"]["mu_n"] == s.mu_n
    bis = cfg["decomposition"]["database"]["bis"]  # Table 3-5 varies one parameter around Spec. M
    assert (bis["mu0"][1], bis["Rs_mm"][1], bis["phi_mm"][1]) == (s.mu0, s.Rs_mm, s.phi_mm)
    assert cfg["diagnosis"]["baseline"]["mu0"] == s.mu0


CONFIG_THESIS_KEYS = {
    "model.Rs_mm",
    "model.mu0",
    "validation.spec_m.mu0",
    "validation.spec_m.mu_n",
    "validation.spec_l.mu0",
    "validation.spec_l.mu_n",
    "decomposition.mu_n",
    "decomposition.database.bis.mu0.1",
    "decomposition.database.bis.Rs_mm.1",
    "diagnosis.baseline.mu0",
}
"""Keys of config/*.yaml where a thesis value is typed for readability; the test above ties each to the data."""


def config_thesis_values(path: Path, numbers: dict[float, str]) -> dict[str, str]:
    """Dotted key (list items by index) -> where the thesis prints it, for every number of ``path`` that is a
    published value (3+ significant digits, or a Spec. M/L value)."""
    import yaml

    wanted = with_specimen_literals(numbers)
    out: dict[str, str] = {}

    def walk(node, key):
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else None
        if items is not None:
            for k, v in items:
                walk(v, f"{key}.{k}" if key else str(k))
        elif isinstance(node, int | float) and not isinstance(node, bool) and float(node) in wanted:
            out[key] = wanted[float(node)]

    walk(yaml.safe_load(path.read_text(encoding="utf-8")), "")
    return out


def test_a_thesis_value_in_a_config_is_one_the_data_ties():
    numbers = published_numbers()
    for path in sorted((SRC.parents[1] / "config").glob("*.yaml")):
        found = config_thesis_values(path, numbers)
        untied = {k: v for k, v in found.items() if path.name != "config.yaml" or k not in CONFIG_THESIS_KEYS}
        assert not untied, f"{path.name}: thesis values typed in (tie them to dcfpb.thesis in a test): {untied}"


def test_the_config_scan_finds_a_planted_thesis_value(tmp_path):
    (tmp_path / "c.yaml").write_text("spectra:\n  Tb_s: [2, 4]\n  extra: {Rs: [1000, 4500.0]}\n  dt_s: 0.01\n")
    assert list(config_thesis_values(tmp_path / "c.yaml", published_numbers())) == ["spectra.extra.Rs.1"]
