"""Benchmark on a small case: planted effects are found on emulated data, nothing is claimed on the null case."""

import math

import pandas as pd
import pytest

from dcfpb.diagnosis.bench import bench_cases, confusion_matrix, run_case, summarize
from dcfpb.lab.protocols import _sine, bench_protocols


def small_protocols():
    return [
        _sine("S1", 150.0, 300.0, 1.5, 60.0, 22.0, "small", 0.002),
        _sine("S2", 100.0, 200.0, 1.5, 40.0, 21.0, "small", 0.002),
        _sine("S3", 80.0, 250.0, 1.5, 80.0, 23.0, "small", 0.002),
    ]


@pytest.mark.integration
@pytest.mark.parametrize("effect", ["static_friction", "heat_partition", "none"])
def test_small_case(effect):
    case = {
        "case": 0,
        "effect": effect,
        "strength": "strong" if effect != "none" else "-",
        "phi_mm": 300.0,
        "mu0": 0.075,
        "seed": 11,
    }
    row = run_case(case, small_protocols())
    assert row["top_effect"] == effect and (row["verdict"] == "none") == (effect == "none")
    if effect != "none":
        assert row["top_shrink"] >= 0.5


def test_summary_rates_and_confusion_matrix():
    rows = pd.DataFrame(
        [
            {"effect": "wear", "top_effect": "wear", "top_shrink": 0.8, "correct": True},
            {"effect": "wear", "top_effect": "heat_partition", "top_shrink": 0.3, "correct": False},
            {"effect": "none", "top_effect": "none", "top_shrink": 0.01, "correct": True},
            {"effect": "none", "top_effect": "wear", "top_shrink": 0.25, "correct": False},
        ]
    )
    s = summarize(rows)
    assert s["correct_top_rate"] == 0.5 and s["null_no_claim_rate"] == 0.5
    assert s["shrink_where_correct_mean"] == pytest.approx(0.8)
    assert not s["goal_met"]["correct_top_rate"]
    m = confusion_matrix(rows)
    assert m.loc["wear", "heat_partition"] == 1 and m.loc["none", "none"] == 1 and m.values.sum() == 4


def test_case_list_is_reproducible_and_complete():
    a, b = bench_cases(n_null=3, seed=5), bench_cases(n_null=3, seed=5)
    assert a == b and len(a) == 11 * 3 + 3
    assert all(c["phi_mm"] in (200.0, 300.0, 400.0) and 0.06 <= c["mu0"] <= 0.09 for c in a)
    assert not math.isnan(a[0]["seed"])


@pytest.mark.parametrize("mechanism, axis", [("direction_asymmetry", "direction"), ("plate_patch", "position")])
def test_small_out_of_catalogue_case_is_not_misattributed_and_its_axis_leads(mechanism, axis):
    case = {"case": 0, "effect": mechanism, "strength": "strong", "phi_mm": 300.0, "mu0": 0.075, "seed": 11}
    row = run_case(case, small_protocols())
    # no catalogue effect named as the cause (one may be a partial explanation, the structure reported)
    assert row["kind"] == "unmodelled" and row["verdict"] != "cause" and row["correct"]
    assert row["unexplained"] == axis
    assert row["axis_first"] == axis and row["true_axis_first"]


@pytest.mark.integration
def test_a_run_in_is_not_named_although_breakaway_closes_half_the_gap_alone():
    # friction higher at the start of every test, decaying over 1.5 m: breakaway and wear each close part of the
    # gap on both channels, but add nothing to the data-driven correction along the travel since the test start
    case = {"case": 0, "effect": "run_in", "strength": "medium", "phi_mm": 300.0, "mu0": 0.075, "seed": 11}
    row = run_case(case, bench_protocols())
    assert row["verdict"] == "none" and row["correct"] and not row["misattributed"]
    assert row["top_shrink"] >= 0.2 and row["lead_effect"] in ("static_friction", "wear")
    assert row["lead_gain_given_axes"] < 0 and row["lead_gain_low"] < 0
    assert row["axis_first"] == "travel_test" and row["unexplained"] == "travel_test"
    assert row["correction_shrink"] > row["top_shrink"] + 0.1


