"""Stage packages: the validation figure list is one list, moved modules keep their public names."""

from dcfpb.validation.figure_list import CH2_FIGURES, CH3_FIGURES, output_key


def test_validation_figures_follow_the_one_list():
    from dcfpb.validation.figures import chapter2_figures, chapter3_figures

    assert tuple(chapter2_figures(None)) == CH2_FIGURES
    assert tuple(chapter3_figures(None, None, None, {})) == CH3_FIGURES
    assert output_key("2-12") == "fig_2_12"


def test_design_names_stay_importable_from_the_package():
    from dcfpb.design import design_summary, json_ready, preliminary_design  # noqa: F401 (CLI dcfpb design)
    from dcfpb.design.stage import design_example, optimum_design_figures, select_optimum_designs  # noqa: F401


def test_one_bearing_from_config_honours_model():
    from dcfpb.bearing.bearing_config import bearing_from_config
    from dcfpb.decomposition.stage import bearing_from_config as decomposition_bearing

    cfg = {"phi_mm": 400.0, "Rs_mm": 4500.0, "mu0": 0.075, "pressure_mpa": 60.0, "T0_c": 20.0, "model": "precise"}
    assert decomposition_bearing is bearing_from_config
    assert bearing_from_config(cfg).model == "precise"


def test_every_stage_of_the_table_has_its_rules_package_and_config_section():
    """dcfpb.audit.stages is the one list: each stage has workflow/rules/<name>.smk, a config section of that
    name in the schema, and (unless workflow-only) a package with a stage.py; no rules file is missing
    from the table."""
    from pathlib import Path

    import yaml

    from dcfpb.audit.stages import STAGES

    root = Path(__file__).resolve().parents[1]
    schema = yaml.safe_load((root / "src/dcfpb/data/config.schema.yaml").read_text(encoding="utf-8"))
    for s in STAGES:
        assert (root / "workflow/rules" / f"{s.name}.smk").is_file(), s.name
        assert s.name in schema["properties"], f"config section {s.name!r} missing from the schema"
        if s.package is not None:
            assert (root / "src/dcfpb" / s.package / "stage.py").is_file(), s.package
    rules = {p.stem for p in (root / "workflow/rules").glob("*.smk")} - {"common"}
    assert rules == {s.name for s in STAGES}


def test_stage_lookup_names_the_known_stages():
    import pytest

    from dcfpb.audit.stages import stage

    assert stage("dependency").package == "dependency"
    with pytest.raises(KeyError, match="ground_motions, validation"):
        stage("chapter_2")


def test_a_stage_is_named_after_its_package():
    """One name per stage: rules file, config section, results folder and package agree."""
    from dcfpb.audit.stages import STAGES

    assert [s.name for s in STAGES if s.package and s.package != s.name] == []
