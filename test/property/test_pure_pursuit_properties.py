"""Hypothesis properties of MATLAB's pure pursuit (PAPER.md §4)."""

from __future__ import annotations

import itertools
import math

from hypothesis import assume, given
from hypothesis import strategies as st
import numpy as np

from hrbr_fuzzy_nav.control.pure_pursuit import SQRT_EPS, PurePursuit

coords = st.floats(min_value=-5.0, max_value=5.0, allow_nan=False, allow_infinity=False)
points = st.tuples(coords, coords)
polylines = st.lists(points, min_size=2, max_size=6)
poses = st.tuples(
    st.floats(min_value=-6.0, max_value=6.0, allow_nan=False, allow_infinity=False),
    st.floats(min_value=-6.0, max_value=6.0, allow_nan=False, allow_infinity=False),
    st.floats(min_value=-8.0, max_value=8.0, allow_nan=False, allow_infinity=False),
)
pose_sequences = st.lists(poses, min_size=1, max_size=5)
lookaheads = st.floats(min_value=0.1, max_value=2.0, allow_nan=False, allow_infinity=False)
omega_limits = st.floats(min_value=0.1, max_value=5.0, allow_nan=False, allow_infinity=False)

TOL = 1e-9


def _distance_to_polyline(px: float, py: float, waypoints: list[tuple[float, float]]) -> float:
    """Smallest distance from p to the polyline (independent of the implementation)."""
    best = math.inf
    for (ax, ay), (bx, by) in itertools.pairwise(waypoints):
        dx, dy = bx - ax, by - ay
        length_sq = dx * dx + dy * dy
        t = 0.0 if length_sq == 0.0 else ((px - ax) * dx + (py - ay) * dy) / length_sq
        t = min(1.0, max(0.0, t))
        best = min(best, math.hypot(px - (ax + t * dx), py - (ay + t * dy)))
    return best


def _arc_length(
    point: tuple[float, float], segment: int, waypoints: list[tuple[float, float]]
) -> float:
    """Arc length of ``point`` on the polyline, given the segment it lies on."""
    along = sum(math.dist(waypoints[k], waypoints[k + 1]) for k in range(segment))
    return along + math.dist(waypoints[segment], point)


def _point_at_arc_length(s: float, waypoints: list[tuple[float, float]]) -> tuple[float, float]:
    """The point at arc length ``s`` from the first waypoint (s inside the path)."""
    for (ax, ay), (bx, by) in itertools.pairwise(waypoints):
        length = math.hypot(bx - ax, by - ay)
        if s <= length and length > 0.0:
            return ax + s / length * (bx - ax), ay + s / length * (by - ay)
        s -= length
    return waypoints[-1]


@given(polylines, pose_sequences, lookaheads, omega_limits, st.booleans())
def test_angular_velocity_within_limit(
    waypoints: list[tuple[float, float]],
    pose_seq: list[tuple[float, float, float]],
    lookahead: float,
    omega_max: float,
    textbook: bool,
) -> None:
    controller = PurePursuit(
        lookahead_distance=lookahead, max_angular_velocity=omega_max, use_textbook=textbook
    )
    controller.reset(np.array(waypoints))
    for x, y, yaw in pose_seq:
        out = controller.compute(x, y, yaw)
        assert abs(out.angular_vel) <= omega_max
        assert out.linear_vel == 2.0
        assert -math.pi < out.alpha_rad <= math.pi


@given(polylines, pose_sequences, lookaheads)
def test_mirror_symmetry(
    waypoints: list[tuple[float, float]],
    pose_seq: list[tuple[float, float, float]],
    lookahead: float,
) -> None:
    # Mirror about the x axis: y → −y, yaw → −yaw ⇒ ω → −ω, v unchanged.
    controller = PurePursuit(lookahead_distance=lookahead)
    mirrored = PurePursuit(lookahead_distance=lookahead)
    controller.reset(np.array(waypoints))
    mirrored.reset(np.array([(x, -y) for x, y in waypoints]))
    for x, y, yaw in pose_seq:
        out = controller.compute(x, y, yaw)
        out_m = mirrored.compute(x, -y, -yaw)
        # α = π exactly maps to itself under (−π, π] wrapping: the one asymmetric case.
        assume(abs(abs(out.alpha_rad) - math.pi) > 1e-6)
        assert out_m.linear_vel == out.linear_vel
        assert out_m.angular_vel == -out.angular_vel or math.isclose(
            out_m.angular_vel, -out.angular_vel, abs_tol=TOL
        )
        assert out_m.segment == out.segment
        assert out_m.lookahead_point[0] == out.lookahead_point[0]
        assert out_m.lookahead_point[1] == -out.lookahead_point[1]


@given(
    st.tuples(coords, coords),
    st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False),
    st.lists(st.floats(min_value=0.05, max_value=3.0, allow_nan=False), min_size=1, max_size=4),
    st.floats(min_value=0.0, max_value=1.0, allow_nan=False),
    lookaheads,
)
def test_zero_lateral_error_on_straight_path_gives_zero_omega(
    start: tuple[float, float],
    heading: float,
    segment_lengths: list[float],
    fraction: float,
    lookahead: float,
) -> None:
    # A straight path of collinear segments; the robot on it, facing along it, short of the end.
    cos_h, sin_h = math.cos(heading), math.sin(heading)
    arc = [0.0, *np.cumsum(segment_lengths).tolist()]
    waypoints = [(start[0] + s * cos_h, start[1] + s * sin_h) for s in arc]
    s_robot = fraction * (arc[-1] - 0.01)
    controller = PurePursuit(lookahead_distance=lookahead)
    controller.reset(np.array(waypoints))
    out = controller.compute(start[0] + s_robot * cos_h, start[1] + s_robot * sin_h, heading)
    assert abs(out.alpha_rad) < 1e-6
    assert abs(out.angular_vel) < 1e-5