@pytest.mark.integration
def test_a_one_way_friction_rise_is_not_named_and_the_report_shows_both_numbers(tmp_path):
    # friction 40 % higher sliding in +x only: a mean rise that breakaway and wear absorb in part (>= 20 % of the
    # held-out gap alone), and an asymmetry only the sliding direction explains
    from dcfpb.diagnosis.report import write_report
    from dcfpb.diagnosis.run import diagnose
    from dcfpb.lab.generate import run_protocols
    from dcfpb.lab.rig import RigConfig
    from dcfpb.lab.unmodelled import unmodelled_config
    from dcfpb.testing_format.baseline import baseline_from_dict

    rig = unmodelled_config(RigConfig(phi_mm=300.0, mu0=0.075), "one_way_rise", "strong")
    tests = run_protocols(bench_protocols(), rig, "phi300", seed=11)
    res = diagnose(tests, baseline_from_dict({"model": "simplified", "mu0": 0.075}, "test"), pairs=False)
    assert res["verdict"] == "none" and res["top_effect"] is None
    lead = res["conditional"][0]
    assert lead["shrink_alone"] >= 0.2 and lead["axes"] == ["direction"]
    assert lead["shrink_axes_alone"] > lead["shrink_alone"] and lead["gain"] < 0 and not lead["there"]
    assert res["unexplained"][0]["axis"] == "direction"
    text = write_report(res, tmp_path / "r.md", figures=False).read_text()
    assert f"{lead['shrink_alone']:.1%}" in text and f"{lead['shrink_with_axes']:.1%}" in text
    assert "adds nothing once the sliding direction" in res["verdict_sentence"]


def test_only_the_chosen_cases_run_with_the_draws_of_the_full_list():
    from dcfpb.diagnosis.bench import run_bench

    full = bench_cases(
        effects=["wear", "static_friction"], strengths=["strong"], n_null=2, seed=7, unmodelled=("direction_asymmetry",)
    )
    rows, _, _ = run_bench(
        effects=["wear", "static_friction"],
        strengths=["strong"],
        n_null=2,
        seed=7,
        unmodelled=("direction_asymmetry",),
        only=[4],
        protocols=small_protocols(),
    )
    assert (
        list(rows.case) == [4] and rows.seed.iloc[0] == full[4]["seed"] and rows.effect.iloc[0] == "direction_asymmetry"
    )


def test_the_benchmark_gathered_from_its_jobs_files_is_the_benchmark_run_at_once(tmp_path):
    """Rows split over job files (netCDF) and gathered give the same rows, rates and confusion matrix."""
    import xarray as xr

    from dcfpb.diagnosis.bench import run_bench
    from dcfpb.diagnosis.stage import _rows_dataset, bench_gather

    rows, summary, conf = run_bench(
        effects=["static_friction"],
        strengths=["strong"],
        n_null=2,
        seed=7,
        unmodelled=(),
        variants=(),
        protocols=small_protocols(),
    )
    parts = []
    for k in (1, 0):  # jobs finish in any order
        path = tmp_path / f"cases_{k}.nc"
        _rows_dataset(rows[rows.case % 2 == k]).to_netcdf(path)
        parts.append(xr.load_dataset(path))
    got, got_summary, got_conf, ds = bench_gather(parts + [xr.Dataset(coords={"case": ("case", [])})])
    cols = list(rows.columns)
    pd.testing.assert_frame_equal(got[cols], rows[cols], check_dtype=False)
    assert got_summary == summary and got_conf.equals(conf)
    assert list(ds["case"].values) == [0, 1, 2] and ds.attrs["emulated"] == 1


def test_a_benchmark_job_without_cases_writes_an_empty_stamped_dataset(tmp_path):
    """More jobs than cases: a job with none writes a dataset the gather skips (it must still carry metadata)."""
    from dcfpb.audit.provenance import stamp_dataset
    from dcfpb.diagnosis.stage import bench_chunk

    cfg = {
        "diagnosis": {
            "bench": {
                "effects": ["wear"],
                "strengths": ["strong"],
                "n_null": 0,
                "unmodelled": [],
                "variants": [],
                "chunks": 3,
            }
        }
    }
    ds = bench_chunk(cfg, 2)  # the one case (0) runs in job 0
    assert ds.sizes["case"] == 0
    stamp_dataset(ds, "benchmark_diagnosis_cases", cfg, [], action="no case")


def test_a_benchmark_job_outside_the_configured_chunks_is_refused():
    from dcfpb.diagnosis.stage import bench_chunk

    with pytest.raises(ValueError, match="chunks is 2, so expected 0..1"):
        bench_chunk({"diagnosis": {"bench": {"chunks": 2}}}, 2)


@pytest.mark.slow
def test_cases_on_two_processes_give_the_same_rows():
    from dcfpb.diagnosis.bench import run_bench

    kw = dict(effects=["static_friction"], strengths=["strong"], n_null=1, seed=7, unmodelled=())
    a, _, _ = run_bench(**kw, workers=1)
    b, _, _ = run_bench(**kw, workers=2)
    # every number to the bit (BLAS on one thread in both), the wall times aside
    cols = [c for c in a.columns if not c.startswith("runtime_")]
    assert {"top_shrink", "axis_first_share", "gap_before", "planted_params"} <= set(cols)
    pd.testing.assert_frame_equal(a[cols], b[cols], check_exact=True)


