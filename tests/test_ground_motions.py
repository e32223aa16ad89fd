"""Ground-motion stage on the embedded FEMA P695 set: classes, peak values, orbit factor C, scaling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dcfpb.bearing.constants import G_MM_S2
from dcfpb.bearing.intensity import displacement_mm, peak_values, velocity_mm_s
from dcfpb.ground_motions import classify, load_record, orbit_shape_factor, resample, scale_to_pgv
from dcfpb.ground_motions.catalogue import catalogue_rows
from dcfpb.ground_motions.config import DEFAULT_CONFIG, merge_config
from dcfpb.ground_motions.record import embedded_catalogue

CFG = merge_config(None)


@pytest.fixture(scope="module")
def rows():
    return catalogue_rows(embedded_catalogue())


def test_embedded_set_has_50_pairs_and_counts_per_class(rows):
    counts = {}
    for r in rows:
        counts[r["class"]] = counts.get(r["class"], 0) + 1
    assert len(rows) == 50
    assert counts == {"NF65": 20, "NF70": 5, "NF75": 8, "SD": 16, None: 1}
    assert [r["rsn"] for r in rows if r["class"] is None] == [68]  # PGV-C1 189 mm/s < 200


def _thesis_class(M, rjb, pgv):
    """The thesis rules written out by hand (3.7.1, 4.2), independent of the config machinery."""
    if not (M >= 6.5 and pgv >= 200.0):
        return None
    if rjb > 30.0:
        return "LD"
    if rjb > 10.0:
        return "SD"
    return "NF65" if M < 7.0 else "NF70" if M < 7.5 else "NF75" if M < 8.0 else None


def test_every_class_follows_from_metadata(rows):
    for r in rows:
        assert r["class"] == _thesis_class(r["M"], r["Rjb_km"], r["pgv_c1_mm_s"]), r["rsn"]
        assert r["passes_filters"] == (r["class"] is not None)


def test_secondary_groupings(rows):
    by = {r["rsn"]: r for r in rows}
    assert by[292]["fault_class"] == "N" and by[1111]["fault_class"] == "SS" and by[960]["fault_class"] == "R"
    assert by[292]["nehrp_class"] == "A/B" and by[1111]["nehrp_class"] == "C" and by[960]["nehrp_class"] == "D"
    for r in rows:  # NEHRP from Vs30 agrees with the class FEMA gives
        assert r["nehrp_class"].replace("A/B", "B") == r["nehrp_source"], r["rsn"]


@pytest.mark.parametrize(
    "M,rjb,expected",
    [
        (7.0, 5.0, "NF70"),  # boundary magnitude -> upper band (Table 4-3 lists M 7.0 as NF70)
        (6.99, 5.0, "NF65"),
        (7.5, 0.0, "NF75"),
        (6.9, 10.0, "NF65"),  # Rjb <= 10 km is NF
        (6.9, 30.0, "SD"),  # 10 < Rjb <= 30 km is SD
        (6.9, 30.01, "LD"),
        (8.0, 5.0, None),  # NF but outside every NF magnitude band
        (6.49, 5.0, None),  # M filter
    ],
)
def test_boundary_rule(M, rjb, expected):
    out = classify(M, rjb, 500.0, 400.0, "strike slip", CFG)
    assert out["class"] == expected, out["class_reason"]


def test_pgv_filter_is_inclusive_and_boundaries_come_from_config():
    assert classify(7.0, 5.0, 200.0, 400.0, "Reverse Oblique", CFG)["class"] == "NF70"
    cfg = merge_config(
        {
            "filters": {"pgv_c1_min_mm_s": 300.0},
            "distance_classes": {
                "closed": "right",
                "bands": {"NF": [None, 15.0], "SD": [15.0, 30.0], "LD": [30.0, None]},
            },
        }
    )
    assert classify(7.0, 12.0, 250.0, 400.0, "thrust", cfg)["class"] is None
    assert classify(7.0, 12.0, 350.0, 400.0, "thrust", cfg)["class"] == "NF70"
    assert DEFAULT_CONFIG["distance_classes"]["bands"]["NF"] == [None, 10.0]  # merge did not mutate defaults


def test_pgv_matches_fema_metadata(rows):
    err = [abs(r["pgv_c1_mm_s"] - r["source_pgv_max_mm_s"]) / r["source_pgv_max_mm_s"] for r in rows]
    assert max(err) < 0.04  # worst: RSN 1633, whose components differ in length
    assert np.median(err) < 0.005
    for r in rows:
        pga = max(r["pga_c1_g"], r["pga_c2_g"])
        assert abs(pga - r["source_pga_max_g"]) <= 0.005 + 0.02 * r["source_pga_max_g"], r["rsn"]


def test_known_records_against_thesis_pgv():
    # Table 3-4 PGV-C1 / PGV-C2, mm/s (records present in the embedded set)
    for rsn, c1, c2 in [(169, 330, 260), (960, 449, 430), (1111, 373, 366), (767, 447, 357)]:
        rec = load_record(rsn)
        assert rec.pgv_c1_mm_s == pytest.approx(c1, rel=0.01)
        assert rec.pgv_c2_mm_s == pytest.approx(c2, rel=0.01)


def test_c1_has_the_larger_pgv(rows):
    for r in rows:
        assert r["pgv_c1_mm_s"] >= r["pgv_c2_mm_s"]
    rec = load_record(1111)
    assert np.max(np.abs(velocity_mm_s(rec.acc_c1_g, rec.dt_s))) == pytest.approx(rec.pgv_c1_mm_s)
    assert np.max(np.abs(velocity_mm_s(rec.acc_c2_g, rec.dt_s))) == pytest.approx(rec.pgv_c2_mm_s)
    assert rec.acc_c1_g.shape == rec.acc_c2_g.shape == (4096,)
    assert rec.metadata["component_name_c1"] == "KOBE/NIS000"


def test_unequal_component_lengths_are_zero_padded():
    rec = load_record(1633)  # FEMA components: 2676 and 2300 samples
    assert rec.acc_c1_g.size == rec.acc_c2_g.size == 2676
    assert sorted([rec.metadata["npts_native_c1"], rec.metadata["npts_native_c2"]]) == [2300, 2676]


def test_unknown_rsn_message():
    with pytest.raises(ValueError, match=r"unknown RSN 1\b.*dcfpb gm list"):
        load_record(1)


def test_scale_to_pgv_same_factor_on_both_components():
    rec = load_record(960)
    f, a1, a2 = scale_to_pgv(rec, 500.0)
    assert f == pytest.approx(500.0 / rec.pgv_c1_mm_s)
    assert np.max(np.abs(velocity_mm_s(a1, rec.dt_s))) == pytest.approx(500.0)
    np.testing.assert_allclose(a2, f * rec.acc_c2_g)
    with pytest.raises(ValueError):
        scale_to_pgv(rec, 0.0)


def test_peak_values_of_a_sine():
    dt, f, amp = 0.001, 1.0, 0.1
    t = np.arange(0, 10 + dt / 2, dt)
    acc = amp * np.sin(2 * np.pi * f * t)
    pk = peak_values(acc, dt)
    w = 2 * np.pi * f
    assert pk["pga_g"] == pytest.approx(amp, rel=1e-6)
    assert pk["pgv_mm_s"] == pytest.approx(2 * amp * G_MM_S2 / w, rel=1e-4)  # v = A/w (1 - cos wt)
    # v has mean A/w, so u drifts; the linear-velocity baseline removes the drift
    assert peak_values(acc, dt, "linear_velocity")["pgd_mm"] == pytest.approx(amp * G_MM_S2 / w**2, rel=2e-2)
    with pytest.raises(ValueError):
        displacement_mm(acc, dt, "quadratic")


def test_resample():
    acc = np.sin(np.arange(101) * 0.3)
    fine = resample(acc, 0.01, 0.0025)
    assert fine.size == 401
    np.testing.assert_allclose(fine[::4], acc)
    np.testing.assert_array_equal(resample(acc, 0.01, 0.01), acc)
    with pytest.raises(ValueError, match="coarser"):
        resample(acc, 0.01, 0.02)
    assert resample(acc, 0.01, 0.02, allow_coarsen=True).size == 51


def test_resample_record_keeps_components_on_one_grid():
    from dcfpb.ground_motions import resample_record

    rec = load_record(1633)  # 0.02 s, components of unequal native length
    fine = resample_record(rec, 0.0025)
    assert fine.acc_c1_g.size == fine.acc_c2_g.size == (rec.acc_c1_g.size - 1) * 8 + 1
    np.testing.assert_allclose(fine.acc_c2_g[::8], rec.acc_c2_g)
    # velocity at the native samples is unchanged; between them it can peak a little higher (1.7 % here)
    pgv_fine = np.max(np.abs(velocity_mm_s(fine.acc_c1_g, 0.0025)))
    assert rec.pgv_c1_mm_s <= pgv_fine <= 1.025 * rec.pgv_c1_mm_s


# --- orbit shape factor C (eqs 3-1..3-3, Table 3-3) ---------------------------------------------


def _ellipse(a, b, n=4001):
    t = np.linspace(0, 2 * np.pi, n)
    return a * np.cos(t), b * np.sin(t)


def test_orbit_circle_is_one_and_line_is_zero():
    assert orbit_shape_factor(*_ellipse(400, 400)) == pytest.approx(1.0, abs=1e-3)
    x = np.linspace(-400, 400, 1001)
    assert orbit_shape_factor(x, 0.3 * x) == pytest.approx(0.0, abs=1e-12)
    assert orbit_shape_factor(np.zeros(10), np.zeros(10)) == 0.0


def test_orbit_ellipse_between_and_monotonic():
    values = [orbit_shape_factor(*_ellipse(400, b)) for b in (20, 50, 100, 133, 200, 300, 399)]
    assert all(0 < v < 1 for v in values)
    assert all(np.diff(values) > 0)
    a, b = 400.0, 133.0
    perimeter = math.pi * (3 * (a + b) - math.sqrt((3 * a + b) * (a + 3 * b)))  # Ramanujan
    c = orbit_shape_factor(*_ellipse(a, b))
    assert c == pytest.approx(2 * math.pi * b / perimeter, abs=1e-3)  # 0.469
    assert c == pytest.approx(0.47, abs=0.005)  # Table 3-1, input M2


def test_orbit_inner_points_are_excluded():
    x, y = _ellipse(400, 400)
    # a stroke out of the origin inside 20 % of D_max must not change C
    stroke = np.linspace(0, 70, 50)
    c_with = orbit_shape_factor(np.concatenate([stroke, x]), np.concatenate([np.zeros(50), y]))
    assert c_with == pytest.approx(orbit_shape_factor(x, y), abs=1e-9)
    assert orbit_shape_factor(np.concatenate([stroke, x]), np.concatenate([np.zeros(50), y]), 0.0) < c_with


def test_ground_orbit_factor_stored(rows):
    for r in rows:
        assert 0.0 < r["orbit_C"] < 1.0


def test_calipers_diameter_matches_brute_force():
    from dcfpb.bearing.orbit_shape import max_pairwise_distance

    rng = np.random.default_rng(1)
    for trial in range(100):
        n = int(rng.integers(2, 60))
        x = rng.normal(size=n) * rng.uniform(0.1, 10)
        y = 2 * x + 1 if trial % 3 == 0 else rng.normal(size=n)  # collinear sets too
        pts = np.column_stack([x, y])
        brute = np.sqrt(((pts[:, None] - pts[None]) ** 2).sum(-1)).max()
        assert max_pairwise_distance(x, y) == pytest.approx(brute, rel=1e-12)


def test_distinct_orbit_points_are_numpys_unique_rows():
    from dcfpb.bearing.orbit_shape import _unique_points

    rng = np.random.default_rng(2)
    for n in (1, 2, 7, 500, 4000):
        # a recorded orbit revisits points: coordinates on a 0.5 mm grid repeat often
        x = np.round(rng.normal(size=n) * 20) / 2
        y = np.round(rng.normal(size=n) * 20) / 2
        assert np.array_equal(_unique_points(x, y), np.unique(np.column_stack([x, y]), axis=0))


@pytest.mark.parametrize(
    "dt_text, dt_s", [("DT=   .0100 SEC", 0.01), ("DT= 0.005", 0.005), ("DT= 20.0 MSEC", 0.02), ("DT= .01 sec", 0.01)]
)
def test_at2_header_step_is_read_in_its_unit(dt_text, dt_s):
    from dcfpb.ground_motions.at2 import parse_at2

    text = "PEER NGA STRONG MOTION DATABASE RECORD\nEVENT, STATION\nACCELERATION TIME SERIES IN UNITS OF G\n"
    text += f"NPTS=     4, {dt_text}\n 0.1 0.2 -0.1 0.0\n"
    assert parse_at2(text).dt_s == pytest.approx(dt_s)


def test_at2_header_step_in_an_unknown_unit_is_refused_naming_it():
    from dcfpb.ground_motions.at2 import AT2FormatError, parse_at2

    text = "T\nE\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=     4, DT= 20.0 MIN\n 0.1 0.2 -0.1 0.0\n"
    with pytest.raises(AT2FormatError, match="DT unit 'MIN'"):
        parse_at2(text)
