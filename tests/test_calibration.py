"""mu_n <-> mu0 calibration on the T05 protocol (section 2.4.4, eq 4-1)."""
import pytest

from dcfpb.calibration import mu0_from_mu_n, mu_at_points, mu_n_from_mu0
from dcfpb.model import BearingModel
from dcfpb.protocols import period_for_velocity, sine_protocol, zero_points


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
