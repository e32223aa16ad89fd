# Stage "validation": validation runs against the experiment tables, chapters 2-3
# (package dcfpb.validation, entry points in dcfpb.validation.stage).
#
#   simulate_lab_tests     Tables 2-2 / 2-3 sine tests x specimens x {precise, simplified, constant}
#   simulate_orbits        Tables 3-1 / 3-2 orbits (circle, ellipse, response orbits of the scaled pairs)
#   simulate_response_models  section 3.5.2 2D response analyses (Figs 3-23 / 3-24)
#   write_validation_tables   Tables 2-2, 2-3, 3-1, 3-2, 3-3 re-derived beside the thesis values
#   write_validation_gaps     reports/tables/validation_gaps.csv: thesis vs model, relative gaps
#   plot_validation_ch2 / plot_validation_ch3   the figures (model curves only)
#
# Records: looked up in the ground-motion catalogues, then in the embedded FEMA P695 set (the thesis
# records are fixed); TSD/TIM (JMA) and records in no source are reported as unavailable.

from pathlib import Path

from dcfpb.validation.figure_list import CH2_FIGURES, CH3_FIGURES
from dcfpb.validation.figure_list import output_key as _fig_key

VALIDATION_DATA = "src/dcfpb/data/thesis"
VALIDATION_TABLES = [f"{VALIDATION_DATA}/thesis_table_{t}.csv" for t in ("2-1", "2-2", "2-3", "3-1", "3-2", "3-4")]
VALIDATION_CODE = code_version("dcfpb.validation.stage")
_MODEL_ONLY = "model curves only; the laboratory's measured curves are not available"
_FIG_NOTES = {
    "2-12": "model temperature (a) only; the measured thermocouple history (b) is not available",
    "2-16": _MODEL_ONLY,
    "2-17": "model beta at points a-g (on eq 2-6 by construction); the experimental points are not available",
    "2-22": f"{_MODEL_ONLY} (model mu at points a-g)",
    "2-31": _MODEL_ONLY,
    "2-33": _MODEL_ONLY,
    "3-2": "generated orbits: circle/ellipse with linear start-up ramps; response orbits only for "
    "IVD, NCC, KNA (TSD and TIM are JMA/K-NET records)",
    "3-7": "model only, t = first snapshot of validation.field_snapshots_s",
    "3-8": "model only, t = second snapshot of validation.field_snapshots_s",
    "3-11": _MODEL_ONLY,
    "3-12": _MODEL_ONLY,
    "3-13": _MODEL_ONLY,
    "3-14": _MODEL_ONLY,
    "3-15": f"{_MODEL_ONLY}; TSD/TIM unavailable",
    "3-16": f"{_MODEL_ONLY}; TSD/TIM unavailable",
    "3-17": _MODEL_ONLY,
    "3-18": _MODEL_ONLY,
    "3-19": "models compared with each other; the experimental force and energy values are not available",
    "3-23": "only the Table 3-4 records in the embedded set (IVD, LPG, NCC, KNA)",
}
_CH2_OUTPUTS = {
    _fig_key(n): thesis_figure(f"fig_{n}", rule="plot_validation_ch2", note=_FIG_NOTES.get(n)) for n in CH2_FIGURES
}
_CH3_OUTPUTS = {
    _fig_key(n): thesis_figure(f"fig_{n}", rule="plot_validation_ch3", note=_FIG_NOTES.get(n)) for n in CH3_FIGURES
}


rule simulate_lab_tests:
    input:
        tables=VALIDATION_TABLES[:3],
    output:
        "results/validation/lab_tests.nc",
    log:
        "logs/validation/simulate_lab_tests.log",
    benchmark:
        "benchmarks/validation/simulate_lab_tests.tsv"
    conda:
        ENV
    resources:
        runtime=20,
        mem_mb=3000,
    params:
        cfg=config_subset("validation", "model"),
        data_dir=lambda w, input: str(Path(input.tables[0]).parent),
        code=VALIDATION_CODE,
    script:
        "../scripts/validation_lab_runs.py"


