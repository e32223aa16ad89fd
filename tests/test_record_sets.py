"""Record sets of a class (thesis tables / classified) and the fine optimum-selection grid of Table 4-10."""

from __future__ import annotations

import csv
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from test_spectra import pulse_pair
from test_spectra_cube import _meta

from dcfpb.ground_motions.catalogue import catalogue_rows, write_catalogue
from dcfpb.ground_motions.record import embedded_catalogue
from dcfpb.ground_motions.stage import build_source
from dcfpb.spectra import batch as B
from dcfpb.spectra import cube as C
from dcfpb.spectra.fine_selection import (
    fine_1d,
    fine_2d,
    fine_optima,
    fine_runs,
    optima_dataset,
    optima_picks,
    selection_cube,
    selection_grid,
    source_slice,
)
from dcfpb.spectra.friction_table import mu0_table
from dcfpb.spectra.gather import gather_selection
from dcfpb.spectra.grid import SpectraGrid, within_limits
from dcfpb.spectra.records import (
    ClassRecords,
    class_records,
    present_classes,
    record_index,
    selection_index,
    thesis_class_rsns,
)
from dcfpb.spectra.selection import select_optimum
from dcfpb.spectra.stats import class_spectra
from dcfpb.spectra.tables import THESIS_TABLE_4_10, table_4_10

RAW = Path(__file__).resolve().parents[1] / "src" / "dcfpb" / "data" / "thesis"
CLASSES = ["NF65", "NF70", "NF75", "SD", "LD"]


def test_thesis_tables_map_to_their_classes():
    got = thesis_class_rsns()
    for table, cls in zip(("4-2", "4-3", "4-4", "4-5", "4-6"), CLASSES, strict=True):
        with open(RAW / f"thesis_table_{table}.csv", newline="") as fh:
            assert got[cls] == [int(r["rsn"]) for r in csv.DictReader(fh)]
    assert 180 in got["NF65"] and 143 in got["NF70"] and 1231 in got["NF75"] and 6952 in got["SD"]
    assert 738 in got["LD"] and all(len(v) == 6 for v in got.values())


@pytest.fixture(scope="module")
def nga_nc(tmp_path_factory):
    path = tmp_path_factory.mktemp("nga") / "catalogue_nga_west2.nc"
    write_catalogue(build_source({}, "nga_west2"), path)
    return str(path)


def test_thesis_table_sets_with_the_shipped_records(nga_nc):
    cr = class_records([None, nga_nc], CLASSES)
    n = {c: len(cr.thesis_members.get(c, [])) for c in CLASSES}
    assert n == {"NF65": 6, "NF70": 6, "NF75": 6, "SD": 4, "LD": 3}
    assert sorted(cr.thesis_missing("SD")) == [5482, 5664] and sorted(cr.thesis_missing("LD")) == [573, 832, 838]
    assert {r for r, _, _ in cr.thesis_members["NF65"]} == set(thesis_class_rsns()["NF65"])
    # every record once, however many sets hold it
    assert len(cr.rsns()) == len(set(cr.rsns()))
    # FEMA P695 alone: the thesis-table set is the thesis records it holds, nothing substituted
    fema = class_records([None], CLASSES)
    assert {r for r, _, _ in fema.thesis_members["NF65"]} == {182, 1063}
    assert "LD" not in fema.thesis_members and fema.thesis_missing("LD") == thesis_class_rsns()["LD"]


def test_classified_set_is_what_the_classifier_says():
    rows = catalogue_rows(embedded_catalogue())
    cr = class_records([None], CLASSES)
    for cls in CLASSES:
        want = sorted(r["rsn"] for r in rows if r["class"] == cls)
        assert [r for r, _, _ in cr.members.get(cls, [])] == want
    assert cr.members and "LD" in cr.empty  # FEMA P695 has no Rjb > 30 km record


# ----------------------------------------------------------------------------- synthetic cubes
RECS = {
    101: pulse_pair(seed=1),
    102: pulse_pair(amp_g=0.5, seed=2),
    103: pulse_pair(amp_g=0.2, seed=4),
    201: pulse_pair(amp_g=0.25, seed=3),
}


