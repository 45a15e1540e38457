"""Course anchoring: the placement of a course at the robot's start pose."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest

from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.placement import (
    IDENTITY,
    compose,
    inverse,
    place_course,
    place_waypoints,
    placement_for_start,
    pose_from_mapping,
    pose_to_mapping,
)
from hrbr_fuzzy_nav.geometry.tracking import SegmentTracker
from hrbr_fuzzy_nav.types import Pose2D

coordinates = st.floats(min_value=-100.0, max_value=100.0, allow_nan=False, allow_infinity=False)
angles = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False, allow_infinity=False)
poses = st.builds(Pose2D, coordinates, coordinates, angles)


def _close(a: Pose2D, b: Pose2D, tol: float = 1e-9) -> bool:
    yaw = math.remainder(a.yaw - b.yaw, 2.0 * math.pi)
    return abs(a.x - b.x) < tol and abs(a.y - b.y) < tol and abs(yaw) < tol


@given(poses)
def test_a_pose_composed_with_its_inverse_is_the_identity(pose: Pose2D) -> None:
    assert _close(compose(pose, inverse(pose)), IDENTITY)
    assert _close(compose(inverse(pose), pose), IDENTITY)


@given(poses, poses)
def test_the_placement_puts_the_course_start_on_the_robot(start: Pose2D, robot: Pose2D) -> None:
    assert _close(compose(placement_for_start(start, robot), start), robot)


@given(poses, poses)
def test_placing_and_placing_back_round_trips_the_waypoints(start: Pose2D, robot: Pose2D) -> None:
    course = load_course('course2_c')
    placement = placement_for_start(start, robot)
    there = place_waypoints(course.waypoints, placement)
    back = place_waypoints(there, inverse(placement))
    np.testing.assert_allclose(back, course.waypoints, rtol=0.0, atol=1e-9)
    lengths = np.hypot(*np.diff(there, axis=0).T)
    np.testing.assert_allclose(lengths, np.hypot(*np.diff(course.waypoints, axis=0).T), atol=1e-9)


def test_a_placed_course_starts_at_the_robot_and_keeps_its_errors() -> None:
    course = load_course('course2_c')
    robot = Pose2D(5.0, -3.0, 2.0)
    placed = place_course(course, placement_for_start(course.start, robot))
    assert _close(placed.start, robot)
    assert placed.length_m == pytest.approx(course.length_m, abs=1e-9)
    assert not placed.waypoints.flags.writeable
    # The same pose relative to the course gives the same tracking errors.
    offset = Pose2D(3.0, 0.4, 0.3)
    here = SegmentTracker(course.waypoints).update(compose(course.start, offset))
    there = SegmentTracker(placed.waypoints).update(compose(robot, offset))
    np.testing.assert_allclose(
        there.errors.as_fis_inputs(), here.errors.as_fis_inputs(), rtol=0.0, atol=1e-9
    )


def test_the_identity_placement_is_the_course_itself() -> None:
    course = load_course('course1_figure8')
    assert place_course(course, IDENTITY) is course


def test_placements_go_to_json_and_back_and_bad_records_give_none() -> None:
    pose = Pose2D(1.5, -2.25, 0.125)
    assert pose_from_mapping(pose_to_mapping(pose)) == pose
    assert pose_from_mapping(None) is None
    assert pose_from_mapping({'x': 1.0, 'y': 2.0}) is None
    assert pose_from_mapping({'x': 1.0, 'y': math.nan, 'yaw': 0.0}) is None
    assert pose_from_mapping({'x': True, 'y': 0.0, 'yaw': 0.0}) is None
