"""The spectra cell store: a cell read from it is the cell the kernel computes, and only new keys run."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
from test_spectra import pulse_pair
from test_spectra_cube import _meta

from dcfpb.bearing.friction import THESIS, Factor, FrictionLaw
from dcfpb.bearing.model import BearingModel
from dcfpb.spectra import batch as B
from dcfpb.spectra import cell_store as S
from dcfpb.spectra import cube as C
from dcfpb.spectra.grid import SpectraGrid
from dcfpb.spectra.records import ClassRecords

DT = 0.01


def _records(moved: bool = False):
    recs = [pulse_pair(seed=1), pulse_pair(amp_g=0.5, seed=2)]
    if moved:  # one sample of the second record, as an engineer's edit of a record file would
        c1 = recs[1][0].copy()
        c1[50] *= 1.01
        recs[1] = (c1, recs[1][1], recs[1][2])
    return recs


def _bearings(mu0s=(0.02, 0.05), law=THESIS):
    return [BearingModel(phi_mm=100.0, Rs_mm=2000.0, mu0=m, law=law) for m in mu0s]


def _batch(store, recs, models_by_job, job_rec):
    packed = B.pack_records(recs, DT)
    keys = S.record_keys(packed)
    return S.run_batch_stored(store, keys, packed, job_rec, models_by_job, DT, B.RUN_ALL)[0]


def test_stored_cells_equal_the_kernel_bit_for_bit_and_are_read_not_run(tmp_path):
    recs, models = _records(), _bearings()
    jobs = [0, 0, 1, 1]
    job_models = [models[0], models[1], models[0], models[1]]
    direct = B.run_batch(B.pack_records(recs, DT), jobs, job_models, DT, B.RUN_ALL)
    first = S.CellStore(tmp_path)
    a = _batch(first, recs, job_models, jobs)
    assert (first.computed, first.reused) == (4, 0)
    again = S.CellStore(tmp_path)  # a later job: a new process reads the files
    b = _batch(again, recs, job_models, jobs)
    assert (again.computed, again.reused) == (0, 4)
    np.testing.assert_array_equal(a, direct)
    np.testing.assert_array_equal(b, direct)


def test_an_edited_record_runs_its_own_cells_only(tmp_path):
    models = _bearings()
    jobs, job_models = [0, 0, 1, 1], [models[0], models[1], models[0], models[1]]
    _batch(S.CellStore(tmp_path), _records(), job_models, jobs)
    store = S.CellStore(tmp_path)
    out = _batch(store, _records(moved=True), job_models, jobs)
    assert (store.computed, store.reused) == (2, 2)
    direct = B.run_batch(B.pack_records(_records(moved=True), DT), jobs, job_models, DT, B.RUN_ALL)
    np.testing.assert_array_equal(out, direct)
    assert not np.array_equal(out[2:], B.run_batch(B.pack_records(_records(), DT), jobs, job_models, DT)[2:])


def test_a_law_or_runs_every_cell_reads_makes_every_key_new(tmp_path):
    recs, jobs = _records(), [0, 1]
    _batch(S.CellStore(tmp_path), recs, _bearings((0.03, 0.03)), jobs)
    other = FrictionLaw(
        "stiffer_velocity",
        THESIS.pressure,
        Factor("one_minus_exp", (0.55, 0.03), "alpha with a faster rise"),
        THESIS.temperature,
    )
    store = S.CellStore(tmp_path)
    _batch(store, recs, _bearings((0.03, 0.03), law=other), jobs)
    assert (store.computed, store.reused) == (2, 0)
    packed = B.pack_records(recs, DT)
    keys = S.record_keys(packed)
    store = S.CellStore(tmp_path)
    _, ran = S.run_batch_stored(store, keys, packed, jobs, _bearings((0.03, 0.03)), DT, B.RUN_1D)
    assert (store.computed, store.reused) == (2, 0) and ran.tolist() == [True, True]
    _, ran = S.run_batch_stored(S.CellStore(tmp_path), keys, packed, jobs, _bearings((0.03, 0.03)), DT, B.RUN_1D)
    assert ran.tolist() == [False, False]  # what the kernel ran: the steps a job reports count these only


def test_jobs_writing_at_once_keep_each_others_cells_and_a_damaged_file_is_run_again(tmp_path):
    recs, models = _records(), _bearings()
    a, b = S.CellStore(tmp_path), S.CellStore(tmp_path)  # two jobs, both started before either wrote
    _batch(a, recs, [models[0]], [0])
    _batch(b, recs, [models[1]], [0])
    files = sorted((tmp_path / S.context_key()).rglob("*.npz"))
    assert len(files) == 2
    store = S.CellStore(tmp_path)
    _batch(store, recs, [models[0], models[1]], [0, 0])
    assert (store.computed, store.reused) == (0, 2)
    files[0].write_bytes(b"not a numpy file")
    store = S.CellStore(tmp_path)
    _batch(store, recs, [models[0], models[1]], [0, 0])
    assert (store.computed, store.reused) == (1, 1)


def _case():
    recs = {101: pulse_pair(seed=1), 201: pulse_pair(amp_g=0.25, seed=3)}
    cr = ClassRecords(members={"NF65": [(101, "x", _meta(6.0))], "SD": [(201, "x", _meta(6.0))]})
    pairs = [
        (rsn, cls, SimpleNamespace(rsn=rsn, acc_c1_g=recs[rsn][0], acc_c2_g=recs[rsn][1], dt_s=recs[rsn][2]))
        for cls in cr.members
        for rsn, _, _ in cr.members[cls]
    ]
    return cr, pairs


def test_one_more_mu_n_runs_only_its_cells_and_the_cube_is_the_one_run_without_store(tmp_path, monkeypatch):
    cr, pairs = _case()
    monkeypatch.setattr(C, "load_pairs", lambda _cr: pairs)
    grid = SpectraGrid(mu_n=(0.03, 0.06), Tb_s=(3,), models=("simplified",))
    C.compute_spectra(cr, grid, precise_classes=[], store=S.CellStore(tmp_path))
    wider = dataclasses.replace(grid, mu_n=(0.03, 0.045, 0.06))
    store = S.CellStore(tmp_path)
    stored = C.compute_spectra(cr, wider, precise_classes=[], store=store)
    assert (store.computed, store.reused) == (2, 4)  # 2 records x the new mu_n; 2 records x 2 old mu_n
    fresh = C.compute_spectra(cr, wider, precise_classes=[])
    for name in ("d_mm", "a_g", "T_max_c", "d_txy_mm", "a_txy_g"):
        np.testing.assert_array_equal(stored[name].values, fresh[name].values)


def test_the_store_is_off_when_the_environment_says_so(monkeypatch, tmp_path):
    monkeypatch.setenv(S.ENV, "off")
    assert S.store_root() is None and S.open_store() is None
    assert "every cell run" in S.store_note(None)
    monkeypatch.setenv(S.ENV, str(tmp_path))
    assert S.open_store().dir.parent == tmp_path
    monkeypatch.delenv(S.ENV)
    assert S.store_root() == S.DEFAULT_ROOT


@pytest.mark.parametrize("runs", [B.RUN_1D, B.RUN_ALL])
def test_keys_follow_every_parameter_of_the_bearing(runs):
    recs = _records()
    packed = B.pack_records(recs, DT)
    keys = S.record_keys(packed)
    base = _bearings((0.03,))[0]
    variants = [base, dataclasses.replace(base, Rs_mm=2001.0), dataclasses.replace(base, T0_c=21.0)]
    par1 = np.stack([m.kernel_params(DT, False) for m in variants])
    par2 = np.stack([m.kernel_params(DT, True) for m in variants])
    cells = S.cell_keys([keys[0]] * 3, par1, par2, base.law_array(), runs)
    assert len(set(cells)) == 3
    assert keys[0] != keys[1]
