"""Generates docs/case-reference.md from the case schema (flumesph.schema.FIELDS), so the
reference cannot drift from what the loader accepts. tests/unit/test_docs.py checks that
the committed file equals this output.

    python -m flumesph.docgen > docs/case-reference.md
"""
from __future__ import annotations

import sys
from typing import Any

from .schema import VALIDATED, FIELDS, SECTIONS, Field

REGENERATE = "python -m flumesph.docgen > docs/case-reference.md"

_KIND_NAMES = {
    "float": "number",
    "int": "integer",
    "bool": "boolean",
    "str": "string",
    "choice": "string",
    "float-or-choice": "number or string",
    "blocks": "array of tables",
    "floats": "array of numbers",
}


def _toml_literal(value: Any) -> str:
    """A default as it would be written in a case file."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_literal(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_literal(v)}" for k, v in value.items()) + " }"
    return repr(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _default_cell(f: Field) -> str:
    """The schema default (numerics.scheme = "sphysics"), and the validated scheme's value
    per domain kind where that differs."""
    text = f"`{_toml_literal(f.default)}`"
    by_kind = [f"{kind} `{_toml_literal(values[f.key])}`" for kind, values in VALIDATED.items() if f.key in values]
    return text + (f" (validated: {', '.join(by_kind)})" if by_kind else "")


def _row(f: Field) -> str:
    cells = [
        f"`{f.key}`",
        _KIND_NAMES.get(f.kind, f.kind),
        f.unit,
        _default_cell(f),
        f.allowed(),
        f.doc,
    ]
    return "| " + " | ".join(_cell(c) for c in cells) + " |"


def _table(fields: list[Field]) -> list[str]:
    return ["| Key | Type | Unit | Default | Allowed | Meaning |", "|---|---|---|---|---|---|"] + [_row(f) for f in fields]


def case_reference_markdown() -> str:
    """The case-file reference: one table per section, in schema order."""
    lines = [
        "# Case-file reference",
        "",
        f"Generated from `flumesph.schema.FIELDS`; do not edit by hand. Regenerate with `{REGENERATE}`.",
        "",
        "A case is a TOML file (or a preset) with the sections below; every key is optional and",
        "takes its default when absent. The same dotted keys work with `flumesph run --set KEY=VALUE`",
        "and `Case.with_overrides`. Units are SI; `-` marks a dimensionless number.",
        "",
        "Defaults: a field you do not set takes the preset's value (`flumesph presets`), else the",
        "value of `numerics.scheme` for the domain kind (the \"validated\" scheme, the default, is",
        "named beside the schema default below), else the schema default, which is SPHysics 2D's",
        "(`numerics.scheme = \"sphysics\"`). A field you set always wins.",
    ]
    top = [f for f in FIELDS if "." not in f.key]
    if top:
        lines += ["", "## Top level", ""] + _table(top)
    for section in SECTIONS:
        fields = [f for f in FIELDS if f.key.split(".", 1)[0] == section and "." in f.key]
        lines += ["", f"## [{section}]", ""] + _table(fields)
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(case_reference_markdown())