rule simulate_orbits:
    input:
        tables=VALIDATION_TABLES[3:5],
        catalogues=table_record_holders(*VALIDATION_TABLES[3:5]),
    output:
        runs="results/validation/orbits.nc",
        field="results/validation/plate_field.nc",
    log:
        "logs/validation/simulate_orbits.log",
    benchmark:
        "benchmarks/validation/simulate_orbits.tsv"
    conda:
        ENV
    resources:
        runtime=20,
        mem_mb=3000,
    params:
        cfg=config_subset("validation", "model"),
        data_dir=lambda w, input: str(Path(input.tables[0]).parent),
        code=VALIDATION_CODE,
    script:
        "../scripts/validation_orbit_runs.py"


rule simulate_response_models:
    input:
        table=VALIDATION_TABLES[5],
        catalogues=named_record_holders(*config["validation"]["response"]["records"]),
    output:
        "results/validation/response_models.nc",
    log:
        "logs/validation/simulate_response_models.log",
    benchmark:
        "benchmarks/validation/simulate_response_models.tsv"
    conda:
        ENV
    resources:
        runtime=30,
        mem_mb=3000,
    params:
        cfg=config_subset("validation", "model"),
        data_dir=lambda w, input: str(Path(input.table).parent),
        code=VALIDATION_CODE,
    script:
        "../scripts/validation_response_runs.py"


rule write_validation_tables:
    input:
        tables=VALIDATION_TABLES[:5],
        orbits="results/validation/orbits.nc",
    output:
        table_2_2=thesis_table("table_2-2", rule="write_validation_tables"),
        table_2_3=thesis_table("table_2-3", rule="write_validation_tables"),
        table_3_1=thesis_table("table_3-1", rule="write_validation_tables"),
        table_3_2=thesis_table("table_3-2", rule="write_validation_tables"),
        table_3_3=thesis_table("table_3-3", rule="write_validation_tables"),
    log:
        "logs/validation/write_validation_tables.log",
    benchmark:
        "benchmarks/validation/write_validation_tables.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("validation", "model"),
        data_dir=lambda w, input: str(Path(input.tables[0]).parent),
        code=VALIDATION_CODE,
    script:
        "../scripts/validation_tables.py"


rule write_validation_gaps:
    input:
        values=f"{VALIDATION_DATA}/thesis_validation_values.csv",
        tables=VALIDATION_TABLES[:3],
        lab="results/validation/lab_tests.nc",
        orbits="results/validation/orbits.nc",
        response="results/validation/response_models.nc",
    output:
        csv=register_extra_output(
            "validation_gaps",
            "reports/tables/validation_gaps.csv",
            "write_validation_gaps",
            caption="Validation gaps, chapters 2-3: thesis values vs the precise / simplified / constant models "
            "(relative gap, experiment or analysis)",
        ),
        md="reports/tables/validation_gaps.md",
    log:
        "logs/validation/write_validation_gaps.log",
    benchmark:
        "benchmarks/validation/write_validation_gaps.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=2000,
    params:
        cfg=config_subset("validation", "model"),
        data_dir=lambda w, input: str(Path(input.tables[0]).parent),
        code=code_version("dcfpb.validation.gaps", "dcfpb.validation.stage"),
    script:
        "../scripts/validation_gaps.py"


rule plot_validation_ch2:
    input:
        lab="results/validation/lab_tests.nc",
    output:
        **_CH2_OUTPUTS,
    log:
        "logs/validation/plot_validation_ch2.log",
    benchmark:
        "benchmarks/validation/plot_validation_ch2.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("validation"),
        code=code_version("dcfpb.validation.figures"),
    script:
        "../scripts/validation_plot_ch2.py"


rule plot_validation_ch3:
    input:
        orbits="results/validation/orbits.nc",
        field="results/validation/plate_field.nc",
        response="results/validation/response_models.nc",
    output:
        **_CH3_OUTPUTS,
    log:
        "logs/validation/plot_validation_ch3.log",
    benchmark:
        "benchmarks/validation/plot_validation_ch3.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("validation"),
        code=code_version("dcfpb.validation.figures"),
    script:
        "../scripts/validation_plot_ch3.py"
