"""dcfpb vs OpenSees FPBearingPTV on the same SDOF.

Tests marked ``opensees`` need openseespy (``pip install -e .[opensees]``) and are skipped
without it; the others check the emulation of FPBearingPTV's modelling choices on the
dcfpb side against analytic cases and run everywhere.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dcfpb.bearing import heat
from dcfpb.bearing.friction import kumar2015
from dcfpb.bearing.friction import mu as mu_np
from dcfpb.bearing.simulate import resample, simulate_sdof
from dcfpb.opensees import compare, emulate

DT = 0.0025


@pytest.fixture(scope="module")
def ops():
    pytest.importorskip("openseespy")
    from dcfpb.opensees.loader import import_opensees

    try:
        return import_opensees()
    except ImportError as exc:  # installed but not loadable here
        pytest.skip(str(exc))


@pytest.fixture(scope="module")
def short_rinaldi(rinaldi):
    """First 8 s of RSN 1063 (both components) on the analysis grid: the strong pulse is in it."""
    a, b, dt = rinaldi
    n = int(8.0 / DT) + 1
    return resample(a, dt, DT)[:n], resample(b, dt, DT)[:n]


# --------------------------------------------------------------------------- emulation (no OpenSees)
def test_rectangle_rule_reads_low_as_zeta_half_predicts():
    """Constant flux: rectangle sum = c q sqrt(dt) sum 1/sqrt(j) vs exact 2 c q sqrt(n dt)."""
    n, q, c = 400, 1.0, heat.heat_gain()
    rise = emulate.rectangle_rise(np.full(n, q), DT, c)
    exact = 2 * c * q * np.sqrt(np.arange(1, n + 1) * DT)
    deficit = 1 - rise[-1] / exact[-1]
    # Euler-Maclaurin: sum_{j<=n} j^-1/2 = 2 sqrt(n) + zeta(1/2) + n^-1/2 / 2 + ...
    predicted = -(-1.4603545 + 0.5 / math.sqrt(n)) / (2 * math.sqrt(n))
    assert deficit == pytest.approx(predicted, rel=2e-3)
    assert 0.03 < deficit < 0.04  # "their heat quadrature reads ~3 % low" after 1 s


def test_exact_rise_matches_the_library_convolution():
    rng = np.random.default_rng(3)
    q = rng.uniform(0, 2, 300) * (rng.uniform(size=300) > 0.4)
    c = heat.heat_gain()
    np.testing.assert_allclose(
        emulate.exact_rise(q, DT, c), heat.temperature_rise_exact(q, DT, c), rtol=1e-10, atol=1e-10
    )


def test_emulated_heat_with_dcfpb_choices_is_dcfpb_temperature(pulse):
    """All heat switches off -> the emulator recomputes the run's own temperature (single kinematics, 2D)."""
    ax, ay, dt = pulse
    m = compare.comparison_model(heat_method="exact")
    ds = simulate_sdof(ax, ay, dt, m, DT)
    t = emulate.opensees_temperature(ds, m, quadrature=False, while_sticking=False, on_sphere=False, pi_value=math.pi)
    assert ds["T"].max() > m.T0_c + 20  # the pulse heats the plate
    np.testing.assert_allclose(t, ds["T"].values, rtol=0, atol=1e-8)


def test_circle_region_is_inside_square_region():
    r = 200.0
    half = math.sqrt(math.pi) * r / 2
    ux = np.array([0.0, 0.99 * half, 0.8 * half, 1.01 * half])
    uy = np.array([0.0, 0.0, 0.8 * half, 0.0])
    assert emulate.covered(ux, uy, r, "square").tolist() == [True, True, True, False]
    assert emulate.covered(ux, uy, r, "circle").tolist() == [True, True, False, False]
    edge = np.array([half])
    assert emulate.covered(edge, np.zeros(1), r).tolist() == [True]  # dcfpb: <=
    assert emulate.covered(edge, np.zeros(1), r, strict=True).tolist() == [False]  # FPBearingPTV: <
    with pytest.raises(ValueError, match="region"):
        emulate.covered(ux, uy, r, "hexagon")


def test_sphere_speed_limits():
    v = np.array([100.0, -50.0])
    zero = np.zeros(2)
    np.testing.assert_allclose(emulate.sphere_speed(zero, zero, v, zero, 4500.0), np.abs(v))
    # 1D at u: |v| sqrt(1 + u^2/(R^2-u^2)) = |v| R / sqrt(R^2-u^2)
    u = np.array([900.0, 900.0])
    np.testing.assert_allclose(
        emulate.sphere_speed(u, zero, v, zero, 4500.0), np.abs(v) * 4500.0 / np.sqrt(4500.0**2 - 900.0**2), rtol=1e-12
    )


