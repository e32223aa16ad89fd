"""Decomposition runs (section 3.5.3): override semantics and limits that must hold exactly."""

import numpy as np
import pytest
import xarray as xr

from dcfpb.bearing.model import BearingModel
from dcfpb.bearing.simulate import simulate_sdof
from dcfpb.decomposition import decompose, eta_factors, four_runs
from dcfpb.decomposition.runs import QUANTITIES, common_length
from dcfpb.decomposition.study import SetRecord, bis_label, bis_variants, run_database, run_record_set
from dcfpb.ground_motions import Record


def test_eta_factors_are_the_printed_ratios():
    f = eta_factors(100.0, 110.0, 120.0, 150.0)
    assert f["etaV"] == pytest.approx(1.1)  # eq 3-17
    assert f["etaT"] == pytest.approx(1.2)  # eq 3-18
    assert f["eta0C"] == pytest.approx(1.25)  # eq 3-19
    assert f["etaT"] * f["eta0C"] == pytest.approx(f["ratio_2D_1D"])
    assert np.isnan(eta_factors(0.0, 1.0, 1.0, 1.0)["etaT"])


def test_common_length_cuts_to_the_shorter_component():
    a, b = common_length(np.ones(10), np.ones(7))
    assert a.size == b.size == 7


def test_zero_second_component_gives_unit_factors(pulse):
    c1, _, dt = pulse
    r = decompose(c1, np.zeros_like(c1), dt, BearingModel())
    # with C2 = 0 the 2D run is the 1D run, so every override imposes the run's own history
    for k in ("etaV", "etaT", "eta0C", "ratio_2D_1D", "bT", "bT_rise", "bv", "bmu"):
        assert r.values[k] == 1.0, k
    assert r.values["d1D_mm"] > 50.0  # the pulse makes the bearing slide


def test_imposing_own_histories_reproduces_the_run(pulse):
    c1, c2, dt = pulse
    m = BearingModel()
    runs = four_runs(c1, c2, dt, m)
    own = runs["1D"]
    again = simulate_sdof(c1, None, dt, m, v_override_mm_s=own["speed"].values, T_override_c=own["T"].values)
    np.testing.assert_array_equal(again["ux"].values, own["ux"].values)
    # every run of a case lives on the same grid
    assert len({ds.sizes["time"] for ds in runs.values()}) == 1


def test_switched_off_dependency_makes_its_factor_one(pulse):
    c1, c2, dt = pulse
    no_t = decompose(c1, c2, dt, BearingModel(temperature_dep=False))
    assert no_t.values["etaT"] == 1.0  # the 2D temperature cannot enter mu
    no_v = decompose(c1, c2, dt, BearingModel(velocity_dep=False))
    assert no_v.values["etaV"] == 1.0  # the 2D speed cannot enter mu
    const = decompose(c1, c2, dt, BearingModel(model="constant", mu0=0.04))
    assert const.values["etaV"] == const.values["etaT"] == 1.0
    assert const.values["eta0C"] == pytest.approx(const.values["ratio_2D_1D"])


def test_second_component_changes_the_2d_run_only(pulse):
    c1, c2, dt = pulse
    r = decompose(c1, c2, dt, BearingModel())
    # the bidirectional run heats more and sees larger speeds than C1 alone
    assert r.values["bT"] > 1.0 and r.values["bv"] > 1.0 and r.values["bmu"] < 1.0
    assert r.values["T2D_max_c"] > r.values["T1D_max_c"]
    # d_Vxy and d_Txy are C1-only runs: neither equals the 2D peak
    assert r.values["dTxy_mm"] != r.values["d2D_mm"]


def test_mirrored_second_component_gives_the_same_factors(pulse):
    c1, c2, dt = pulse
    a = decompose(c1, c2, dt, BearingModel()).values
    b = decompose(c1, -c2, dt, BearingModel()).values
    for k in ("d1D_mm", "dVxy_mm", "dTxy_mm", "d2D_mm", "etaT", "eta0C", "bT"):
        assert b[k] == pytest.approx(a[k], rel=1e-12, abs=1e-12), k


def test_bis_variants_of_table_3_5():
    v = bis_variants(BearingModel(), mu0=[0.015, 0.075, 0.135], Rs_mm=[2000, 4500, 8000], phi_mm=[200, 400, 600])
    assert list(v)[0] == "IS-0.075-6-400"
    assert len(v) == 7  # base + 2 per parameter (the base value repeats)
    assert {
        "IS-0.015-6-400",
        "IS-0.135-6-400",
        "IS-0.075-4-400",
        "IS-0.075-8-400",
        "IS-0.075-6-200",
        "IS-0.075-6-600",
    } <= set(v)
    assert bis_label(BearingModel(Rs_mm=8000)) == "IS-0.075-8-400"


