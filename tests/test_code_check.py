"""Code-format design check (dcfpb.code_check): the code's formulas against hand numbers, the RotD100 kernel
against an ODE solution, its plain twin and pyrotd, the prototype reading, the suite's scaling, bound physics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dcfpb.code_check import constants as C
from dcfpb.code_check.lambdas import CodeInputError, bound_factors, damping_coefficient, torsion_displacement
from dcfpb.code_check.spectrum import asce7_target, design_spectrum, table_target


# --------------------------------------------------------------------------- the code's formulas
def test_the_two_lambda_formulas_against_hand_numbers():
    lmax, lmin = bound_factors(1.2, 1.15, 1.1, 0.9, 0.95, 0.9)
    assert lmax == pytest.approx(1.45475, abs=1e-12)  # (1 + 0.75 x 0.2) x 1.15 x 1.1
    assert lmin == pytest.approx(0.790875, abs=1e-12)  # (1 - 0.75 x 0.1) x 0.95 x 0.9
    assert bound_factors(1, 1, 1, 1, 1, 1) == (1.0, 1.0)


@pytest.mark.parametrize(
    "args",
    [
        (0.9, 1.1, 1.1, 0.9, 0.9, 0.9),
        (1.2, 1.1, 1.1, 1.1, 0.9, 0.9),
        (1.2, -1.0, 1.1, 0.9, 0.9, 0.9),
        (1.2, math.nan, 1, 1, 1, 1),
    ],
)
def test_factors_on_the_wrong_side_of_one_or_not_positive_are_refused(args):
    with pytest.raises(CodeInputError):
        bound_factors(*args)


@pytest.mark.parametrize(
    "beta, B", [(0.0, 0.8), (0.02, 0.8), (0.035, 0.9), (0.10, 1.2), (0.15, 1.35), (0.35, 1.8), (0.5, 2.0), (0.8, 2.0)]
)
def test_damping_table_interpolation(beta, B):
    assert damping_coefficient(beta) == pytest.approx(B, abs=1e-12)


def test_torsion_term_and_its_floor():
    # y 15 m, e = 5 % of b = 1.5 m, plan 30 m x 20 m: 1 + 15000 x 12 x 1500 / (30000^2 + 20000^2) = 1.20769
    dtm, f = torsion_displacement(400.0, 15000.0, 1500.0, 30000.0, 20000.0)
    assert f == pytest.approx(1 + 15000 * 12 * 1500 / 1.3e9, rel=1e-12) and dtm == pytest.approx(400 * f)
    dtm0, f0 = torsion_displacement(400.0, 0.0, 1500.0, 30000.0, 20000.0)  # at the centre: the floor
    assert f0 == 1.0 and dtm0 == pytest.approx(400 * C.value("torsion_floor"))
    # a longer torsional period (P_T < 1) raises the term as 1 / P_T^2
    _, f_half = torsion_displacement(400.0, 15000.0, 1500.0, 30000.0, 20000.0, P_T=0.5)
    assert f_half - 1 == pytest.approx(4 * (f - 1))


def test_design_spectrum_branches():
    S_MS, S_M1, T_L = 1.5, 0.9, 8.0
    T0, TS = 0.2 * S_M1 / S_MS, S_M1 / S_MS
    T = np.array([0.0, T0, TS, 1.0, 2.0, T_L, 10.0])
    np.testing.assert_allclose(
        design_spectrum(T, S_MS, S_M1, T_L), [0.4 * S_MS, S_MS, S_MS, S_M1, S_M1 / 2, S_M1 / T_L, S_M1 * T_L / 100]
    )


@pytest.mark.parametrize("site", [(1.5, 0.0, 8.0), (1.5, -0.3, 8.0), (0.0, 0.9, 8.0), (1.5, 0.9, 0.0), (150, 90, 8)])
def test_a_site_that_is_not_a_site_is_refused(site):
    with pytest.raises(CodeInputError):
        asce7_target(*site)


def test_a_target_table_is_read_and_interpolated_log_log(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("period_s,sa_g\n1,0.8\n4,0.2\n", encoding="utf-8")
    t = table_target(p)
    assert float(t.sa_g(2.0)) == pytest.approx(0.4)  # 0.8 / T on a log-log line
    p.write_text("period_s,sa_g\n2,0.8\n1,0.2\n", encoding="utf-8")
    with pytest.raises(CodeInputError, match="increasing"):
        table_target(p)


def test_every_constant_names_its_clause_and_how_far_it_was_checked():
    rows = C.table()
    assert len(rows) >= 20
    for key, r in rows.items():
        assert r["code"] and r["clause"] and r["checked"], key
        assert r["value"], key


# --------------------------------------------------------------------------- RotD100
def _pair(n=600, dt=0.01, seed=1):
    rng = np.random.default_rng(seed)
    return rng.normal(0, 0.3, n), rng.normal(0, 0.2, n), dt


def test_rotd100_kernel_is_the_exact_solution_of_the_oscillator():
    from scipy.integrate import solve_ivp

    from dcfpb.code_check.rotd import rotd100_kernel

    ax, ay, dt = _pair(250)
    t = np.arange(ax.size) * dt
    for T in (0.3, 2.0):
        w = 2 * math.pi / T

        def f(tt, y, a, w=w):
            return [y[1], -np.interp(tt, t, a) - 2 * 0.05 * w * y[1] - w * w * y[0]]

        ux = solve_ivp(f, (0, t[-1]), [0, 0], args=(ax,), t_eval=t, rtol=1e-10, atol=1e-13, max_step=dt).y[0]
        uy = solve_ivp(f, (0, t[-1]), [0, 0], args=(ay,), t_eval=t, rtol=1e-10, atol=1e-13, max_step=dt).y[0]
        exact = w * w * np.max(np.hypot(ux, uy))
        assert rotd100_kernel(ax, ay, dt, np.array([T]), 0.05)[0] == pytest.approx(exact, rel=1e-6)


def test_rotd100_kernel_against_its_plain_twin():
    from dcfpb.code_check.reference import rotd100_reference
    from dcfpb.code_check.rotd import rotd100_kernel

    ax, ay, dt = _pair(300)
    T = [0.3, 1.0, 2.5]
    ours = rotd100_kernel(ax, ay, dt, np.array(T), 0.05)
    twin = rotd100_reference(list(ax), list(ay), dt, T, 0.05, substeps=40)
    np.testing.assert_allclose(ours, twin, rtol=2e-3)  # central differences on 40 sub-steps: O(h^2)


def test_rotd100_of_a_real_pair_agrees_with_pyrotd():
    pyrotd = pytest.importorskip("pyrotd")
    from dcfpb.code_check.rotd import rotd100
    from dcfpb.ground_motions.record import load_record

    r = load_record(1063)
    T = np.geomspace(0.2, 8.0, 14)
    ours = rotd100(r.acc_c1_g, r.acc_c2_g, r.dt_s, T, 0.05)
    # pyrotd works in the frequency domain: its input is padded so the record does not wrap round
    pad = np.zeros(2**14)
    res = pyrotd.calc_rotated_spec_accels(
        r.dt_s, np.concatenate([r.acc_c1_g, pad]), np.concatenate([r.acc_c2_g, pad]), 1 / T, 0.05, percentiles=[100]
    )
    theirs = np.array([x.spec_accel for x in res])
    np.testing.assert_allclose(ours, theirs, rtol=0.01)


def test_rotd100_is_the_peak_over_every_direction():
    from dcfpb.code_check.rotd import rotd100

    ax, ay, dt = _pair(800)
    T = np.array([0.5, 2.0])
    full = rotd100(ax, ay, dt, T, 0.05)
    for theta in np.linspace(0, math.pi, 13):
        c, s = math.cos(theta), math.sin(theta)
        one = rotd100(c * ax + s * ay, 0 * ax, dt, T, 0.05)  # the response to the pair seen along theta
        assert np.all(one <= full * (1 + 1e-9))
    # a pair along one direction only: RotD100 is that component's spectrum
    np.testing.assert_allclose(rotd100(ax, 0 * ax, dt, T, 0.05), rotd100(0 * ax, ax, dt, T, 0.05), rtol=1e-12)


# --------------------------------------------------------------------------- prototype tests and the ELF
def test_mu_per_cycle_of_a_rigid_plastic_pendulum_is_its_mu():
    from dcfpb.bearing.protocols import sine_protocol
    from dcfpb.code_check.prototype import mu_per_cycle

    t, u = sine_protocol(200.0, 4.0, 3, 4.0 / 800)
    v = np.gradient(u)
    N, mu, R = 1000.0, 0.06, 4000.0
    F = N * u / R + mu * N * np.sign(v)  # the pendulum spring stores and returns its work
    np.testing.assert_allclose(mu_per_cycle(u, F, N, 200.0, 800), mu, rtol=2e-3)


def test_design_displacement_is_the_fixed_point_of_eq_17_5_1():
    from dcfpb.bearing.constants import G_MM_S2
    from dcfpb.code_check.elf import design_displacement, effective_damping, effective_period_s

    target = asce7_target(1.5, 0.9, 8.0)
    e = design_displacement(target, 0.06, 4000.0)
    T = effective_period_s(e["D_M_mm"], 0.06, 4000.0)
    assert T == pytest.approx(e["T_M_s"])
    B = damping_coefficient(effective_damping(e["D_M_mm"], 0.06, 4000.0))
    assert e["D_M_mm"] == pytest.approx(G_MM_S2 * 0.9 * T / (4 * math.pi**2 * B), rel=1e-5)
    # more friction: more damping and a stiffer effective pendulum, a smaller displacement
    assert design_displacement(target, 0.09, 4000.0)["D_M_mm"] < e["D_M_mm"]


def test_long_test_cycles_follow_the_code_with_its_floor():
    from dcfpb.code_check.prototype import long_test_cycles

    assert long_test_cycles(1.5, 0.9, 1.6) == math.ceil(30 * 0.9 / (1.5 * 1.6))
    assert long_test_cycles(1.5, 0.3, 2.0) == 10


# --------------------------------------------------------------------------- the suite
def _small_catalogue_candidates():
    from dcfpb.code_check.suite import candidates
    from dcfpb.ground_motions.record import embedded_catalogue

    return candidates([embedded_catalogue()])


def test_the_scaled_suite_is_nowhere_below_the_target_and_its_factors_are_bounded():
    from dcfpb.code_check.suite import mean_is_not_below, scaling_periods, select

    target = asce7_target(1.5, 0.9, 8.0)
    cands = _small_catalogue_candidates()
    s = select(cands, target, scaling_periods(2.0, 4.0, 8), 11, 0.25, 4.0, 2)
    assert len(s["pairs"]) == 11 and mean_is_not_below(s)
    assert all(0.25 <= p["scale_factor"] <= 4.0 for p in s["pairs"])
    events = [p["event"] for p in s["pairs"]]
    assert max(events.count(e) for e in events) <= 2
    assert s["min_mean_over_target"] >= 1.0 - 1e-9 and s["amplification"] >= 1.0


def test_a_suite_that_cannot_reach_the_target_within_its_factors_is_refused():
    from dcfpb.code_check.suite import scaling_periods, select

    cands = _small_catalogue_candidates()
    with pytest.raises(CodeInputError, match="within the factors"):
        select(cands, asce7_target(4.5, 4.5, 8.0), scaling_periods(2.0, 4.0, 6), 11, 0.9, 1.1, 2)
    with pytest.raises(CodeInputError, match="at least 7"):
        select(cands, asce7_target(1.5, 0.9, 8.0), scaling_periods(2.0, 4.0, 6), 5, 0.25, 4.0, 2)


# --------------------------------------------------------------------------- bounds in the response
def test_lower_friction_gives_the_larger_displacement_and_the_explicit_law_lies_between():
    from dcfpb.bearing.model import BearingModel, radius_from_period
    from dcfpb.code_check.response import governing, run_cases
    from dcfpb.code_check.suite import scaling_periods, select

    cands = _small_catalogue_candidates()
    suite = select(cands, asce7_target(1.5, 0.9, 8.0), scaling_periods(2.0, 4.0, 6), 7, 0.25, 4.0, 2)
    b = BearingModel(phi_mm=100.0, Rs_mm=radius_from_period(4.0), mu0=0.113)
    cases = run_cases(b, suite, 0.11, 0.055, 0.005, 5.0)
    assert cases["lower"]["D_M_mm"] > cases["explicit"]["D_M_mm"] > cases["upper"]["D_M_mm"]
    assert governing(cases)["D_M_mm"] == "lower"


@pytest.mark.integration
def test_lambda_test_from_the_model_is_what_emulated_measured_tests_give():
    from dcfpb.bearing.model import BearingModel, radius_from_period
    from dcfpb.code_check.lab_check import compare
    from dcfpb.code_check.prototype import nominal_and_lambdas, run_sequence, test_sequence

    b = BearingModel(phi_mm=100.0, Rs_mm=radius_from_period(4.0), mu0=0.113, T0_c=20.0)
    tests = test_sequence(420.0, 510.0, 3.1, 10)
    model = nominal_and_lambdas(run_sequence(b, tests, 0.005))
    assert model["lambda_test_max"] > 1.05 and model["lambda_test_min"] < 0.95  # the plate heats within a test
    rel = compare(model, b, tests, 20.0)["relative_difference"]
    for k, v in rel.items():
        assert abs(v) < 0.03, (k, v)


# --------------------------------------------------------------------------- the command
BASE = ["code-check", "--Tb", "4", "--mu0", "0.113", "--mu-n", "0.06", "--S-MS", "1.5", "--S-M1", "0.9"]


def test_code_check_command_reports_bounds_that_order_the_displacements(tmp_path, capsys):
    import json

    from dcfpb.cli import main

    out = tmp_path / "cc.md"
    rc = main([*BASE, "--no-lab-check", "--capacity", "700", "--out", str(out)])
    res = json.loads(capsys.readouterr().out)
    assert rc == 0
    n = res["numbers"]
    assert n["lambda_max"] > 1 > n["lambda_min"] and n["mu_upper"] > n["mu_nominal"] > n["mu_lower"]
    assert n["D_M_lower_mm"] > n["D_M_explicit_mm"] > n["D_M_upper_mm"]  # lower friction, larger displacement
    assert n["D_TM_lower_mm"] >= C.value("torsion_floor") * n["D_M_lower_mm"] - 1e-9
    assert len(res["suite"]) == 11 and {c["clause"] for c in res["checks"]} >= {"bearing geometry"}
    text = out.read_text(encoding="utf-8")
    assert "## 5. Checks" in text and all((tmp_path / f"cc_{k}.png").is_file() for k in ("suite", "loops", "cycles"))


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--S-M1", "0"], "--S-M1"),
        (["--T-L", "-1"], "--T-L"),
        (["--lambda-ae", "0.5", "0.9"], "--lambda-ae MAX"),
        (["--lambda-spec", "1.1", "-0.2"], "--lambda-spec MIN"),
        (["--pairs", "5"], "--pairs"),
        (["--mu0", "0.9"], "--mu0"),
        (["--Rs", "2000"], "--Tb or the plate radius --Rs"),
        (["--sf-min", "0.99", "--sf-max", "1.01"], "within the factors"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, extra, words):
    from dcfpb.cli import main

    argv = [*BASE, "--no-lab-check", "--out", str(tmp_path / "cc.md")]
    # a later value of a repeated option wins in argparse: the bad one replaces the good
    rc = main(argv + extra)
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and words in lines[0] and out == ""
    assert list(tmp_path.iterdir()) == []


def test_the_scaled_suite_rotd100_agrees_with_pyrotd_and_its_mean_meets_the_target():
    pyrotd = pytest.importorskip("pyrotd")
    from dcfpb.code_check.suite import scaling_periods, select

    target = asce7_target(1.5, 0.9, 8.0)
    s = select(_small_catalogue_candidates(), target, scaling_periods(1.9, 4.2, 8), 11, 0.25, 4.0, 2)
    pad = np.zeros(2**14)  # pyrotd works in the frequency domain: padded so the record does not wrap round
    theirs = []
    for p in s["pairs"]:
        res = pyrotd.calc_rotated_spec_accels(
            p["dt_s"],
            p["scale_factor"] * np.concatenate([p["acc_x_g"], pad]),
            p["scale_factor"] * np.concatenate([p["acc_y_g"], pad]),
            1 / s["periods_s"],
            0.05,
            percentiles=[100],
        )
        theirs.append([x.spec_accel for x in res])
        np.testing.assert_allclose(p["scale_factor"] * p["sa_g"], theirs[-1], rtol=0.01)
    assert np.all(np.mean(theirs, axis=0) >= 0.99 * s["target_sa_g"])  # the code's condition, by pyrotd


def test_every_constant_is_a_parameter_and_a_changed_one_changes_the_check(capsys):
    import json

    from dcfpb.cli import main

    def run(*extra):
        assert main([*BASE, "--no-lab-check", *extra]) == 0
        return json.loads(capsys.readouterr().out)

    base = run()
    # the 0.75 of Eqs 17.2-1/-2 taken as 1: lambda_max grows by (1 + 0.2) / (1 + 0.75 x 0.2) with lambda_ae,max 1.2
    full = run("--constant", "lambda_ae_weight=1.0")
    assert full["numbers"]["lambda_max"] == pytest.approx(base["numbers"]["lambda_max"] * 1.2 / 1.15, rel=1e-9)
    # a stricter restoring-force rule fails where the code's passes
    rise = {c["check"]: c for c in run("--constant", "restoring_force_rise=0.2")["checks"]}
    assert not next(c for k, c in rise.items() if k.startswith("restoring"))["passed"]
    with C.overridden({"prototype_amplitudes_DM": [0.5, 1.0]}):
        assert C.values("prototype_amplitudes_DM") == [0.5, 1.0]
    assert C.values("prototype_amplitudes_DM") == [0.25, 0.5, 0.67, 1.0]  # the table again outside the block


@pytest.mark.parametrize("item, words", [("nope=1", "not in the table"), ("torsion_floor=x", "like the table")])
def test_a_bad_constant_is_refused_before_any_work(capsys, item, words):
    from dcfpb.cli import main

    assert main([*BASE, "--no-lab-check", "--constant", item]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]
