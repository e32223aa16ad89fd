"""mu_n <-> mu0: T05 calibration (section 2.4.4, eq 4-1) and the thesis's published points (Table 4-9)."""

import numpy as np
import pytest

from dcfpb.bearing.calibration import mu0_from_mu_n, mu_at_points, mu_n_from_mu0
from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.mu0_source import model_for_mu_n, mu0_for_mu_n, mu0_source_from_config
from dcfpb.bearing.protocols import period_for_velocity, sine_protocol, zero_points
from dcfpb.bearing.published_mu0 import THESIS_MU0_CSV, thesis_mu0, thesis_mu0_points


def test_t05_protocol_points():
    period = period_for_velocity(200.0, 400.0)
    assert period == pytest.approx(3.1416, rel=1e-4)  # Table 2-2: 3.14 s
    pts = zero_points(period, 4)
    assert list(pts) == list("abcdefg")
    assert pts["e"] == pytest.approx(2.5 * period) and pts["f"] == pytest.approx(3.0 * period)
    t, u = sine_protocol(200.0, period, 4, 0.0025)
    assert abs(u).max() == pytest.approx(200.0, rel=1e-4)


@pytest.mark.parametrize("phi", [100.0, 400.0])
def test_inverse_roundtrip(phi):
    m = BearingModel(phi_mm=phi)
    mu_n = mu_n_from_mu0(m)
    assert 0 < mu_n < m.mu0  # heating lowers mu by the third cycle
    assert mu0_from_mu_n(mu_n, m) == pytest.approx(m.mu0, rel=1e-5)


def test_no_temperature_dependency_means_mu_n_near_mu0():
    m = BearingModel(temperature_dep=False)
    vals = mu_at_points(m)
    # only alpha(400 mm/s) * gamma(60 MPa) remain, both ~1
    assert vals["e"] == pytest.approx(0.075, rel=2e-3)


def test_long_protocols_have_named_points():
    # ASCE T02 runs 20 cycles: 39 interior zero points, more than the alphabet
    pts = zero_points(4.26, 20)
    assert len(pts) == 39 and len(set(pts)) == 39
    assert list(pts)[:2] == ["a", "b"] and pts["z1"] == pytest.approx(27 * 4.26 / 2)


# --------------------------------------------------------------------------- thesis points (mu0_source "thesis")
TABLE_4_9_MU0_ROW = {0.015: 0.018, 0.03: 0.041, 0.045: 0.072, 0.06: 0.113, 0.075: 0.164, 0.09: 0.23, 0.105: 0.319}


def test_published_points_load_and_mu0_rises_with_mu_n():
    pts = thesis_mu0_points()
    assert THESIS_MU0_CSV.parent.parts[-2:] == ("data", "thesis") and THESIS_MU0_CSV.is_file()  # package data
    assert {(m, m0) for m, m0, _ in pts[100.0]} == set(TABLE_4_9_MU0_ROW.items())
    assert {src for _, _, src in pts[100.0]} == {"Table 4-9 (mu0 row)"}
    for phi in (200.0, 300.0, 400.0):  # section 2.4.4: mu0 0.075 <-> mu_n 0.043 for every tested slider
        assert [p[:2] for p in pts[phi]] == [(0.043, 0.075)] and pts[phi][0][2] == "section 2.4.4"
    for phi, p in pts.items():
        mu_n, mu0 = np.array([q[0] for q in p]), np.array([q[1] for q in p])
        assert (np.diff(mu_n) > 0).all() and (np.diff(mu0) > 0).all() and (mu0 > mu_n).all(), phi


def test_thesis_source_returns_the_published_mu0_exactly():
    for mu_n, mu0 in TABLE_4_9_MU0_ROW.items():
        r = mu0_for_mu_n(mu_n, 100.0, "thesis")
        assert (r.mu0, r.extrapolated, r.basis) == (mu0, False, "published")
    assert mu0_for_mu_n(0.043, 400.0, "thesis").mu0 == 0.075
    assert model_for_mu_n(0.09, phi_mm=100.0).mu0 == 0.23  # the library default is "thesis"


