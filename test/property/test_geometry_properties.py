"""Property tests of the geometry core: angle wrapping, segment tracking, course distances."""

from __future__ import annotations

from itertools import pairwise
import math

from hypothesis import given
from hypothesis import strategies as st
import numpy as np

from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from hrbr_fuzzy_nav.geometry.tracking import SegmentTracker
from hrbr_fuzzy_nav.metrics import distance_to_polyline
from hrbr_fuzzy_nav.types import FloatArray, Pose2D

ANGLES = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
COORDS = st.floats(min_value=-30.0, max_value=30.0, allow_nan=False, allow_infinity=False)
HEADINGS = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False, allow_infinity=False)
STEPS = st.tuples(st.floats(min_value=0.2, max_value=10.0), HEADINGS)


def _circular_gap(a: float, b: float) -> float:
    """Distance between two angles on the circle [rad]."""
    return abs(wrap_to_pi(a - b))


@st.composite
def courses(draw: st.DrawFn) -> FloatArray:
    """Polylines of 2-7 waypoints with segments of 0.2-10 m in any direction."""
    x, y = draw(COORDS), draw(COORDS)
    points = [(x, y)]
    for length, heading in draw(st.lists(STEPS, min_size=1, max_size=6)):
        x, y = x + length * math.cos(heading), y + length * math.sin(heading)
        points.append((x, y))
    return np.array(points)


POSES = st.builds(Pose2D, COORDS, COORDS, HEADINGS)


@given(ANGLES)
def test_wrap_to_pi_range(angle: float) -> None:
    wrapped = wrap_to_pi(angle)
    assert -math.pi < wrapped <= math.pi


@given(ANGLES)
def test_wrap_to_pi_idempotent(angle: float) -> None:
    wrapped = wrap_to_pi(angle)
    assert wrap_to_pi(wrapped) == wrapped


@given(ANGLES, st.integers(min_value=-50, max_value=50))
def test_wrap_to_pi_two_pi_periodic(angle: float, turns: int) -> None:
    shifted = wrap_to_pi(angle + 2.0 * math.pi * turns)
    assert _circular_gap(shifted, wrap_to_pi(angle)) < 1e-9
    assert _circular_gap(wrap_to_pi(angle), angle) < 1e-9  # same direction as the input


@given(st.lists(ANGLES, min_size=1, max_size=20))
def test_wrap_to_pi_array_equals_scalar(angles: list[float]) -> None:
    wrapped = wrap_to_pi(np.array(angles))
    assert wrapped.tolist() == [wrap_to_pi(a) for a in angles]


@given(courses(), st.lists(POSES, min_size=1, max_size=5))
def test_projection_lies_on_the_segment_line(waypoints: FloatArray, poses: list[Pose2D]) -> None:
    tracker = SegmentTracker(waypoints)
    for pose in poses:
        state = tracker.update(pose)
        a, b = waypoints[state.segment], waypoints[state.segment + 1]
        ab = b - a
        proj = np.array(state.proj)
        expected = a + state.progress * ab
        np.testing.assert_allclose(proj, expected, atol=1e-9)
        # R − proj is perpendicular to A→B and as long as |dist_err_line|.
        offset = np.array([pose.x, pose.y]) - proj
        assert abs(float(offset @ ab)) <= 1e-7 * float(np.linalg.norm(ab)) * (
            1.0 + float(np.linalg.norm(offset))
        )
        assert abs(float(np.linalg.norm(offset)) - abs(state.errors.dist_err_line)) < 1e-9
        if not state.complete:
            assert state.progress <= 1.0


@given(courses(), st.lists(POSES, min_size=1, max_size=5))
def test_mirroring_about_x_negates_signed_errors(
    waypoints: FloatArray, poses: list[Pose2D]
) -> None:
    mirrored_course = waypoints * np.array([1.0, -1.0])
    tracker = SegmentTracker(waypoints)
    mirrored = SegmentTracker(mirrored_course)
    for pose in poses:
        state = tracker.update(pose)
        image = mirrored.update(Pose2D(pose.x, -pose.y, -pose.yaw))
        assert image.segment == state.segment
        assert image.complete == state.complete
        assert abs(image.errors.dist_err_line + state.errors.dist_err_line) < 1e-9
        for name in ('theta_far', 'theta_near', 'theta_lookahead'):
            assert _circular_gap(getattr(image.errors, name), -getattr(state.errors, name)) < 1e-9
        assert abs(image.errors.dist_err_target - state.errors.dist_err_target) < 1e-9


@given(courses(), st.lists(st.tuples(COORDS, COORDS), min_size=1, max_size=8))
def test_nearest_distance_is_at_most_any_course_sample(
    waypoints: FloatArray, points: list[tuple[float, float]]
) -> None:
    xy = np.array(points)
    nearest = distance_to_polyline(xy[:, 0], xy[:, 1], waypoints)
    # Samples along every segment (ends included) are course points: none can be nearer.
    fractions = np.linspace(0.0, 1.0, 11)[:, None]
    samples = np.concatenate([a + fractions * (b - a) for a, b in pairwise(waypoints)])
    to_samples = np.hypot(xy[:, 0, None] - samples[:, 0], xy[:, 1, None] - samples[:, 1])
    assert np.all(nearest <= to_samples.min(axis=1) + 1e-9)
    assert np.all(nearest >= 0.0)
