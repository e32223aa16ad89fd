"""CITATION.cff cites the thesis as the thesis text names it, and nothing it does not give."""

import re
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
THESIS = REPO.parent / "shared" / "thesis" / "thesis.md"  # the thesis text beside the checkout (shared/)


@pytest.fixture(scope="module")
def cff() -> dict:
    return yaml.safe_load((REPO / "CITATION.cff").read_text(encoding="utf-8"))


def test_required_fields_and_the_preferred_citation(cff):
    assert {"cff-version", "message", "title", "authors"} <= set(cff)
    thesis = cff["preferred-citation"]
    assert thesis["type"] == "thesis"
    assert thesis["authors"] == [
        {"family-names": "Li", "given-names": "Jiaxi", "affiliation": "Tokyo Institute of Technology"}
    ]
    assert thesis["institution"]["name"] == "Tokyo Institute of Technology"


@pytest.mark.skipif(not THESIS.is_file(), reason=f"thesis text not found at {THESIS}")
def test_the_citation_says_what_the_thesis_title_page_says_and_no_more(cff):
    head = THESIS.read_text(encoding="utf-8")[:3000]
    thesis = cff["preferred-citation"]
    title = " ".join(thesis["title"].split())
    assert title.lower() in " ".join(head.split()).lower()
    assert "Li Jiaxi" in head and thesis["department"] in head
    for field, pattern in (("year", r"\b(19|20)[0-9]{2}\b"), ("url", r"https?://"), ("doi", r"\b10\.[0-9]{4,}/")):
        if not re.search(pattern, head):
            assert field not in thesis, f"{field}: not given by the thesis title page"
