"""Spectra cube, class means, Table 4-7/4-9/4-10 builders on synthetic records."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest
from test_spectra import pulse_pair

from dcfpb.spectra import batch as B
from dcfpb.spectra import cube as C
from dcfpb.spectra.friction_table import mu0_table, with_mu0_source
from dcfpb.spectra.grid import SpectraGrid
from dcfpb.spectra.records import META_KEYS, ClassRecords
from dcfpb.spectra.stats import class_spectra, record_values
from dcfpb.spectra.tables import (
    THESIS_TABLE_4_10,
    optimum_rows,
    table_4_7,
    table_4_9,
    table_4_10,
    table_4_10_for_source,
)


def _meta(duration, **kw):
    m = {k: None for k in META_KEYS}
    m.update(event="synthetic", station="s", source="test", duration_s=duration, M=6.7, Rjb_km=1.0, pulse=1)
    m.update(kw)
    return m


def _small_case():
    recs = {101: pulse_pair(seed=1), 102: pulse_pair(amp_g=0.5, seed=2), 201: pulse_pair(amp_g=0.25, seed=3)}
    cr = ClassRecords(
        members={"NF65": [(101, "x", _meta(6.0)), (102, "x", _meta(6.0))], "SD": [(201, "x", _meta(6.0))]},
        empty={"LD": "no catalogue record has Rjb > 30 km"},
    )
    pairs = [
        (rsn, cls, SimpleNamespace(rsn=rsn, acc_c1_g=recs[rsn][0], acc_c2_g=recs[rsn][1], dt_s=recs[rsn][2]))
        for cls in cr.members
        for rsn, _, _ in cr.members[cls]
    ]
    grid = SpectraGrid(mu_n=(0.03, 0.06), Tb_s=(3, 5), models=("simplified", "precise"), grid_extent_mm=600.0)
    return recs, cr, pairs, grid


def _cube(cr, pairs, grid, threads):
    mp = pytest.MonkeyPatch()
    mp.setattr(C, "load_pairs", lambda _cr: pairs)
    try:
        return C.compute_spectra(cr, grid, precise_classes=["NF65"], threads=threads, batch_size=5)
    finally:
        mp.undo()


@pytest.fixture(scope="module")
def small_cube():
    recs, cr, pairs, grid = _small_case()
    return _cube(cr, pairs, grid, threads=1), recs, grid


def test_cube_is_bit_identical_on_one_and_two_threads(small_cube):
    ds1, _, _ = small_cube
    _, cr, pairs, grid = _small_case()
    ds2 = _cube(cr, pairs, grid, threads=2)
    assert set(ds1.data_vars) == set(ds2.data_vars)
    for name in ds1.data_vars:
        a, b = ds1[name].values, ds2[name].values
        if a.dtype.kind == "f":
            assert np.array_equal(a, b, equal_nan=True) and a.tobytes() == b.tobytes(), name
        else:
            assert np.array_equal(a, b), name


def test_cube_layout_and_empty_class(small_cube):
    ds, _, grid = small_cube
    assert ds["d_mm"].dims == ("record", "mu_n", "Tb_s", "dims", "model")
    assert ds["d_txy_mm"].dims == ("record", "mu_n", "Tb_s", "model")
    assert list(ds["record"].values) == [101, 102, 201]
    assert list(ds["cls"].values) == ["NF65", "NF65", "SD"]
    assert dict(zip(ds["class_name"].values, ds["n_records"].values, strict=False)) == {"NF65": 2, "SD": 1, "LD": 0}
    assert "Rjb" in str(ds["class_note"].sel(class_name="LD").values)
    # precise only for NF65, simplified everywhere
    assert np.isnan(ds["d_mm"].sel(record=201, model="precise")).all()
    assert np.isfinite(ds["d_mm"].sel(model="simplified")).all()
    assert np.isfinite(ds["d_mm"].sel(record=[101, 102], model="precise")).all()
    assert ds.attrs["n_runs"] == (3 + 2) * 4 * 3 and ds.attrs["runs_per_s"] > 0
    assert ds["Rs_mm"].values == pytest.approx(grid.Rs_mm)


def test_cube_cell_equals_a_direct_serial_run(small_cube):
    ds, recs, grid = small_cube
    mu0 = float(ds["mu0"].sel(mu_n=0.06, model="simplified"))
    m = C.bearing(grid, "simplified", mu0, 1)
    ref = B.batch_reference([recs[102]], [0], [m], grid.dt_s)[0]
    cell = ds.sel(record=102, mu_n=0.06, Tb_s=5.0, model="simplified")
    assert float(cell["d_mm"].sel(dims=1)) == ref[B.OUT_D1]
    assert float(cell["a_g"].sel(dims=2)) == ref[B.OUT_A2]
    assert float(cell["d_txy_mm"]) == ref[B.OUT_DT]


def test_mu0_table_reproduces_mu_n(small_cube):
    ds, _, grid = small_cube
    # the runs use the thesis points (Table 4-9: mu_n 0.03 -> 0.041, 0.06 -> 0.113), the same for both models
    assert ds.attrs["mu0_source"] == "thesis"
    assert ds["mu0"].values.tolist() == [[0.041, 0.041], [0.113, 0.113]]
    assert not ds["mu0_extrapolated"].values.any()
    # each model's calibrated mu0 gives back the nominal mu_n on T05 (eq 4-1) ...
    table = mu0_table(grid, "per_model", "thesis")
    assert table["mu_n_check_calibrated"].values == pytest.approx(
        np.repeat(ds["mu_n"].values[:, None], 2, axis=1), abs=1e-6
    )
    # ... and heating lowers mu below mu0 on T05, more so for a larger mu0
    ratio = table["mu0_calibrated"].values / ds["mu_n"].values[:, None]
    assert (ratio > 1).all() and (ratio[1] > ratio[0]).all()
    t = table_4_7(table)
    assert t["mu0_thesis"].tolist() == [0.041, 0.113] and t["mu0_thesis_mu0"].tolist() == [0.041, 0.113]
    assert (
        t["mu0_calibrated_mu0_simplified"].tolist() == table["mu0_calibrated"].sel(model="simplified").values.tolist()
    )
    assert set(t["mu0_source"]) == {"thesis"} and set(t["thesis_mu0_basis"]) == {"published"}


def test_cube_with_the_other_mu0_source_runs_the_calibrated_bearing(small_cube):
    ds, recs, grid = small_cube
    simple = dataclasses.replace(grid, models=("simplified",))
    table = with_mu0_source(mu0_table(simple), "calibrated")
    mu0 = float(table["mu0"].sel(mu_n=0.06, model="simplified"))
    assert table.attrs["mu0_source"] == "calibrated" and mu0 > float(ds["mu0"].sel(mu_n=0.06, model="simplified"))
    ref = B.batch_reference([recs[102]], [0], [C.bearing(simple, "simplified", mu0, 1)], grid.dt_s)[0]
    _, cr, pairs, _ = _small_case()
    mp = pytest.MonkeyPatch()
    mp.setattr(C, "load_pairs", lambda _cr: pairs)
    try:
        cal = C.compute_spectra(cr, simple, precise_classes=[], threads=1, mu0=table)
    finally:
        mp.undo()
    assert cal.attrs["mu0_source"] == "calibrated"
    assert float(cal["d_mm"].sel(record=102, mu_n=0.06, Tb_s=5.0, dims=1, model="simplified")) == ref[B.OUT_D1]


def test_class_means_are_means_of_records_and_ratios_of_records(small_cube):
    ds, _, _ = small_cube
    cs = class_spectra(ds, "simplified")
    per = record_values(ds, "simplified")
    nf = per.sel(record=[101, 102])
    assert float(cs["d_1d_mm"].sel(class_name="NF65", mu_n=0.03, Tb_s=3)) == pytest.approx(
        float(nf["d_1d_mm"].sel(mu_n=0.03, Tb_s=3).mean())
    )
    r = nf["d_2d_mm"] / nf["d_1d_mm"]
    assert float(cs["d2d_d1d"].sel(class_name="NF65", mu_n=0.06, Tb_s=5)) == pytest.approx(
        float(r.sel(mu_n=0.06, Tb_s=5).mean())
    )
    assert np.isnan(cs["d_1d_mm"].sel(class_name="LD")).all() and not bool(cs["has_model_runs"].sel(class_name="LD"))
    assert float(cs["limit_upper_mm"].sel(Tb_s=3)) == pytest.approx(0.15 * 2 * float(ds["Rs_mm"].sel(Tb_s=3)))
    # precise class means exist only where precise was run
    cp = class_spectra(ds, "precise")
    assert bool(cp["has_model_runs"].sel(class_name="NF65")) and not bool(cp["has_model_runs"].sel(class_name="SD"))


@pytest.fixture(scope="module")
def other_cube(small_cube):
    """The cells of Tb 5 s again with the calibrated mu0 (the pipeline's simulate_spectra_other_mu0)."""
    ds, _, grid = small_cube
    sub = dataclasses.replace(grid, Tb_s=(5.0,), models=("simplified",))
    _, cr, pairs, _ = _small_case()
    mp = pytest.MonkeyPatch()
    mp.setattr(C, "load_pairs", lambda _cr: pairs)
    try:
        return C.compute_spectra(
            cr, sub, precise_classes=[], threads=1, mu0=with_mu0_source(mu0_table(sub), "calibrated")
        )
    finally:
        mp.undo()


def test_table_4_9_lists_thesis_records_first_and_missing_ones(small_cube, other_cube):
    ds, _, _ = small_cube
    t = table_4_9(ds, [180, 102], tb_s=5.0, model="simplified", cls="NF65", other=other_cube)
    assert list(t["row"][:3]) == [
        "mu0 (thesis, Table 4-9)",
        "mu0 (thesis points)",
        "mu0 (T05 calibration, simplified model)",
    ]
    assert list(t["mu0_source"][:3]) == ["printed", "thesis", "calibrated"]
    assert t.loc[0, "0.03"] == 0.041 and t.loc[0, "0.06"] == 0.113  # printed mu0 row of Table 4-9
    assert t.loc[2, "0.06"] == float(other_cube["mu0"].sel(mu_n=0.06, model="simplified")) > 0.113
    d = t[t["row"].str.startswith("d_1D")]
    assert list(d["row"]) == ["d_1D (RSN 102)"] * 2 + ["d_1D (RSN 101)"] * 2 + ["d_1D (RSN 180)"]
    assert list(d["mu0_source"][:2]) == ["thesis", "calibrated"]
    assert d.iloc[0]["role"] == "thesis record" and "missing" in d.iloc[4]["role"]
    assert math.isnan(d.iloc[4]["0.03"])
    assert d.iloc[0]["0.06"] == float(ds["d_mm"].sel(record=102, mu_n=0.06, Tb_s=5.0, dims=1, model="simplified"))
    assert d.iloc[1]["0.06"] == float(
        other_cube["d_mm"].sel(record=102, mu_n=0.06, Tb_s=5.0, dims=1, model="simplified")
    )
    # a larger mu0 for the same mu_n: the calibrated bearing slides less
    assert d.iloc[1]["0.06"] < d.iloc[0]["0.06"]


def _synthetic_class_spectra(small_cube, d, a):
    ds, _, _ = small_cube
    cs = class_spectra(ds, "simplified").copy(deep=True)
    cs["d_1d_mm"].loc[{"class_name": "NF65"}] = d
    cs["a_1d_g"].loc[{"class_name": "NF65"}] = a
    return cs


def test_table_4_10_applies_the_rule_per_tb_and_shows_the_thesis_row(small_cube):
    ds, _, _ = small_cube
    rs = ds["Rs_mm"].values  # 2Rs: ~2236 mm at 3 s, ~6210 mm at 5 s
    # Tb 3: both mu_n admissible, mu_n 0.06 has smaller d and a -> 0.06
    # Tb 5: mu_n 0.06 violates mu_n < d/2Rs (d 300 < 373 mm) -> 0.03
    d = np.array([[300.0, 500.0], [200.0, 300.0]])
    a = np.array([[0.20, 0.10], [0.15, 0.12]])
    assert 0.03 * 2 * rs[1] < 500 < 0.15 * 2 * rs[1]
    cs = _synthetic_class_spectra(small_cube, d, a)
    rows = optimum_rows(cs, [3, 5], ["NF65"])
    assert rows["mu_n"].tolist() == [0.06, 0.03]
    assert rows["d_1d_mm"].tolist() == [200.0, 500.0]
    # the same grid with the calibrated mu0: at Tb 3 mu_n 0.03 now has the smaller d and a -> 0.03
    cal = _synthetic_class_spectra(
        small_cube, np.array([[150.0, 500.0], [200.0, 300.0]]), np.array([[0.10, 0.10], [0.15, 0.12]])
    )
    cal.attrs["mu0_source"] = "calibrated"
    spectra = {("classified", "thesis"): cs, ("classified", "calibrated"): cal}
    t = table_4_10(spectra, [3, 5, 9], ["NF65", "LD"], configured=("classified", "thesis"))
    assert len(t) == 2 * 3 * 2  # class x Tb x (record set, mu0 source), long form
    nf3 = t[(t["class"] == "NF65") & (t["Tb_s"] == 3)].set_index("mu0_source")
    assert nf3.loc["thesis", "configured"] and not nf3.loc["calibrated", "configured"]
    assert set(nf3["mu_n_thesis"]) == {THESIS_TABLE_4_10["NF65"][3][0]}
    assert (nf3.loc["thesis", "mu_n"], nf3.loc["calibrated", "mu_n"]) == (0.06, 0.03)
    assert nf3.loc["thesis", "mu0"] == 0.113 and not nf3.loc["thesis", "mu0_extrapolated"]  # Table 4-9 point
    assert nf3.loc["thesis", "d_1d_gap_pct"] == pytest.approx(100 * (200 / 250 - 1))
    assert nf3.loc["calibrated", "d_1d_gap_pct"] == pytest.approx(100 * (150 / 250 - 1))
    assert set(nf3["n_records"]) == {2}
    # the thesis's Tb 3 s optimum is mu_n 0.09, not on this grid and no fine grid given: not interpolated
    assert nf3["d_1d_mm_at_thesis_cell"].isna().all() and set(nf3["status_fine"]) == {"no fine grid"}
    nf9 = t[(t["class"] == "NF65") & (t["Tb_s"] == 9)]
    assert set(nf9["status"]) == {"Tb not on the spectra grid"} and not nf9["mu0_extrapolated"].any()
    ld = t[t["class"] == "LD"]
    assert ld["mu_n"].isna().all() and set(ld["status"]) == {"class empty"}
    assert "utopia" in t.attrs["rule"]
    # the figures read the configured pair's rows back under the plain names
    view = table_4_10_for_source(t)
    assert view["mu_n"].tolist()[:2] == [0.06, 0.03] and "status" in view
    assert table_4_10_for_source(t, "calibrated")["mu_n"].tolist()[:2] == [0.03, 0.03]
    with pytest.raises(ValueError, match="no rows of record set 'thesis_tables'"):
        table_4_10_for_source(t, record_set="thesis_tables")


def test_the_cube_gathered_from_its_periods_is_the_cube_run_at_once(small_cube):
    """Each period run alone, then gathered (in any order): the same cells, the same coordinates, runs summed."""
    from dcfpb.spectra.gather import gather_periods

    ds, _, grid = small_cube
    _, cr, pairs, _ = _small_case()
    parts = [_cube(cr, pairs, dataclasses.replace(grid, Tb_s=(tb,)), 1) for tb in reversed(grid.Tb_s)]
    got = gather_periods(parts)
    assert list(got["Tb_s"].values) == list(ds["Tb_s"].values)
    for name in ("d_mm", "a_g", "T_max_c", "d_txy_mm", "a_txy_g", "mu0", "Rs_mm", "n_records"):
        np.testing.assert_array_equal(got[name].values, ds[name].values, err_msg=name)  # NaN cells alike
    assert got.attrs["n_runs"] == ds.attrs["n_runs"] and got.attrs["n_jobs"] == ds.attrs["n_jobs"]
    with pytest.raises(ValueError, match="given twice"):
        gather_periods(parts + parts[:1])
    other = _cube(cr, pairs, dataclasses.replace(grid, Tb_s=(4.0,), mu_n=(0.03,)), 1)
    with pytest.raises(ValueError, match="do not fit together"):
        gather_periods(parts + [other])


def test_the_cube_gathered_from_record_chunks_is_the_cube_run_at_once(small_cube):
    """Each record chunk run alone (its members from the record index), then gathered: the same cells in the
    cube's record order, the class counts of the whole set, the runs summed; a missing chunk is refused."""
    from dcfpb.spectra.gather import gather_chunks
    from dcfpb.spectra.records import chunk_members, record_index

    ds, _, grid = small_cube
    _, cr, pairs, _ = _small_case()
    index = record_index(cr, ["NF65", "SD", "LD"], 2)
    chunks = sorted(set(index["record_chunk"].values.tolist()))
    parts = []
    for chunk in reversed(chunks):
        mine = {rsn for rsn, _, _ in chunk_members(index, chunk)}
        sub = ClassRecords(members={c: [m for m in ms if m[0] in mine] for c, ms in cr.members.items()})
        sub.members = {c: ms for c, ms in sub.members.items() if ms}
        parts.append(_cube(sub, [p for p in pairs if p[0] in mine], grid, 1))
    got = gather_chunks(parts, index, ["NF65"])
    assert list(got["record"].values) == list(ds["record"].values)
    for name in ("d_mm", "a_g", "T_max_c", "d_txy_mm", "a_txy_g", "mu0", "n_records", "class_note", "cls"):
        np.testing.assert_array_equal(got[name].values, ds[name].values, err_msg=name)
    assert got.attrs["n_runs"] == ds.attrs["n_runs"] and got.attrs["precise_classes"] == ds.attrs["precise_classes"]
    if len(parts) > 1:
        with pytest.raises(ValueError, match="record index does not"):
            gather_chunks(parts[1:], index, ["NF65"])


def test_chunks_read_back_from_files_keep_every_class_name(small_cube, tmp_path):
    """A chunk whose class names are short (SD) read first: the gathered cube, written and read back, still
    says NF65 for the other records (a netCDF string keeps the width of the file it came from)."""
    import xarray as xr

    from dcfpb.spectra.gather import gather_chunks
    from dcfpb.spectra.records import record_index

    ds, _, grid = small_cube
    _, cr, pairs, _ = _small_case()
    index = record_index(cr, ["NF65", "SD", "LD"], 1)
    parts = []
    for k, cls in enumerate(("SD", "NF65")):
        sub = ClassRecords(members={cls: cr.members[cls]})
        _cube(sub, [p for p in pairs if p[1] == cls], grid, 1).to_netcdf(tmp_path / f"chunk_{k}.nc")
        parts.append(xr.load_dataset(tmp_path / f"chunk_{k}.nc"))
    gather_chunks(parts, index, ["NF65"]).to_netcdf(tmp_path / "cube.nc")
    got = xr.load_dataset(tmp_path / "cube.nc")
    assert got["cls"].values.tolist() == ds["cls"].values.tolist() == ["NF65", "NF65", "SD"]
    assert got["class_name"].values.tolist() == ds["class_name"].values.tolist()


def test_a_mu0_source_slice_of_a_fine_grid_says_which_source_it_is(small_cube):
    """The fine selection grid holds both sources along a dimension; a slice read as a cube carries its own."""
    import xarray as xr

    from dcfpb.audit.provenance.attributes import MissingAttributeError
    from dcfpb.spectra.fine_selection import source_slice

    ds, _, _ = small_cube
    slices = [ds.expand_dims(mu0_source=[s]) for s in ("thesis", "calibrated")]
    fine = xr.concat(slices, dim="mu0_source", data_vars="minimal", coords="minimal", compat="override")
    fine.attrs = {k: v for k, v in ds.attrs.items() if k != "mu0_source"}  # as selection_cube writes it
    for source in ("thesis", "calibrated"):
        assert class_spectra(source_slice(fine, source), "simplified").attrs["mu0_source"] == source
    with pytest.raises(MissingAttributeError, match="no attribute 'mu0_source'"):
        class_spectra(fine.sel(mu0_source="thesis", drop=True), "simplified")  # never guessed
