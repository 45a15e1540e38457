"""Meta-test: no function of the two packages is over 80 lines (issue 17 §4).

A function's length is what a reader has to take in: from its ``def`` line to its last line,
without its docstring (a long ``Args:`` section or a long signature of keyword options is
documentation, not logic). Longer functions are split into helpers whose names say what each
part does. The few left long on purpose are in :data:`ALLOWED`, each with its reason.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ('hrbr_fuzzy_nav', 'sim_jackal')
MAX_LINES = 80

ALLOWED: frozenset[str] = frozenset(
    {
        # The hot physics loop of the dynamic model (the contact forces of the four wheels),
        # one pass per integration step: a split would add calls to the innermost loop.
        # (sim_jackal/dynamic/jackal.py DynamicJackal.step, the other hot loop, is under the
        # limit by this count and left alone too.)
        'sim_jackal/dynamic/contact.py:GroundContact.generalized_force',
        # Page builders: one Markdown list of the page's sections each, to be split by section
        # (the next step of issue 17 §4; the page generators are now in hrbr_fuzzy_nav/reports/).
        'hrbr_fuzzy_nav/reports/sim_to_real.py:page',
        'hrbr_fuzzy_nav/reports/sim_to_real.py:_odometry_section',
        'hrbr_fuzzy_nav/comparison/findings.py:_findings',
    }
)
"""``path:qualified name`` of the functions allowed over :data:`MAX_LINES`."""


def _docstring_lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """The lines of the function's docstring (0 without one)."""
    first = node.body[0]
    if (
        isinstance(first, ast.Expr)
        and isinstance(first.value, ast.Constant)
        and isinstance(first.value.value, str)
    ):
        assert first.end_lineno is not None
        return first.end_lineno - first.lineno + 1
    return 0


def _lengths() -> dict[str, int]:
    """Every function's length without its docstring, by ``path:qualified name``."""
    lengths: dict[str, int] = {}

    def visit(node: ast.AST, path: str, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                assert child.end_lineno is not None
                name = f'{prefix}{child.name}'
                total = child.end_lineno - child.lineno + 1
                lengths[f'{path}:{name}'] = total - _docstring_lines(child)
                visit(child, path, f'{name}.')
            elif isinstance(child, ast.ClassDef):
                visit(child, path, f'{prefix}{child.name}.')
            else:
                visit(child, path, prefix)

    for package in PACKAGES:
        for file in sorted((ROOT / package).rglob('*.py')):
            path = file.relative_to(ROOT).as_posix()
            visit(ast.parse(file.read_text(encoding='utf-8')), path, '')
    return lengths


def test_no_function_is_over_80_lines() -> None:
    long = {name: n for name, n in _lengths().items() if n > MAX_LINES and name not in ALLOWED}
    assert not long, (
        f'functions over {MAX_LINES} lines (without the docstring): split them into helpers '
        'whose names say what each part does:\n'
        + '\n'.join(f'  {name}: {n} lines' for name, n in sorted(long.items()))
    )


def test_the_allowed_functions_are_still_long() -> None:
    lengths = _lengths()
    stale = sorted(name for name in ALLOWED if lengths.get(name, 0) <= MAX_LINES)
    assert not stale, f'remove from ALLOWED (gone, moved or now short enough): {stale}'
