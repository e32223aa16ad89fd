# Stage "dependency": chapter 2.5 and appendices A-B (package dcfpb.dependency; each rule's work in
# dcfpb.dependency.stage).
#
#   simulate_dependency_study -> write_dependency_outputs   Figs 2-36..2-39, dependency ratio table
#   simulate_appendix_a       -> write_appendix_a_outputs   Table A-1, Fig A-1
#   simulate_appendix_b       -> write_appendix_b_outputs   Table B-1 (T with mu0 of both friction.mu0_source
#                                                           values), 1D/2D orbit-temperature-energy figure
#   write_dependency_records                                  which thesis records were found / missing
#
# Records: thesis abbreviations of src/dcfpb/data/thesis/thesis_table_2-4.csv (or "RSN<n>") looked up in the
# ground-motion catalogues (CATALOGUES, embedded FEMA P695 first); missing ones are reported, never replaced.
# The bearing (phi, Rs, mu0, pressure, T0, dt) comes from the shared `model` section.

DEPENDENCY_TABLE = config["dependency"]["record_table"]
DEPENDENCY_CODE = code_version("dcfpb.dependency.stage")
_STUDY_ACCURACY_NOTE = (
    "Table 2-4 records present in the catalogues only (FEMA P695 lacks JKB, TC1, TSD, TIM); "
    "precise model filled, simplified hollow"
)
_STUDY_JKB_NOTE = (
    "JKB (RSN 1106) is not in FEMA P695: the first present record of "
    "dependency.study.hysteresis_records is shown (KNA, also Kobe 1995)"
)


rule simulate_dependency_study:
    input:
        catalogues=named_record_holders(
            *config["dependency"]["study"]["records"], *config["dependency"]["study"]["hysteresis_records"]
        ),
        table=DEPENDENCY_TABLE,
    output:
        "results/dependency/dependency_study.nc",
    log:
        "logs/dependency/simulate_dependency_study.log",
    benchmark:
        "benchmarks/dependency/simulate_dependency_study.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        cfg=config_subset("dependency", "model"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_simulate_study.py"


rule write_dependency_outputs:
    input:
        "results/dependency/dependency_study.nc",
    output:
        fig_force=thesis_figure("fig_2-36", rule="write_dependency_outputs", note=_STUDY_ACCURACY_NOTE),
        fig_disp=thesis_figure("fig_2-37", rule="write_dependency_outputs", note=_STUDY_ACCURACY_NOTE),
        fig_hyst_v=thesis_figure("fig_2-38", rule="write_dependency_outputs", note=_STUDY_JKB_NOTE),
        fig_hyst_t=thesis_figure("fig_2-39", rule="write_dependency_outputs", note=_STUDY_JKB_NOTE),
        table=register_extra_output(
            "table_2-5_dependency_ratios",
            "reports/tables/table_2-5_dependency_ratios.csv",
            "write_dependency_outputs",
            caption="Section 2.5: mean ratio of max displacement / max restoring force "
            "without a dependency to the full model, per PGV, thesis statements "
            "beside (no such table in the thesis)",
        ),
    log:
        "logs/dependency/write_dependency_outputs.log",
    benchmark:
        "benchmarks/dependency/write_dependency_outputs.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("dependency"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_study_outputs.py"


