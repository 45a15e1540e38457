"""Tests of the corner generator and of the Nav2-style segment builders."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.errors import CourseError
from hrbr_fuzzy_nav.geometry.builders import (
    Arc,
    LeftCircle,
    LeftTurn,
    RightCircle,
    RightTurn,
    Straight,
    arc_chord_count,
    corner_path,
    generate_path,
)
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.types import Pose2D

S45 = math.sqrt(0.5)

# --- arc_chord_count ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ('radius_m', 'angle_rad', 'step_m', 'expected'),
    [
        (1.0, math.pi / 2.0, 2.0, 1),  # one chord of 2 sin 45° = 1.414 m
        (1.0, math.pi / 2.0, 1.4, 2),  # 1.414 > 1.4: two chords of 2 sin 22.5° = 0.765 m
        (1.0, math.pi / 2.0, 2.0 * math.sin(math.pi / 8.0), 2),  # exact fit is not split again
        (1.22, math.pi / 2.0, 1.0, 2),  # course2_c corners
        (1.4, math.pi / 2.0, 0.75, 3),  # course3_b dips: 30° chords of 0.7247 m
        (1.0, math.pi, 5.0, 1),  # a chord of a half circle is at most the diameter
        (1.0, -math.pi / 2.0, 1.4, 2),  # the sign of the angle does not matter
    ],
)
def test_arc_chord_count(radius_m: float, angle_rad: float, step_m: float, expected: int) -> None:
    count = arc_chord_count(radius_m, angle_rad, step_m)
    assert count == expected
    assert 2.0 * radius_m * math.sin(abs(angle_rad) / (2.0 * count)) <= step_m + 1e-12


@pytest.mark.parametrize(('radius_m', 'step_m'), [(0.0, 1.0), (1.0, 0.0), (math.nan, 1.0)])
def test_arc_chord_count_rejects_bad_numbers(radius_m: float, step_m: float) -> None:
    with pytest.raises(CourseError, match='must be a finite number > 0'):
        arc_chord_count(radius_m, 1.0, step_m)


# --- corner_path -------------------------------------------------------------------------


def test_corner_path_right_angle_left_turn_by_hand() -> None:
    # Corner (4, 0) r = 1, turning left to +y: tangent points (3, 0) and (4, 1), centre (3, 1),
    # two chords: the midpoint at 45° is (3 + sin 45°, 1 − cos 45°).
    waypoints = corner_path([(0, 0, 0), (4, 0, 1), (4, 4, 0)], chord_step_m=1.0)
    expected = np.array([[0, 0], [3, 0], [3 + S45, 1 - S45], [4, 1], [4, 4]])
    np.testing.assert_allclose(waypoints, expected, atol=1e-12)


def test_corner_path_right_turn_mirrors_left_turn() -> None:
    waypoints = corner_path([(0, 0, 0), (4, 0, 1), (4, -4, 0)], chord_step_m=1.0)
    expected = np.array([[0, 0], [3, 0], [3 + S45, -1 + S45], [4, -1], [4, -4]])
    np.testing.assert_allclose(waypoints, expected, atol=1e-12)


def test_corner_path_obtuse_corner_tangent_length() -> None:
    # A 60° left turn at (5, 0) with r = 2: tangent length 2 tan 30° = 1.1547 m.
    end = (5 + 3 * math.cos(math.pi / 3), 3 * math.sin(math.pi / 3), 0.0)
    waypoints = corner_path([(0, 0, 0), (5, 0, 2), end], chord_step_m=10.0)
    t = 2.0 * math.tan(math.pi / 6.0)
    expected = np.array(
        [
            [0.0, 0.0],
            [5.0 - t, 0.0],
            [5.0 + t * math.cos(math.pi / 3), t * math.sin(math.pi / 3)],
            [end[0], end[1]],
        ]
    )
    np.testing.assert_allclose(waypoints, expected, atol=1e-12)


def test_corner_path_arc_points_lie_on_the_circle_and_chords_respect_step() -> None:
    waypoints = corner_path([(0, 0, 0), (10, 0, 3), (10, 10, 0)], chord_step_m=0.5)
    arc = waypoints[1:-1]
    np.testing.assert_allclose(np.hypot(arc[:, 0] - 7.0, arc[:, 1] - 3.0), 3.0, atol=1e-12)
    chords = np.hypot(*np.diff(arc, axis=0).T)
    assert chords.max() <= 0.5 + 1e-12
    np.testing.assert_allclose(chords, chords[0], atol=1e-12)  # equal chords


def test_corner_path_skips_corners_without_a_turn() -> None:
    waypoints = corner_path([(0, 0, 0), (2, 0, 1), (4, 0, 0)], chord_step_m=1.0)
    np.testing.assert_array_equal(waypoints, [[0, 0], [4, 0]])


def test_corner_path_flush_arcs_share_one_waypoint() -> None:
    # Two quarter arcs whose tangent lengths fill the 2 m straight exactly (an S bend).
    waypoints = corner_path([(0, 0, 0), (2, 0, 1), (2, -2, 1), (4, -2, 0)], chord_step_m=2.0)
    expected = [[0, 0], [1, 0], [2, -1], [3, -2], [4, -2]]
    np.testing.assert_allclose(waypoints, expected, atol=1e-12)


def test_corner_path_reproduces_course2_c_from_its_corner_points() -> None:
    # The 16 × 18 m "C" lap: straights between these corners, 1.22 m radius, 1 m step.
    corners = [
        (0, 0, 0), (16, 0, 1.22), (16, -6, 1.22), (0, -6, 1.22), (0, -12, 1.22),
        (16, -12, 1.22), (16, -18, 1.22), (-5, -18, 1.22), (-5, 0, 1.22), (0, 0, 0),
    ]  # fmt: skip
    waypoints = corner_path(corners, chord_step_m=1.0)
    reference = load_course('course2_c').waypoints
    assert waypoints.shape == reference.shape
    # The CSV is rounded to 4 decimals: the generator agrees to within that rounding.
    np.testing.assert_allclose(waypoints, reference, atol=5e-5)


def test_corner_path_reproduces_the_dips_of_course3_b() -> None:
    # The first 32 waypoints of course3_b: three 1.4 m dips built from flush quarter arcs.
    # (The return loop has an extra waypoint on a straight, which corners cannot express.)
    corners = [
        (0, 0, 0), (2.4, 0, 1.4), (2.4, -2.8, 1.4), (5.2, -2.8, 1.4), (5.2, 0, 1.4),
        (8, 0, 1.4), (8, -2.8, 1.4), (10.8, -2.8, 1.4), (10.8, 0, 1.4), (13.6, 0, 1.4),
        (13.6, -2.8, 1.4), (15, -2.8, 0),
    ]  # fmt: skip
    waypoints = corner_path(corners, chord_step_m=0.75)
    np.testing.assert_allclose(waypoints, load_course('course3_b').waypoints[:32], atol=5e-5)


@pytest.mark.parametrize(
    ('corners', 'match'),
    [
        ([(0, 0, 0)], 'at least 2 corner points'),
        ([(0, 0, 0), (1, 0)], r'corners\[1\]: must be \[x, y, radius\]'),
        ([(0, 0, 0), (1, math.inf, 0)], r'corners\[1\]: must be \[x, y, radius\]'),
        ([(0, 0, 1), (1, 0, 0)], r'corners\[0\]\[2\]: an end point takes radius 0'),
        ([(0, 0, 0), (1, 0, 2)], r'corners\[1\]\[2\]: an end point takes radius 0'),
        ([(0, 0, 0), (4, 0, -1), (4, 4, 0)], r'corners\[1\]\[2\]: an interior corner'),
        ([(0, 0, 0), (0, 0, 1), (4, 4, 0)], r'corners\[1\]: coincides with corners\[0\]'),
        ([(0, 0, 0), (4, 0, 1), (0, 0, 0)], r'corners\[1\]: the course reverses'),
        # Incoming straight too short: needs 3 m of the 1 m straight.
        ([(0, 0, 0), (1, 0, 3), (1, 9, 0)], r'corners\[1\]: the arc of radius 3 m does not fit'),
        # Outgoing (last) straight too short.
        ([(0, 0, 0), (9, 0, 3), (9, 1, 0)], r'corners\[1\]: the arc .* to corners\[2\]'),
        # Two arcs compete for one straight: 1 + 1.5 m > 2 m.
        (
            [(0, 0, 0), (5, 0, 1), (5, 2, 1.5), (0, 2, 0)],
            r'corners\[2\]: the arc of radius 1.5 m does not fit: it needs 2.5000 m',
        ),
    ],
)
def test_corner_path_rejects(corners: list[tuple[float, ...]], match: str) -> None:
    with pytest.raises(CourseError, match=match):
        corner_path(corners, chord_step_m=1.0)


def test_corner_path_rejects_bad_chord_step() -> None:
    with pytest.raises(CourseError, match='chord_step'):
        corner_path([(0, 0, 0), (1, 0, 0)], chord_step_m=-1.0)


# --- segment builders --------------------------------------------------------------------


def test_straight_samples_equal_steps_ending_exactly() -> None:
    poses = Straight(1.0).sample(Pose2D(1.0, 2.0, math.pi / 2.0), 0.3)
    # ceil(1 / 0.3) = 4 pieces of 0.25 m.
    assert len(poses) == 4
    np.testing.assert_allclose(
        np.array([(p.x, p.y) for p in poses]),
        np.array([[1, 2.25], [1, 2.5], [1, 2.75], [1, 3]]),
        atol=1e-12,
    )
    assert all(p.yaw == math.pi / 2.0 for p in poses)


def test_arc_left_quarter_by_hand() -> None:
    poses = Arc(2.0, math.pi / 2.0).sample(Pose2D(0.0, 0.0, 0.0), 10.0)
    # One piece: the arc length π is <= 10; the centre is (0, 2), the end (2, 2) facing +y.
    assert len(poses) == 1
    assert poses[0].x == pytest.approx(2.0)
    assert poses[0].y == pytest.approx(2.0)
    assert poses[0].yaw == pytest.approx(math.pi / 2.0)


def test_arc_spacing_is_along_the_arc() -> None:
    poses = Arc(1.0, math.pi).sample(Pose2D(0.0, 0.0, 0.0), 0.5)
    assert len(poses) == math.ceil(math.pi / 0.5)
    np.testing.assert_allclose([math.hypot(p.x, p.y - 1.0) for p in poses], 1.0, atol=1e-12)
    assert (poses[-1].x, poses[-1].y) == pytest.approx((0.0, 2.0), abs=1e-12)
    assert poses[-1].yaw == pytest.approx(math.pi)


def test_right_turn_and_left_turn_mirror() -> None:
    left = LeftTurn(1.0).sample(Pose2D(0.0, 0.0, 0.0), 0.2)
    right = RightTurn(1.0).sample(Pose2D(0.0, 0.0, 0.0), 0.2)
    np.testing.assert_allclose(
        [(p.x, -p.y, -p.yaw) for p in left], [(p.x, p.y, p.yaw) for p in right], atol=1e-12
    )
    assert (right[-1].x, right[-1].y, right[-1].yaw) == pytest.approx((1.0, -1.0, -math.pi / 2.0))


@pytest.mark.parametrize('circle', [LeftCircle(1.5), RightCircle(1.5)])
def test_circles_return_to_start(circle: LeftCircle | RightCircle) -> None:
    start = Pose2D(1.0, -1.0, 0.3)
    poses = circle.sample(start, 0.1)
    assert (poses[-1].x, poses[-1].y) == pytest.approx((start.x, start.y), abs=1e-12)
    assert len(poses) == math.ceil(2.0 * math.pi * 1.5 / 0.1)


def test_generate_path_chains_segments() -> None:
    # 2 m east, a 1 m radius left quarter turn, 1 m north: ends at (3, 2).
    path = generate_path(Pose2D(0.0, 0.0, 0.0), 0.5, [Straight(2.0), LeftTurn(1.0), Straight(1.0)])
    assert path[0].tolist() == [0.0, 0.0]
    np.testing.assert_allclose(path[4], [2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(path[-1], [3.0, 2.0], atol=1e-12)
    steps = np.hypot(*np.diff(path, axis=0).T)
    assert steps.max() <= 0.5 + 1e-12
    # Length: 2 + π/2 chords (slightly shorter than the arc) + 1.
    assert 3.0 + 1.5 < steps.sum() < 3.0 + math.pi / 2.0


@pytest.mark.parametrize(
    ('segments', 'spacing', 'match'),
    [
        ([Straight(0.0)], 0.5, r'Straight\.length_m'),
        ([Arc(-1.0, 1.0)], 0.5, r'Arc\.radius_m'),
        ([Arc(1.0, 0.0)], 0.5, r'Arc\.angle_rad'),
        ([Straight(1.0)], 0.0, 'spacing_m'),
    ],
)
def test_generate_path_rejects(segments: list[Straight | Arc], spacing: float, match: str) -> None:
    with pytest.raises(CourseError, match=match):
        generate_path(Pose2D(0.0, 0.0, 0.0), spacing, segments)
