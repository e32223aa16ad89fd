"""Section 2.5 dependency study: variants (eqs 2-23/2-24), ratios, thesis comparison, record lookup."""

import numpy as np
import pytest
import xarray as xr

from dcfpb.bearing import friction
from dcfpb.bearing.intensity import velocity_mm_s
from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.simulate import simulate_sdof
from dcfpb.dependency.study import (
    THESIS_NO_T_DISPLACEMENT_RATIO,
    VARIANTS,
    ThesisRecord,
    dependency_ratios,
    dependency_variants,
    ratio_table,
    resolve_records,
    run_dependency_study,
)
from dcfpb.ground_motions import Record

SMALL = dict(grid_extent_mm=600.0)  # precise grid trimmed to the pulse's reach: same physics, faster


@pytest.fixture(scope="module")
def pulse_record():
    t = np.arange(0, 8, 0.01)
    env = np.exp(-(((t - 3.0) / 1.2) ** 2))
    c1 = 0.45 * np.sin(2 * np.pi * t / 1.4) * env
    c2 = 0.30 * np.cos(2 * np.pi * t / 0.9) * env
    pgv = lambda a: float(np.abs(velocity_mm_s(a, 0.01)).max())  # noqa: E731
    rec = Record(rsn=0, dt_s=0.01, acc_c1_g=c1, acc_c2_g=c2, pgv_c1_mm_s=pgv(c1), pgv_c2_mm_s=pgv(c2))
    return ThesisRecord("PULSE", None, "present", "synthetic", rec, "test")


def test_variants_switch_exactly_one_factor():
    v = dependency_variants(BearingModel())
    assert (v["all"].velocity_dep, v["all"].temperature_dep) == (True, True)
    assert (v["no_velocity"].velocity_dep, v["no_velocity"].temperature_dep) == (False, True)
    assert (v["no_temperature"].velocity_dep, v["no_temperature"].temperature_dep) == (True, False)


@pytest.mark.parametrize("variant, eq", [("no_velocity", "2-23"), ("no_temperature", "2-24")])
def test_variant_mu_follows_its_equation(pulse_record, variant, eq):
    """mu of the run = mu0 gamma(60) alpha(v) beta(T_prev) with alpha (eq 2-23) or beta (eq 2-24) set to 1."""
    rec = pulse_record.record
    m = dependency_variants(BearingModel(model="simplified"))[variant]
    ds = simulate_sdof(rec.acc_c1_g, None, rec.dt_s, m)
    speed, t_prev, mu = ds["speed"].values[1:], ds["T"].values[:-1], ds["mu"].values[1:]
    expected = friction.mu(
        m.mu0, 60.0, speed, t_prev, velocity=(variant != "no_velocity"), temperature=(variant != "no_temperature")
    )
    assert np.allclose(mu, expected, rtol=1e-12)
    if variant == "no_temperature":  # the heat is still computed, it just does not feed back
        assert ds.attrs["T_max_C"] > 30.0


def test_switch_already_off_gives_identical_runs(pulse_record):
    """With temperature_dep off in the base model, 'no_temperature' is the full run (ratio exactly 1)."""
    base = BearingModel(temperature_dep=False, **SMALL)
    ds = run_dependency_study([pulse_record], [200.0, 400.0], base, models=("simplified", "precise"))
    r = dependency_ratios(ds)
    assert np.all(r["d_max_mm"].sel(variant="no_temperature").values == 1.0)
    assert np.all(r["F_max_N"].sel(variant="no_temperature").values == 1.0)
    assert np.all(ds["T_max_C"].sel(variant="no_temperature") == ds["T_max_C"].sel(variant="all"))
    # velocity still matters there
    assert not np.all(r["d_max_mm"].sel(variant="no_velocity").values == 1.0)


def test_study_physics_and_bookkeeping(pulse_record):
    ds = run_dependency_study(
        [pulse_record, ThesisRecord("TSD", None, "not_in_peer", "JMA")],
        [150.0, 300.0, 600.0],
        BearingModel(**SMALL),
        models=("simplified",),
        hysteresis_record="PULSE",
        hysteresis_model="simplified",
    )
    assert list(ds["variant"].values) == list(VARIANTS)
    assert "TSD (not_in_peer)" in ds.attrs["unavailable_records"]
    # C1 scaled so its PGV hits each target
    for j, target in enumerate(ds["pgv"].values):
        f = float(ds["scale_factor"].isel(record=0, pgv=j))
        assert f * pulse_record.record.pgv_c1_mm_s == pytest.approx(target, rel=1e-9)
    d = ds["d_max_mm"].sel(model="simplified", variant="all").values[0]
    assert np.all(np.diff(d) > 0)  # stronger pulse, larger displacement
    # beta(T) < 1 once the plate is above 17.5 degC: ignoring it raises friction -> smaller displacement
    ratio = dependency_ratios(ds)["d_max_mm"].sel(model="simplified", variant="no_temperature").values
    assert np.all(ratio < 1.0)
    # the kept loop is the run's own: its peak matches the peak table
    u = ds["hyst_ux_mm"].isel(pgv=2).sel(variant="all").values
    assert np.nanmax(np.abs(u)) == pytest.approx(d[2], rel=1e-12)


