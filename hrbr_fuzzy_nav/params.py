"""Parameters of the path-tracking laws: one frozen snapshot and one schema table.

The schema is the single place that gives each parameter its default, unit, range and
description; the CLI, course files and the ROS parameter layer all validate through
:func:`validate_law_params`.

The commanded speed of a run is resolved and checked in one place, :func:`resolve_speed`:
the speed asked for (``--speed`` of ``run``, ``closed-loop``, ``score``; the node parameter
``linear_velocity``) or, when none is, the course file's ``speed``. Every path calls it: the
in-process run, ``compare``, ``closed-loop`` (which hands the resolved speed to the controller
and the evaluator), the controller and evaluator nodes, and bag scoring.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import CourseError, ParamError

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.geometry.course import Course

__all__ = [
    'LAW_NAMES',
    'LAW_PARAM_SCHEMA',
    'MAX_SPEED_MPS',
    'LawParams',
    'ParamSpec',
    'resolve_speed',
    'validate_law_params',
]

LAW_NAMES: tuple[str, ...] = ('hrbr_fuzzy', 'pure_pursuit')
"""The names by which a law is chosen (CLI ``--law``, node parameter ``law``)."""


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """One numeric parameter: name, default, unit, inclusive range and description."""

    name: str
    default: float
    unit: str
    min_value: float
    max_value: float
    description: str


LAW_PARAM_SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec(
        'linear_velocity',
        2.0,
        'm/s',
        0.0,
        2.0,
        'constant forward speed commanded on the course (PAPER.md §1)',
    ),
    ParamSpec(
        'max_angular_velocity',
        4.0,
        'rad/s',
        0.01,
        10.0,
        'the angular velocity command is saturated to ±this (PAPER.md §1)',
    ),
    ParamSpec(
        'lookahead_distance',
        0.5,
        'm',
        0.01,
        10.0,
        'pure pursuit lookahead distance L_d (PAPER.md §4)',
    ),
    ParamSpec('far_point_k', 0.95, '1', 0.0, 1.0, 'far point F = k·proj + (1−k)·B (PAPER.md §2)'),
)


@dataclass(frozen=True, slots=True)
class LawParams:
    """Validated parameters of a path-tracking law (see :data:`LAW_PARAM_SCHEMA`).

    Attributes:
        linear_velocity: constant forward speed [m/s].
        max_angular_velocity: saturation of the yaw-rate command [rad/s].
        lookahead_distance: pure pursuit lookahead distance [m].
        far_point_k: far-point blend factor k [1].
        use_textbook_pure_pursuit: use ω = v·2 sin α / L_d instead of MATLAB's ω = 2 sin α / L_d
            (not the paper's comparator).
    """

    linear_velocity: float = 2.0
    max_angular_velocity: float = 4.0
    lookahead_distance: float = 0.5
    far_point_k: float = 0.95
    use_textbook_pure_pursuit: bool = False

    def __post_init__(self) -> None:
        validate_law_params(self)


def validate_law_params(params: LawParams) -> None:
    """Check every numeric field of ``params`` against :data:`LAW_PARAM_SCHEMA`.

    Raises:
        ParamError: naming the parameter, its value and the allowed range.
    """
    for spec in LAW_PARAM_SCHEMA:
        value = getattr(params, spec.name)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            msg = f'{spec.name} must be a number, got {value!r}'
            raise ParamError(msg)
        if not math.isfinite(value) or not spec.min_value <= value <= spec.max_value:
            msg = (
                f'{spec.name} must be in [{spec.min_value}, {spec.max_value}] {spec.unit}, '
                f'got {value!r}'
            )
            raise ParamError(msg)
    textbook: object = params.use_textbook_pure_pursuit
    if not isinstance(textbook, bool):
        msg = f'use_textbook_pure_pursuit must be a bool, got {textbook!r}'
        raise ParamError(msg)


MAX_SPEED_MPS: float = next(p.max_value for p in LAW_PARAM_SCHEMA if p.name == 'linear_velocity')
"""The highest commanded speed accepted anywhere [m/s]: the Jackal's limit (PAPER.md §1)."""


def resolve_speed(requested: float | None, *, course: Course, option: str = '--speed') -> float:
    """Return the commanded speed of a run: ``requested``, or the course's when it is None.

    The one resolution and validation of the speed (module docstring): it must be a finite
    number in (0, :data:`MAX_SPEED_MPS`] m/s.

    Args:
        requested: the speed asked for [m/s]; None for the course's ``speed``.
        course: the course driven (its file names the field in a message).
        option: how the user gave ``requested`` (``--speed``, ``linear_velocity``), for messages.

    Returns:
        The speed [m/s].

    Raises:
        ParamError: ``requested`` is out of range; the message names ``option``.
        CourseError: the course's speed is out of range; the message names the course file
            and its field ``speed``.
    """
    error: type[ParamError | CourseError]
    if requested is None:
        value: object = course.speed_mps
        where = str(course.source) if course.source is not None else f'course {course.name}'
        prefix, error = f'{where}: speed', CourseError
    else:
        value, prefix, error = requested, option, ParamError
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or not 0.0 < value <= MAX_SPEED_MPS
    ):
        msg = f'{prefix}: must be a speed in (0, {MAX_SPEED_MPS:g}] m/s, got {value!r}'
        raise error(msg)
    return float(value)