def _record(rsn, c1, c2, dt, **meta):
    v1 = np.max(np.abs(np.cumsum(c1) * dt * 9806.65))
    v2 = np.max(np.abs(np.cumsum(c2) * dt * 9806.65))
    return Record(
        rsn=rsn,
        dt_s=dt,
        acc_c1_g=c1,
        acc_c2_g=c2,
        pgv_c1_mm_s=v1,
        pgv_c2_mm_s=v2,
        metadata={"event": "synthetic", "station": str(rsn), "M": 7.0, "Rjb_km": 5.0, **meta},
    )


def test_record_set_scales_c1_to_each_pgv(pulse):
    c1, c2, dt = pulse
    rec = _record(1, c1, c2, dt, fault_class="SS")
    ds = run_record_set([SetRecord("P1", rec)], [300.0, 600.0], BearingModel())
    assert ds["value"].dims == ("record", "pgv", "quantity")
    assert list(ds["quantity"].values) == list(QUANTITIES)
    pgv = ds["value"].sel(quantity="pgv_c1_mm_s").values[0]
    np.testing.assert_allclose(pgv, [300.0, 600.0], rtol=1e-9)
    d1 = ds["value"].sel(quantity="d1D_mm").values[0]
    assert d1[1] > d1[0]  # a stronger input moves the bearing further


def test_database_parallel_equals_serial(pulse):
    c1, c2, dt = pulse
    recs = [_record(1, c1, c2, dt, fault_class="SS"), _record(2, 0.8 * c2, 0.5 * c1, dt, fault_class="R")]
    models = bis_variants(BearingModel(), mu0=[0.03])
    serial = run_database(recs, models, workers=1)
    parallel = run_database(recs, models, workers=2)
    assert serial["value"].dims == ("bis", "record", "quantity")
    np.testing.assert_array_equal(serial["value"].values, parallel["value"].values)
    assert list(serial["fault_class"].values) == ["SS", "R"]


def test_database_gathered_from_record_chunks_is_the_database_run_at_once(pulse, tmp_path):
    """Each chunk's records run apart, written and read back; the gather puts them in the catalogue order and
    equals the database run at once, names of any length included."""
    from dcfpb.decomposition.gather import empty_chunk, gather_database

    c1, c2, dt = pulse
    recs = [
        _record(1, c1, c2, dt, fault_class="SS"),
        _record(2, 0.8 * c2, 0.5 * c1, dt, fault_class="R", event="a much longer event name than the others"),
        _record(3, 0.6 * c1, 0.9 * c2, dt, fault_class="N"),
    ]
    models = bis_variants(BearingModel(), mu0=[0.03])
    whole = run_database(recs, models)
    parts = []
    for k, chunk in enumerate(([recs[1]], [recs[2], recs[0]])):
        run_database(chunk, models).to_netcdf(tmp_path / f"chunk_{k}.nc")
        parts.append(xr.load_dataset(tmp_path / f"chunk_{k}.nc"))
    empty_chunk(2, 3).to_netcdf(tmp_path / "chunk_2.nc")
    parts.append(xr.load_dataset(tmp_path / "chunk_2.nc"))
    got = gather_database(parts, [1, 2, 3])
    np.testing.assert_array_equal(got["value"].values, whole["value"].values)
    for name in whole.coords:
        a, b = got[name].values, whole[name].values
        assert np.array_equal(a, b, equal_nan=True) if b.dtype.kind == "f" else a.tolist() == b.tolist(), name
    assert got.attrs["n_records"] == 3
    with pytest.raises(ValueError, match="RSN"):
        gather_database(parts[:1], [1, 2, 3])


def test_variant_groups_of_the_stage():
    from dcfpb.decomposition.stage import bearing_from_config, variant_groups, variants_from_config

    cfg = {
        "model": {"phi_mm": 400, "Rs_mm": 4500, "mu0": 0.075, "pressure_mpa": 60, "T0_c": 20, "model": "simplified"},
        "decomposition": {"database": {"bis": {"mu0": [0.135, 0.015], "Rs_mm": [8000], "phi_mm": []}}},
    }
    models = variants_from_config(cfg)
    groups = variant_groups(models, bearing_from_config(cfg["model"]))
    assert groups["mu0"] == ["IS-0.015-6-400", "IS-0.075-6-400", "IS-0.135-6-400"]  # sorted by mu0
    assert groups["Rs_mm"] == ["IS-0.075-6-400", "IS-0.075-8-400"]
    assert groups["phi_mm"] == ["IS-0.075-6-400"]
    with pytest.raises(ValueError, match="missing"):
        bearing_from_config({"phi_mm": 400})


@pytest.mark.parametrize("model", [BearingModel(), BearingModel(model="precise", grid_spacing_mm=25.0)])
def test_kernel_views_give_the_numbers_of_the_datasets(pulse, model):
    # decompose reads the kernel histories directly; the simulate_sdof Datasets are the reference
    c1, c2, dt = pulse
    lean = decompose(c1, 0.7 * c2, dt, model).values
    full = decompose(c1, 0.7 * c2, dt, model, keep_runs=True).values
    assert lean.keys() == full.keys()
    for k in lean:
        assert lean[k] == full[k] or (np.isnan(lean[k]) and np.isnan(full[k])), k
