"""The Snakemake spine: lint, the test-config DAG end to end, incremental reruns, provenance, index, report.

Every test works on a temporary copy of the workflow (Snakefile, workflow/, config/, data/) and of
the package source (src/, put first on PYTHONPATH of every snakemake call), so nothing is written
into the repository's results/ or reports/ and edits to the checkout during a test run (code
reruns!) do not disturb it.  The stage-agnostic checks read the
stage of each rule from its log path (logs/<stage>/<rule>.log, the workflow convention) and the
dependencies from `snakemake --rulegraph`, so they stay right when the placeholder stages are
filled in.  A probe stage injected into one copy exercises the spectra -> design -> report chain
while those stages are still placeholders.

Where ``make check`` has just made the full default run (DCFPB_DEFAULT_RUN=1), the tests that only
read a complete run or ask what it would plan use that run (``complete``) instead of building the
test-config DAG; the tests that execute jobs (library edit, kill and resume, PEER download, fitted
law) run only the rules behind Table 4-10 and the availability report (``TARGETS``) of the test
configuration.  Every snakemake call shares the checkout's numba cache (``snapshot_env``), whose
directories are keyed by the code they were compiled from, so a copy recompiles only what it edits.
"""

from __future__ import annotations

import csv
import functools
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import pytest

from dcfpb.audit.numba_cache import cache_root
from dcfpb.audit.stages import STAGE_NAMES

pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]
COPY = ("Snakefile", "workflow", "profiles", "config", "data", "src")
TEST_CONFIG = "config/test.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
DEFAULT_RUN = os.environ.get("DCFPB_DEFAULT_RUN") == "1"
TABLE_4_10 = "reports/tables/table_4-10.csv"
AVAILABILITY = "reports/ground_motions/availability.md"
# what the jobs-executing tests need: the spectra chain behind Table 4-10 (catalogues, mu0, spectra,
# selection grid, optimum designs) and the record availability report
TARGETS = (TABLE_4_10, AVAILABILITY)
# config files each working directory runs with beyond config/config.yaml (the test config unless listed)
RUN_CONFIGS: dict[Path, tuple[str, ...]] = {REPO: ()}


# --------------------------------------------------------------------------- helpers
def copy_workflow(dst: Path) -> Path:
    dst.mkdir(parents=True, exist_ok=True)
    ignore = shutil.ignore_patterns(".snakemake", "*.pyc", "*.egg-info")  # keep numba's cache (__pycache__/*.nbi)
    for name in COPY:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=ignore)
        else:
            shutil.copy2(src, dst / name)
    return dst


def snapshot_env(wd: Path) -> dict[str, str]:
    """Environment that imports dcfpb from the copy's src/ (the checkout's frozen state).

    The numba cache is the checkout's: its directories are named after a hash of the code a kernel
    is compiled from, so a copy with the checkout's code loads the machine code compiled there and an
    edited copy compiles into a directory of its own.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(wd / "src"), *filter(None, [env.get("PYTHONPATH")])])
    env["DCFPB_NUMBA_CACHE_DIR"] = str(cache_root())
    return env


def run_configs(wd: Path) -> tuple[str, ...]:
    return RUN_CONFIGS.get(wd, (TEST_CONFIG,))


def smk(wd: Path, *args: str, configfiles=None, check: bool = True, timeout: int = 900):
    if configfiles is None:
        configfiles = run_configs(wd)
    cmd = [*SNAKEMAKE, "--cores", "2", *args]
    if configfiles:
        cmd += ["--configfile", *configfiles]
    proc = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, timeout=timeout, env=snapshot_env(wd))
    if check and proc.returncode != 0:
        raise AssertionError(
            f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-8000:]}"
        )
    return proc


def planned_jobs(wd: Path, *configfiles: str, targets: tuple[str, ...] = ()) -> dict[str, str | None]:
    """Rules a dry run of ``targets`` (else of `all`) would execute -> their stage (logs/<stage>/...; None: `all`)."""
    out = smk(wd, "--dry-run", *targets, configfiles=(*run_configs(wd), *configfiles))
    text = out.stdout + out.stderr
    jobs: dict[str, str | None] = {}
    current = None
    for line in text.splitlines():
        m = re.match(r"^(?:local)?(?:rule|checkpoint) (\w+):\s*$", line)
        if m:
            current = m.group(1)
            jobs.setdefault(current, None)
            continue
        m = re.match(r"^\s+log: logs/([^/]+)/", line)
        if m and current:
            jobs[current] = m.group(1)
    return jobs


@functools.cache
def rule_graph(wd: Path) -> dict[str, set[str]]:
    """rule -> rules that consume its outputs (edges of `snakemake --rulegraph`); once per working directory."""
    dot = smk(wd, "--rulegraph").stdout
    names = dict(re.findall(r"^\s*(\d+)\[label = \"(\w+)\"", dot, flags=re.M))
    graph: dict[str, set[str]] = {n: set() for n in names.values()}
    for a, b in re.findall(r"^\s*(\d+) -> (\d+)", dot, flags=re.M):
        graph[names[a]].add(names[b])
    return graph


def downstream(graph: dict[str, set[str]], rules: set[str]) -> set[str]:
    seen, todo = set(rules), list(rules)
    while todo:
        for nxt in graph.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def rule_stages(wd: Path) -> dict[str, str]:
    """rule -> stage for every rule that ran, from logs/<stage>/<rule>.log (logs/<stage>/<rule>/<item>.log for a
    rule over items)."""
    stages = {p.stem: p.parent.name for p in (wd / "logs").glob("*/*.log")}
    return stages | {p.parent.name: p.parent.parent.name for p in (wd / "logs").glob("*/*/*.log")}


def write_override(wd: Path, name: str, cfg: dict) -> str:
    """Write a config override; in the checkout itself (the default run) it goes to a temporary folder."""
    import yaml

    if wd == REPO:
        path = Path(tempfile.mkdtemp(prefix="dcfpb-override-")) / name
        path.write_text(yaml.safe_dump(cfg))
        return str(path)
    path = wd / "config" / name
    path.write_text(yaml.safe_dump(cfg))
    return f"config/{name}"


@pytest.fixture(scope="module")
def done(tmp_path_factory) -> Path:
    """A copy of the workflow after one complete run of the test configuration."""
    wd = copy_workflow(tmp_path_factory.mktemp("wf") / "dcfpb")
    smk(wd)
    return wd


@pytest.fixture(scope="module")
def complete(request) -> Path:
    """A complete run to read and plan on: the checkout's default run after make check, else ``done``."""
    if DEFAULT_RUN:
        return request.getfixturevalue("default_run")
    return request.getfixturevalue("done")


