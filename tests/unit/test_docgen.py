"""docs/case-reference.md is generated from the schema; these tests keep it from drifting."""
from pathlib import Path

from flumesph.docgen import REGENERATE, case_reference_markdown
from flumesph.schema import FIELDS

CASE_REFERENCE = Path(__file__).resolve().parents[2] / "docs" / "case-reference.md"


def test_case_reference_is_up_to_date():
    committed = CASE_REFERENCE.read_text(encoding="utf-8")
    assert committed == case_reference_markdown(), f"docs/case-reference.md is stale; regenerate it with `{REGENERATE}`"


def test_every_schema_field_is_documented():
    text = CASE_REFERENCE.read_text(encoding="utf-8")
    missing = [f.key for f in FIELDS if f"| `{f.key}` |" not in text]
    assert not missing, f"fields missing from the case reference: {missing}"


def test_header_says_how_to_regenerate():
    assert REGENERATE in case_reference_markdown().splitlines()[2]
