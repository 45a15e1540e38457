"""Command mapping and wheel PID (PAPER.md §5), with numbers worked by hand."""

from __future__ import annotations

import pytest

from sim_jackal.dynamic.drive import WheelPid, command_to_rim_speeds
from sim_jackal.dynamic.params import JackalParams

H = 5e-4
MAPPING = {'linear_gain': 0.9782, 'angular_gain_m': 0.275, 'speed_limit_mps': 2.2}


def test_mapping_by_hand() -> None:
    # v = 1, ω = 1: 0.9782 ∓ 0.275.
    left, right = command_to_rim_speeds(1.0, 1.0, **MAPPING)
    assert left == pytest.approx(0.7032)
    assert right == pytest.approx(1.2532)


def test_mapping_clamps_to_the_speed_limit() -> None:
    # v = 2, ω = 1: left 1.6814, right 2.2314 -> 2.2.
    left, right = command_to_rim_speeds(2.0, 1.0, **MAPPING)
    assert left == pytest.approx(1.6814)
    assert right == 2.2
    assert command_to_rim_speeds(-5.0, 0.0, **MAPPING) == (-2.2, -2.2)


def test_turn_in_place_is_antisymmetric() -> None:
    left, right = command_to_rim_speeds(0.0, 2.0, **MAPPING)
    assert left == pytest.approx(-0.55)
    assert right == pytest.approx(0.55)


def test_first_step_from_rest_by_hand() -> None:
    pid = WheelPid(JackalParams())
    torques = pid.torques(1.0, -1.0, [0.0, 0.0, 0.0, 0.0], H)
    # e = ±1 m/s: Kp e + Ki e h = 4 + 500 * 5e-4 = 4.25 N m; no derivative (speed unchanged).
    assert torques == [
        pytest.approx(4.25),
        pytest.approx(-4.25),
        pytest.approx(4.25),
        pytest.approx(-4.25),
    ]


def test_derivative_acts_on_the_measured_speed() -> None:
    pid = WheelPid(JackalParams())
    pid.torques(0.0, 0.0, [0.0] * 4, H)
    # The rim speed jumps 0 -> 0.098 m/s (θ̇ = 1 rad/s) in one step: e = -0.098,
    # integral = -0.098 h; τ = 4 (-0.098) + 500 (-0.098 h) - (-0.002) (0.098 / h)
    #   = -0.392 - 0.0245 + 0.392 = -0.0245 N m.
    torques = pid.torques(0.0, 0.0, [1.0] * 4, H)
    assert torques[0] == pytest.approx(-0.0245)
    # A step of the target alone gives no derivative kick.
    pid.reset()
    assert pid.torques(1.0, 1.0, [0.0] * 4, H)[0] == pytest.approx(4.25)


def test_torque_limit() -> None:
    pid = WheelPid(JackalParams())
    assert pid.torques(2.2, -2.2, [0.0] * 4, H) == [7.0, -7.0, 7.0, -7.0]


def test_integral_windup_limit() -> None:
    params = JackalParams()
    pid = WheelPid(params)
    for _ in range(10_000):  # 5 s of a 1 m/s error: unclamped Ki ∫e would be 2500 N m
        pid.torques(1.0, 1.0, [0.0] * 4, H)
    assert pid.integral_m[0] == pytest.approx(7.0 / 500.0)  # |Ki I| <= 7 N m
    # Once the error vanishes, the integral term alone is at most the limit.
    speed_rate = 1.0 / params.wheel_radius_m
    pid.torques(1.0, 1.0, [speed_rate] * 4, H)  # derivative kick of the speed step
    torques = pid.torques(1.0, 1.0, [speed_rate] * 4, H)
    assert torques[0] == pytest.approx(7.0)


def test_reset_clears_the_state() -> None:
    pid = WheelPid(JackalParams())
    pid.torques(1.0, 1.0, [0.0] * 4, H)
    pid.reset()
    assert pid.integral_m == [0.0] * 4
    assert pid.torques(0.0, 0.0, [0.0] * 4, H) == [0.0] * 4
