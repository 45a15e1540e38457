"""The one parameter spec: a name, a default, a range or choices, a unit and a description.

Every schema of the package is a tuple of :class:`ParamSpec`: the controller node's settings
(:mod:`hrbr_fuzzy_nav.control.settings`), each law's parameters (its module, registered in
:mod:`hrbr_fuzzy_nav.control.registry`), the evaluator's
(:mod:`hrbr_fuzzy_nav.evaluation.settings`) and the simulator's (:mod:`sim_jackal.settings`).
The ROS layer declares node parameters from a schema (:mod:`hrbr_fuzzy_nav.ros.parameters`),
the CLI generates options from one (:mod:`hrbr_fuzzy_nav.commands.law_options`), and every
value given anywhere is checked by the one :func:`check_value`, whose message names the
parameter.

This module is part of the foundation: it imports nothing of the package but its errors.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import ParamError

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping

__all__ = ['ParamSpec', 'ParamValue', 'check_value', 'check_values', 'spec_table']

ParamValue = float | int | str | bool
"""The type of a parameter value; the spec's default fixes which one."""


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """One parameter: its default (which fixes its type) and its allowed values.

    Attributes:
        name: the parameter's name (node parameter, law-parameter file key; the CLI option is
            ``--`` + the name with ``-`` for ``_`` unless a law names another).
        default: the value when none is given; its type is the parameter's type (an int is
            accepted for a float).
        description: one line, for ``--help``, ``ros2 param describe`` and ``hrbr-nav laws``.
        min_value: inclusive lower bound of a number; None = none.
        max_value: inclusive upper bound of a number; None = none.
        choices: the allowed values of a string; empty = any string.
        read_only: the value is fixed at start-up (a node refuses to change it at run time).
        unit: SI unit of a number (``m``, ``rad/s``, ``1``); empty for strings and flags.
        tune_range: the search interval of ``hrbr-nav tune`` for a tunable number; None = the
            parameter is not tuned.
        path: a string parameter naming a file, resolved against the folder of the file that
            gives it (a law-parameter YAML).
    """

    name: str
    default: ParamValue
    description: str
    min_value: float | None = None
    max_value: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    unit: str = ''
    tune_range: tuple[float, float] | None = None
    path: bool = False

    @property
    def type_name(self) -> str:
        """``float``, ``int``, ``str`` or ``bool``: the type of the default."""
        return type(self.default).__name__

    def describe(self) -> str:
        """Return the description with the unit, for help texts: ``text [unit]``."""
        unit = f' [{self.unit}]' if self.unit and self.unit != '1' else ''
        return f'{self.description}{unit}'

    def range_text(self) -> str:
        """Return the allowed values as text: ``[0.01, 10]``, ``one of a, b`` or ``''``."""
        if self.choices:
            return 'one of ' + ', '.join(self.choices)
        if self.min_value is None and self.max_value is None:
            return ''
        low = '-inf' if self.min_value is None else f'{self.min_value:g}'
        high = 'inf' if self.max_value is None else f'{self.max_value:g}'
        return f'[{low}, {high}]'


def check_value(spec: ParamSpec, value: object, *, where: str = '') -> None:
    """Check ``value`` against ``spec``: its type (an int is a float), range and choices.

    Args:
        spec: the parameter.
        value: the value given.
        where: what gave it, put before the parameter's name in a message (a file, a law).

    Raises:
        ParamError: naming the parameter, what it must be and the value given.
    """
    label = f'{where}: {spec.name}' if where else spec.name
    expected = type(spec.default)
    ok_type = isinstance(value, expected) and not (
        expected in (float, int) and isinstance(value, bool)
    )
    if expected is float and isinstance(value, int) and not isinstance(value, bool):
        ok_type = True
    if not ok_type:
        msg = f'{label} must be a {expected.__name__}, got {value!r}'
        raise ParamError(msg)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        low = -math.inf if spec.min_value is None else spec.min_value
        high = math.inf if spec.max_value is None else spec.max_value
        if not math.isfinite(value) or not low <= value <= high:
            unit = f' {spec.unit}' if spec.unit and spec.unit != '1' else ''
            msg = f'{label} must be in [{low}, {high}]{unit}, got {value!r}'
            raise ParamError(msg)
    if spec.choices and value not in spec.choices:
        msg = f'{label} must be one of {", ".join(spec.choices)}, got {value!r}'
        raise ParamError(msg)


def check_values(
    schema: Iterable[ParamSpec], values: Mapping[str, object], *, where: str = ''
) -> None:
    """Check every entry of ``values`` against its spec in ``schema``; refuse unknown names.

    Raises:
        ParamError: an unknown name (the message lists the known ones) or a refused value.
    """
    specs = {spec.name: spec for spec in schema}
    for name, value in values.items():
        spec = specs.get(name)
        if spec is None:
            prefix = f'{where}: ' if where else ''
            known = ', '.join(sorted(specs)) or 'none'
            msg = f'{prefix}unknown parameter {name!r} (known: {known})'
            raise ParamError(msg)
        check_value(spec, value, where=where)


def spec_table(schema: Iterable[ParamSpec]) -> list[dict[str, object]]:
    """Return the schema as JSON-ready rows (``hrbr-nav laws --json``, generated docs)."""
    return [
        {
            'name': spec.name,
            'type': spec.type_name,
            'default': spec.default,
            'unit': spec.unit,
            'range': spec.range_text(),
            'read_only': spec.read_only,
            'tunable': spec.tune_range is not None,
            'description': spec.description,
        }
        for spec in schema
    ]
