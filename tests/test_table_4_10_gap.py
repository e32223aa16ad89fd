"""The Table 4-10 gap diagnosis (dcfpb.spectra.table_4_10_gap): rules, the choice split, factors, verdict."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest

from dcfpb.spectra import selection_rules as S
from dcfpb.spectra import table_4_10_gap as G
from dcfpb.spectra.components import component_statistics, one_component_runs
from dcfpb.spectra.table_4_10_gap_report import table_4_10_gap_markdown, verdict

ALL = np.ones(5, dtype=bool)


# --------------------------------------------------------------------------- the rules on known fronts
def test_utopia_picks_the_balanced_point_of_a_symmetric_front():
    # relative excess (d/d*-1, a/a*-1): (0, 1), (0.3, 0.3), (1, 0): the middle is nearest to (0, 0)
    d = np.array([100.0, 130.0, 200.0])
    a = np.array([0.2, 0.13, 0.1])
    assert S.utopia(d, a, np.ones(3, bool)) == 1


def test_min_acceleration_within_the_displacement_allowance():
    d = np.array([100.0, 110.0, 120.0, 130.0, 200.0])
    a = np.array([0.5, 0.4, 0.3, 0.2, 0.1])
    assert S.min_acceleration(d, a, ALL, slack=0.25) == 2  # d <= 125 mm: cells 0..2, least a at 2
    assert S.min_acceleration(d, a, ALL, slack=1.0) == 4  # d <= 200 mm: every cell
    assert S.min_acceleration(d, a, np.array([1, 1, 0, 0, 0], bool), slack=0.25) == 1  # never an inadmissible cell


def test_min_displacement_within_the_acceleration_allowance():
    d = np.array([500.0, 400.0, 300.0, 200.0, 100.0])
    a = np.array([0.10, 0.11, 0.12, 0.124, 0.2])
    assert S.min_displacement(d, a, ALL, slack=0.25) == 3  # a <= 0.125 g: cells 0..3, least d at 3
    assert S.min_displacement(d, a, ALL, slack=0.15) == 1  # a <= 0.115 g: cells 0..1


def test_normalised_sum():
    d = np.array([100.0, 140.0, 130.0])  # d/d* = 1, 1.4, 1.3
    a = np.array([0.2, 0.14, 0.16])  # a/a* = 1.43, 1, 1.14: sums 2.43, 2.4, 2.44
    assert S.normalised_sum(d, a, np.ones(3, bool)) == 1


def test_knee_is_the_front_point_farthest_below_the_chord():
    # scaled to [0, 1] over the front: (0, 1), (0.1, 0.2), (0.5, 0.05), (1, 0): 1-x-y = 0, 0.7, 0.45, 0
    d = np.array([100.0, 110.0, 150.0, 200.0])
    a = np.array([1.0, 0.36, 0.24, 0.2])
    assert S.knee(d, a, np.ones(4, bool)) == 1
    assert S.knee(d[:2], a[:2], np.ones(2, bool)) is None  # two front points: no knee
    straight = np.array([0.3, 0.2, 0.1])
    assert S.knee(np.array([100.0, 200.0, 300.0]), straight, np.ones(3, bool)) is None  # on the chord


def test_ties_go_to_the_smaller_mu_and_no_admissible_cell_gives_none():
    d = np.array([200.0, 200.0, 300.0])
    a = np.array([0.1, 0.1, 0.2])
    for r in S.RULES:
        assert r.pick(d, a, np.zeros(3, bool)) is None, r.name
    assert S.normalised_sum(d, a, np.ones(3, bool)) == 0
    assert S.min_acceleration(d, a, np.ones(3, bool)) == 0


# --------------------------------------------------------------------------- synthetic rows
MU = np.array([0.02, 0.04, 0.06, 0.08])
RS = 1000.0  # admissible: 2000 mu < d < 300 mm


def make_row(cls, tb, mu_thesis, d_mean, a_mean, thesis=None, n=4, spread=0.0, listed=None, classified=None, c2=None):
    """A row whose per-record values are the class mean times (1 + spread * [-1.5, -0.5, 0.5, 1.5][:n])."""
    f = 1 + spread * (np.arange(n) - (n - 1) / 2)
    d_rec = {"ref": np.outer(f, d_mean)}
    a_rec = {"ref": np.outer(f, a_mean)}
    if classified is not None:
        d_rec["classified"] = np.outer(np.ones(n), classified[0])
        a_rec["classified"] = np.outer(np.ones(n), classified[1])
    k = int(np.flatnonzero(np.isclose(MU, mu_thesis))[0])
    th = thesis or (d_mean[k], a_mean[k])
    return G.RowInputs(
        cls=cls,
        Tb_s=float(tb),
        mu_n_thesis=mu_thesis,
        d_thesis=float(th[0]),
        a_thesis=float(th[1]),
        mu_n=MU,
        selectable=np.ones(MU.size, bool),
        on_table_grid=np.array([False, True, False, True]),
        Rs_mm=RS,
        d_rec=d_rec,
        a_rec=a_rec,
        rsns=np.arange(100, 100 + n),
        n_listed=listed or n,
        pgv_c1=np.full(n, 500.0),
        pgv_c2=np.full(n, 400.0),
        c2_d=None if c2 is None else np.asarray(c2[0]),
        c2_a=None if c2 is None else np.asarray(c2[1]),
    )


# a front over MU where utopia picks 0.04 and min_a (d <= 1.25 d*) picks 0.06
D = np.array([290.0, 250.0, 200.0, 190.0])
A = np.array([0.10, 0.11, 0.14, 0.20])


def test_front_answers():
    ok = np.ones(4, bool)
    assert MU[S.utopia(D, A, ok)] == 0.04
    assert MU[S.min_acceleration(D, A, ok)] == 0.06


def _nf_rows(mu_thesis):
    return [make_row(c, tb, mu_thesis, D, A) for c in G.CHOICE_CLASSES for tb in (3, 6, 9)]


def test_the_rule_is_chosen_on_the_nf_rows():
    res = G.diagnose(_nf_rows(0.06))
    assert res["chosen"] == "min_a"
    res = G.diagnose(_nf_rows(0.04))
    assert res["chosen"] == "utopia"  # ties with other rules keep the pipeline's rule (listed first)


def test_changing_only_sd_and_ld_never_changes_the_chosen_rule():
    nf = _nf_rows(0.06)
    held_a = [make_row("SD", 3, 0.04, D, A), make_row("LD", 3, 0.04, D, A)]
    held_b = [make_row("SD", 3, 0.08, D * 0.5 + 100, A[::-1]), make_row("LD", 3, 0.02, D, A)]
    a, b = G.diagnose(nf + held_a), G.diagnose(nf + held_b)
    assert a["chosen"] == b["chosen"] == "min_a"
    sa = a["scores"].set_index("rule")
    sb = b["scores"].set_index("rule")
    assert (sa["n_choice_matched"] == sb["n_choice_matched"]).all()
    assert sa.loc["utopia", "n_held_out_matched"] == 2  # the held-out rows are scored, not used
    assert (sa["n_held_out_rows"] == 2).all()


def test_score_counts_matches_then_log_distance():
    thesis = {("NF65", 3.0): 0.06, ("NF65", 6.0): 0.04}
    picks = {r.name: {("NF65", 3.0): 0.02, ("NF65", 6.0): 0.02} for r in S.RULES}
    picks["knee"] = {("NF65", 3.0): 0.06, ("NF65", 6.0): 0.08}  # one match
    picks["sum"] = {("NF65", 3.0): 0.05, ("NF65", 6.0): 0.04}  # one match, nearer on the other row
    df, chosen = G.rule_scores(picks, thesis, miss=math.log(6))
    assert chosen == "sum"
    assert int(df.set_index("rule").loc["knee", "n_choice_matched"]) == 1


# --------------------------------------------------------------------------- factors
def test_component_statistics():
    d1, a1 = np.array([100.0, 300.0]), np.array([0.2, 0.1])
    d2, a2 = np.array([200.0, 100.0]), np.array([0.1, 0.3])
    s = component_statistics(d1, a1, d2, a2, pgv_c1=[500, 400], pgv_c2=[400, 600])
    assert s["C1"] == (200.0, pytest.approx(0.15))
    assert s["C2"] == (150.0, pytest.approx(0.2))
    assert s["worse"] == (250.0, pytest.approx(0.25))  # per record, each response on its own
    assert s["larger_pgv"] == (100.0, pytest.approx(0.25))  # record 2 has the larger-PGV C2


def test_median_closes_a_gap_that_one_outlier_makes():
    d = np.outer([1.0, 1.0, 1.0, 3.0], D)  # one record three times the others
    row = make_row("NF65", 6, 0.04, D, A, thesis=(D[1], A[1]))
    row.d_rec["ref"] = d
    res = G.diagnose([row])["rows"][("NF65", 6.0)]
    assert res["d"].status == "explained" and res["d"].by[0][0] == "median"
    assert res["d"].by[0][1] == pytest.approx(0.0)
    assert res["a"].status == "agrees"


def test_leave_one_out_and_missing_record_bounds():
    v = np.array([1.0, 2.0, 3.0, 6.0])
    np.testing.assert_allclose(G.leave_one_out_means(v), [11 / 3, 10 / 3, 3.0, 2.0])
    lo, hi = G.missing_record_range(v, 2)  # two more records within [1, 6]
    assert (lo, hi) == pytest.approx(((12 + 2) / 6, (12 + 12) / 6))
    assert G.missing_record_range(v, 0) == (3.0, 3.0)


# --------------------------------------------------------------------------- verdict logic
def test_attribute_gap_cases():
    assert G.attribute_gap(10.0, {"classified": 40.0}, {}).status == "agrees"
    att = G.attribute_gap(-40.0, {"classified": -5.0, "median": 12.0, "C2": -30.0}, {"one_record": (-50, 10)})
    assert att.status == "explained" and [k for k, _ in att.by] == ["classified", "median"]
    att = G.attribute_gap(30.0, {"classified": 25.0}, {"one_record": (5.0, 40.0)})
    assert att.status == "bounded" and att.by == [("one_record", 5.0)]
    att = G.attribute_gap(30.0, {"classified": 25.0}, {"missing": (20.0, 40.0)})
    assert att.status == "unexplained" and att.best == ("missing", 20.0)


def test_attribute_mu_cases():
    assert G.attribute_mu(0.05, 0.05, {"table_grid": 0.045}).status == "agrees"
    att = G.attribute_mu(0.05, 0.035, {"table_grid": 0.045, "rule min_a": 0.05})
    assert att.status == "explained" and att.by == [("rule min_a", 0.05)]
    att = G.attribute_mu(0.05, 0.035, {"table_grid": 0.045, "rule knee": 0.09})
    assert att.status == "unexplained" and att.best[0] == "table_grid"


def test_a_row_whose_gap_goes_with_the_record_set_is_attributed_to_it():
    thesis = (D[1] * 1.4, A[1] * 1.3)  # ours 40 % / 30 % below; the classified records hit the thesis
    row = make_row("SD", 3, 0.04, D, A, thesis=thesis, classified=(D * 1.4, A * 1.3))
    res = G.diagnose([row])
    r = res["rows"][("SD", 3.0)]
    assert r["d"].status == r["a"].status == "explained"
    assert r["d"].by[0] == ("classified", pytest.approx(0.0))
    text = "\n".join(verdict(res))
    assert "closed by record set classified" in text
    assert "record set classified: brings d_1D within ±15 % in SD 3 s" in text


def test_a_row_with_missing_records_is_bounded_not_filled():
    thesis = (D[1] * 1.3, A[1])
    row = make_row("LD", 3, 0.04, D, A, thesis=thesis, spread=0.4, listed=6)  # 4 of 6 records, values 0.4..1.6 x
    r = G.diagnose([row])["rows"][("LD", 3.0)]
    assert r["n_records"] == 4 and r["n_listed"] == 6
    assert r["d"].status == "bounded" and {k for k, _ in r["d"].by} <= {"one_record", "missing"}


def test_a_gap_no_factor_reaches_is_unexplained_and_said_so():
    row = make_row("NF70", 9, 0.04, D, A, thesis=(D[1] * 2, A[1]), c2=(D[1] * np.ones(4), A[1] * np.ones(4)))
    res = G.diagnose([row])
    assert res["rows"][("NF70", 9.0)]["d"].status == "unexplained"
    md = table_4_10_gap_markdown(res, "note")
    assert "Unexplained by every factor measured here: d_1D in NF70 9 s" in md
    assert "## Verdict" in md and "C2_pct" in md


# --------------------------------------------------------------------------- C2 runs
def test_one_component_runs_use_the_named_component():
    from dcfpb.spectra import batch as B
    from dcfpb.spectra.cube import bearing
    from dcfpb.spectra.grid import SpectraGrid

    t = np.arange(0, 4.0, 0.01)
    c1 = 0.3 * np.sin(2 * np.pi * t / 1.5) * np.exp(-0.5 * t)
    c2 = 0.5 * np.sin(2 * np.pi * t / 2.5) * np.exp(-0.4 * t)
    rec = SimpleNamespace(acc_c1_g=c1, acc_c2_g=c2, dt_s=0.01)
    grid = SpectraGrid(mu_n=(0.06,), Tb_s=(3.0,), dt_s=0.005)
    d2, a2 = one_component_runs([rec], [(0.06, 3.0)], grid, lambda m: 0.113, component="C2")
    d1, a1 = one_component_runs([rec], [(0.06, 3.0)], grid, lambda m: 0.113, component="C1")
    b = bearing(dataclasses.replace(grid), "simplified", 0.113, 0)
    ref2 = B.batch_reference([(c2, c1, 0.01)], [0], [b], grid.dt_s, B.RUN_1D)[0]
    ref1 = B.batch_reference([(c1, c2, 0.01)], [0], [b], grid.dt_s, B.RUN_1D)[0]
    assert d2[0, 0] == pytest.approx(ref2[B.OUT_D1], rel=1e-9) and a2[0, 0] == pytest.approx(ref2[B.OUT_A1], rel=1e-9)
    assert d1[0, 0] == pytest.approx(ref1[B.OUT_D1], rel=1e-9)
    assert d1[0, 0] != pytest.approx(d2[0, 0], rel=1e-3)  # the stronger C2 moves the bearing differently
    flipped = SimpleNamespace(acc_c1_g=c1, acc_c2_g=-c1, dt_s=0.01)  # C2 = -C1: a symmetric bearing, same peaks
    df, af = one_component_runs([flipped], [(0.06, 3.0)], grid, lambda m: 0.113, component="C2")
    assert df[0, 0] == pytest.approx(d1[0, 0], rel=1e-6) and af[0, 0] == pytest.approx(a1[0, 0], rel=1e-6)
    with pytest.raises(ValueError, match="component 'C3'"):
        one_component_runs([rec], [(0.06, 3.0)], grid, lambda m: 0.113, component="C3")


def test_a_file_that_is_not_a_selection_grid_is_refused_by_name():
    import xarray as xr

    from dcfpb.spectra.stage import check_selection_grid

    with pytest.raises(ValueError, match="results/x.nc: expected a fine selection grid"):
        check_selection_grid(xr.Dataset({"d_mm": ("record", [1.0])}), "results/x.nc")


def test_resolution_and_the_closing_paragraph_follow_the_numbers():
    # thesis picks 0.04 (on the coarse grid 0.04, 0.08); a fine-grid pick of 0.02 is the resolution's doing
    d = np.array([200.0, 250.0, 240.0, 230.0])  # 0.02 dominates the fine grid; 0.04 is best of the coarse cells
    a = np.array([0.10, 0.11, 0.14, 0.20])
    row = make_row("NF65", 3, 0.04, d, a, thesis=(d[1] * 1.3, a[1]), classified=(d * 1.3, a))
    res = G.diagnose([row])
    r = res["rows"][("NF65", 3.0)]
    assert r["mu"].status == "explained" and ("table_grid", 0.04) in r["mu"].by
    text = "\n".join(verdict(res))
    assert "on the Table 4-7 grid (the thesis's mu_n lies on that grid in 1/1)" in text
    assert "Over all rows classified lowers the mean |gaps|" in text  # the classified records hit the thesis here
    assert "1 of 1 rows have a d_1D or a_1D gap outside ±15 % (1 gaps): 1 are closed" in text