def test_kT_scale_switch_changes_only_the_temperature_factor():
    law = emulate.with_kT_scale(kumar2015(), emulate.KT_SCALE_OPENSEES)
    for t in (20.0, 150.0):
        ratio = mu_np(0.075, 60.0, 400.0, t, law=law) / mu_np(0.075, 60.0, 400.0, t, law=kumar2015())
        assert ratio == pytest.approx(0.789 / 0.79, rel=1e-12)
    with pytest.raises(ValueError, match="Kumar temperature form"):
        emulate.with_kT_scale("thesis", 0.789)


def test_no_switch_is_plain_dcfpb_and_bad_switch_is_refused(pulse):
    ax, _, dt = pulse
    x = resample(ax, dt, DT)
    m = compare.comparison_model()
    plain = simulate_sdof(x, None, DT, m, DT)
    emu = emulate.run_emulating(x, None, DT, m, ())
    np.testing.assert_array_equal(emu.ux.values, plain.ux.values)
    with pytest.raises(ValueError, match="unknown switch"):
        emulate.run_emulating(x, None, DT, m, ("pi_3",))


def test_quadrature_switch_lowers_temperature_and_converges(pulse):
    ax, _, dt = pulse
    x = resample(ax, dt, DT)
    m = compare.comparison_model()
    base = emulate.run_emulating(x, None, DT, m, ())
    quad = emulate.run_emulating(x, None, DT, m, ("quadrature",))
    assert quad.attrs["converged"] == 1
    rise_b = base.attrs["T_emulated_max_C"] - 20
    rise_q = quad.attrs["T_emulated_max_C"] - 20
    assert 0.005 < 1 - rise_q / rise_b < 0.06


def test_nrmse_known_answer():
    b = np.sin(np.linspace(0, 6, 601))
    assert compare.nrmse(b + 0.1, b) == pytest.approx(0.1 / np.abs(b).max())
    # vector form: constant offset (0.3, 0.4) -> 0.5 / max |b|
    assert compare.nrmse(b + 0.3, b, b + 0.4, b) == pytest.approx(0.5 / np.hypot(b, b).max())


def test_fit_length_cuts_and_pads():
    x = np.arange(5.0)
    assert compare.fit_length(x, 3).tolist() == [0.0, 1.0, 2.0]
    assert compare.fit_length(x, 7).tolist() == [0.0, 1.0, 2.0, 3.0, 4.0, 0.0, 0.0]


def test_element_args_translate_and_refuse():
    from dcfpb.opensees.opensees import element_args

    m = compare.comparison_model()
    a = element_args(m)
    assert a.k_initial_n_mm == pytest.approx(m.kf_n_mm + m.vertical_load_n / 4500.0)
    assert a.conductivity_n_s_c == pytest.approx(16.0)  # 0.016 W/(mm degC) = 16 N/(s degC)
    assert a.rate_s_mm == pytest.approx(0.1) and a.p_ref_mpa == 60.0 and a.r_contact_mm == 200.0
    assert element_args(m, skip_heat=True).temperature_flag == 20
    assert element_args(m.replace(temperature_dep=False)).temperature_flag == 0
    for bad, field in (
        (dict(kinematics="double"), "kinematics"),
        (dict(law="thesis"), "law"),
        (dict(T0_c=25.0), "T0_c"),
        (dict(model="precise"), "model"),
        (dict(coupling=False), "coupling"),
    ):
        with pytest.raises(ValueError, match=field):
            element_args(m.replace(**bad))


# --------------------------------------------------------------------------- OpenSees
@pytest.mark.opensees
def test_loader_imports_with_bundled_blas(ops):
    assert hasattr(ops, "element") and hasattr(ops, "analyze")