@given(polylines, pose_sequences, lookaheads)
def test_lookahead_and_projection_lie_on_path(
    waypoints: list[tuple[float, float]],
    pose_seq: list[tuple[float, float, float]],
    lookahead: float,
) -> None:
    controller = PurePursuit(lookahead_distance=lookahead)
    controller.reset(np.array(waypoints))
    for x, y, yaw in pose_seq:
        out = controller.compute(x, y, yaw)
        assert _distance_to_polyline(*out.lookahead_point, waypoints) < TOL
        assert _distance_to_polyline(*out.projection_point, waypoints) < TOL


@given(polylines, pose_sequences, lookaheads)
def test_projection_never_moves_backwards_along_path(
    waypoints: list[tuple[float, float]],
    pose_seq: list[tuple[float, float, float]],
    lookahead: float,
) -> None:
    controller = PurePursuit(lookahead_distance=lookahead)
    controller.reset(np.array(waypoints))
    previous = 0.0
    for x, y, yaw in pose_seq:
        out = controller.compute(x, y, yaw)
        s_now = _arc_length(out.projection_point, out.segment, waypoints)
        assert s_now >= previous - TOL
        previous = s_now


@given(polylines, pose_sequences, lookaheads)
def test_lookahead_is_lookahead_distance_along_path_or_last_waypoint(
    waypoints: list[tuple[float, float]],
    pose_seq: list[tuple[float, float, float]],
    lookahead: float,
) -> None:
    controller = PurePursuit(lookahead_distance=lookahead)
    controller.reset(np.array(waypoints))
    total = _arc_length(waypoints[-1], len(waypoints) - 2, waypoints)
    for x, y, yaw in pose_seq:
        out = controller.compute(x, y, yaw)
        s_proj = _arc_length(out.projection_point, out.segment, waypoints)
        if s_proj + lookahead < total - 1e-6:
            expected = _point_at_arc_length(s_proj + lookahead, waypoints)
            assert math.dist(out.lookahead_point, expected) < 1e-7
        elif s_proj + lookahead > total + 1e-6:
            # Too little path left: clamped to the last waypoint, exactly.
            assert out.lookahead_point == (float(waypoints[-1][0]), float(waypoints[-1][1]))
        else:
            assert math.dist(out.lookahead_point, waypoints[-1]) < 1e-7


@given(polylines, pose_sequences, lookaheads)
def test_omega_is_two_y_body_over_distance_times_nominal_lookahead(
    waypoints: list[tuple[float, float]],
    pose_seq: list[tuple[float, float, float]],
    lookahead: float,
) -> None:
    # sin α = y_body / D, so the unsaturated ω = 2·y_body / (D·L_d) with the *nominal* L_d and
    # the actual distance D to the lookahead point (PAPER.md §4.4).
    controller = PurePursuit(lookahead_distance=lookahead, max_angular_velocity=1e6)
    controller.reset(np.array(waypoints))
    for x, y, yaw in pose_seq:
        out = controller.compute(x, y, yaw)
        dx = out.lookahead_point[0] - x
        dy = out.lookahead_point[1] - y
        distance = math.hypot(dx, dy)
        assume(distance > 1e-3)
        assume(abs(abs(out.alpha_rad) - math.pi) >= SQRT_EPS)
        y_body = -math.sin(yaw) * dx + math.cos(yaw) * dy
        expected = 2.0 * y_body / (distance * lookahead)
        assert math.isclose(out.unsaturated_angular_vel, expected, rel_tol=1e-9, abs_tol=1e-9)


@given(
    st.tuples(coords, coords),
    st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False),
    st.floats(min_value=0.0, max_value=3.0, allow_nan=False),
    st.floats(min_value=-4.0, max_value=4.0, allow_nan=False),
    lookaheads,
)
def test_on_straight_path_omega_is_two_y_body_over_lookahead_squared(
    start: tuple[float, float],
    heading: float,
    s_robot: float,
    yaw: float,
    lookahead: float,
) -> None:
    # Robot on a long straight path (any heading): the lookahead point is L_d ahead along the
    # line, so D = L_d and ω = 2·y_body / L_d², the classic pure pursuit curvature identity.
    cos_h, sin_h = math.cos(heading), math.sin(heading)
    end = s_robot + lookahead + 5.0
    waypoints = [start, (start[0] + end * cos_h, start[1] + end * sin_h)]
    controller = PurePursuit(lookahead_distance=lookahead, max_angular_velocity=1e6)
    controller.reset(np.array(waypoints))
    x, y = start[0] + s_robot * cos_h, start[1] + s_robot * sin_h
    out = controller.compute(x, y, yaw)
    assume(abs(abs(out.alpha_rad) - math.pi) >= 1e-6)
    dx = out.lookahead_point[0] - x
    dy = out.lookahead_point[1] - y
    y_body = -math.sin(yaw) * dx + math.cos(yaw) * dy
    assert math.isclose(out.unsaturated_angular_vel, 2.0 * y_body / lookahead**2, abs_tol=1e-7)
