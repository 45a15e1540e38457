"""Course anchoring: place a course so that its start pose is where the robot stands.

A course file is written in its own frame ``c`` (``course.start`` is the pose the robot is meant
to start from). With ``course_frame: start_pose`` the course is placed in the odometry frame
``o`` by the planar rigid transform ``oMc`` that maps its start pose onto the robot's pose at
the start of the run::

    oMc = oMr ∘ cMs⁻¹        (r: the robot at the start, s: the course's start pose)

and every waypoint goes ``p__o = R(yaw) p__c + t`` with ``oMc = (t_x, t_y, yaw)``. The
transform is applied once, to the waypoints and the start pose; the law and the scoring then
see an ordinary course. ``course_frame: odom`` is the identity (the course as written).
Poses compose as SE(2) elements (frames after Pinocchio's ``oMb`` naming, STYLE.md (c)).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from hrbr_fuzzy_nav.types import Pose2D

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'COURSE_FRAMES',
    'IDENTITY',
    'compose',
    'inverse',
    'place_course',
    'place_waypoints',
    'placement_for_start',
    'pose_from_mapping',
    'pose_to_mapping',
]

COURSE_FRAMES: tuple[str, ...] = ('odom', 'start_pose')
"""``odom``: the course as written; ``start_pose``: placed at the robot's pose at the start."""

IDENTITY = Pose2D(0.0, 0.0, 0.0)
"""The placement of ``course_frame: odom``."""


def compose(a: Pose2D, b: Pose2D) -> Pose2D:
    """Return ``a ∘ b``: the pose ``b`` (given in frame ``a``) expressed in ``a``'s parent."""
    cos_a, sin_a = math.cos(a.yaw), math.sin(a.yaw)
    return Pose2D(
        a.x + cos_a * b.x - sin_a * b.y,
        a.y + sin_a * b.x + cos_a * b.y,
        wrap_to_pi(a.yaw + b.yaw),
    )


def inverse(a: Pose2D) -> Pose2D:
    """Return the inverse pose: composed with ``a`` (either side) it gives the identity."""
    cos_a, sin_a = math.cos(a.yaw), math.sin(a.yaw)
    return Pose2D(
        -cos_a * a.x - sin_a * a.y,
        sin_a * a.x - cos_a * a.y,
        wrap_to_pi(-a.yaw),
    )


def placement_for_start(course_start: Pose2D, robot_pose: Pose2D) -> Pose2D:
    """Return ``oMc``, the placement that puts ``course_start`` on ``robot_pose``.

    Args:
        course_start: the course's start pose, in the course's frame ([m], [rad]).
        robot_pose: the robot's pose at the start of the run, in ``odom`` ([m], [rad]).

    Returns:
        The course frame's pose in ``odom``: ``compose(result, course_start) == robot_pose``.
    """
    return compose(robot_pose, inverse(course_start))


def place_waypoints(waypoints: FloatArray, placement: Pose2D) -> FloatArray:
    """Return the waypoints (N, 2) [m] of the course frame expressed in ``odom``.

    Args:
        waypoints: shape (N, 2), in the course's frame [m].
        placement: ``oMc`` (:func:`placement_for_start`).

    Returns:
        A new read-only float64 array of shape (N, 2) [m].
    """
    cos_a, sin_a = math.cos(placement.yaw), math.sin(placement.yaw)
    rotation = np.array([[cos_a, -sin_a], [sin_a, cos_a]], dtype=np.float64)
    offset = np.array([placement.x, placement.y], dtype=np.float64)
    placed: FloatArray = np.asarray(waypoints, dtype=np.float64) @ rotation.T + offset
    placed.setflags(write=False)
    return placed


def place_course(course: Course, placement: Pose2D) -> Course:
    """Return ``course`` with its waypoints and start pose placed by ``oMc`` = ``placement``.

    The identity placement returns ``course`` itself, so ``course_frame: odom`` is bit for bit
    today's behaviour.
    """
    if placement == IDENTITY:
        return course
    from hrbr_fuzzy_nav.geometry.course import make_course  # noqa: PLC0415 - import cycle

    return make_course(
        course.name,
        place_waypoints(course.waypoints, placement),
        description=course.description,
        speed_mps=course.speed_mps,
        start=compose(placement, course.start),
        source=course.source,
    )


def pose_to_mapping(pose: Pose2D) -> dict[str, float]:
    """Return ``{'x', 'y', 'yaw'}`` ([m], [rad]), as the status and score.json hold it."""
    return {'x': pose.x, 'y': pose.y, 'yaw': pose.yaw}


def pose_from_mapping(data: object) -> Pose2D | None:
    """Return the pose of a ``{'x', 'y', 'yaw'}`` mapping of finite numbers, or None."""
    if not isinstance(data, dict):
        return None
    values = [data.get(key) for key in ('x', 'y', 'yaw')]
    if not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        for v in values
    ):
        return None
    x, y, yaw = (float(v) for v in values)  # type: ignore[arg-type]
    return Pose2D(x, y, yaw)
