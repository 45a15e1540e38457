"""Score a recorded run against a course with the one :func:`hrbr_fuzzy_nav.metrics.score`.

:func:`score_bag` reads the bag (:func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`),
places the course with :func:`resolve_placement` and scores the odometry and commands against
it (no rclpy). Unless told otherwise the course is placed where the controller recorded it
(``course_frame: start_pose``, issue 12), so a bag scores the same without being told it again.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import BagInputError
from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.placement import IDENTITY, place_course, placement_for_start
from hrbr_fuzzy_nav.geometry.tracking import DEFAULT_FAR_POINT_K
from hrbr_fuzzy_nav.metrics import score
from hrbr_fuzzy_nav.params import DEFAULT_MAX_ANGULAR_VELOCITY, resolve_speed
from hrbr_fuzzy_nav.types import Pose2D

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.evaluation.bag_reader import BagData
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.metrics import Score

__all__ = ['resolve_placement', 'score_bag']


def resolve_placement(bag: BagData, course: Course, course_frame: str | None = None) -> Pose2D:
    """Return the placement ``oMc`` of the course to score ``bag`` against.

    Args:
        bag: what :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag` returned.
        course: the course as written.
        course_frame: ``odom`` (the course as written), ``start_pose`` (the placement the
            controller recorded, else the one that puts the course's start on the first
            odometry sample), or None: the recorded placement if there is one, else ``odom``.

    Raises:
        BagInputError: an unknown ``course_frame``.
    """
    if course_frame is None:
        return IDENTITY if bag.placement is None else bag.placement
    if course_frame == 'odom':
        return IDENTITY
    if course_frame != 'start_pose':
        msg = f'course_frame: must be odom or start_pose, got {course_frame!r}'
        raise BagInputError(msg)
    if bag.placement is not None:
        return bag.placement
    traj = bag.trajectory
    first = Pose2D(float(traj.x_m[0]), float(traj.y_m[0]), float(traj.yaw_rad[0]))
    return placement_for_start(course.start, first)


def score_bag(
    path: Path | str,
    *,
    course: Course | Path | str,
    speed_mps: float | None = None,
    odom_topic: str | None = None,
    cmd_topic: str | None = None,
    max_angular_velocity: float = DEFAULT_MAX_ANGULAR_VELOCITY,
    far_point_k: float = DEFAULT_FAR_POINT_K,
    course_frame: str | None = None,
) -> tuple[Score, BagData]:
    """Score a recorded run against a course with the one :func:`hrbr_fuzzy_nav.metrics.score`.

    Args:
        path: the bag (see :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`).
        course: a :class:`~hrbr_fuzzy_nav.geometry.course.Course`, or a shipped course name or
            course file path for :func:`~hrbr_fuzzy_nav.geometry.course.load_course`.
        speed_mps: the commanded speed for the course completion time [m/s]; None uses the
            course's own speed.
        odom_topic: see :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`.
        cmd_topic: see :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`.
        max_angular_velocity: the controller's yaw-rate limit [rad/s], for the saturation
            metrics.
        far_point_k: the far-point ratio k of PAPER.md §2, for the reconstructed errors.
        course_frame: where the course lies (:func:`resolve_placement`); None = as recorded.

    Returns:
        The score and the bag description.

    Raises:
        CourseError: the course is unknown or invalid (checked before the bag is read).
        BagInputError: see :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`.
        BagError: see :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`.
    """
    if isinstance(course, (str, Path)):
        course = load_course(course)
    bag = read_bag(path, odom_topic=odom_topic, cmd_topic=cmd_topic)
    course = place_course(course, resolve_placement(bag, course, course_frame))
    result = score(
        bag.trajectory,
        course.waypoints,
        speed_mps=resolve_speed(speed_mps, course=course, option='speed_mps'),
        commands=bag.commands,
        max_angular_velocity=max_angular_velocity,
        far_point_k=far_point_k,
    )
    return result, bag
