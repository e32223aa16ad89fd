"""T05 calibration variants against the thesis's analysis values (section 2.4.4, diagnosis.studies.reproduction_gap)."""

import math

from dcfpb.diagnosis.studies import reproduction_gap as R


def test_smaller_heat_partition_lowers_point_d_and_raises_mu_n():
    full, part = R.Variant(), R.Variant(heat_partition=0.5)
    assert R.t05_points(part, 200.0, 0.075, 23.82)["T_d"] < R.t05_points(full, 200.0, 0.075, 23.82)["T_d"] - 10.0
    assert R.mu_n_of(part, 100.0, 0.072) > R.mu_n_of(full, 100.0, 0.072)


def test_baseline_matches_the_pipeline_calibration():
    # calibrated mu0 of Table 4-9 (mu_n 0.045) and point d 128.6 degC as in the validation stage
    assert math.isclose(R.mu0_of(R.Variant(), 100.0, 0.045), 0.08486, rel_tol=2e-3)
    assert math.isclose(R.t05_points(R.Variant(), 200.0, 0.075, 23.82)["T_d"], 128.57, rel_tol=2e-3)


def test_split_and_candidates_listed():
    rows = R.score(R.Variant())
    cal = [k for k, (_, _, c) in rows.items() if c]
    assert cal == [f"mu0 phi100 mu_n {m:g}" for m in R.CALIBRATION_MU_N]
    assert len(rows) - len(cal) == 6  # 4 Table 4-9 points, point d, phi400
    eq = {"Table A-1 T_max NCC-C1 (degC)": 100.0, "Table 4-9 d_1D RSN 182 mu_n 0.015 (mm)": 900.0}
    res = {
        "base_rows": rows,
        "base_eq": eq,
        "base_cal": 0.2,
        "base_held": 0.5,
        "runtime_s": 0.0,
        "results": [
            {
                "candidate": c,
                "param": c.options[0] if c.options else 1.0,
                "rows": rows,
                "moves": {k: 0.0 for k in eq},
                "cal": 0.2,
                "held": 0.5,
                "options": {o: 0.2 for o in c.options},
            }
            for c in R.CANDIDATES
        ],
    }
    md = R.reproduction_gap_markdown(res)
    for c in R.CANDIDATES:
        assert f"| {c.name} |" in md
    for name, _ in R.NOT_TESTABLE:
        assert name in md


def test_calibration_error_uses_only_calibration_points(monkeypatch):
    seen = []
    monkeypatch.setattr(R, "mu0_of", lambda v, phi, mu_n: seen.append(mu_n) or 1.0)
    R.calibration_error(R.Variant())
    assert tuple(seen) == R.CALIBRATION_MU_N


def test_t05_points_are_those_of_the_whole_t05_run():
    from dcfpb.bearing import kernels as K
    from dcfpb.bearing.t05 import t05_protocol, t05_run

    v = R.Variant(heat_partition=0.6)
    got = R.t05_points(v, 200.0, 0.075, 23.82)
    _, hist = t05_run(v.bearing(200.0, 0.075, 23.82), v.dt_s)
    p = t05_protocol()
    assert got["T_d"] == hist[p.point_step("d"), K.H_T]
    assert (got["e"], got["f"]) == (hist[p.point_step("e"), K.H_MU], hist[p.point_step("f"), K.H_MU])
    got["e"] = -1.0  # the caller's copy: the cached run stays as computed
    assert R.t05_points(v, 200.0, 0.075, 23.82)["e"] == hist[p.point_step("e"), K.H_MU]
