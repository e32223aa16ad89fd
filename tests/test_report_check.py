"""The published-equals-computed check: provenance footers ignored, every other change named."""

from __future__ import annotations

import os
import subprocess
import time

import pytest

from dcfpb.audit.report_check import check, compare_text, main

FOOTER = (
    "\n<!-- dcfpb 0.1.0 commit {c} rule write_table config sha256 abc; full provenance: dcfpb provenance FILE -->\n"
)


def _git(repo, *args):
    subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True)


@pytest.fixture
def repo(tmp_path):
    (tmp_path / "reports/tables").mkdir(parents=True)
    (tmp_path / "reports/opensees").mkdir()
    (tmp_path / "reports/tables/t.csv").write_text("Tb_s,d_mm\n3,195.06\n")
    (tmp_path / "reports/tables/t.md").write_text(
        "| Tb_s | d_mm |\n|---|---|\n| 3 | 195.06 |\n" + FOOTER.format(c="aaa")
    )
    (tmp_path / "reports/opensees/opensees.md").write_text("made elsewhere\n")
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "add", ".")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "reports")
    return tmp_path


def test_a_rerun_that_changes_only_provenance_passes(repo):
    start = time.time() - 1
    (repo / "reports/tables/t.md").write_text("| Tb_s | d_mm |\n|---|---|\n| 3 | 195.06 |\n" + FOOTER.format(c="bbb"))
    (repo / "reports/tables/t.csv").write_text("Tb_s,d_mm\n3,195.06\n")
    problems, skipped, equal = check(repo, since=start)
    assert problems == [] and equal == 2 and skipped == ["reports/opensees/opensees.md"]
    assert main(["--repo", str(repo), "--since", str(start)]) == 0


def test_a_changed_number_an_unwritten_table_and_an_uncommitted_one_fail(repo, capsys):
    start = time.time()
    (repo / "reports/tables/t.csv").write_text("Tb_s,d_mm\n3,197.00\n")
    old = start - 100
    os.utime(repo / "reports/tables/t.md", (old, old))  # the run did not write it
    (repo / "reports/tables/new.csv").write_text("x\n1\n")
    problems, _, equal = check(repo, since=start)
    kinds = {p.path: p.kind for p in problems}
    assert kinds == {
        "reports/tables/t.csv": "differs",
        "reports/tables/t.md": "stale",
        "reports/tables/new.csv": "unpublished",
    }
    assert equal == 0
    differs = next(p for p in problems if p.kind == "differs")
    assert "line 2, column d_mm: committed 195.06 vs fresh 197.00" in str(differs)
    assert main(["--repo", str(repo), "--since", str(start)]) == 1
    out = capsys.readouterr().out
    assert "differs: reports/tables/t.csv" in out and "0 agree with the committed ones, 3 do not" in out


def test_a_deleted_table_fails(repo):
    (repo / "reports/tables/t.csv").unlink()
    problems, _, _ = check(repo)
    assert [(p.path, p.kind) for p in problems] == [("reports/tables/t.csv", "missing")]


def test_the_index_line_of_the_optional_stage_is_not_compared(repo):
    """Whether this installation runs the opensees stage changes only its own index line."""
    index = (
        "| Output | Description |\n|---|---|\n"
        "| `reports/opensees/opensees.md` | x (skipped: openseespy not installed) |\n"
    )
    (repo / "reports/index.md").write_text(index)
    _git(repo, "add", ".")
    _git(repo, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "index")
    start = time.time() - 1
    for name in ("t.csv", "t.md"):
        p = repo / "reports/tables" / name
        p.write_text(p.read_text())
    (repo / "reports/index.md").write_text(
        index.replace(
            "`reports/opensees/opensees.md` | x (skipped: openseespy not installed)",
            "[`reports/opensees/opensees.md`](opensees/opensees.md) | x (rule `compare_opensees`)",
        )
    )
    problems, skipped, equal = check(repo, since=start)
    assert problems == [] and equal == 3


# --------------------------------------------------------------------------- published, not bytes
def _cmp(old: str, new: str, suffix=".csv", table="t"):
    return compare_text(old, new, suffix, table)


def test_the_last_printed_digit_may_round_either_way():
    """Another CPU's rounding moves a length across a 0.05 mm boundary: one unit of 0.1 mm agrees."""
    res = _cmp("Tb_s,d_1d_mm\n3.0,322.6\n", "Tb_s,d_1d_mm\n3.0,322.7\n")
    assert res.ok and res.largest().deviation == pytest.approx(0.1)


def test_two_units_of_the_last_digit_fail_with_line_column_and_deviation():
    res = _cmp("Tb_s,d_1d_mm\n3.0,322.6\n", "Tb_s,d_1d_mm\n3.0,322.8\n")
    assert not res.ok
    worst = res.largest(res.beyond)
    assert (worst.line, worst.column, worst.old, worst.new) == (2, "d_1d_mm", "322.6", "322.8")
    assert "tolerance 0.1" in str(worst)


