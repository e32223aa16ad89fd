# The thesis-output registry: every thesis figure/table a rule declares (thesis_figure, thesis_table,
# register_output), and the outputs that are no thesis item; report.smk builds reports/index.md from it.

from snakemake.exceptions import WorkflowError

from dcfpb.audit.thesis_index import load_thesis_items

# --------------------------------------------------------------------------- registry
THESIS_ITEMS_CSV = "data/raw/thesis_items.csv"
THESIS_ITEMS = {row["id"]: row for row in load_thesis_items(THESIS_ITEMS_CSV)}
THESIS_OUTPUTS = {}  # item id -> {"path", "rule", "caption", "note"}
EXTRA_OUTPUTS = {}  # name -> {"path", "rule", "caption"}: outputs that are no thesis item
_REGISTRY = {"frozen": False}


def _check_open(what):
    if _REGISTRY["frozen"]:
        raise WorkflowError(
            f"{what}: the output registry is closed (report.smk has been included); "
            "include your stage file before report.smk in the Snakefile"
        )


def register_output(item_id, path, rule, caption=None, note=None):
    """Declare that `rule` regenerates thesis item `item_id` (e.g. "fig_4-11") as `path`.

    Returns `path`, so it can be used inline in `output:`.  The item must exist in
    data/raw/thesis_items.csv; registering an item twice is an error.  `note` (optional) says
    how our version differs (record set, model curves only, ...); it is shown in reports/index.md.
    """
    _check_open(f"register_output({item_id!r})")
    if item_id not in THESIS_ITEMS:
        raise WorkflowError(f"register_output: unknown thesis item {item_id!r} (see {THESIS_ITEMS_CSV})")
    if item_id in THESIS_OUTPUTS:
        raise WorkflowError(f"register_output: {item_id} already registered by rule {THESIS_OUTPUTS[item_id]['rule']}")
    THESIS_OUTPUTS[item_id] = {
        "path": str(path),
        "rule": str(rule),
        "caption": caption or THESIS_ITEMS[item_id]["caption"],
        "note": note or "",
    }
    return path


def register_extra_output(name, path, rule, caption):
    """Declare a final output that is not a thesis item (gap table, availability report, ...).

    It is built by `rule all` and listed under "Other outputs" in reports/index.md.
    """
    _check_open(f"register_extra_output({name!r})")
    if name in EXTRA_OUTPUTS:
        raise WorkflowError(f"register_extra_output: {name} already registered")
    EXTRA_OUTPUTS[name] = {"path": str(path), "rule": str(rule), "caption": str(caption)}
    return path


def register_skipped_output(name, path, caption, reason):
    """Declare an optional stage's output that this installation does not build (e.g. openseespy absent).

    The default target leaves it out; reports/index.md lists it under "Other outputs" as skipped, with the reason.
    """
    _check_open(f"register_skipped_output({name!r})")
    if name in EXTRA_OUTPUTS:
        raise WorkflowError(f"register_skipped_output: {name} already registered")
    EXTRA_OUTPUTS[name] = {"path": str(path), "rule": "", "caption": str(caption), "skipped": str(reason)}
    return path


def figure_path(item_id):
    """reports/figures/<item_id>.png"""
    return f"reports/figures/{item_id}.png"


def table_path(item_id):
    """reports/tables/<item_id>.csv (dcfpb.audit.provenance.write_table adds the .md twin)"""
    return f"reports/tables/{item_id}.csv"


def _chapter_category(item_id):
    ch = THESIS_ITEMS[item_id]["chapter"]
    return f"Appendix {ch}" if ch.isalpha() else f"Chapter {ch}"


def _report_labels(item_id, note):
    item = THESIS_ITEMS[item_id]
    kind = "Figure" if item["kind"] == "figure" else "Table"
    return {"item": f"{kind} {item['number']}", "thesis caption": item["caption"], "note": note or ""}


def thesis_figure(item_id, rule, note=None, caption=None):
    """Register thesis figure `item_id` and return its PNG path flagged for the HTML report."""
    path = register_output(item_id, figure_path(item_id), rule, caption=caption, note=note)
    return report(
        path,
        caption="../report/thesis_item.rst",
        category=_chapter_category(item_id),
        subcategory=THESIS_ITEMS[item_id]["section"],
        labels=_report_labels(item_id, note),
    )


def thesis_table(item_id, rule, note=None, caption=None):
    """Register thesis table `item_id` and return its CSV path flagged for the HTML report."""
    path = register_output(item_id, table_path(item_id), rule, caption=caption, note=note)
    return report(
        path,
        caption="../report/thesis_item.rst",
        category=_chapter_category(item_id),
        subcategory=THESIS_ITEMS[item_id]["section"],
        labels=_report_labels(item_id, note),
    )