@pytest.fixture(scope="module")
def spectra_run(request, tmp_path_factory) -> Path:
    """A test-config run that made at least ``TARGETS``: ``done`` where it is built anyway, else only those rules."""
    if not DEFAULT_RUN:
        return request.getfixturevalue("done")
    wd = copy_workflow(tmp_path_factory.mktemp("spectra_run") / "dcfpb")
    smk(wd, *TARGETS)
    return wd


# --------------------------------------------------------------------------- structure
def test_lint_clean(tmp_path):
    wd = copy_workflow(tmp_path / "dcfpb")
    proc = smk(wd, "--lint", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0 and "Congratulations, your workflow is in a good condition!" in out, out[-4000:]


def test_full_run_outputs_and_conventions(complete):
    index = list(csv.DictReader(open(complete / "reports/index.csv", encoding="utf-8")))
    for row in index:
        if row["state"] == "regenerated":
            assert (complete / row["file"]).is_file(), row
    # every rule that ran logged to logs/<stage>/<rule>.log and benchmarked to benchmarks/<stage>/<rule>.tsv
    stages = rule_stages(complete)
    assert {"build_catalogue", "write_availability", "write_report_index"} <= set(stages)
    for rule, stage in stages.items():
        assert stage in STAGE_NAMES, (rule, stage)
        bench = complete / "benchmarks" / stage
        assert (bench / f"{rule}.tsv").is_file() or any((bench / rule).glob("*.tsv")), rule
        assert re.fullmatch(r"[a-z][a-z0-9]*(_[a-z0-9]+)+", rule), f"rule {rule}: snake_case verb_noun"


def test_the_opensees_stage_runs_only_where_openseespy_imports(tmp_path):
    """Without openseespy the stage is out of the default DAG and the index says why."""
    from dcfpb.opensees.stage import available

    wd = copy_workflow(tmp_path / "dcfpb")
    blocker = tmp_path / "blocked" / "openseespy"
    blocker.mkdir(parents=True)
    (blocker / "__init__.py").write_text("raise ImportError('openseespy blocked for this test')\n")
    env = snapshot_env(wd)
    env["PYTHONPATH"] = os.pathsep.join([str(blocker.parent), env["PYTHONPATH"]])
    cmd = [*SNAKEMAKE, "--cores", "1", "--dry-run", "--configfile", TEST_CONFIG]
    text = "".join(
        subprocess.run(cmd, cwd=wd, capture_output=True, text=True, timeout=300, env=env, check=True).stdout.splitlines(
            True
        )
    )
    assert "compare_opensees" not in text
    assert ("compare_opensees" in planned_jobs(wd)) == available()


def test_the_test_configuration_runs_the_whole_dag(done):
    """config/test.yaml is the whole study made small: every rule of the default DAG runs on it to the end.

    Built even when the other tests read the default run (make check), so a rule that fails only on a
    small configuration (the design example without an optimum stopped the code check) is seen in CI.
    """
    index = list(csv.DictReader(open(done / "reports/index.csv", encoding="utf-8")))
    assert any(r["state"] == "regenerated" for r in index)
    assert (done / "reports/design/code_check.md").is_file()
    proc = smk(done, "--dry-run")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_after_complete_run_nothing_is_planned(complete):
    if complete == REPO:
        pytest.skip("tests/test_default_run.py checks it on the default run")
    proc = smk(complete, "--dry-run")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_index_lists_every_thesis_item_in_order(complete):
    from dcfpb.audit.thesis_index import planned_reason

    items = list(csv.DictReader(open(REPO / "data/raw/thesis_items.csv", encoding="utf-8")))
    index = list(csv.DictReader(open(complete / "reports/index.csv", encoding="utf-8")))
    assert [r["id"] for r in index] == [r["id"] for r in items]
    md = (complete / "reports/index.md").read_text(encoding="utf-8")
    for it, row in zip(items, index, strict=False):
        label = f"| {'Figure' if it['kind'] == 'figure' else 'Table'} {it['number']} |"
        assert label in md, label
        if row["state"] == "not reproducible":
            assert it["status"] == "not_reproducible" and row["detail"] == it["reason"]
        elif row["state"] == "not yet implemented":
            assert it["status"] == "reproducible" and row["detail"].startswith(planned_reason(it["stage"]))
        else:
            assert row["state"] == "regenerated" and row["file"] and row["rule"]
    # the ingest stage regenerates the record tables (availability analogue)
    by_id = {r["id"]: r for r in index}
    assert by_id["table_4-2"]["file"] == "reports/ground_motions/availability.md"
    assert "not reproducible: needs records we lack (TSD" in md  # a JMA record of Appendix B
    if run_configs(complete) == (TEST_CONFIG,):  # the test config leaves some spectra items out
        assert f"not yet implemented ({planned_reason('spectra')}" in md


def test_the_table_4_10_gap_report_runs_on_the_test_config(complete):
    """One diagnosis row per filled Table 4-10 row the run made, every factor measured, listed."""
    from dcfpb.audit.provenance import read_provenance

    md = (complete / "reports/diagnosis/table_4-10_gap.md").read_text(encoding="utf-8")
    assert "## Verdict" in md and "Selection rule chosen on the NF65, NF70, NF75 rows" in md
    gap_csv = complete / "reports/tables/table_4-10_gap.csv"
    rows = list(csv.DictReader(open(gap_csv, encoding="utf-8")))
    ref = sorted((r["class"], float(r["Tb_s"])) for r in rows if r["factor"] == "reference")
    with open(complete / TABLE_4_10, encoding="utf-8") as fh:
        filled = sorted(
            (r["class"], float(r["Tb_s"]))
            for r in csv.DictReader(fh)
            if r["record_set"] == "thesis_tables" and r["mu0_source"] == "thesis" and r["mu_n_thesis"]
        )
    assert ref and ref == filled
    cfg = json.loads(read_provenance(gap_csv)["config"])
    grid = {(c, float(t)) for c in cfg["spectra"]["classes"] for t in cfg["design"]["table_Tb_s"]}
    assert set(ref) <= grid  # spectra.classes x design.table_Tb_s
    if run_configs(complete) == (TEST_CONFIG,):
        assert ref == [(c, t) for c in ("NF65", "NF75") for t in (3.0, 6.0, 9.0)]
    factors = {r["factor"] for r in rows}
    assert {"record_set", "records", "mu_n_resolution", "selection_rule", "component", "statistic"} <= factors
    assert (complete / "benchmarks/spectra/write_table_4_10_gap.tsv").is_file()
    assert "reports/diagnosis/table_4-10_gap.md" in (complete / "reports/index.md").read_text(encoding="utf-8")


def test_every_output_carries_provenance_that_verifies(complete, hash_each_netcdf_once):
    from dcfpb.audit.provenance import read_provenance, verify

    if complete == REPO:  # the same checks, once per run
        pytest.skip("tests/test_default_run.py checks it on the default run")
    outputs = sorted(complete.glob("results/**/*.nc")) + sorted(
        p for p in complete.glob("reports/**/*") if p.suffix in (".csv", ".md", ".png") and p.name != "report.html"
    )
    assert outputs
    cwd = os.getcwd()
    os.chdir(complete)
    try:
        for p in outputs:
            rel = p.relative_to(complete)
            rec = read_provenance(rel)
            assert rec["rule"] and rec["config_sha256"] and rec["git_commit"], rel
            assert json.loads(rec["config"]) is not None
            assert verify(rel) == [], rel
            if p.suffix == ".nc":
                assert f"rule {rec['rule']})" in rec["history"].splitlines()[-1]
    finally:
        os.chdir(cwd)


def netcdf_variables_without_metadata(wd: Path) -> dict[str, list[str]]:
    """results/**/*.nc of a run -> its numeric variables (data and coordinates) lacking units or long_name."""
    import xarray as xr

    from dcfpb.audit.provenance import missing_variable_metadata

    out = {}
    for p in sorted(wd.glob("results/**/*.nc")):
        with xr.open_dataset(p, decode_cf=False) as ds:  # raw attributes, every coordinate as stored
            missing = missing_variable_metadata(ds)
        if missing:
            out[str(p.relative_to(wd))] = missing
    return out


def test_every_numeric_netcdf_variable_has_units_and_long_name(complete):
    assert sorted(complete.glob("results/**/*.nc"))
    assert netcdf_variables_without_metadata(complete) == {}


# --------------------------------------------------------------------------- incremental reruns
def _assert_only_dependents(complete: Path, section: str, override: dict, name: str):
    stages = rule_stages(complete)
    graph = rule_graph(complete)
    jobs = planned_jobs(complete, write_override(complete, name, override))
    jobs.pop("all", None)
    own = {r for r, s in stages.items() if s == section}
    allowed = downstream(graph, own)
    assert set(jobs) <= allowed, f"changing {section} plans {sorted(set(jobs) - allowed)}, not downstream of it"
    return jobs, own


def test_ingest_change_reruns_ingest_and_downstream_only(complete):
    change = {"ground_motions": {"filters": {"M_min": 6.6}}}
    jobs, own = _assert_only_dependents(complete, "ground_motions", change, "o_ingest.yaml")
    assert {"build_catalogue", "write_availability"} <= set(jobs)
    assert "write_report_index" in jobs  # downstream of the availability report


def test_spectra_grid_change_never_reruns_ingest_or_validation(complete):
    jobs, own = _assert_only_dependents(complete, "spectra", {"spectra": {"mu_n": [0.03, 0.12]}}, "o_spectra.yaml")
    # the record index reads which records and chunks, no grid key: it is the one spectra rule that stays
    assert own - {"index_spectra_records"} <= set(jobs), "every spectra rule but the record index reads the grid"
    assert "index_spectra_records" not in jobs
    assert not {r for r, s in jobs.items() if s in ("ground_motions", "validation")}, jobs
    # the code check reads the design example, so it follows the spectra
    assert {s for s in jobs.values()} <= {"spectra", "design", "code_check", "report"}, jobs


def test_a_plot_key_reruns_only_the_rules_that_draw(complete):
    """spectra.plot_Tb_s / plot_mu_n are the lines of the class figures: no simulation reads them."""
    for key, value in (("plot_Tb_s", [3, 9]), ("plot_mu_n", [0.03])):
        jobs = planned_jobs(complete, write_override(complete, f"o_{key}.yaml", {"spectra": {key: value}}))
        jobs.pop("all", None)
        computing = {r for r in jobs if r.startswith(("simulate_", "calibrate_", "benchmark_", "select_", "check_"))}
        assert not computing, (key, sorted(computing))
        assert any(r.startswith("plot_spectra_") for r in jobs), (key, jobs)


def planned_wildcards(wd: Path, *configfiles: str) -> list[tuple[str, str]]:
    """(rule, wildcards) of every job a dry run of `all` would execute ('' for a rule without wildcards)."""
    out = smk(wd, "--dry-run", configfiles=(*run_configs(wd), *configfiles))
    jobs, current = [], None
    for line in (out.stdout + out.stderr).splitlines():
        m = re.match(r"^(?:local)?(?:rule|checkpoint) (\w+):\s*$", line)
        if m:
            current = m.group(1)
            jobs.append((current, ""))
            continue
        m = re.match(r"^\s+wildcards: (.+)$", line)
        if m and current:
            jobs[-1] = (current, m.group(1).strip())
    return jobs


def test_a_new_isolation_period_runs_its_own_cells_only(complete):
    """One more value in spectra.Tb_s: that period's chunk jobs and the rules that read every period, nothing else."""
    folders = (complete / "results/spectra/periods").glob("Tb_*s")
    periods = [float(p.name[len("Tb_") : -1]) for p in folders if p.is_dir()]
    assert periods and 4.5 not in periods
    over = write_override(complete, "o_tb.yaml", {"spectra": {"Tb_s": sorted(periods + [4.5])}})
    jobs = planned_wildcards(complete, over)
    computing = [(r, w) for r, w in jobs if r.startswith(("simulate_", "calibrate_", "benchmark_", "index_"))]
    chunks = sorted(p.stem for p in (complete / "results/spectra/periods" / f"Tb_{periods[0]:g}s").glob("chunk_*.nc"))
    expected = [f"tb=4.5, chunk={c[len('chunk_') :]}" for c in chunks]
    assert chunks and sorted(w for _, w in computing) == expected, computing
    assert {r for r, _ in computing} == {"simulate_spectra_chunk"}, computing
    assert ("gather_spectra", "") in jobs
    # the other-mu0 cells and the fine selection grid read only the table periods, which did not change
    selection = {
        "simulate_selection_chunk",
        "pick_selection_optima",
        "complete_selection_chunk",
        "gather_selection_grid",
    }
    assert not {r for r, _ in jobs} & {"gather_spectra_other_mu0", *selection}, jobs


def test_mu0_source_change_reruns_exactly_the_mu_n_to_mu0_rules_and_their_dependents(complete):
    """friction.mu0_source is read only where a mu_n becomes a mu0 (spectra mu0 table, Appendix B)."""
    jobs = planned_jobs(complete, write_override(complete, "o_mu0.yaml", {"friction": {"mu0_source": "calibrated"}}))
    jobs.pop("all", None)
    converting = {"calibrate_spectra_friction", "simulate_appendix_b"}
    assert converting <= set(jobs)
    assert set(jobs) == downstream(rule_graph(complete), converting) - {"all"}, jobs
    assert {
        "simulate_spectra_chunk",
        "simulate_spectra_chunk_other_mu0",
        "write_table_4_9",
        "select_optimum_designs",
        "write_design_example",
        "write_appendix_b_outputs",
    } <= set(jobs)
    assert not {r for r, s in jobs.items() if s in ("ground_motions", "validation", "decomposition", "diagnosis")}, jobs
    assert not {"simulate_dependency_study", "simulate_appendix_a"} & set(jobs)


def test_report_change_reruns_report_only(complete):
    jobs, own = _assert_only_dependents(complete, "report", {"report": {"title": "changed"}}, "o_report.yaml")
    assert set(jobs) == own == {r for r, s in rule_stages(complete).items() if s == "report"}


PROBE = """
# Probe stage injected by tests/test_workflow.py: one spectra rule, one design rule downstream of it.
rule simulate_probe_spectra:
    input:
        CATALOGUE,
    output:
        "results/spectra/probe.json",
    params:
        cfg=config_subset("spectra", "model"),
        code=code_version("dcfpb.audit.provenance"),
    log:
        "logs/spectra/simulate_probe_spectra.log",
    benchmark:
        "benchmarks/spectra/simulate_probe_spectra.tsv"
    run:
        import json
        Path(output[0]).write_text(json.dumps(params.cfg))
        Path(log[0]).write_text("ok\\n")


rule select_probe_design:
    input:
        "results/spectra/probe.json",
    output:
        register_extra_output("probe_design", "reports/probe/design.txt", "select_probe_design", caption="probe"),
    params:
        cfg=config_subset("design"),
    log:
        "logs/design/select_probe_design.log",
    benchmark:
        "benchmarks/design/select_probe_design.tsv"
    run:
        Path(output[0]).write_text(Path(input[0]).read_text())
        Path(log[0]).write_text("ok\\n")


rule plot_probe_figure:
    input:
        "results/spectra/probe.json",
    output:
        fig=thesis_figure("fig_1-1", "plot_probe_figure", note="probe figure"),
    params:
        cfg=config_subset("spectra"),
    log:
        "logs/spectra/plot_probe_figure.log",
    benchmark:
        "benchmarks/spectra/plot_probe_figure.tsv"
    run:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from dcfpb.audit.provenance import save_figure
        fig, ax = plt.subplots()
        ax.plot(params.cfg["spectra"]["Tb_s"], params.cfg["spectra"]["Tb_s"])
        save_figure(fig, output.fig, "plot_probe_figure", params.cfg, list(input))
        Path(log[0]).write_text("ok\\n")
"""


def inject_stage(wd: Path, name: str, code: str) -> None:
    """Add workflow/rules/<name>.smk, included just before report.smk (which closes the registry)."""
    (wd / f"workflow/rules/{name}.smk").write_text(textwrap.dedent(code))
    snakefile = (wd / "Snakefile").read_text()
    marker = 'include: "workflow/rules/report.smk"'
    assert marker in snakefile
    (wd / "Snakefile").write_text(snakefile.replace(marker, f'include: "workflow/rules/{name}.smk"\n{marker}'))


def copy_run(src: Path, dst: Path) -> Path:
    """A copy of a complete run: the workflow, its outputs, logs and benchmarks and Snakemake's record of them."""
    copy_workflow(dst)
    for f in (dst / "config").glob("o_*.yaml"):
        f.unlink()
    for name in ("results", "reports", "logs", "benchmarks", ".snakemake/metadata", ".snakemake/incomplete"):
        if (src / name).is_dir():
            shutil.copytree(src / name, dst / name, symlinks=True)
    RUN_CONFIGS[dst] = run_configs(src)
    return dst


@pytest.fixture(scope="module")
def probed(complete, tmp_path_factory) -> Path:
    """The completed run plus a probe stage: only the probe and the index have to run."""
    wd = copy_run(complete, tmp_path_factory.mktemp("probe") / "dcfpb")
    inject_stage(wd, "probe", PROBE)
    jobs = planned_jobs(wd)
    jobs.pop("all", None)
    assert set(jobs) == {"simulate_probe_spectra", "select_probe_design", "plot_probe_figure", "write_report_index"}, (
        jobs
    )
    smk(wd)
    return wd


def test_probe_stage_spectra_change_plans_spectra_design_report_only(probed):
    jobs = planned_jobs(probed, write_override(probed, "o_spectra.yaml", {"spectra": {"Tb_s": [4, 8]}}))
    jobs.pop("all", None)
    assert {"simulate_probe_spectra", "select_probe_design", "write_report_index"} <= set(jobs)
    assert set(jobs.values()) <= {"spectra", "design", "code_check", "report"}, jobs
    assert "build_catalogue" not in jobs
    # and an ingest change reaches the probe through the catalogue
    change = {"ground_motions": {"filters": {"M_min": 6.6}}}
    jobs = planned_jobs(probed, write_override(probed, "o_ingest.yaml", change))
    assert {"build_catalogue", "simulate_probe_spectra", "select_probe_design"} <= set(jobs)
    # a model change reaches the probe (it declares "model") but no ingest rule
    jobs = planned_jobs(probed, write_override(probed, "o_model.yaml", {"model": {"mu0": 0.06}}))
    jobs.pop("all", None)
    assert "simulate_probe_spectra" in jobs and "build_catalogue" not in jobs
    index = (probed / "reports/index.md").read_text()
    assert "reports/probe/design.txt" in index
    assert "| Figure 1-1 | Base isolated buildings installed with SSBs | [`reports/figures/fig_1-1.png`]" in index


# --------------------------------------------------------------------------- library edits, kills


def _tables(wd: Path) -> dict[str, list[str]]:
    """Every CSV/Markdown table under reports/, provenance footers aside."""
    from dcfpb.audit.report_check import comparable

    return {
        str(p.relative_to(wd)): comparable(p.read_text(encoding="utf-8"))
        for p in sorted(wd.glob("reports/**/*"))
        if p.suffix in (".csv", ".md")
    }


def _clone_run(run: Path, tmp_path_factory, name: str) -> Path:
    return copy_run(run, tmp_path_factory.mktemp(name) / "dcfpb")


def test_library_edit_reruns_with_the_new_code_and_moves_the_table(spectra_run, tmp_path_factory):
    wd = _clone_run(spectra_run, tmp_path_factory, "edit")
    before = (wd / TABLE_4_10).read_text(encoding="utf-8")
    kernels = wd / "src/dcfpb/bearing/kernels.py"
    text = kernels.read_text(encoding="utf-8")
    # a comment changes no number: nothing to rerun
    kernels.write_text(text + "\n# a remark on the driver\n", encoding="utf-8")
    out = smk(wd, "--dry-run", *TARGETS)
    assert "Nothing to be done" in out.stdout + out.stderr
    # the earthquake driver evaluates mu at zero speed: the spectra (not the T05 calibration) move
    old = "        speed_mu = v_override[i] if use_vo else speed\n"
    assert text.count(old) == 1
    kernels.write_text(text.replace(old, "        speed_mu = v_override[i] if use_vo else 0.0\n"), encoding="utf-8")
    jobs = planned_jobs(wd, targets=TARGETS)
    assert "simulate_spectra_chunk" in jobs and "build_catalogue" not in jobs, jobs
    smk(wd, TABLE_4_10)
    after = (wd / TABLE_4_10).read_text(encoding="utf-8")
    assert after != before, "table unchanged after a driver edit: the job ran stale machine code"


def test_a_killed_spectra_job_resumes_to_identical_tables(spectra_run, tmp_path_factory):
    wd = _clone_run(spectra_run, tmp_path_factory, "kill")
    expected = _tables(spectra_run)
    cmd = [*SNAKEMAKE, "--cores", "2", "--configfile", TEST_CONFIG, "--forcerun", "simulate_spectra_chunk", *TARGETS]
    proc = subprocess.Popen(
        cmd, cwd=wd, env=snapshot_env(wd), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    logs = wd / "logs/spectra/simulate_spectra_chunk"
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        if any("mu0 (" in p.read_text(encoding="utf-8", errors="replace") for p in logs.glob("*/*.log")):
            break  # mu0 read: a chunk's cells are being computed
        time.sleep(0.2)
    assert proc.poll() is None, "the run ended before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    import xarray as xr

    for cube in [wd / "results/spectra/spectra.nc", *(wd / "results/spectra/periods").glob("**/*.nc")]:
        if cube.exists():  # a file at the output path is complete, never half-written
            with xr.open_dataset(cube) as ds:
                assert "d_mm" in ds
    smk(wd, "--unlock")
    smk(wd, *TARGETS)  # the workflow profile reruns the incomplete job
    assert _tables(wd) == expected
    out = smk(wd, "--dry-run", *TARGETS)
    assert "Nothing to be done" in out.stdout + out.stderr


def test_a_peer_download_in_data_raw_fills_the_ld_class(spectra_run, tmp_path_factory):
    from test_peer_download import _at2_pair, _row, search_results

    wd = _clone_run(spectra_run, tmp_path_factory, "peer")
    folder = wd / "data/raw/peer/PEERNGARecords_Unscaled"
    folder.mkdir(parents=True)
    rows = [
        _row(i, rsn, 1.0, "-", "Synthetic_ Event", f"Station {i}", "strike slip", 45.0 + i, _at2_pair(folder, rsn))
        for i, rsn in enumerate((990101, 990102), start=1)
    ]
    (folder / "_SearchResults.csv").write_text(search_results(rows))
    over = write_override(
        wd,
        "o_peer.yaml",
        {"ground_motions": {"sources": ["fema_p695", "peer"]}, "spectra": {"classes": ["NF65", "NF75", "LD"]}},
    )
    smk(wd, *TARGETS, configfiles=(TEST_CONFIG, over))
    with open(wd / TABLE_4_10, encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["class"] == "LD"]
    ld = [r for r in rows if r["record_set"] == "classified"]
    assert ld and all(r["n_records"] == "2" and r["status"] != "class empty" for r in ld), ld
    # the synthetic records are in no thesis table: the thesis-table set of LD stays empty, not substituted
    assert {r["n_records"] for r in rows if r["record_set"] == "thesis_tables"} == {"0"}
    availability = (wd / AVAILABILITY).read_text(encoding="utf-8")
    assert "### LD: 2 records" in availability and "PEERNGARecords_Unscaled" in availability


def test_a_fitted_law_file_is_carried_into_the_spectra_and_table_4_10(spectra_run, tmp_path_factory):
    """Emulated tests of a bearing with half the thesis velocity dependency -> dcfpb fit -> model.law."""
    import xarray as xr

    from dcfpb.bearing.law_file import file_sha256

    wd = _clone_run(spectra_run, tmp_path_factory, "law")
    env = snapshot_env(wd)
    dcfpb = [sys.executable, "-m", "dcfpb"]
    subprocess.run(
        [*dcfpb, "lab", "--table", "bench", "--specimen", "phi300", "--plant", "velocity=0.5", "--out", "lab"],
        cwd=wd,
        env=env,
        check=True,
        capture_output=True,
    )
    subprocess.run(
        [*dcfpb, "fit", "lab", "--out", "config/my_bearing.yaml"], cwd=wd, env=env, check=True, capture_output=True
    )
    # the law was fitted with the simplified heat model: the spectra run that model only
    law = {"model": {"law": "config/my_bearing.yaml"}, "spectra": {"models": ["simplified"], "precise_classes": []}}
    # the thesis's mu0 points belong to the thesis law: refused before any job runs
    bad = smk(wd, "--dry-run", configfiles=(TEST_CONFIG, write_override(wd, "o_law_bad.yaml", law)), check=False)
    assert bad.returncode != 0 and "friction.mu0_source" in bad.stdout + bad.stderr
    with_precise = {**law, "spectra": {"models": ["simplified", "precise"]}, "friction": {"mu0_source": "calibrated"}}
    bad = smk(
        wd, "--dry-run", configfiles=(TEST_CONFIG, write_override(wd, "o_law_bad2.yaml", with_precise)), check=False
    )
    assert bad.returncode != 0 and "fitted with the simplified heat model" in bad.stdout + bad.stderr
    over = write_override(wd, "o_law.yaml", {**law, "friction": {"mu0_source": "calibrated"}})
    before = (wd / TABLE_4_10).read_text(encoding="utf-8")
    smk(wd, TABLE_4_10, configfiles=(TEST_CONFIG, over))
    sha = file_sha256(wd / "config/my_bearing.yaml")
    with xr.open_dataset(wd / "results/spectra/spectra.nc") as cube:
        assert cube.attrs["law"] == "my_bearing" and cube.attrs["law_sha256"] == sha
        periods = sorted((wd / "results/spectra/periods").glob("Tb_*s/chunk_*.nc"))
        assert periods and all(str(p.relative_to(wd)) in cube.attrs["dcfpb_inputs"] for p in periods)
    for p in periods:  # the law file is read by the cells' jobs, and recorded there (verify follows the chain)
        with xr.open_dataset(p) as cells:
            assert "config/my_bearing.yaml" in cells.attrs["dcfpb_inputs"] and cells.attrs["law_sha256"] == sha
    assert (wd / TABLE_4_10).read_text(encoding="utf-8") != before
    # an edit of the law file reruns the spectra
    path = wd / "config/my_bearing.yaml"
    path.write_text(path.read_text(encoding="utf-8").replace("name: my_bearing", "name: my_bearing_v2"))
    assert "simulate_spectra_chunk" in planned_jobs(wd, over, targets=TARGETS)


# --------------------------------------------------------------------------- guards
def _parse_error(tmp_path: Path, stage_code: str) -> str:
    wd = copy_workflow(tmp_path / "dcfpb")
    inject_stage(wd, "bad", stage_code)
    proc = smk(wd, "--dry-run", check=False)
    assert proc.returncode != 0
    return proc.stdout + proc.stderr


def test_registry_rejects_unknown_and_duplicate_items(tmp_path):
    # items no stage will ever register (photos), so the checks stay valid as stages land
    assert "unknown thesis item 'fig_9-99'" in _parse_error(
        tmp_path / "a", 'register_output("fig_9-99", "x.png", "r")\n'
    )
    err = _parse_error(
        tmp_path / "b", 'register_output("fig_2-5", "a.png", "r")\nregister_output("fig_2-5", "b.png", "r")\n'
    )
    assert "fig_2-5 already registered" in err
    err = _parse_error(tmp_path / "c", 'register_output("fig_2-5", "reports/figures/fig_2-5.png", "no_such_rule")\n')
    assert "unknown rule 'no_such_rule'" in err
    err = _parse_error(tmp_path / "d", 'register_output("fig_2-5", "reports/figures/nope.png", "build_catalogue")\n')
    assert "does not output" in err


def test_schema_rejects_bad_config(tmp_path):
    wd = copy_workflow(tmp_path / "dcfpb")
    for bad in (
        {"spectra": {"mu_n": "0.05"}},
        {"model": {"model": "exact"}},
        {"spectrum": {}},
        {"friction": {"mu0_source": "printed"}},
    ):
        proc = smk(wd, "--dry-run", configfiles=(TEST_CONFIG, write_override(wd, "bad.yaml", bad)), check=False)
        assert proc.returncode != 0 and "ValidationError" in proc.stdout + proc.stderr, bad


def test_the_project_example_config_plans_the_study_with_its_law_file(tmp_path):
    wd = copy_workflow(tmp_path / "dcfpb")
    jobs = planned_jobs(wd, "config/examples/project.yaml")
    # the cells' jobs are known once the record index (a checkpoint) has run; their gathers are planned
    assert {"index_spectra_records", "gather_spectra", "select_optimum_designs"} <= set(jobs), jobs
    # a law file that cannot describe a bearing is refused before any job runs
    (wd / "config/bad_law.yaml").write_text(
        "dcfpb_law_file: 1\npressure: {form: unity}\nvelocity: {form: unity}\n"
        "temperature: {form: exp, coeffs: [1.0, -0.5]}\n"
    )
    over = write_override(wd, "o_bad_law.yaml", {"model": {"law": "config/bad_law.yaml"}})
    proc = smk(wd, "--dry-run", configfiles=(TEST_CONFIG, "config/examples/project.yaml", over), check=False)
    assert (
        proc.returncode != 0
        and "model.law" in proc.stdout + proc.stderr
        and "temperature factor" in (proc.stdout + proc.stderr)
    )


def test_html_report(probed):
    proc = smk(probed, "--report", "reports/report.html")
    html = (probed / "reports/report.html").read_text(encoding="utf-8", errors="replace")
    assert len(html) > 10_000, proc.stdout[-2000:]
    assert "fig_1-1.png" in html and "Base isolated buildings installed with SSBs" in html
    assert "index.md" in html


# --------------------------------------------------------------------------- SLURM
def _comparable_outputs(wd: Path) -> dict[str, object]:
    """Output contents without what legitimately differs between runs.

    netCDF: provenance timestamp, workdir and history, the input and output hashes (the netCDF
    files embed wall-clock rates and their inputs' timestamps; their data is compared file by
    file here anyway), and wall-clock measurements (attributes/variables named like runtime_s,
    runs_per_s, total_time_s, also as keys inside a JSON attribute such as the fine grid's tally).
    """
    import xarray as xr

    timing = re.compile(r"(^|_)(runtime|wall|elapsed)(_|$)|_per_s$|^total_time_s$")

    out: dict[str, object] = {}
    for p in sorted(wd.glob("results/**/*")) + sorted(wd.glob("reports/**/*")):
        if not p.is_file() or p.name.endswith(".provenance.json") or p.name == "report.html":
            continue
        rel = str(p.relative_to(wd))
        if p.suffix == ".nc":
            with xr.open_dataset(p) as ds:
                ds = ds.load()
            ds = ds.drop_vars([v for v in ds.variables if timing.search(str(v))])
            ds.attrs = {
                k: v
                for k, v in ds.attrs.items()
                if not timing.search(k)
                and k
                not in (
                    "history",
                    "dcfpb_created",
                    "dcfpb_workdir",
                    "dcfpb_output",
                    "dcfpb_inputs",
                    "dcfpb_output_sha256",
                )
            }
            ds.attrs = {k: _without_timing(v, timing) for k, v in ds.attrs.items()}
            out[rel] = ds
        else:
            out[rel] = p.read_bytes()
    return out


def _without_timing(value, timing):
    """A JSON attribute without its wall-clock keys (any other attribute as it is)."""
    import json

    if not isinstance(value, str) or not value.startswith("{"):
        return value

    def strip(obj):
        if isinstance(obj, dict):
            return {k: strip(v) for k, v in obj.items() if not timing.search(k)}
        return [strip(v) for v in obj] if isinstance(obj, list) else obj

    try:
        return json.dumps(strip(json.loads(value)), sort_keys=True)
    except ValueError:
        return value


@pytest.mark.slurm
def test_slurm_run_equals_local_run(tmp_path):
    """Needs a running SLURM cluster (scripts/slurm-local.sh start) and snakemake-executor-plugin-slurm."""
    if shutil.which("sbatch") is None or subprocess.run(["sinfo"], capture_output=True).returncode != 0:
        pytest.skip("no SLURM cluster (start one with scripts/slurm-local.sh start)")
    local = copy_workflow(tmp_path / "local")
    smk(local)
    remote = copy_workflow(tmp_path / "slurm")
    shutil.rmtree(remote / "src")
    shutil.copytree(local / "src", remote / "src", symlinks=True)  # the very same code as the local run
    proc = subprocess.run(
        [*SNAKEMAKE, "--profile", "workflow/profiles/slurm", "--configfile", TEST_CONFIG],
        cwd=remote,
        capture_output=True,
        text=True,
        timeout=1800,
        env=snapshot_env(remote),
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-8000:]
    a, b = _comparable_outputs(local), _comparable_outputs(remote)
    assert sorted(a) == sorted(b)
    for name in a:
        if hasattr(a[name], "identical"):
            assert a[name].identical(b[name]), name
        else:
            assert a[name] == b[name], name
    # the jobs really went through SLURM (the plugin reports each submission)
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+)", proc.stdout + proc.stderr)
    assert len(submitted) >= 3, proc.stdout[-3000:] + proc.stderr[-3000:]
