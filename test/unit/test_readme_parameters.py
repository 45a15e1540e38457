"""The README's "On a real Jackal" tables list every node parameter with its default and range."""

from __future__ import annotations

from pathlib import Path
import re

import pytest

from hrbr_fuzzy_nav.control.settings import controller_settings_schema
from hrbr_fuzzy_nav.schema import ParamSpec

README = Path(__file__).resolve().parents[2] / 'README.md'


def _table(title: str) -> dict[str, list[str]]:
    """The rows of the parameter table after ``title``: name → cells."""
    text = README.read_text(encoding='utf-8')
    section = text[text.index('## On a real Jackal') :]
    section = section[section.index(title) :]
    rows: dict[str, list[str]] = {}
    for line in section.splitlines()[1:]:
        if rows and not line.startswith('|'):
            break
        cells = [c.strip() for c in re.split(r'(?<!\\)\|', line.strip())[1:-1]]
        if line.startswith('|') and cells[0].startswith('`'):
            rows[cells[0].strip('`')] = cells
    return rows


def _default_text(spec: ParamSpec) -> str:
    if isinstance(spec.default, bool):
        return 'true' if spec.default else 'false'
    if isinstance(spec.default, str):
        return f'`{spec.default}`' if spec.default else '(empty)'
    return f'{spec.default:g}'


@pytest.mark.parametrize('spec', controller_settings_schema(), ids=lambda s: s.name)
def test_every_controller_parameter_is_in_the_table_with_its_default(spec: ParamSpec) -> None:
    rows = _table('**Controller parameters**')
    assert spec.name in rows, f'README: {spec.name} missing from the controller table'
    default = rows[spec.name][2]
    assert default.replace(' (off)', '') in {_default_text(spec), f'{spec.default}'}, default


def test_every_evaluator_parameter_is_in_the_table() -> None:
    from hrbr_fuzzy_nav.evaluation.settings import EVALUATOR_SETTINGS_SCHEMA

    rows = _table('**Evaluator parameters**')
    assert {s.name for s in EVALUATOR_SETTINGS_SCHEMA} == set(rows)
