"""config/README.md is what the config schema says (python -m dcfpb.audit.config_docs > config/README.md)."""

from pathlib import Path

from dcfpb.audit.config_docs import markdown

DOC = Path(__file__).resolve().parents[1] / "config" / "README.md"


def test_every_schema_key_is_a_row_with_its_default_and_unit():
    schema = {
        "$defs": {"len": {"type": "number", "description": "a length (mm)"}},
        "properties": {
            "sec": {
                "description": "a section",
                "required": ["a_mm"],
                "properties": {
                    "a_mm": {"$ref": "#/$defs/len"},
                    "b": {"type": "object", "properties": {"c_s": {"type": "number", "default": 2}}},
                    "mu_n": {"type": "number", "default": 0.04},
                },
            }
        },
    }
    page = markdown(schema)
    assert "| `a_mm` | number | required | mm | a length (mm) |" in page
    assert "| `b.c_s` | number | `2` | s |  |" in page
    assert "| `mu_n` | number | `0.04` | 1 |  |" in page


def test_committed_config_readme_matches_the_schema():
    assert DOC.read_text(encoding="utf-8") == markdown(), (
        "config/README.md is stale: python -m dcfpb.audit.config_docs > config/README.md"
    )