def _cr():
    """NF65 classified {101, 102}; the NF65 thesis table lists {102, 103, 999} (999 absent)."""
    return ClassRecords(
        members={"NF65": [(101, "x", _meta(6.0)), (102, "x", _meta(6.0))], "SD": [(201, "x", _meta(6.0))]},
        thesis_members={"NF65": [(102, "x", _meta(6.0)), (103, "x", _meta(6.0))]},
        thesis_rsns={"NF65": [102, 103, 999]},
    )


def _pairs(cr):
    return [
        (rsn, cls, SimpleNamespace(rsn=rsn, acc_c1_g=RECS[rsn][0], acc_c2_g=RECS[rsn][1], dt_s=RECS[rsn][2]))
        for rsn, _, _, cls, _ in cr.records()
    ]


@pytest.fixture()
def synthetic(monkeypatch):
    monkeypatch.setattr(C, "load_pairs", _pairs)


GRID = SpectraGrid(mu_n=(0.03, 0.06), Tb_s=(3.0,), models=("simplified",), grid_extent_mm=600.0)


@pytest.fixture(scope="module")
def cubes():
    mp = pytest.MonkeyPatch()
    mp.setattr(C, "load_pairs", _pairs)
    try:
        table = mu0_table(GRID, "per_model", "thesis")
        from dcfpb.spectra.friction_table import with_mu0_source

        return {
            src: C.compute_spectra(_cr(), GRID, (), 1, mu0=with_mu0_source(table, src))
            for src in ("thesis", "calibrated")
        }
    finally:
        mp.undo()


@pytest.mark.integration
def test_record_set_and_mu0_source_are_independent(cubes):
    th = cubes["thesis"]
    assert list(th["record"].values) == [101, 102, 201, 103]  # 102 is in both sets, simulated once
    assert list(th["thesis_cls"].values) == ["", "NF65", "", "NF65"]
    per = th["d_mm"].sel(dims=1, model="simplified")
    for src, cube in cubes.items():
        for rs, rsns in (("classified", [101, 102]), ("thesis_tables", [102, 103])):
            cs = class_spectra(cube, "simplified", record_set=rs)
            assert cs.attrs["mu0_source"] == src and cs.attrs["record_set"] == rs
            want = cube["d_mm"].sel(dims=1, model="simplified", record=rsns).mean("record")
            np.testing.assert_allclose(cs["d_1d_mm"].sel(class_name="NF65").values, want.values)
            nf = cs.sel(class_name="NF65")
            assert int(nf["n_records"]) == 2 and int(nf["n_thesis_table"]) == 3
            assert int(nf["n_thesis_records"]) == (1 if rs == "classified" else 2)
            assert str(nf["thesis_records_missing"].values) == ("103 999" if rs == "classified" else "999")
    # same records, other mu0: the thesis-set means differ only through mu0 (larger calibrated mu0 -> less d)
    d_th = class_spectra(th, "simplified", record_set="thesis_tables")["d_1d_mm"].sel(
        class_name="NF65", mu_n=0.06, Tb_s=3.0
    )
    d_cal = class_spectra(cubes["calibrated"], "simplified", record_set="thesis_tables")["d_1d_mm"]
    assert float(d_cal.sel(class_name="NF65", mu_n=0.06, Tb_s=3.0)) < float(d_th)
    assert float(per.sel(record=103, mu_n=0.06, Tb_s=3.0)) > 0
    spectra = {
        (rs, src): class_spectra(c, "simplified", record_set=rs)
        for rs in ("thesis_tables", "classified")
        for src, c in cubes.items()
    }
    t = table_4_10(spectra, [3], ["NF65"], configured=("thesis_tables", "calibrated"))
    assert len(t) == 4 and t["configured"].sum() == 1
    row = t[t["configured"]].iloc[0]
    assert (row["record_set"], row["mu0_source"]) == ("thesis_tables", "calibrated")
    for _, r in t.iterrows():
        cs = spectra[(r["record_set"], r["mu0_source"])].sel(class_name="NF65", Tb_s=3.0)
        if np.isfinite(r["mu_n"]):
            assert r["d_1d_mm"] == float(cs["d_1d_mm"].sel(mu_n=r["mu_n"]))


