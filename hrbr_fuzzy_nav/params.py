"""The commanded speed of a run: its limit and its one resolution, :func:`resolve_speed`.

The speed asked for (``--speed`` of ``run``, ``closed-loop``, ``score``; the node parameter
``linear_velocity``) or, when none is, the course file's ``speed``. Every path calls it: the
in-process run, ``compare``, ``closed-loop`` (which hands the resolved speed to the controller
and the evaluator), the controller and evaluator nodes, and bag scoring. The laws' own
parameters are in their schemas (:mod:`hrbr_fuzzy_nav.control.registry`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import CourseError, ParamError

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.geometry.course import Course

__all__ = ['DEFAULT_MAX_ANGULAR_VELOCITY', 'MAX_SPEED_MPS', 'resolve_speed']

MAX_SPEED_MPS: float = 2.0
"""The highest commanded speed accepted anywhere [m/s]: the Jackal's limit (PAPER.md §1)."""

DEFAULT_MAX_ANGULAR_VELOCITY: float = 4.0
"""The ω saturation of every law unless set [rad/s]: the Jackal's ±4 rad/s (PAPER.md §1)."""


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
