# Stage "diagnosis": sim-to-real gap diagnosis (packages dcfpb.diagnosis and dcfpb.lab,
# entry points in dcfpb.diagnosis.stage; write_thesis_case, write_reproduction_gap: dcfpb.diagnosis.studies).
#
#   emulate_lab_tests     thesis protocols (diagnosis.lab: Table 2-2 subset) on the virtual test rig with
#                         the planted effects -> EMULATED measured-test files (+ truth.json)
#   diagnose_lab_tests    dcfpb diagnose on them against diagnosis.baseline -> report + JSON
#   benchmark_diagnosis_cases  one job per `{chunk}` (diagnosis.bench.chunks): case k runs in job k mod chunks
#   benchmark_diagnosis   gathers them: confusion matrix over every catalogue effect x strength planted + null
#                         cases + rig mechanisms outside the catalogue x strength (dcfpb.lab.unmodelled)
#   write_thesis_case     the real case: validation model vs the thesis's experiment-derived values
#   write_reproduction_gap our T05 calibration (section 2.4.4) vs the thesis's own analysis values: one-parameter
#                         implementation variants fitted on Table 4-9 points, checked on the rest
#
# Emulated data are labelled EMULATED in every file attribute and report title.

DIAGNOSIS_TABLES = [f"src/dcfpb/data/thesis/thesis_table_{t}.csv" for t in ("2-1", "2-2")]
DIAGNOSIS_VALUES = "src/dcfpb/data/thesis/thesis_validation_values.csv"


rule emulate_lab_tests:
    input:
        tables=DIAGNOSIS_TABLES,
    output:
        tests=directory("results/diagnosis/lab"),
    log:
        "logs/diagnosis/emulate_lab_tests.log",
    benchmark:
        "benchmarks/diagnosis/emulate_lab_tests.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        cfg=config_subset("diagnosis.lab", "validation.spec_m", "model.Rs_mm"),
        code=code_version("dcfpb.diagnosis.stage", "dcfpb.lab.generate"),
    script:
        "../scripts/diagnosis_lab.py"


rule diagnose_lab_tests:
    input:
        tests="results/diagnosis/lab",
    output:
        report=register_extra_output(
            "diagnosis_lab_report",
            "reports/diagnosis/lab_diagnosis.md",
            rule="diagnose_lab_tests",
            caption="Gap diagnosis of EMULATED thesis-protocol tests with a planted effect (dcfpb diagnose)",
        ),
        json="results/diagnosis/lab_diagnosis.json",
        figures=multiext("reports/diagnosis/lab_diagnosis", "_residual.png", "_ranking.png", "_axes.png"),
    log:
        "logs/diagnosis/diagnose_lab_tests.log",
    benchmark:
        "benchmarks/diagnosis/diagnose_lab_tests.tsv"
    conda:
        ENV
    resources:
        runtime=15,
        mem_mb=2000,
    params:
        cfg=config_subset("diagnosis.baseline", "diagnosis.holdout"),
        code=code_version("dcfpb.diagnosis.stage"),
    script:
        "../scripts/diagnosis_diagnose.py"


BENCH_CHUNKS = range(config["diagnosis"]["bench"]["chunks"])


rule benchmark_diagnosis_cases:
    output:
        "results/diagnosis/bench/cases_{chunk}.nc",
    log:
        "logs/diagnosis/benchmark_diagnosis_cases/{chunk}.log",
    benchmark:
        "benchmarks/diagnosis/benchmark_diagnosis_cases/{chunk}.tsv"
    wildcard_constraints:
        chunk=r"\d+",
    priority: 10
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1500,
    params:
        cfg=config_subset("diagnosis.bench"),
        code=code_version("dcfpb.diagnosis.stage"),
    script:
        "../scripts/diagnosis_bench_cases.py"


rule benchmark_diagnosis:
    input:
        cases=expand("results/diagnosis/bench/cases_{chunk}.nc", chunk=BENCH_CHUNKS),
    output:
        nc="results/diagnosis/bench_cases.nc",
        confusion=register_extra_output(
            "diagnosis_bench_confusion",
            "reports/tables/diagnosis_bench_confusion.csv",
            rule="benchmark_diagnosis",
            caption="EMULATED benchmark of dcfpb diagnose: confusion matrix",
        ),
        md=register_extra_output(
            "diagnosis_bench",
            "reports/diagnosis/bench.md",
            rule="benchmark_diagnosis",
            caption="EMULATED benchmark of dcfpb diagnose: rates against the goals",
        ),
    log:
        "logs/diagnosis/benchmark_diagnosis.log",
    benchmark:
        "benchmarks/diagnosis/benchmark_diagnosis.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset("diagnosis.bench"),
        code=code_version("dcfpb.diagnosis.stage"),
    script:
        "../scripts/diagnosis_bench.py"


rule write_thesis_case:
    input:
        tables=DIAGNOSIS_TABLES,
        values=DIAGNOSIS_VALUES,
    output:
        md=register_extra_output(
            "diagnosis_thesis_case",
            "reports/diagnosis/thesis_case.md",
            rule="write_thesis_case",
            caption="Diagnosis of the validation model against the thesis values (mu_n, eq 2-16, mu0, Spec. L)",
        ),
        table="reports/tables/diagnosis_thesis_case.csv",
    log:
        "logs/diagnosis/write_thesis_case.log",
    benchmark:
        "benchmarks/diagnosis/write_thesis_case.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=10,
        mem_mb=1000,
    params:
        cfg=config_subset("diagnosis.thesis_case", "validation", "model"),
        code=code_version("dcfpb.diagnosis.studies.thesis_case_report"),
    script:
        "../scripts/diagnosis_thesis_case.py"


rule write_reproduction_gap:
    output:
        md=register_extra_output(
            "diagnosis_reproduction_gap",
            "reports/diagnosis/reproduction_gap.md",
            rule="write_reproduction_gap",
            caption="T05 calibration (section 2.4.4): candidate implementation choices against the thesis's analysis",
        ),
        table="reports/tables/diagnosis_reproduction_gap.csv",
    log:
        "logs/diagnosis/write_reproduction_gap.log",
    benchmark:
        "benchmarks/diagnosis/write_reproduction_gap.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=1000,
    params:
        cfg=config_subset(),
        code=code_version("dcfpb.diagnosis.studies.reproduction_gap"),
    script:
        "../scripts/diagnosis_reproduction_gap.py"
