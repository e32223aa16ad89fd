# Report stage: reports/index.md (every thesis figure and table, in thesis order, with the file
# that regenerates it or why it is not reproduced); FINAL_OUTPUTS feeds `rule all` (Snakefile).
#
# This file must be included LAST in the Snakefile: it closes the output registry that the stage
# files fill with register_output()/thesis_figure()/thesis_table()/register_extra_output().

import json

from snakemake.exceptions import WorkflowError

for _item, _reg in {**THESIS_OUTPUTS, **EXTRA_OUTPUTS}.items():
    if _reg.get("skipped"):
        continue
    try:
        _producer = workflow.get_rule(_reg["rule"])
    except Exception as _exc:
        raise WorkflowError(f"{_item}: registered by unknown rule {_reg['rule']!r}") from _exc
    if not _producer.is_producer(_reg["path"]):
        raise WorkflowError(f"{_item}: rule {_reg['rule']} does not output {_reg['path']!r}")
_REGISTRY["frozen"] = True

REGISTERED_PATHS = sorted({r["path"] for r in {**THESIS_OUTPUTS, **EXTRA_OUTPUTS}.values() if not r.get("skipped")})
FINAL_OUTPUTS = [*REGISTERED_PATHS, "reports/index.md", "reports/index.csv"]


report: "../report/workflow.rst"


rule write_report_index:
    input:
        thesis_items=THESIS_ITEMS_CSV,
        outputs=REGISTERED_PATHS,
    output:
        md=report(
            "reports/index.md",
            caption="../report/index.rst",
            category="Index",
            labels={"item": "index", "thesis caption": "every thesis figure and table", "note": ""},
        ),
        csv="reports/index.csv",
    log:
        "logs/report/write_report_index.log",
    benchmark:
        "benchmarks/report/write_report_index.tsv"
    conda:
        ENV
    resources:
        runtime=5,
        mem_mb=500,
    params:
        cfg=config_subset("report"),
        registry=json.dumps({"thesis": THESIS_OUTPUTS, "extra": EXTRA_OUTPUTS}, sort_keys=True),
        code=code_version("dcfpb.audit.thesis_index", "dcfpb.audit.pipeline", "dcfpb.audit.provenance"),
    script:
        "../scripts/report_index.py"