rule simulate_appendix_a:
    input:
        catalogues=named_record_holders(*config["dependency"]["appendix_a"]["records"]),
        table=DEPENDENCY_TABLE,
    output:
        "results/dependency/appendix_a.nc",
    log:
        "logs/dependency/simulate_appendix_a.log",
    benchmark:
        "benchmarks/dependency/simulate_appendix_a.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=20,
        mem_mb=2000,
    params:
        cfg=config_subset("dependency", "model"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_simulate_appendix_a.py"


rule write_appendix_a_outputs:
    input:
        "results/dependency/appendix_a.nc",
    output:
        table=thesis_table(
            "table_A-1",
            rule="write_appendix_a_outputs",
            note="records present in the catalogues only (FEMA P695 lacks JKB, TC1, TSD, TIM); "
            "thesis temperatures withheld; strong duration by a coded rule on the input energy",
        ),
        fig=thesis_figure(
            "fig_A-1",
            rule="write_appendix_a_outputs",
            note="records present in the catalogues only; shaded: strong excitation windows "
            "(dcfpb.dependency.appendix_a.strong_excitation_windows)",
        ),
    log:
        "logs/dependency/write_appendix_a_outputs.log",
    benchmark:
        "benchmarks/dependency/write_appendix_a_outputs.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("dependency"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_appendix_a_outputs.py"


rule simulate_appendix_b:
    input:
        catalogues=named_record_holders(*config["dependency"]["appendix_b"]["records"]),
        table=DEPENDENCY_TABLE,
        mu0_points=THESIS_MU0_POINTS,
    output:
        "results/dependency/appendix_b.nc",
    log:
        "logs/dependency/simulate_appendix_b.log",
    benchmark:
        "benchmarks/dependency/simulate_appendix_b.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=30,
        mem_mb=3000,
    params:
        cfg=config_subset("dependency", "model", "friction"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_simulate_appendix_b.py"


rule write_appendix_b_outputs:
    input:
        "results/dependency/appendix_b.nc",
    output:
        table=thesis_table(
            "table_B-1",
            rule="write_appendix_b_outputs",
            note="long form (record x slider); records present in the catalogues only (NCC, KNA from the "
            "embedded set, RSN 180 from data/raw/nga_west2; TSD is a JMA record we do not have); thesis "
            "temperatures withheld; ours with the thesis's mu0 and with our T05-calibrated mu0",
        ),
        fig=register_extra_output(
            "fig_appendix_B_records",
            "reports/figures/appendix_B_records.png",
            "write_appendix_b_outputs",
            caption="Appendix B layout (orbit, contact temperature, input energy; 1D vs 2D) "
            "for every record we have (Figs B-1/B-2 need TSD; B-3/B-4: rule plot_appendix_b_rsn180)",
        ),
    log:
        "logs/dependency/write_appendix_b_outputs.log",
    benchmark:
        "benchmarks/dependency/write_appendix_b_outputs.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("dependency"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_appendix_b_outputs.py"


# Figs B-3/B-4: RSN 180 (shipped in data/raw/nga_west2) with the phi100 and phi400 sliders; drawn when the
# configuration simulates them (Figs B-1/B-2 need TSD, a JMA record we do not have).
_B = config["dependency"]["appendix_b"]
_B_NOTE = (
    f"unscaled; {_B['table_model']} model, mu0 per slider from friction.mu0_source ({config['friction']['mu0_source']})"
)
if (
    "RSN180" in _B["records"]
    and {100.0, 400.0} <= {float(p) for p in _B["phi_mm"]}
    and "nga_west2" in config["ground_motions"]["sources"]
):

    rule plot_appendix_b_rsn180:
        input:
            "results/dependency/appendix_b.nc",
        output:
            fig_b_3=thesis_figure("fig_B-3", "plot_appendix_b_rsn180", note=_B_NOTE),
            fig_b_4=thesis_figure("fig_B-4", "plot_appendix_b_rsn180", note=_B_NOTE),
        log:
            "logs/dependency/plot_appendix_b_rsn180.log",
        benchmark:
            "benchmarks/dependency/plot_appendix_b_rsn180.tsv"
        conda:
            ENV
        resources:
            runtime=5,
            mem_mb=1000,
        params:
            cfg=config_subset("dependency"),
            code=DEPENDENCY_CODE,
        script:
            "../scripts/dependency_appendix_b_figures.py"


rule write_dependency_records:
    input:
        dependency="results/dependency/dependency_study.nc",
        appendix_a="results/dependency/appendix_a.nc",
        appendix_b="results/dependency/appendix_b.nc",
    output:
        register_extra_output(
            "dependency_records",
            "reports/tables/dependency_records.csv",
            "write_dependency_records",
            caption="Chapter 2.5 / Appendices A-B: thesis records found in the catalogues "
            "or reported unavailable (and why)",
        ),
    log:
        "logs/dependency/write_dependency_records.log",
    benchmark:
        "benchmarks/dependency/write_dependency_records.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("dependency"),
        code=DEPENDENCY_CODE,
    script:
        "../scripts/dependency_records.py"
