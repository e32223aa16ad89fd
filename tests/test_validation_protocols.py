"""Laboratory test protocols against Tables 2-2 / 2-3 (period, amplitude, speed, cycles, travel)."""

import math

import numpy as np
import pytest

from dcfpb import thesis
from dcfpb.bearing.protocols import (
    accumulated_displacement_mm,
    lab_protocol,
    protocol_period_s,
    protocol_properties,
    protocol_zero_points,
)
from dcfpb.thesis.lab_tests import (
    ValidationInputError,
    initial_temperature,
    load_asce_tests,
    load_dependency_tests,
    load_specimens,
)
from dcfpb.validation.runs import Friction, run_lab_sequence, zero_point_steps
from dcfpb.validation.stage import protocol_table

DT = 0.0025
DEP = load_dependency_tests()
ASCE = load_asce_tests()


def test_tables_have_the_thesis_tests():
    assert [t.test for t in DEP] == [f"T{i:02d}" for i in range(1, 12)]
    assert [t.test for t in ASCE] == [f"T{i:02d}" for i in range(1, 12)] + ["T12a", "T12b", "T12c", "T13"]
    assert set(load_specimens()) == {"phi200", "phi300", "phi400"}
    assert all(t.amplitude_mm == 200 and t.cycles == 4 for t in DEP)


@pytest.mark.parametrize("test", DEP, ids=lambda t: t.test)
def test_dependency_protocol_matches_table_2_2(test):
    t, u = lab_protocol(test, DT)
    p = protocol_properties(t, u)
    assert p["amplitude_mm"] == pytest.approx(test.amplitude_mm, rel=1e-4)
    assert p["peak_velocity_mm_s"] == pytest.approx(test.velocity_mm_s, rel=1e-3)
    assert p["period_s"] == pytest.approx(test.period_s, abs=0.006)  # listed to 2 decimals
    assert p["cycles"] == pytest.approx(test.cycles, rel=1e-3)


@pytest.mark.parametrize("test", ASCE, ids=lambda t: t.test)
def test_asce_protocol_matches_table_2_3(test):
    t, u = lab_protocol(test, DT)
    p = protocol_properties(t, u)
    assert p["amplitude_mm"] == pytest.approx(test.amplitude_mm, rel=1e-4)
    assert p["peak_velocity_mm_s"] == pytest.approx(test.velocity_mm_s, rel=1e-3)
    # the listed 4.26 s disagrees with 2 pi A / v = 4.293 s of the listed velocities by < 1 %
    assert p["period_s"] == pytest.approx(test.period_s, rel=0.01)
    assert p["cycles"] == pytest.approx(test.cycles, rel=1e-3)
    assert accumulated_displacement_mm(u) == pytest.approx(4 * test.amplitude_mm * test.cycles, rel=1e-3)


def test_asce_accumulated_displacement_column():
    df = protocol_table("2-3")
    listed = df["accumulated_listed_m"].to_numpy()
    assert np.all(np.diff(listed) > 0)
    expected_total = sum(4 * t.amplitude_mm * t.cycles for t in ASCE) / 1000.0
    assert df["accumulated_protocol_m"].iloc[-1] == pytest.approx(expected_total, rel=1e-3)
    # every listed increment = sine travel 4 A n + a start-up travel of 2-2.5 A per test
    extra = df["extra_travel_listed_per_amplitude"].to_numpy()
    assert np.all((extra > 1.5) & (extra < 3.0)), extra


def test_zero_points_are_at_zero_displacement_and_peak_speed():
    t05 = next(t for t in DEP if t.test == "T05")
    _, u = lab_protocol(t05, DT)
    pts = protocol_zero_points(t05)
    assert list(pts) == list("abcdefg")
    assert pts["e"] == pytest.approx(2.5 * protocol_period_s(t05)) and pts["f"] == pytest.approx(
        3 * protocol_period_s(t05)
    )
    steps = zero_point_steps(protocol_period_s(t05), t05.cycles, DT)
    assert np.abs(u[steps]).max() < 400.0 * DT  # within one step of travel at v_max
    v = np.gradient(u, DT)
    assert np.abs(v[steps]) == pytest.approx(np.full(steps.size, 400.0), rel=1e-3)


def test_sequence_tracks_accumulated_displacement_and_constant_mu():
    tests = [t for t in ASCE if t.test in ("T02", "T03")]
    out = list(run_lab_sequence(tests, "phi200", 200.0, "constant", Friction(0.075, 0.043), dt_s=0.005))
    assert [o[1]["test"] for o in out] == ["T02", "T03"]
    travel = [4 * t.amplitude_mm * t.cycles / 1000 for t in tests]
    assert out[0][1]["accumulated_model_m"] == pytest.approx(travel[0], rel=1e-3)
    assert out[1][1]["accumulated_model_m"] == pytest.approx(sum(travel), rel=1e-3)
    ds, info = out[1]
    assert np.allclose(info["point_mu"], 0.043)
    # energy of a rigid-plastic loop: 4 mu N A per cycle (elastic spring kf makes it slightly smaller)
    n_load = 60.0 * math.pi * 200.0**2 / 4
    e_expected = 4 * 0.043 * n_load * 100.0 * 3 / 1000.0
    assert info["E_diss_J"] == pytest.approx(e_expected, rel=0.01)


def test_hotter_at_higher_velocity():
    tests = [t for t in DEP if t.test in ("T03", "T05", "T07")]
    temps = [
        info["point_T_C"][3]
        for _, info in run_lab_sequence(tests, "phi400", 400.0, "simplified", Friction(0.075, 0.043), dt_s=0.005)
    ]
    assert temps[0] < temps[1] < temps[2]


def test_initial_temperature_policy():
    t02 = DEP[1]
    assert initial_temperature(t02, "phi200") == (21.42, "Table 2-2 T0 (phi200), measured")
    T0, how = initial_temperature(t02, "phi400")
    assert T0 == 21.42 and "reused" in how
    assert initial_temperature(t02, "phi400", 20)[0] == 20.0
    with pytest.raises(ValidationInputError, match="T0_policy"):
        initial_temperature(t02, "phi400", "warm")


def test_bad_table_names_file_and_field(tmp_path):
    for name in ("thesis_table_2-1.csv", "thesis_table_2-2.csv"):
        (tmp_path / name).write_text(thesis.path(name).read_text(encoding="utf-8"), encoding="utf-8")
    bad = thesis.path("thesis_table_2-2.csv").read_text(encoding="utf-8").replace(",62.83,4,19.81", ",62.83,four,19.81")
    (tmp_path / "thesis_table_2-2.csv").write_text(bad, encoding="utf-8")
    with pytest.raises(ValidationInputError, match=r"thesis_table_2-2.csv: line 2, field 'cycles'"):
        load_dependency_tests(tmp_path)
    (tmp_path / "thesis_table_2-2.csv").write_text("test,pressure_mpa\nT01,60\n", encoding="utf-8")
    with pytest.raises(ValidationInputError, match="missing column"):
        load_dependency_tests(tmp_path)
    with pytest.raises(ValidationInputError, match="file not found"):
        load_asce_tests(tmp_path)
