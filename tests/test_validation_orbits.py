"""Orbit generators of Tables 3-1/3-2: C factors (eqs 3-1..3-3), velocities, start-up ramps, response orbits."""

import math

import numpy as np
import pytest

from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.orbit_shape import orbit_shape_factor
from dcfpb.bearing.orbits import artificial_orbit, orbit_C, orbit_peak_velocities, ramp_layout, response_orbit
from dcfpb.thesis.lab_tests import ValidationInputError, load_orbit_inputs

DT = 0.0025


def test_tables_3_1_3_2():
    m = load_orbit_inputs("M")
    assert [i.num for i in m] == [f"M{k}" for k in range(1, 8)]
    assert (m[0].a_mm, m[0].b_mm, m[0].pgv_c1_mm_s, m[0].duration_s) == (400.0, 400.0, 400.0, 24.0)
    assert (m[1].a_mm, m[1].b_mm) == (400.0, 133.0)
    assert [i.rsn for i in m[2:]] == [169, 960, 1111, None, None]  # TSD/TIM are JMA records
    assert [i.scale_factor for i in load_orbit_inputs("L")[2:5]] == [0.98, 1.53, 1.91]
    with pytest.raises(ValidationInputError):
        load_orbit_inputs("X")


def test_circle_and_ellipse_without_ramp_have_analytic_C():
    # duration = whole periods -> no ramp: circle C -> 1 and ellipse C -> 2 pi b / perimeter (Table 3-3)
    w, n, ramp = ramp_layout(400.0, 400.0, 4 * 2 * math.pi)
    assert (n, ramp) == (4, pytest.approx(0.0, abs=1e-9))
    _, x, y = artificial_orbit(400.0, 400.0, 400.0, 4 * 2 * math.pi, DT)
    assert orbit_shape_factor(x, y) == pytest.approx(1.0, abs=1e-4)
    _, x, y = artificial_orbit(400.0, 133.0, 400.0, 4 * 2 * math.pi, DT)
    a, b = 400.0, 133.0
    h = ((a - b) / (a + b)) ** 2
    perimeter = math.pi * (a + b) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h)))  # Ramanujan
    assert orbit_C(x, y) == pytest.approx(2 * math.pi * b / perimeter, rel=1e-3)
    assert orbit_C(np.linspace(-400, 400, 500), np.zeros(500)) == 0.0


def test_table_orbits_start_up_layout_and_velocities():
    # M1: 24 s at w = 1 rad/s -> 3 full cycles + 2 ramps of (24 - 6 pi)/2 s
    w, n, ramp = ramp_layout(400.0, 400.0, 24.0)
    assert (w, n) == (1.0, 3) and ramp == pytest.approx((24 - 6 * math.pi) / 2)
    t, x, y = artificial_orbit(400.0, 400.0, 400.0, 24.0, DT)
    assert t[-1] == pytest.approx(24.0)
    assert np.hypot(x[0], y[0]) == 0.0 and np.hypot(x[-1], y[-1]) == pytest.approx(0.0, abs=1e-9)
    full = (t > ramp + 0.01) & (t < t[-1] - ramp - 0.01)
    assert np.allclose(np.hypot(x[full], y[full]), 400.0)
    vx = np.gradient(x, DT)
    assert np.abs(vx[full]).max() == pytest.approx(400.0, rel=1e-4)  # PGV-C1 on the full cycles
    _, x, y = artificial_orbit(400.0, 133.0, 400.0, 30.0, DT)
    assert np.abs(y).max() == pytest.approx(133.0, rel=1e-4) and np.abs(x).max() == pytest.approx(400.0, rel=1e-4)
    # the ramp lowers C of the circle below 1 (path without area)
    assert 0.85 < orbit_C(*artificial_orbit(400.0, 400.0, 400.0, 24.0, DT)[1:]) < 1.0
    with pytest.raises(ValueError):
        ramp_layout(400.0, 400.0, 3.0)


def test_response_orbit_with_constant_mu():
    m = BearingModel(model="constant", mu0=0.043)
    quiet = np.zeros(400)
    _, x, y, _ = response_orbit(quiet, quiet, 0.01, 1.5, m)
    assert np.abs(x).max() == 0.0 and np.abs(y).max() == 0.0
    # a unidirectional pulse gives a line orbit: C = 0 and y stays 0
    tt = np.arange(0, 6, 0.01)
    pulse = 0.4 * np.sin(2 * np.pi * tt / 1.5) * np.exp(-(((tt - 2) / 0.8) ** 2))
    _, x, y, ds = response_orbit(pulse, np.zeros_like(pulse), 0.01, 2.0, m)
    assert np.abs(x).max() > 10.0 and np.abs(y).max() == 0.0
    assert orbit_C(x, y) == 0.0
    # scaling the pair by s is the same as scaling the record
    _, x2, _, _ = response_orbit(2.0 * pulse, np.zeros_like(pulse), 0.01, 1.0, m)
    assert np.allclose(x2, x)
    vx, vy = orbit_peak_velocities(x, y, DT)
    assert vx > 0 and vy == 0
    with pytest.raises(ValueError):
        response_orbit(pulse, pulse, 0.01, 0.0, m)


def test_table_3_3_closed_forms():
    from dcfpb.validation.stage import shape_factor_table

    df = shape_factor_table()
    assert list(df["orbit"]) == ["circular", "ellipse", "linear"]
    assert df["C_computed"].to_numpy() == pytest.approx(df["C_closed_form"].to_numpy(), abs=1e-4)