def test_held_out_mechanisms_are_summarised_apart_from_the_in_sample_ones():
    from dcfpb.diagnosis.bench import format_summary

    def row(effect, top, first):
        return {
            "effect": effect,
            "top_effect": top,
            "top_shrink": 0.3,
            "correct": top == "none",
            "verdict": "none" if top == "none" else "cause",
            "unexplained": "x" if top == "none" else "",
            "true_axis_first": first,
        }

    rows = pd.DataFrame(
        [
            row("plate_patch", "none", True),
            row("run_in", "none", True),
            row("waviness", "none", True),
            row("hot_softening", "temperature", False),
            row("cycle_hardening", "coupling", False),
            row("cycle_hardening", "none", False),
        ]
    )
    s = summarize(rows)
    ins, held = s["out_of_catalogue"]["in-sample"], s["out_of_catalogue"]["held-out"]
    assert ins["n"] == 2 and ins["misattribution_rate"] == 0.0
    assert held["n"] == 4 and held["misattribution_rate"] == 0.5 and held["cause_rate"] == 0.5
    assert held["true_axis_first_rate"] == 0.25 and held["unexplained_reported_rate"] == 0.5
    assert s["goal_met"]["in-sample misattribution"] and not s["goal_met"]["held-out misattribution"]
    assert s["out_of_catalogue"]["imitating"]["n"] == 0 and "imitating misattribution" not in s["goal_met"]
    assert s["misattribution"]["out of the catalogue, held-out"] == {"n": 4, "rate": 0.5}
    text = format_summary(s)
    assert "in-sample" in text and "held-out" in text and "50.0% of 4" in text
    m = confusion_matrix(rows)
    assert m.loc["cycle_hardening", "coupling"] == 1 and list(m.index)[-3:] == [
        "hot_softening",
        "cycle_hardening",
        "waviness",
    ]


def test_shape_variants_are_right_when_their_effect_is_named_as_cause_or_partial():
    from dcfpb.diagnosis.bench import bench_cases, kind_of, planted_effect, verdict_counts

    assert kind_of("wear_stepwise") == "variant" and planted_effect("wear_stepwise") == "wear"
    cases = bench_cases(n_null=2, seed=5, unmodelled=("run_in",), variants=("wear_stepwise",))
    # the variants come last: the cases before them are drawn as without them
    assert cases[: 11 * 3 + 2 + 3] == bench_cases(n_null=2, seed=5, unmodelled=("run_in",))
    assert [c["effect"] for c in cases[-3:]] == ["wear_stepwise"] * 3
    # the imitating mechanisms come after the variants, whatever their place in the unmodelled list
    more = bench_cases(n_null=2, seed=5, unmodelled=("edge_band", "run_in"), variants=("wear_stepwise",))
    assert more[: len(cases)] == cases and [c["effect"] for c in more[-3:]] == ["edge_band"] * 3

    def row(effect, top, verdict, correct):
        return {
            "effect": effect,
            "top_effect": top,
            "verdict": verdict,
            "top_shrink": 0.6,
            "correct": correct,
            "true_axis_first": True,
        }

    rows = pd.DataFrame(
        [
            row("wear", "wear", "cause", True),
            row("wear_stepwise", "wear", "partial", True),
            row("breakaway_two_stage", "static_friction", "cause", True),
            row("heat_partition_hot", "none", "none", False),
            row("none", "none", "none", True),
            row("run_in", "wear", "partial", True),
        ]
    )
    s = summarize(rows)
    assert s["n_planted"] == 4 and s["correct_top_rate"] == 0.75 and not s["goal_met"]["correct_top_rate"]
    assert s["variant_right_rate"] == pytest.approx(2 / 3) and s["variant_cause_rate"] == pytest.approx(1 / 3)
    # a partial explanation that was not planted is a misattribution, in every group
    ins = s["out_of_catalogue"]["in-sample"]
    assert ins["misattribution_rate"] == 1.0 and ins["partial_rate"] == 1.0 and ins["cause_rate"] == 0.0
    assert s["misattribution"]["shape variant"]["rate"] == 0.0 and s["misattribution"]["null"]["rate"] == 0.0
    v = verdict_counts(rows)
    assert v.loc["shape variant"].tolist() == [1, 1, 1] and v.loc["out of the catalogue, in-sample", "partial"] == 1