def test_between_published_points_mu0_is_piecewise_linear():
    r = thesis_mu0(0.0375, 100.0)
    assert r.mu0 == pytest.approx((0.041 + 0.072) / 2) and r.basis == "interpolated" and not r.extrapolated
    assert thesis_mu0(0.02, 100.0).mu0 == pytest.approx(0.018 + (0.041 - 0.018) / 3)
    dense = [thesis_mu0(m, 100.0).mu0 for m in np.linspace(0.015, 0.105, 37)]
    assert (np.diff(dense) > 0).all()
    # one published point fixes only mu0 / mu_n: proportional, and flagged away from that point
    r = thesis_mu0(0.045, 400.0)
    assert r.mu0 == pytest.approx(0.045 * 0.075 / 0.043) and r.basis == "proportional" and r.extrapolated


def test_outside_the_published_points_mu0_is_extrapolated_and_flagged_or_refused():
    r = thesis_mu0(0.12, 100.0)  # the spectra grid's top mu_n, above Table 4-9's 0.105
    assert r.extrapolated and r.basis == "extrapolated"
    assert r.mu0 == pytest.approx(0.319 + (0.319 - 0.23) / 0.015 * 0.015)
    assert thesis_mu0(0.012, 100.0).extrapolated
    with pytest.raises(
        ValueError, match=r"mu_n 0.005 is outside the published points of phi 100 mm.*<= mu_n, which eq 2-7 rules out"
    ):
        thesis_mu0(0.005, 100.0)
    with pytest.raises(ValueError, match=r"no published mu0 for a phi 150 mm slider.*calibrated"):
        mu0_for_mu_n(0.045, 150.0, "thesis")


def test_malformed_points_are_refused(tmp_path):
    bad = tmp_path / "mu0.csv"
    bad.write_text("phi_mm,mu_n,mu0,specimen,source,note\n100,0.015,0.05,x,s,\n100,0.03,0.04,x,s,\n")
    with pytest.raises(ValueError, match="does not increase"):
        thesis_mu0_points(bad)
    bad.write_text("phi_mm,mu_n,mu0,specimen,source,note\n100,0.015,0.01,x,s,\n")
    with pytest.raises(ValueError, match="line 2: mu0 0.01 <= mu_n"):
        thesis_mu0_points(bad)
    bad.write_text("phi_mm,mu_n,specimen\n")
    with pytest.raises(ValueError, match="missing column"):
        thesis_mu0_points(bad)


def test_calibrated_source_is_the_t05_calibration_and_constant_is_mu_n():
    m = BearingModel(phi_mm=100.0)
    r = mu0_for_mu_n(0.045, 100.0, "calibrated", m)
    assert (r.mu0, r.extrapolated, r.basis) == (mu0_from_mu_n(0.045, m), False, "T05 calibration")
    assert r.mu0 > 0.072  # our model needs more mu0 than the thesis for the same mu_n
    assert model_for_mu_n(0.045, mu0_source="calibrated", phi_mm=100.0).mu0 == r.mu0
    for source in ("thesis", "calibrated"):
        assert mu0_for_mu_n(0.05, 150.0, source, BearingModel(phi_mm=150.0, model="constant")).mu0 == 0.05
    with pytest.raises(ValueError, match="expected one of thesis, calibrated"):
        mu0_for_mu_n(0.045, 100.0, "table")


def test_mu0_source_of_a_config():
    assert mu0_source_from_config({}) == "thesis"
    assert mu0_source_from_config({"friction": {"mu0_source": "calibrated"}}) == "calibrated"
    with pytest.raises(ValueError, match="friction.mu0_source"):
        mu0_source_from_config({"friction": {"mu0_source": "printed"}})