def test_fine_selection_grid_runs_the_fine_cells_and_the_thesis_cell(synthetic):
    cr = ClassRecords(members={"NF65": [(101, "x", _meta(6.0)), (102, "x", _meta(6.0))]})
    selection = (0.03, 0.045, 0.06)
    grid = selection_grid(GRID, selection, ["NF65"], [3.0], "simplified")
    thesis_mu = THESIS_TABLE_4_10["NF65"][3][0]
    assert grid.mu_n == tuple(sorted({*selection, thesis_mu})) and grid.Tb_s == (3.0,)
    fine = selection_cube(cr, GRID, mu0_table(grid, "per_model", "thesis"), selection, [3.0])
    assert list(fine["mu0_source"].values) == ["thesis", "calibrated"]
    th = source_slice(fine, "thesis")
    d1 = th["d_mm"].sel(dims=1, model="simplified")
    assert np.isfinite(d1).all()  # every fine cell and the thesis cell are run in 1D
    # the run at a fine mu_n is the run of that bearing, not an interpolation
    mu0 = float(th["mu0"].sel(mu_n=0.045, model="simplified"))
    ref = B.batch_reference([RECS[102]], [0], [C.bearing(grid, "simplified", mu0, 0)], grid.dt_s)[0]
    assert float(d1.sel(record=102, mu_n=0.045, Tb_s=3.0)) == ref[B.OUT_D1]
    # the fine optimum is the rule's choice among the selection mu_n, with its 2D runs done
    cs = class_spectra(th, "simplified").sel(class_name="NF65", Tb_s=3.0)
    d, a, mus = cs["d_1d_mm"].values, cs["a_1d_g"].values, cs["mu_n"].values
    ok = within_limits(d, mus, float(cs["Rs_mm"])) & np.isin(mus, selection)
    k = select_optimum(d, a, ok)
    t = table_4_10(
        {("classified", "thesis"): class_spectra(th, "simplified")},
        [3.0],
        ["NF65"],
        fine={("classified", "thesis"): class_spectra(th, "simplified")},
        selection_mu_n=selection,
    )
    if k is None:
        assert np.isnan(t["mu_n_fine"].iloc[0])
    else:
        assert t["mu_n_fine"].iloc[0] == mus[k] and np.isfinite(t["d2d_d1d_fine"].iloc[0])
        assert np.isfinite(th["d_mm"].sel(dims=2, mu_n=mus[k], model="simplified")).all()
    # the thesis cell's class mean comes from the run at the thesis's mu_n
    assert t["d_1d_mm_at_thesis_cell"].iloc[0] == pytest.approx(float(d1.sel(mu_n=thesis_mu, Tb_s=3.0).mean()))


def test_fine_grid_copies_the_cells_the_cubes_hold(synthetic, cubes):
    cr = ClassRecords(members={"NF65": [(101, "x", _meta(6.0)), (102, "x", _meta(6.0))]})
    selection = (0.03, 0.045, 0.06)
    grid = selection_grid(GRID, selection, ["NF65"], [3.0], "simplified")
    table = mu0_table(grid, "per_model", "thesis")
    ran = selection_cube(cr, GRID, table, selection, [3.0])
    lent = selection_cube(cr, GRID, table, selection, [3.0], reuse=cubes)
    for name in ("d_mm", "a_g", "d_txy_mm"):
        a, b = lent[name].values, ran[name].values
        done = np.isfinite(b)  # every 1D cell, and the 2D / eta_T cells at the fine optima
        assert np.array_equal(a[done], b[done])  # copied == run, bit for bit
    assert np.isfinite(lent["d_mm"].sel(dims=1)).all()
    assert int(lent.attrs["n_runs"]) < int(ran.attrs["n_runs"])
    # a cube run with another mu0 for the same mu_n lends nothing
    assert selection_cube(cr, GRID, table, selection, [3.0], reuse={"thesis": cubes["calibrated"]}).attrs[
        "n_runs"
    ] > int(lent.attrs["n_runs"])


