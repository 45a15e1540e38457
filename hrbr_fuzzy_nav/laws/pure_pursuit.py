"""``pure_pursuit``: MATLAB's ``controllerPurePursuit``, the paper's baseline (PAPER.md §4).

The pursuit algorithm itself is :class:`~hrbr_fuzzy_nav.control.pure_pursuit.PurePursuit`,
step for step MATLAB's; the segment tracker runs beside it only for the diagnostics and the
completion, so both shipped laws report the same signals and stop at the same place.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.base import LawDefinition
from hrbr_fuzzy_nav.control.pure_pursuit import DEFAULT_LOOKAHEAD_DISTANCE, PurePursuit
from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.laws.tracked import STOP, TrackedLaw
from hrbr_fuzzy_nav.schema import ParamSpec
from hrbr_fuzzy_nav.types import Command

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.tuning.batch_laws import BatchPurePursuit, TrackedErrors
    from hrbr_fuzzy_nav.types import FloatArray, Pose2D

__all__ = ['LAW', 'SCHEMA', 'PurePursuitLaw']

SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec(
        'lookahead_distance',
        DEFAULT_LOOKAHEAD_DISTANCE,
        'pure pursuit lookahead distance L_d (PAPER.md §4)',
        0.01,
        10.0,
        unit='m',
        tune_range=(0.125, 2.0),
    ),
    ParamSpec(
        'use_textbook_pure_pursuit',
        False,
        'ω = v·2 sin α / L_d instead of MATLAB ω = 2 sin α / L_d (not the paper)',
    ),
)
"""Pure pursuit's own parameters."""


class PurePursuitLaw(TrackedLaw):
    """MATLAB ``controllerPurePursuit`` (PAPER.md §4) with the segment tracker for diagnostics.

    Args:
        params: the law's record (speed, ω limit, lookahead distance, textbook variant).
    """

    name = 'pure_pursuit'

    def __init__(self, params: LawParams) -> None:
        super().__init__(params)
        self._pursuit = PurePursuit(
            desired_linear_velocity=params.linear_velocity,
            max_angular_velocity=params.max_angular_velocity,
            lookahead_distance=params.number('lookahead_distance'),
            use_textbook=params.flag('use_textbook_pure_pursuit'),
        )

    def reset(self, waypoints: FloatArray, *, start_at_nearest: bool = False) -> None:
        """Start tracking ``waypoints``; the pursuit state restarts with a full search.

        MATLAB's first call searches the whole path for the closest projection, so pure pursuit
        itself always resumes at the nearest point; ``start_at_nearest`` sets where the segment
        tracker (diagnostics and completion) starts.
        """
        super().reset(waypoints, start_at_nearest=start_at_nearest)
        self._pursuit.reset(waypoints)

    def step(
        self,
        pose: Pose2D,
        t_s: float,  # noqa: ARG002 - a time-invariant law
        twist: Command | None = None,  # noqa: ARG002 - it needs no measured twist
    ) -> Command:
        """Return MATLAB's pure pursuit (v, ω) for ``pose``; zero once the course is complete."""
        state = self._track(pose)
        out = self._pursuit.compute(pose.x, pose.y, pose.yaw)
        self._diagnose(
            state,
            aim_point=(float(out.lookahead_point[0]), float(out.lookahead_point[1])),
            raw=out.unsaturated_angular_vel,
            angular_vel=out.angular_vel,
        )
        if state.complete:
            return STOP
        return Command(out.linear_vel, out.angular_vel)


class _BatchPurePursuitLaw:
    """N pure pursuits in lock-step (``tuning.batch_laws.BatchPurePursuit``)."""

    def __init__(self, pursuit: BatchPurePursuit) -> None:
        self._pursuit = pursuit

    def reset(self) -> None:
        """Restart every pursuit with a full search."""
        self._pursuit.reset()

    def step(
        self,
        rx: FloatArray,
        ry: FloatArray,
        yaw: FloatArray,
        errors: TrackedErrors,  # noqa: ARG002 - pure pursuit needs the pose only
    ) -> FloatArray:
        """Return MATLAB's saturated ω of every candidate [rad/s]."""
        return self._pursuit.compute(rx, ry, yaw)


def _batch(course: Course, candidates: Sequence[LawParams]) -> _BatchPurePursuitLaw:
    from hrbr_fuzzy_nav.tuning.batch_laws import BatchPurePursuit  # noqa: PLC0415 - tuning path only

    shared = {(p.linear_velocity, p.max_angular_velocity) for p in candidates}
    textbook = {p.flag('use_textbook_pure_pursuit') for p in candidates}
    if len(shared) != 1 or len(textbook) != 1:
        msg = 'pure_pursuit: a batch needs one speed, ω limit and variant for every candidate'
        raise ParamError(msg)
    (speed, limit), (use_textbook,) = shared.pop(), textbook
    return _BatchPurePursuitLaw(
        BatchPurePursuit(
            course.waypoints,
            np.array([p.number('lookahead_distance') for p in candidates]),
            desired_linear_velocity=speed,
            max_angular_velocity=limit,
            use_textbook=use_textbook,
        )
    )


LAW = LawDefinition(
    name='pure_pursuit',
    summary="MATLAB controllerPurePursuit, the paper's baseline (PAPER.md §4)",
    schema=SCHEMA,
    build=PurePursuitLaw,
    batch=_batch,
    option_names={'use_textbook_pure_pursuit': '--textbook-pure-pursuit'},
)
"""The registry's entry (entry point ``pure_pursuit``)."""
