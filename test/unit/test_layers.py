"""Meta-test: the layer graph between ``sim_jackal`` and ``hrbr_fuzzy_nav`` (issue 17 §3).

Every module of both packages is parsed with :mod:`ast` (nothing is imported); every import
counts: top-level, function-local and inside ``if TYPE_CHECKING:`` blocks. ``from P import name``
counts as an import of ``P.name`` when that is a module of the packages (``from hrbr_fuzzy_nav
import runner`` is an import of the runner, not of the package). The rules:

(a) **The plant.** ``sim_jackal`` is the simulated vehicle. It may import only the foundation
    of ``hrbr_fuzzy_nav`` (:data:`FOUNDATION`): ``types``, ``errors``, ``geometry`` (courses,
    angles, placement: pure geometry), ``resources``, ``params`` (the speed limit), ``schema``
    (parameter specs) and the shared ROS helpers ``ros.conversions``, ``ros.parameters``,
    ``ros.spin`` and ``ros_domain``; never the layers that drive a plant (laws, runner,
    experiment, closed loop, evaluation, metrics, comparison, tuning, calibration, commands,
    plotting, cli).
(b) **The foundation.** The foundation imports no ``sim_jackal``, and from ``hrbr_fuzzy_nav``
    only the foundation: otherwise the plant would reach the laws through it.
(c) **The calibration** fits the plant to real runs by driving the laws on courses, so it sits
    above both: it may import anything below (``sim_jackal``, the laws, runner, metrics,
    evaluation, geometry), but nothing of the layers that present results: ``commands``,
    ``cli``, ``comparison``, ``reports``. Conversely only those layers import it:
    ``hrbr_fuzzy_nav.commands`` (``hrbr-nav sim calibrate|validate|report``), the pages
    (``hrbr_fuzzy_nav.reports``) and the report tables of ``hrbr-nav compare``
    (``hrbr_fuzzy_nav.comparison.tables``, which show the calibrated preset beside the robot
    in ``hrbr-nav sim validate``'s table); no other module of ``hrbr_fuzzy_nav``.

An edge that breaks a rule is reported as ``module -> imported module (line N)``.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ('hrbr_fuzzy_nav', 'sim_jackal')

FOUNDATION_PACKAGES = ('hrbr_fuzzy_nav', 'hrbr_fuzzy_nav.ros')
"""Package ``__init__`` modules in the foundation (only the module itself, not what is below)."""

FOUNDATION = (
    'hrbr_fuzzy_nav.types',
    'hrbr_fuzzy_nav.errors',
    'hrbr_fuzzy_nav.geometry',
    'hrbr_fuzzy_nav.resources',
    'hrbr_fuzzy_nav.params',
    'hrbr_fuzzy_nav.schema',
    'hrbr_fuzzy_nav.ros.conversions',
    'hrbr_fuzzy_nav.ros.parameters',
    'hrbr_fuzzy_nav.ros.spin',
    'hrbr_fuzzy_nav.ros_domain',
)
"""The foundation of ``hrbr_fuzzy_nav``: these modules and everything below them."""

CALIBRATION = 'hrbr_fuzzy_nav.calibration'
CALIBRATION_IMPORTERS = (
    'hrbr_fuzzy_nav.commands',
    'hrbr_fuzzy_nav.comparison.tables',
    'hrbr_fuzzy_nav.reports',
)
"""Who may import the calibration besides itself (rule (c))."""
ABOVE_CALIBRATION = (
    'hrbr_fuzzy_nav.commands',
    'hrbr_fuzzy_nav.cli',
    'hrbr_fuzzy_nav.comparison',
    'hrbr_fuzzy_nav.reports',
)
"""The layers that present results: the calibration imports none of them (rule (c))."""

TEMPORARY_EDGES: frozenset[tuple[str, str]] = frozenset()
"""(importer, imported) edges tolerated for now; each must still exist (so it is removed)."""


@dataclass(frozen=True, slots=True)
class Edge:
    """One import: ``module`` imports ``imported`` at ``line``."""

    module: str
    imported: str
    line: int

    def __str__(self) -> str:
        """``module -> imported module (line N)``."""
        return f'{self.module} -> {self.imported} (line {self.line})'


def _module_paths() -> dict[str, Path]:
    """Every module of both packages, by dotted name (a package by its ``__init__``)."""
    modules: dict[str, Path] = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob('*.py')):
            parts = path.relative_to(ROOT).with_suffix('').parts
            if parts[-1] == '__init__':
                parts = parts[:-1]
            modules['.'.join(parts)] = path
    return modules


def imports_of(
    module: str, source: str, *, known: frozenset[str], is_package: bool = False
) -> list[Edge]:
    """Every import in ``source`` (top-level, function-local, ``TYPE_CHECKING``) as edges.

    Args:
        module: the dotted name of the module ``source`` is.
        source: its text.
        known: the dotted names of the modules of the packages (to resolve ``from P import m``
            to the module ``P.m``).
        is_package: ``source`` is a package's ``__init__`` (for relative imports).

    Returns:
        The edges, in the order of the source.
    """
    package = module if is_package else module.rpartition('.')[0]
    edges: list[Edge] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            edges.extend(Edge(module, alias.name, node.lineno) for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                anchor = package.split('.')[: len(package.split('.')) - node.level + 1]
                base = '.'.join([*anchor, *([base] if base else [])])
            for alias in node.names:
                name = f'{base}.{alias.name}'
                edges.append(Edge(module, name if name in known else base, node.lineno))
    return sorted(edges, key=lambda edge: (edge.line, edge.imported))


def _all_edges() -> list[Edge]:
    paths = _module_paths()
    known = frozenset(paths)
    edges: list[Edge] = []
    for module, path in paths.items():
        source = path.read_text(encoding='utf-8')
        is_package = path.name == '__init__.py'
        edges.extend(imports_of(module, source, known=known, is_package=is_package))
    return edges


def _under(name: str, prefixes: tuple[str, ...]) -> bool:
    return any(name == p or name.startswith(p + '.') for p in prefixes)


def is_foundation(name: str) -> bool:
    """``name`` is a foundation module of ``hrbr_fuzzy_nav`` (rule (a))."""
    return name in FOUNDATION_PACKAGES or _under(name, FOUNDATION)


def violations(edges: list[Edge]) -> list[Edge]:
    """The edges that break rules (a), (b) or (c), temporary ones excepted."""
    bad: list[Edge] = []
    for edge in edges:
        if (edge.module, edge.imported) in TEMPORARY_EDGES:
            continue
        into_nav = _under(edge.imported, ('hrbr_fuzzy_nav',))
        if _under(edge.module, ('sim_jackal',)):
            broken = into_nav and not is_foundation(edge.imported)  # (a)
        elif is_foundation(edge.module):
            broken = _under(edge.imported, ('sim_jackal',)) or (
                into_nav and not is_foundation(edge.imported)
            )  # (b)
        elif _under(edge.module, (CALIBRATION,)):
            broken = _under(edge.imported, ABOVE_CALIBRATION)  # (c), upwards
        else:
            broken = _under(edge.imported, (CALIBRATION,)) and not _under(
                edge.module, CALIBRATION_IMPORTERS
            )  # (c), who uses the calibration
        if broken:
            bad.append(edge)
    return bad


def _report(edges: list[Edge]) -> str:
    return '\n'.join(f'  {edge}' for edge in edges)


def test_the_checker_finds_every_kind_of_import() -> None:
    """A synthetic plant module that reaches the laws three ways: all three edges are found."""
    source = (
        'from __future__ import annotations\n'
        'from typing import TYPE_CHECKING\n'
        'from hrbr_fuzzy_nav import runner\n'
        'from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi\n'
        'if TYPE_CHECKING:\n'
        '    from hrbr_fuzzy_nav.metrics import Score\n'
        'def f() -> None:\n'
        '    import hrbr_fuzzy_nav.calibration.fit as fit  # noqa: PLC0415\n'
        '    from . import kinematic\n'
    )
    known = frozenset(_module_paths())
    edges = imports_of('sim_jackal.fake', source, known=known)
    imported = {(edge.imported, edge.line) for edge in edges}
    assert ('hrbr_fuzzy_nav.runner', 3) in imported
    assert ('hrbr_fuzzy_nav.metrics', 6) in imported
    assert ('hrbr_fuzzy_nav.calibration.fit', 8) in imported
    assert ('sim_jackal.kinematic', 9) in imported
    assert [str(edge) for edge in violations(edges)] == [
        'sim_jackal.fake -> hrbr_fuzzy_nav.runner (line 3)',
        'sim_jackal.fake -> hrbr_fuzzy_nav.metrics (line 6)',
        'sim_jackal.fake -> hrbr_fuzzy_nav.calibration.fit (line 8)',
    ]


def test_the_checker_applies_each_rule() -> None:
    """One allowed and one forbidden edge per rule, on made-up modules."""
    edges = [
        Edge('hrbr_fuzzy_nav.geometry.fake', 'hrbr_fuzzy_nav.types', 1),
        Edge('hrbr_fuzzy_nav.geometry.fake', 'sim_jackal.base', 2),
        Edge('hrbr_fuzzy_nav.params', 'hrbr_fuzzy_nav.control.laws', 3),
        Edge('hrbr_fuzzy_nav.calibration.fake', 'sim_jackal.kinematic', 4),
        Edge('hrbr_fuzzy_nav.calibration.fake', 'hrbr_fuzzy_nav.commands.sim', 5),
        Edge('hrbr_fuzzy_nav.commands.fake', 'hrbr_fuzzy_nav.calibration.fit', 6),
        Edge('hrbr_fuzzy_nav.tuning.fake', 'hrbr_fuzzy_nav.calibration.fit', 7),
        Edge('hrbr_fuzzy_nav.runner', 'sim_jackal.base', 8),
    ]
    assert [edge.line for edge in violations(edges)] == [2, 3, 5, 7]


def test_the_packages_keep_their_layers() -> None:
    """Rules (a), (b), (c) of the module docstring hold for every module of both packages."""
    edges = _all_edges()
    modules = {edge.module for edge in edges}
    assert {'sim_jackal.kinematic', 'hrbr_fuzzy_nav.calibration.fit'} <= modules
    assert any(
        edge.module.startswith('sim_jackal.') and is_foundation(edge.imported) for edge in edges
    )
    bad = violations(edges)
    if bad:
        pytest.fail('imports that break the layers (test/unit/test_layers.py):\n' + _report(bad))


def test_the_temporary_edges_still_exist() -> None:
    """Each tolerated edge is still in the code; once it is gone, drop it from the list."""
    present = {(edge.module, edge.imported) for edge in _all_edges()}
    gone = sorted(TEMPORARY_EDGES - present)
    assert not gone, f'remove from TEMPORARY_EDGES in test/unit/test_layers.py: {gone}'
