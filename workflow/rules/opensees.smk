# Stage "opensees": dcfpb beside OpenSees FPBearingPTV (Kumar et al. 2015) on the same SDOF,
# agreement and speed (package dcfpb.opensees; bench/bench_opensees.py for timing runs by hand).
#
#   compare_opensees -> reports/opensees/opensees.{csv,md} (+ opensees_explain.csv, opensees_meta.json)
#
# Optional: the rule is always defined (`snakemake --cores 2 reports/opensees/opensees.csv`), but it
# joins the default DAG only when openseespy imports; otherwise reports/index.md lists the stage as
# skipped.  The tables hold wall-clock timings, so a rerun never reproduces them byte for byte.

from dcfpb.opensees.stage import SKIP_REASON as _OPENSEES_SKIP
from dcfpb.opensees.stage import available as _opensees_available

OPENSEES_DIR = "reports/opensees"
_OPENSEES_CAPTION = "dcfpb vs OpenSees FPBearingPTV on the same SDOF: agreement and speed"


rule compare_opensees:
    output:
        csv=f"{OPENSEES_DIR}/opensees.csv",
        md=f"{OPENSEES_DIR}/opensees.md",
        explain=f"{OPENSEES_DIR}/opensees_explain.csv",
        meta=f"{OPENSEES_DIR}/opensees_meta.json",
    log:
        "logs/opensees/compare_opensees.log",
    benchmark:
        "benchmarks/opensees/compare_opensees.tsv"
    conda:
        ENV
    resources:
        runtime=30,
        mem_mb=2000,
    params:
        cfg=config_subset("opensees"),
        code=code_version("dcfpb.opensees.stage", "dcfpb.opensees.study", "dcfpb.opensees.outputs"),
    script:
        "../scripts/opensees_compare.py"


if _opensees_available():
    register_extra_output("opensees", f"{OPENSEES_DIR}/opensees.md", "compare_opensees", _OPENSEES_CAPTION)
    register_extra_output(
        "opensees_table",
        f"{OPENSEES_DIR}/opensees.csv",
        "compare_opensees",
        "the comparison table, one row per record x dims x length",
    )
else:
    register_skipped_output("opensees", f"{OPENSEES_DIR}/opensees.md", _OPENSEES_CAPTION, _OPENSEES_SKIP)
    register_skipped_output(
        "opensees_table",
        f"{OPENSEES_DIR}/opensees.csv",
        "the comparison table, one row per record x dims x length",
        _OPENSEES_SKIP,
    )