@pytest.mark.opensees
@pytest.mark.parametrize("two_d", [False, True], ids=["1D", "2D"])
def test_agreement_on_a_short_record(ops, short_rinaldi, two_d):
    """8 s of RSN 1063: peak displacement, force history and (explained) temperature agree."""
    from dcfpb.opensees.opensees import run_fpbearingptv

    ax, ay = short_rinaldi
    ay = ay if two_d else None
    m = compare.comparison_model()
    dc = simulate_sdof(ax, ay, DT, m, DT)
    os_ = run_fpbearingptv(ax, ay, DT, m, DT)
    assert os_.attrs["retried_steps"] == 0
    assert dc.attrs["d_max_mm"] > 300  # a real test: the bearing slides far and heats up
    agree = compare.agreement(dc, os_, m.T0_c)
    assert abs(agree["d_rel_err"]) < 0.01
    assert agree["F_nrmse"] < 0.02
    # dcfpb's exact quadrature reads a few % above FPBearingPTV's rectangle rule ...
    assert 0.005 < agree["T_rise_rel_err"] < 0.06
    # ... and with FPBearingPTV's heat model switched on in dcfpb the gap closes
    emu = emulate.run_emulating(ax, ay, DT, m, emulate.SWITCHES)
    t_gap = compare.rise_rel_err(emu.attrs["T_emulated_max_C"], os_.attrs["T_max_C"])
    assert abs(t_gap) < 0.01
    assert abs(emu.attrs["d_max_mm"] / os_.attrs["d_max_mm"] - 1) < 0.005
    assert (
        compare.nrmse(emu.Fx.values, os_.Fx.values, emu.Fy.values if two_d else None, os_.Fy.values if two_d else None)
        < 0.02
    )


@pytest.mark.opensees
def test_element_facts_read_from_its_source(ops, short_rinaldi):
    """pi = 22/7, kT = 0.789(...), kv from the previous step's speed on the sphere, rectangle-rule temperature."""
    from dcfpb.opensees.opensees import run_fpbearingptv

    ax, _ = short_rinaldi
    m = compare.comparison_model()
    os_ = run_fpbearingptv(ax, None, DT, m, DT)
    p_os = m.vertical_load_n / (22.0 / 7.0 * 200.0**2)
    np.testing.assert_allclose(os_.kp.values[2:], 0.7 ** ((p_os - 60.0) / 50.0), rtol=1e-12)
    t = os_["T"].values
    np.testing.assert_allclose(os_.kT.values[2:], 0.789 * (0.7 ** (t[2:] / 50.0) + 0.4), rtol=1e-12)
    speed = emulate.sphere_speed(os_.ux.values, os_.uy.values, os_.vx.values, os_.vy.values, m.Rs_mm)
    np.testing.assert_allclose(os_.kv.values[2:], 1 - 0.5 * np.exp(-0.1 * speed[1:-1]), rtol=1e-9, atol=1e-12)
    # flux recorded at step i is the state of step i-1; temperature is their rectangle sum
    q = np.zeros_like(t)
    q[:-1] = os_.q.values[1:]
    c = heat.heat_gain() * math.sqrt(math.pi * 7.0 / 22.0)
    rise = emulate.rectangle_rise(q, DT, c)
    np.testing.assert_allclose(t[3:], 20.0 + rise[2:-1], rtol=1e-9)


@pytest.mark.opensees
def test_temperature_flag_zero_still_heats_twenty_skips(ops, pulse):
    from dcfpb.opensees.opensees import run_fpbearingptv

    ax, _, dt = pulse
    m = compare.comparison_model(temperature_dep=False)
    flag0 = run_fpbearingptv(ax, None, dt, m, DT)
    assert np.allclose(flag0.kT.values[1:], 1.0)
    assert flag0.attrs["T_max_C"] > 40.0  # the O(N^2) sum still runs with IsTemperatureDependent = 0
    skipped = run_fpbearingptv(ax, None, dt, m, DT, skip_heat=True)
    assert np.isnan(skipped.attrs["T_max_C"])
    assert np.ptp(skipped["T"].values[1:]) == 0.0
    np.testing.assert_allclose(skipped.ux.values, flag0.ux.values, rtol=0, atol=1e-9)


def test_pendulum_terms_known_answers():
    import xarray as xr

    m = compare.comparison_model()
    r, n_load = m.Rs_mm, m.vertical_load_n
    u = 900.0
    excess = u / math.sqrt(r * r - u * u) - u / r
    assert compare.pendulum_bound(u, m) == pytest.approx(excess / (u / r + m.mu0))
    assert compare.pendulum_bound(0.0, m) == 0.0
    # constant state: rms = value, so NRMSE = dF / F
    ds = xr.Dataset(
        {k: ("time", np.full(10, v)) for k, v in dict(ux=u, uy=0.0, Fx=2.0e6, Fy=0.0).items()}, attrs={"dims": 1}
    )
    assert compare.pendulum_force_nrmse(ds, m) == pytest.approx(n_load * excess / 2.0e6)
