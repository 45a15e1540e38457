"""Golden tests of MATLAB's pure pursuit (PAPER.md §4) with hand-computed values.

Every expected number is derived in the test from the geometry (the arithmetic is written out),
never copied from the implementation's output. Defaults: L_d = 0.5 m, v = 2 m/s, ω_max = 4.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrbr_fuzzy_nav.control.pure_pursuit import SQRT_EPS, PurePursuit
from hrbr_fuzzy_nav.errors import ControlError, ParamError

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.types import FloatArray

L_D = 0.5


def _controller(waypoints: Sequence[Sequence[float]], **kwargs: float) -> PurePursuit:
    controller = PurePursuit(**kwargs)  # type: ignore[arg-type]
    controller.reset(np.array(waypoints, dtype=float))
    return controller


def _omega(dx: float, dy: float, yaw: float = 0.0, lookahead: float = L_D) -> float:
    """ω = 2 sin α / L_d for a lookahead point at (dx, dy) from the robot, by hand."""
    # sin(atan2(dy, dx) − yaw) = (dy cos yaw − dx sin yaw) / |(dx, dy)|
    return 2.0 * (dy * math.cos(yaw) - dx * math.sin(yaw)) / math.hypot(dx, dy) / lookahead


def test_straight_path_with_lateral_offset() -> None:
    # Path along +x, robot 0.3 m right of it at x = 1, heading +x.
    # P = (1, 0); lookahead 0.5 m further along: (1.5, 0); vector (0.5, 0.3).
    # sin α = 0.3 / √(0.25 + 0.09) = 0.3 / 0.583095 = 0.514496; ω = 2·0.514496 / 0.5 = 2.057983.
    out = _controller([[0, 0], [10, 0]]).compute(1.0, -0.3, 0.0)
    assert out.projection_point == pytest.approx((1.0, 0.0))
    assert out.lookahead_point == pytest.approx((1.5, 0.0))
    assert out.alpha_rad == pytest.approx(math.atan2(0.3, 0.5))
    assert out.angular_vel == pytest.approx(2.057983, abs=1e-6)
    assert out.unsaturated_angular_vel == out.angular_vel
    assert not out.saturated
    assert out.linear_vel == 2.0
    assert out.segment == 0


def test_nominal_lookahead_not_actual_distance() -> None:
    # ω uses the nominal L_d: with the point at distance D = 0.583095 ≠ L_d, ω ≠ 2·y/L_d².
    out = _controller([[0, 0], [10, 0]]).compute(1.0, -0.3, 0.0)
    y_body = 0.3
    distance = math.hypot(0.5, 0.3)
    assert out.angular_vel == pytest.approx(2.0 * y_body / (distance * L_D))
    assert out.angular_vel != pytest.approx(2.0 * y_body / L_D**2)


def test_textbook_variant_multiplies_by_speed() -> None:
    # Same geometry: ω_textbook = v·2 sin α / L_d = 0.5·2.057983 = 1.028992 with v = 0.5.
    out = _controller([[0, 0], [10, 0]], desired_linear_velocity=0.5, use_textbook=True).compute(
        1.0, -0.3, 0.0
    )
    assert out.angular_vel == pytest.approx(0.5 * 2.057983, abs=1e-6)
    assert out.linear_vel == 0.5


def test_lookahead_crosses_corner_onto_next_segment() -> None:
    # Path (0,0)→(1,0)→(1,5); robot on it at (0.8, 0). P = (0.8, 0); 0.2 m left on segment 0,
    # so the remaining 0.3 m go up segment 1: lookahead (1, 0.3).
    # MATLAB's interpolation: d = 0.2 + 5 = 5.2, overshoot 4.7, a = 4.7/5 = 0.94,
    # 0.94·(1,0) + 0.06·(1,5) = (1, 0.3). Vector (0.2, 0.3): ω = 2·0.3/√0.13/0.5 = 3.328201.
    out = _controller([[0, 0], [1, 0], [1, 5]]).compute(0.8, 0.0, 0.0)
    assert out.projection_point == pytest.approx((0.8, 0.0))
    assert out.segment == 0
    assert out.lookahead_point == pytest.approx((1.0, 0.3))
    assert out.angular_vel == pytest.approx(2 * 0.3 / math.sqrt(0.13) / 0.5)
    assert out.angular_vel == pytest.approx(3.328201, abs=1e-6)


def test_projection_advances_through_corner_in_window() -> None:
    # Path (0,0)→(1,0)→(1,5). Call 1 at (0.5, 0): P = (0.5, 0).
    # Call 2 at (1.2, 0.5): partial [(0.5,0),(1,0)] gives (1,0) at √(0.04+0.25) = 0.5385;
    # d = 0 ≤ L_d so segment 1 is searched: (1, 0.5) at 0.2 is closer → P = (1, 0.5), i = 1.
    # Lookahead 0.5 m up segment 1: (1, 1). Vector (−0.2, 0.5): ω = 2·0.5/√0.29/0.5 = 3.713907.
    controller = _controller([[0, 0], [1, 0], [1, 5]])
    controller.compute(0.5, 0.0, 0.0)
    out = controller.compute(1.2, 0.5, 0.0)
    assert out.segment == 1
    assert out.projection_point == pytest.approx((1.0, 0.5))
    assert out.lookahead_point == pytest.approx((1.0, 1.0))
    assert out.angular_vel == pytest.approx(2 * 0.5 / math.sqrt(0.29) / 0.5)


def test_lookahead_clamps_to_last_waypoint() -> None:
    # Path (0,0)→(1,0); robot at (0.8, 0.1). P = (0.8, 0), only 0.2 m left < L_d:
    # a = (0.2 − 0.5)/0.2 = −1.5 ≤ 0 → lookahead = w_1 = (1, 0).
    # Vector (0.2, −0.1): ω = 2·(−0.1)/√0.05/0.5 = −1.788854.
    out = _controller([[0, 0], [1, 0]]).compute(0.8, 0.1, 0.0)
    assert out.lookahead_point == (1.0, 0.0)
    assert out.angular_vel == pytest.approx(-1.788854, abs=1e-6)


def test_lookahead_clamps_across_several_short_segments() -> None:
    # Path (0,0)→(0.1,0)→(0.2,0)→(0.3,0): 0.3 m from P = (0, 0) < L_d → the last waypoint.
    out = _controller([[0, 0], [0.1, 0], [0.2, 0], [0.3, 0]]).compute(0.0, 0.0, 0.0)
    assert out.lookahead_point == (0.3, 0.0)
    assert out.angular_vel == 0.0


def test_lookahead_at_exact_overshoot_zero_is_segment_end() -> None:
    # Path (0,0)→(0.5,0)→(0.5,1): from P = (0,0) exactly L_d reaches w_1; overshoot 0 → w_1.
    out = _controller([[0, 0], [0.5, 0], [0.5, 1]]).compute(0.0, 0.0, 0.0)
    assert out.lookahead_point == (0.5, 0.0)


def test_projection_never_moves_backwards() -> None:
    # Path along +x. Call 1 at (3, 0.2): P = (3, 0). Call 2 at (1, 0.2): the partial segment
    # [(3,0),(10,0)] holds the robot's projection behind its start, clamped to (3, 0).
    # Lookahead (3.5, 0); vector (2.5, −0.2): ω = 2·(−0.2)/√6.29/0.5 = −0.318975.
    controller = _controller([[0, 0], [10, 0]])
    first = controller.compute(3.0, 0.2, 0.0)
    assert first.projection_point == pytest.approx((3.0, 0.0))
    out = controller.compute(1.0, 0.2, 0.0)
    assert out.projection_point == first.projection_point  # clamped to P itself, bit for bit
    assert out.lookahead_point == pytest.approx((3.5, 0.0))
    assert out.angular_vel == pytest.approx(2 * -0.2 / math.sqrt(6.29) / 0.5)
    # A fresh controller (full search) projects to (1, 0) instead.
    fresh = _controller([[0, 0], [10, 0]]).compute(1.0, 0.2, 0.0)
    assert fresh.projection_point == pytest.approx((1.0, 0.0))


def test_windowed_search_skips_far_closer_segment() -> None:
    # Path (0,0)→(3,0)→(3,1)→(−1,1) loops back above the start. Robot at (0, 0.9), heading +x.
    loop = [[0, 0], [3, 0], [3, 1], [-1, 1]]
    # Full search (first call): segment 0 gives (0,0) at 0.9, segment 1 (3, 0.9) at 3.0,
    # segment 2 (0, 1) at 0.1 < 0.9 → P = (0, 1), i = 2. Lookahead: d = |P − w_3| = 1,
    # overshoot 0.5, a = 0.5 → 0.5·(0,1) + 0.5·(−1,1) = (−0.5, 1).
    # Vector (−0.5, 0.1): ω = 2·0.1/√0.26/0.5 = 0.784465.
    full = _controller(loop).compute(0.0, 0.9, 0.0)
    assert full.segment == 2
    assert full.projection_point == pytest.approx((0.0, 1.0))
    assert full.lookahead_point == pytest.approx((-0.5, 1.0))
    assert full.angular_vel == pytest.approx(2 * 0.1 / math.sqrt(0.26) / 0.5)
    # Windowed: call 1 at (0, −0.1) keeps P = (0,0), i = 0 (segment 2 is 1.1 away). Call 2 at
    # (0, 0.9): d = |(0,0) − (3,0)| = 3 > L_d, so no later segment is searched; P = (0,0).
    # Lookahead (0.5, 0); vector (0.5, −0.9): ω = 2·(−0.9)/√1.06/0.5 = −3.496629.
    windowed = _controller(loop)
    first = windowed.compute(0.0, -0.1, 0.0)
    assert first.segment == 0
    out = windowed.compute(0.0, 0.9, 0.0)
    assert out.segment == 0
    assert out.projection_point == (0.0, 0.0)
    assert out.lookahead_point == pytest.approx((0.5, 0.0))
    assert out.angular_vel == pytest.approx(2 * -0.9 / math.sqrt(1.06) / 0.5)


def test_window_stops_after_accumulated_distance_exceeds_lookahead() -> None:
    # Path (0,0)→(1,0)→(1,1)→(0,1). Call 1 at (0.8, −0.1): full search keeps segment 0
    # (0.1 away; segment 1 is √0.05 = 0.2236, segment 2 is 1.1) → P = (0.8, 0).
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    controller = _controller(square)
    assert controller.compute(0.8, -0.1, 0.0).projection_point == pytest.approx((0.8, 0.0))
    # Call 2 at (0.5, 0.9): partial [(0.8,0),(1,0)] gives (0.8,0) at √0.9 = 0.9487; d = 0.2 ≤ L_d
    # → segment 1: (1, 0.9) at 0.5 is closer → P = (1, 0.9), i = 1; d = 0.2 + 1 = 1.2 > L_d →
    # stop: segment 2's (0.5, 1) at 0.1 is NOT considered.
    # Lookahead: 0.1 m to w_2, then d = 1.1, overshoot 0.6, a = 0.6 → 0.6·(1,1) + 0.4·(0,1) =
    # (0.6, 1). Vector (0.1, 0.1) → α = π/4 → ω = 2·sin(π/4)/0.5 = 2√2 = 2.828427.
    out = controller.compute(0.5, 0.9, 0.0)
    assert out.segment == 1
    assert out.projection_point == pytest.approx((1.0, 0.9))
    assert out.lookahead_point == pytest.approx((0.6, 1.0))
    assert out.angular_vel == pytest.approx(2.0 * math.sqrt(2.0))
    # The full search (fresh controller) reaches segment 2: P = (0.5, 1), i = 2; exactly
    # L_d = 0.5 is left to w_3 → overshoot 0 → lookahead = w_3 = (0, 1).
    fresh = _controller(square).compute(0.5, 0.9, 0.0)
    assert fresh.segment == 2
    assert fresh.projection_point == pytest.approx((0.5, 1.0))
    assert fresh.lookahead_point == pytest.approx((0.0, 1.0))


def test_equal_distance_keeps_earlier_segment() -> None:
    # "Strictly closer": robot exactly at the corner (1, 0) of (0,0)→(1,0)→(1,5); segments 0
    # and 1 both hold it at distance 0, so the earlier one stays: P = (1, 0), i = 0.
    out = _controller([[0, 0], [1, 0], [1, 5]]).compute(1.0, 0.0, 0.0)
    assert out.segment == 0
    assert out.projection_point == (1.0, 0.0)
    # Lookahead from P = w_1: d = 0, next segment: d = 5, overshoot 4.5, a = 0.9 → (1, 0.5).
    assert out.lookahead_point == pytest.approx((1.0, 0.5))


def test_alpha_exactly_pi_turns_counter_clockwise() -> None:
    # Robot at the start of a +x path heading exactly backwards (yaw = π): lookahead (0.5, 0),
    # α = 0 − π = −π → wrapped to +π (PAPER.md (−π, π]); 2 sin(fl(π))/0.5 = +4.9e−16 > 0, the
    # α ≈ π rule gives ω = sign(+4.9e−16)·1 = +1 rad/s.
    out = _controller([[0, 0], [10, 0]]).compute(0.0, 0.0, math.pi)
    assert out.alpha_rad == math.pi
    assert out.angular_vel == 1.0
    assert out.unsaturated_angular_vel == 1.0


@pytest.mark.parametrize(
    ('yaw', 'expected'),
    [
        # α = −π − 1e−9 → wrapped π − 1e−9: |α| − π = −1e−9, within √eps; sin > 0 → +1.
        (math.pi + 1e-9, 1.0),
        # α = −π + 1e−9 (already in range): sin < 0 → −1.
        (math.pi - 1e-9, -1.0),
    ],
)
def test_alpha_near_pi_rule_keeps_sign(yaw: float, expected: float) -> None:
    out = _controller([[0, 0], [10, 0]]).compute(0.0, 0.0, yaw)
    assert abs(abs(out.alpha_rad) - math.pi) < SQRT_EPS
    assert out.angular_vel == expected


def test_alpha_just_outside_pi_tolerance_uses_the_law() -> None:
    # yaw = π − 1e−6: α = −π + 1e−6, ||α| − π| = 1e−6 > √eps = 1.49e−8, so ω = 2 sin α / L_d
    # = 2·(−1e−6)/0.5 = −4e−6 (sin(−π + δ) = −sin δ ≈ −δ).
    out = _controller([[0, 0], [10, 0]]).compute(0.0, 0.0, math.pi - 1e-6)
    assert out.angular_vel == pytest.approx(-4e-6, rel=1e-6)


def test_alpha_near_pi_rule_is_then_saturated() -> None:
    out = _controller([[0, 0], [10, 0]], max_angular_velocity=0.25).compute(0.0, 0.0, math.pi)
    assert out.unsaturated_angular_vel == 1.0
    assert out.angular_vel == 0.25
    assert out.saturated


@pytest.mark.parametrize(('yaw', 'sign'), [(-math.pi / 2, 1.0), (math.pi / 2, -1.0)])
def test_saturation(yaw: float, sign: float) -> None:
    # Lookahead (0.5, 0) straight to the side: |α| = π/2, |ω| = 2·1/0.5 = 4 > ω_max = 3.
    out = _controller([[0, 0], [10, 0]], max_angular_velocity=3.0).compute(0.0, 0.0, yaw)
    assert out.unsaturated_angular_vel == pytest.approx(sign * 4.0)
    assert out.angular_vel == sign * 3.0
    assert out.saturated


def test_exact_limit_is_not_saturated() -> None:
    # |ω| = 4 = ω_max: MATLAB clips only when |ω| > ω_max.
    out = _controller([[0, 0], [10, 0]]).compute(0.0, 0.0, -math.pi / 2)
    assert out.angular_vel == pytest.approx(4.0)
    assert not out.saturated


def test_one_waypoint_is_projection_and_lookahead() -> None:
    # Robot at origin heading +x, single waypoint (2, 1): sin α = 1/√5, ω = 2/√5/0.5 = 1.788854.
    out = _controller([[2, 1]]).compute(0.0, 0.0, 0.0)
    assert out.projection_point == (2.0, 1.0)
    assert out.lookahead_point == (2.0, 1.0)
    assert out.segment == 0
    assert out.angular_vel == pytest.approx(2 / math.sqrt(5) / 0.5)
    assert out.linear_vel == 2.0


@pytest.mark.parametrize('waypoints', [np.zeros((0, 2)), np.array([]), np.full((3, 2), np.nan)])
def test_no_waypoints_gives_zero_command(waypoints: FloatArray) -> None:
    controller = PurePursuit()
    controller.reset(waypoints)
    out = controller.compute(1.5, -2.0, 0.3)
    assert (out.linear_vel, out.angular_vel) == (0.0, 0.0)
    assert out.lookahead_point == (1.5, -2.0)


def test_never_reset_gives_zero_command() -> None:
    out = PurePursuit().compute(0.0, 0.0, 0.0)
    assert (out.linear_vel, out.angular_vel) == (0.0, 0.0)


def test_nan_rows_are_dropped() -> None:
    with_nan: list[list[float]] = [[0, 0], [np.nan, 1], [5, np.nan], [10, 0]]
    controller = _controller(with_nan)
    np.testing.assert_array_equal(controller.waypoints, [[0, 0], [10, 0]])
    out = controller.compute(1.0, -0.3, 0.0)
    # Same as test_straight_path_with_lateral_offset.
    assert out.angular_vel == pytest.approx(2.057983, abs=1e-6)
    assert out.segment == 0


def test_reset_on_waypoint_change_restarts_full_search() -> None:
    controller = _controller([[0, 0], [10, 0]])
    controller.compute(3.0, 0.0, 0.0)
    assert controller.projection_point == pytest.approx((3.0, 0.0))
    # A different path: P restarts at its w_0 = (0, 1) and the next call is a full search.
    controller.reset(np.array([[0.0, 1.0], [10.0, 1.0]]))
    assert controller.projection_point == (0.0, 1.0)
    out = controller.compute(1.0, 0.8, 0.0)
    # Projection (1, 1); lookahead (1.5, 1); vector (0.5, 0.2): ω = 2·0.2/√0.29/0.5 = 1.485563.
    assert out.projection_point == pytest.approx((1.0, 1.0))
    assert out.angular_vel == pytest.approx(2 * 0.2 / math.sqrt(0.29) / 0.5)


def test_set_waypoints_resets_only_when_changed() -> None:
    path = np.array([[0.0, 0.0], [np.nan, 0.0], [10.0, 0.0]])
    controller = PurePursuit()
    assert controller.set_waypoints(path)
    controller.compute(3.0, 0.0, 0.0)
    # Same contents (NaN equal to NaN, as MATLAB's isequal in the block): no reset.
    assert not controller.set_waypoints(path.copy())
    assert controller.projection_point == pytest.approx((3.0, 0.0))
    assert controller.set_waypoints(np.array([[0.0, 0.0], [10.0, 0.0]]))
    assert controller.projection_point == (0.0, 0.0)


def test_reset_with_same_array_restarts() -> None:
    path = np.array([[0.0, 0.0], [10.0, 0.0]])
    controller = _controller(path.tolist())
    controller.compute(3.0, 0.0, 0.0)
    controller.reset(path)
    assert controller.projection_point == (0.0, 0.0)
    assert controller.compute(1.0, 0.0, 0.0).projection_point == pytest.approx((1.0, 0.0))


def test_heading_any_range_is_wrapped() -> None:
    # yaw + 2π·k gives the same α and ω.
    base = _controller([[0, 0], [10, 0]]).compute(1.0, -0.3, 0.1)
    turned = _controller([[0, 0], [10, 0]]).compute(1.0, -0.3, 0.1 + 6 * math.pi)
    assert turned.alpha_rad == pytest.approx(base.alpha_rad, abs=1e-12)
    assert turned.angular_vel == pytest.approx(base.angular_vel, abs=1e-12)
    assert base.angular_vel == pytest.approx(_omega(0.5, 0.3, 0.1))


def test_degenerate_repeated_waypoint() -> None:
    # A repeated waypoint (zero-length segment) does not break the walk:
    # (0,0)→(0.2,0)→(0.2,0)→(2,0), robot (0,0): lookahead 0.5 m along = (0.5, 0).
    out = _controller([[0, 0], [0.2, 0], [0.2, 0], [2, 0]]).compute(0.0, 0.0, 0.0)
    assert out.lookahead_point == pytest.approx((0.5, 0.0))
    assert out.angular_vel == pytest.approx(0.0)


@pytest.mark.parametrize(
    'pose',
    [(math.nan, 0.0, 0.0), (0.0, math.inf, 0.0), (0.0, 0.0, math.nan), (0.0, 0.0, -math.inf)],
)
def test_non_finite_pose_raises(pose: tuple[float, float, float]) -> None:
    controller = _controller([[0, 0], [10, 0]])
    with pytest.raises(ControlError, match='pose must be finite'):
        controller.compute(*pose)


def test_bad_waypoints_raise() -> None:
    controller = PurePursuit()
    with pytest.raises(ControlError, match=r'shape \(N, 2\)'):
        controller.reset(np.zeros((3, 3)))
    with pytest.raises(ControlError, match=r'waypoints\[1\] is not finite'):
        controller.reset(np.array([[0.0, 0.0], [np.inf, 1.0]]))


@pytest.mark.parametrize(
    ('name', 'value'),
    [
        ('lookahead_distance', 0.0),
        ('lookahead_distance', math.nan),
        ('max_angular_velocity', -1.0),
        ('max_angular_velocity', math.inf),
        ('desired_linear_velocity', math.nan),
    ],
)
def test_bad_parameters_raise(name: str, value: float) -> None:
    with pytest.raises(ParamError, match=name):
        PurePursuit(**{name: value})  # type: ignore[arg-type]


def test_output_is_frozen() -> None:
    out = _controller([[0, 0], [10, 0]]).compute(0.0, 0.0, 0.0)
    with pytest.raises(AttributeError):
        out.angular_vel = 1.0  # type: ignore[misc]