def test_significant_digit_quantities_scale_their_tolerance():
    """A ratio carries 4 significant digits: 1.286 vs 1.287 agrees, 1.286 vs 1.289 does not."""
    assert _cmp("r,d2d_d1d\na,1.286\n", "r,d2d_d1d\na,1.287\n").ok
    assert not _cmp("r,d2d_d1d\na,1.286\n", "r,d2d_d1d\na,1.289\n").ok
    assert _cmp("r,mu0\na,0.01851\n", "r,mu0\na,0.01852\n").ok
    assert not _cmp("r,mu0\na,0.01851\n", "r,mu0\na,0.01855\n").ok


@pytest.mark.parametrize(
    ("old", "new", "what"),
    [
        ("class,Tb_s,mu_n_thesis_mu0\nNF65,6.0,0.015\n", "class,Tb_s,mu_n_thesis_mu0\nNF65,6.0,0.03\n", "optimum mu_n"),
        ("class,Tb_s,mu_n_thesis_mu0\nNF65,6.0,0.015\n", "class,Tb_s,mu_n_thesis_mu0\nNF65,6.5,0.015\n", "optimum Tb"),
        ("class,n_records\nNF65,20\n", "class,n_records\nNF65,21\n", "a count"),
        ("GM,agrees_with_thesis\nNCC,yes\n", "GM,agrees_with_thesis\nNCC,no\n", "a verdict"),
        ("GM,status\nNCC,present\n", "GM,status\nNCC,missing\n", "a status"),
        ("GM,d_mm\nNCC,1.0\n", "GM,d_m\nNCC,1.0\n", "a header"),
        ("a,b\n1,2\n", "a,b\n1,2\n3,4\n", "a row"),
    ],
)
def test_a_changed_optimum_count_verdict_or_layout_always_fails(old, new, what):
    assert not _cmp(old, new).ok, what


def test_free_text_integers_are_exact_and_decimals_agree_to_their_last_digit():
    md = "# t\n\ncorrect top effect: 100.0% of 33 cases, d_1D 180 mm\n"
    assert _cmp(md, md.replace("100.0%", "99.9%"), ".md").ok
    assert not _cmp(md, md.replace("100.0%", "99.7%"), ".md").ok
    assert not _cmp(md, md.replace("of 33", "of 32"), ".md").ok
    assert not _cmp(md, md.replace("180 mm", "181 mm"), ".md").ok
    assert not _cmp(md, md.replace("cases", "tests"), ".md").ok


def test_markdown_tables_and_json_lines_use_their_column_precision():
    md = "| class | d_1d_mm | a_1d_g |\n|---|---|---|\n| NF65 | 180.1 | 0.1817 |\n"
    assert _cmp(md, md.replace("180.1", "180.2"), ".md").ok
    assert not _cmp(md, md.replace("180.1", "180.3"), ".md").ok
    assert not _cmp(md, md.replace("0.1817", "0.1820"), ".md").ok
    js = '```json\n{\n  "d_1d_mm": 180.1,\n  "n_records": 20\n}\n```\n'
    assert _cmp(js, js.replace("180.1", "180.2"), ".md").ok
    assert not _cmp(js, js.replace("20", "21"), ".md").ok


def test_optimiser_outputs_agree_within_their_stated_tolerance():
    """The diagnosis benchmark's fitted values: 0.0386 vs 0.0385 (0.3 %) agrees, 10 % does not."""
    md = "| case | planted_params | top_shrink |\n|---|---|---|\n| 0 | {'strength': 0.0386} | 0.977 |\n"
    assert _cmp(md, md.replace("0.0386", "0.0385"), ".md", "bench").ok
    assert not _cmp(md, md.replace("0.977", "0.877"), ".md", "bench").ok
    assert _cmp(md, md.replace("0.977", "0.974"), ".md", "bench").ok
    # the same change in a table that is not an optimiser's fails at 4 significant digits
    assert not _cmp(md, md.replace("0.977", "0.974"), ".md", "t").ok


def test_against_another_runs_folder(repo, tmp_path):
    other = tmp_path / "other"
    (other / "reports/tables").mkdir(parents=True)
    (other / "reports/tables/t.csv").write_text("Tb_s,d_mm\n3,195.1\n")
    (other / "reports/tables/t.md").write_text("| Tb_s | d_mm |\n|---|---|\n| 3 | 195.06 |\n" + FOOTER.format(c="ccc"))
    problems, _, equal = check(repo, against=other)
    assert problems == [] and equal == 2
    (other / "reports/tables/t.csv").write_text("Tb_s,d_mm\n3,195.5\n")
    problems, _, _ = check(repo, against=other)
    assert [(p.path, p.kind) for p in problems] == [("reports/tables/t.csv", "differs")]
