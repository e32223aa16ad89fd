"""The published-equals-computed check: provenance footers ignored, every other change named."""

from __future__ import annotations

import os
import subprocess
import time

import pytest

from dcfpb.report_check import check, main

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
    assert "line 2: committed '3,195.06' vs fresh '3,197.00'" in str(differs)
    assert main(["--repo", str(repo), "--since", str(start)]) == 1
    out = capsys.readouterr().out
    assert "differs: reports/tables/t.csv" in out and "0 equal to the committed ones, 3 not" in out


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
