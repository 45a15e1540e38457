"""The one interface both path-tracking laws implement (issue 2 §6)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.types import Command, FloatArray, Pose2D, TrackingErrors

__all__ = ['Diagnostics', 'PathTracker']


@dataclass(frozen=True, slots=True)
class Diagnostics:
    """What a law saw and decided at its last step, for logging and live plots.

    Attributes:
        errors: the five error signals of PAPER.md §2 at the last step (both laws compute them).
        segment: index i of the active segment [w_i, w_{i+1}] of the segment tracker.
        aim_point: the far point F (fuzzy) or the lookahead point (pure pursuit), x/y [m].
        fired_rules: 1-based indices of the rules with non-zero firing strength (fuzzy only).
        complete: the segment tracker passed the end of the last segment (PAPER.md §2).
        saturated: the commanded angular velocity was clipped to ±max_angular_velocity.
        unsaturated_angular_vel: the law's output before saturation [rad/s].
    """

    errors: TrackingErrors
    segment: int
    aim_point: tuple[float, float]
    fired_rules: tuple[int, ...]
    complete: bool
    saturated: bool
    unsaturated_angular_vel: float


class PathTracker(Protocol):
    """A constant-speed path-tracking law over a waypoint list.

    ``reset`` starts a course (and clears all tracking state); ``step`` maps the current pose
    to a command; ``diagnostics`` describes the last step. Implementations raise
    :class:`hrbr_fuzzy_nav.errors.ControlError` for a pose they cannot use (NaN, inf).
    """

    name: str

    def reset(self, waypoints: FloatArray, *, start_at_nearest: bool = False) -> None:
        """Start tracking ``waypoints`` (shape (N, 2), metres).

        From the first segment, or with ``start_at_nearest`` from the segment nearest the
        robot's first pose (a controller restarted mid-course).
        """

    def step(self, pose: Pose2D, t_s: float) -> Command:
        """Return the command for ``pose`` at time ``t_s`` [s]."""

    @property
    def diagnostics(self) -> Diagnostics:
        """Describe the last call of :meth:`step`."""