def _synthetic(ratio_d_no_t=0.8, ratio_d_no_v=None):
    pgv = np.array([250.0, 500.0, 750.0, 1000.0])
    rec = ["A", "B"]
    d_all = np.array([[100.0, 150.0, 200.0, 261.0], [80.0, 120.0, 160.0, 200.0]])
    d = np.empty((2, 4, 1, 3))
    d[..., 0, 0] = d_all
    d[..., 0, 1] = d_all * (ratio_d_no_v if ratio_d_no_v is not None else np.array([1.3, 1.05, 1.0, 1.0]))
    d[..., 0, 2] = d_all * ratio_d_no_t
    f = np.ones_like(d)
    f[..., 2] = 1.2
    dims = ("record", "pgv", "model", "variant")
    ds = xr.Dataset(
        {"d_max_mm": (dims, d), "F_max_N": (dims, f)},
        coords={"record": rec, "pgv": pgv, "model": ["precise"], "variant": list(VARIANTS)},
    )
    ds.attrs.update(hysteresis_record="A", hysteresis_model="precise")
    return ds


def test_ratio_table_statistics_and_thesis_columns():
    tab = ratio_table(_synthetic(0.8))
    row = tab[
        (tab.variant == "no_temperature") & (tab.quantity == "d_max_mm") & (tab.pgv_m_s == "all") & (tab.n_cases == 8)
    ].iloc[0]
    assert row.mean_ratio == pytest.approx(0.8)
    assert row.mean_abs_error_pct == pytest.approx(20.0)
    assert float(row.thesis_value) == THESIS_NO_T_DISPLACEMENT_RATIO
    assert float(row.gap) == pytest.approx(0.0, abs=1e-12)
    assert row.claim_holds == "yes"
    # velocity: error 30/5 % below 0.5 m/s vs 0 % above -> "matters mainly below 0.5" holds
    low = tab[(tab.variant == "no_velocity") & (tab.quantity == "d_max_mm") & (tab.pgv_m_s == "<0.5")].iloc[0]
    assert low.mean_abs_error_pct == pytest.approx(30.0)
    assert low.claim_holds == "yes"
    assert np.allclose(tab[(tab.variant == "no_temperature") & (tab.quantity == "F_max_N")].mean_ratio, 1.2)


def test_velocity_claim_can_fail():
    ds = _synthetic(0.8, ratio_d_no_v=np.array([1.0, 1.0, 1.3, 1.3]))
    tab = ratio_table(ds)
    low = tab[(tab.variant == "no_velocity") & (tab.quantity == "d_max_mm") & (tab.pgv_m_s == "<0.5")].iloc[0]
    assert low.claim_holds == "no"


def test_jkb_row_compares_with_261_vs_185():
    tab = ratio_table(_synthetic(185.0 / 261.0))
    jkb = tab[tab.records.str.contains("JKB not available")].iloc[0]
    assert jkb.mean_ratio == pytest.approx(185.0 / 261.0)
    assert float(jkb.gap) == pytest.approx(0.0, abs=1e-3)
    assert "261 mm" in jkb.thesis_statement


def test_resolve_records_statuses(tmp_path):
    recs = {r.label: r for r in resolve_records(["KNA", "TSD", "JKB", "RSN960"])}
    assert recs["KNA"].present and recs["KNA"].rsn == 1111
    assert recs["TSD"].status == "not_in_peer" and not recs["TSD"].present
    assert recs["JKB"].status == "missing" and "1106" in recs["JKB"].detail
    assert recs["RSN960"].record.rsn == 960
    with pytest.raises(ValueError, match="XYZ.*thesis_table_2-4.csv"):
        resolve_records(["XYZ"])
    with pytest.raises(FileNotFoundError, match="nope.nc"):
        resolve_records(["KNA"], catalogues=[tmp_path / "nope.nc"])


def test_hysteresis_model_must_be_run(pulse_record):
    with pytest.raises(ValueError, match="hysteresis_model 'precise'"):
        run_dependency_study(
            [pulse_record],
            [250.0],
            BearingModel(),
            models=("simplified",),
            hysteresis_record="PULSE",
            hysteresis_model="precise",
        )


def test_no_available_record_is_an_error():
    with pytest.raises(ValueError, match="none of the requested records"):
        run_dependency_study([ThesisRecord("TSD", None, "not_in_peer", "JMA")], [250.0], BearingModel())
