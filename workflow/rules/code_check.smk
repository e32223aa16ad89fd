# Stage "code_check": code-format design check of the design example (package dcfpb.code_check, each rule's
# work in dcfpb.code_check.stage; CLI `dcfpb code-check`).
#
#   check_design_code -> reports/design/code_check.md    lambda_test from the prototype tests run through the
#                                                         P-V-T model (and from EMULATED measured tests of the
#                                                         same bearing), the bounds of ASCE 7-16 Eqs 17.2-1/-2,
#                                                         a suite from the ground-motion catalogues scaled to the target
#                                                         by RotD100, response histories at both bounds and with
#                                                         the explicit law, the checks clause by clause
#
# The bearing is the optimum of the design example (design.example on the spectra cube); the site and the
# code's factors are code_check keys; every code constant is a row of src/dcfpb/data/codes/code_constants.csv.

CODE_CHECK_CONSTANTS = workflow_relative("src/dcfpb/data/codes/code_constants.csv")


rule check_design_code:
    input:
        cube=SPECTRA_CUBE,
        catalogues=CATALOGUES,
        constants=CODE_CHECK_CONSTANTS,
    output:
        md=register_extra_output(
            "code_check",
            "reports/design/code_check.md",
            "check_design_code",
            caption="Code-format design check of the design example: lambda_test from the P-V-T model, bound "
            "analyses on a scaled record suite, the checks clause by clause",
        ),
        table="reports/tables/code_check.csv",
        figures=multiext("reports/design/code_check", "_suite.png", "_loops.png", "_cycles.png"),
    log:
        "logs/code_check/check_design_code.log",
    benchmark:
        "benchmarks/code_check/check_design_code.tsv"
    conda:
        ENV
    resources:
        runtime=10,
        mem_mb=2000,
    params:
        cfg=config_subset("code_check", "design", "spectra", "model", drop=PRESENTATION),
        code=code_version("dcfpb.code_check.stage"),
    script:
        "../scripts/code_check.py"