def test_fine_grid_2d_runs_are_the_runs_of_their_bearings(synthetic):
    # the 2D / eta_T runs at the fine optima sit beside the 1D runs of the fine pass: all of one bearing
    cr = ClassRecords(members={"NF65": [(101, "x", _meta(6.0)), (102, "x", _meta(6.0))]})
    selection = (0.015, 0.03, 0.045, 0.06, 0.09)
    grid = selection_grid(GRID, selection, ["NF65"], [3.0], "simplified")
    fine = selection_cube(cr, GRID, mu0_table(grid, "per_model", "thesis"), selection, [3.0])
    th = source_slice(fine, "thesis").sel(Tb_s=3.0, model="simplified")
    full_mu = [float(m) for m in th["mu_n"].values if np.isfinite(th["d_mm"].sel(dims=2, mu_n=m)).all()]
    assert full_mu, fine.attrs["full_runs_mu_n"]
    for mu in full_mu:
        bearing = C.bearing(grid, "simplified", float(th["mu0"].sel(mu_n=mu)), 0)
        for r in (101, 102):
            ref = B.batch_reference([RECS[r]], [0], [bearing], grid.dt_s)[0]
            cell = th.sel(record=r, mu_n=mu)
            got = [float(cell["d_mm"].sel(dims=1)), float(cell["d_mm"].sel(dims=2)), float(cell["a_g"].sel(dims=2))]
            assert got == [ref[B.OUT_D1], ref[B.OUT_D2], ref[B.OUT_A2]]
            assert float(cell["d_txy_mm"]) == ref[B.OUT_DT] and float(cell["a_txy_g"]) == ref[B.OUT_AT]


def _chunk_records(members):
    """ClassRecords of (RSN, class, thesis-table class) members, as a chunk job builds them from the index."""
    cr = ClassRecords()
    for rsn, cls, thesis_cls in members:
        entry = (rsn, "x", _meta(6.0))
        if cls:
            cr.members.setdefault(cls, []).append(entry)
        if thesis_cls:
            cr.thesis_members.setdefault(thesis_cls, []).append(entry)
    return cr


def test_fine_grid_run_by_record_chunk_is_the_grid_run_at_once(synthetic):
    """1D per chunk -> optima over all chunks -> 2D per chunk -> gather gives the grid of ``selection_cube``, bit
    for bit: the optima are class means over every record, whichever chunk ran it."""
    cr = _cr()
    selection = (0.03, 0.045, 0.06)
    grid = selection_grid(GRID, selection, ["NF65", "SD"], [3.0], "simplified")
    table = mu0_table(grid, "per_model", "thesis")
    whole = selection_cube(cr, GRID, table, selection, [3.0])
    index = selection_index(record_index(cr, ["NF65", "SD"], 1), ["NF65", "SD"])
    runs = fine_runs(grid, table, selection, present_classes(index))
    members = [(r[0], r[3], r[4]) for r in cr.records()]
    chunks = [_chunk_records([m for m in members if m[0] in rsns]) for rsns in ((101, 103), (102, 201))]
    one_d = [fine_1d(c, runs) for c in chunks]
    picked = fine_optima(gather_selection(one_d, index), runs)
    assert picked, "no fine optimum: the 2D step would not be tested"
    got = gather_selection([fine_2d(p, c, picked, runs) for p, c in zip(one_d, chunks, strict=True)], index)
    assert list(got["record"].values) == list(whole["record"].values)
    for name in whole.data_vars:
        assert got[name].equals(whole[name]), name
    for key in ("n_runs", "full_runs_mu_n", "thesis_cells", "selection_mu_n"):
        assert got.attrs[key] == whole.attrs[key], key
    # the optima travel between the jobs as a dataset and come back the same
    assert optima_picks(optima_dataset(picked, runs)) == picked
    # a chunk missing from the gather is refused, not taken for a smaller study
    with pytest.raises(ValueError, match="RSN"):
        gather_selection(one_d[:1], index)


def test_selection_index_keeps_the_table_4_10_classes_of_either_record_set():
    cr = ClassRecords(
        members={"NF65": [(1, "x", {})], "XX": [(2, "x", {}), (3, "x", {})]},
        thesis_members={"NF65": [(2, "x", {})]},
    )
    index = record_index(cr, ["NF65", "XX"], 1)
    sel = selection_index(index, ["NF65"])
    # record 2 stays for its thesis table (its classified class blanked), record 3 leaves with class XX
    assert list(sel["record"].values) == [1, 2]
    assert list(sel["cls"].values) == ["NF65", ""] and list(sel["thesis_cls"].values) == ["", "NF65"]
    assert list(sel["class_name"].values) == ["NF65"] and present_classes(sel) == ["NF65"]
