"""Tests of the one run score on hand-made trajectories with known metrics."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.metrics import CommandLog, Score, Trajectory, distance_to_polyline, score

LINE = [(0.0, 0.0), (5.0, 0.0)]
L_COURSE = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0)]


def _trajectory(x: list[float], y: list[float], t: list[float] | None = None) -> Trajectory:
    t_s = [float(i) for i in range(len(x))] if t is None else t
    return Trajectory(
        t_s=np.array(t_s), x_m=np.array(x), y_m=np.array(y), yaw_rad=np.zeros(len(x))
    )


def test_straight_line_offset_by_a_tenth() -> None:
    # 0.1 m right of the line (y = −0.1): every dist_err_line sample is +0.1.
    x = [0.0, 1.0, 2.0, 3.0, 4.0, 4.5, 5.25, 6.0]
    t = [xi / 2.0 for xi in x]
    result = score(_trajectory(x, [-0.1] * len(x), t), LINE, speed_mps=2.0)
    assert result.rmse_m == pytest.approx(0.1)
    assert result.max_error_m == pytest.approx(0.1)
    assert result.rmse_time_weighted_m == pytest.approx(0.1)
    # Completion at the first sample past the end (x = 5.25): the last sample is not scored.
    assert result.completed
    assert result.n_scored == 7
    assert result.n_samples == 8
    assert result.path_length_m == pytest.approx(5.25)
    assert result.cct_s == pytest.approx(5.25 / 2.0)
    assert result.completion_time_s == pytest.approx(5.25 / 2.0)
    # Past the end the nearest course point is B = (5, 0): √(0.25² + 0.1²).
    assert result.max_nearest_m == pytest.approx(math.hypot(0.25, 0.1))
    assert result.rms_nearest_m == pytest.approx(math.sqrt((6 * 0.01 + 0.25**2 + 0.01) / 7))


def test_rmse_and_max_error_of_mixed_errors() -> None:
    # Errors +0.3, −0.4, 0 (left is negative): RMSE √(0.25/3), ME 0.4.
    result = score(_trajectory([1.0, 2.0, 3.0], [-0.3, 0.4, 0.0]), LINE, speed_mps=1.0)
    assert result.rmse_m == pytest.approx(math.sqrt(0.25 / 3.0))
    assert result.max_error_m == pytest.approx(0.4)
    assert not result.completed
    assert math.isnan(result.completion_time_s)
    # Driven length: √(1 + 0.49) + √(1 + 0.16).
    assert result.path_length_m == pytest.approx(math.sqrt(1.49) + math.sqrt(1.16))
    assert result.cct_s == pytest.approx(result.path_length_m)


def test_time_weighting_differs_from_sample_weighting() -> None:
    # e = 1, 1, 0 at t = 0, 9, 10. Samples: √(2/3). Trapezoid: (9·1 + 1·0.5) / 10 = 0.95.
    result = score(
        _trajectory([0.0, 1.0, 2.0], [-1.0, -1.0, 0.0], [0.0, 9.0, 10.0]), LINE, speed_mps=2.0
    )
    assert result.rmse_m == pytest.approx(math.sqrt(2.0 / 3.0))
    assert result.rmse_time_weighted_m == pytest.approx(math.sqrt(0.95))


def test_uses_the_controllers_segment_tracking() -> None:
    # (1, −1) on segment 0: e = 1; (4.5, 1) switches to segment 1: e = 0.5 (PAPER.md §2).
    result = score(_trajectory([1.0, 4.5], [-1.0, 1.0]), L_COURSE, speed_mps=2.0)
    assert result.rmse_m == pytest.approx(math.sqrt((1.0 + 0.25) / 2.0))
    assert result.max_error_m == pytest.approx(1.0)


def test_nearest_distance_is_free_of_segment_switch_artefacts() -> None:
    # (3.9, 3) is still on segment 0 (s = 0.975): dist_err_line = −3, but the course is 0.1 m away.
    result = score(_trajectory([3.9], [3.0]), L_COURSE, speed_mps=2.0)
    assert result.max_error_m == pytest.approx(3.0)
    assert result.rms_nearest_m == pytest.approx(0.1)
    assert result.max_nearest_m == pytest.approx(0.1)


def test_one_sample() -> None:
    result = score(_trajectory([2.0], [0.25]), LINE, speed_mps=2.0)
    assert result.rmse_m == pytest.approx(0.25)
    assert result.rmse_time_weighted_m == pytest.approx(0.25)  # zero duration: sample RMSE
    assert result.path_length_m == 0.0
    assert result.cct_s == 0.0
    assert result.n_scored == 1
    assert not result.completed


def test_empty_trajectory_is_rejected() -> None:
    with pytest.raises(InputError, match='trajectory: needs at least one sample'):
        score(_trajectory([], []), LINE, speed_mps=2.0)


def test_completion_time_starts_at_first_moving_command() -> None:
    x = [0.0, 0.0, 0.0, 2.0, 4.0, 6.0]
    t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    commands = CommandLog(
        t_s=np.array([0.0, 1.0, 2.0, 3.0, 4.0]),
        linear_vel=np.array([0.0, 0.0, 2.0, 2.0, 2.0]),
        angular_vel=np.zeros(5),
    )
    result = score(_trajectory(x, [0.0] * 6, t), LINE, speed_mps=2.0, commands=commands)
    # Complete at x = 6 (t = 5); the first moving command is at t = 2.
    assert result.completed
    assert result.completion_time_s == pytest.approx(3.0)
    without = score(_trajectory(x, [0.0] * 6, t), LINE, speed_mps=2.0)
    assert without.completion_time_s == pytest.approx(5.0)  # from the first sample


def test_saturation_fraction_and_angular_acceleration() -> None:
    commands = CommandLog(
        t_s=np.array([0.0, 0.5, 1.0, 1.5, 2.0]),
        linear_vel=np.full(5, 2.0),
        angular_vel=np.array([0.0, 4.0, -4.0, 4.0 - 1e-10, 2.0]),
    )
    result = score(_trajectory([0.0, 1.0], [0.0, 0.0]), LINE, speed_mps=2.0, commands=commands)
    # |ω| >= 4 − 1e-9 for three of five commands.
    assert result.saturation_fraction == pytest.approx(0.6)
    # |Δω| / Δt = 8, 16, 16, 4 (rounded): mean 11.
    assert result.mean_abs_angular_accel_radps2 == pytest.approx(11.0, abs=1e-6)
    limited = score(
        _trajectory([0.0, 1.0], [0.0, 0.0]),
        LINE,
        speed_mps=2.0,
        commands=commands,
        max_angular_velocity=2.0,
    )
    assert limited.saturation_fraction == pytest.approx(0.8)


def test_angular_acceleration_skips_repeated_time_stamps() -> None:
    commands = CommandLog(
        t_s=np.array([0.0, 0.0, 1.0]), linear_vel=np.ones(3), angular_vel=np.array([0.0, 5.0, 6.0])
    )
    result = score(_trajectory([0.0], [0.0]), LINE, speed_mps=2.0, commands=commands)
    assert result.mean_abs_angular_accel_radps2 == pytest.approx(1.0)


def test_commands_after_completion_are_not_part_of_the_run() -> None:
    # Complete at x = 5.25 (t = 3): the stop there counts, the repeats after it do not.
    x = [0.0, 2.0, 4.0, 5.25, 5.5]
    commands = CommandLog(
        t_s=np.array([0.0, 1.0, 2.0, 3.0, 3.001, 3.002, 4.0]),
        linear_vel=np.array([2.0, 2.0, 2.0, 0.0, 0.0, 0.0, 0.0]),
        angular_vel=np.array([4.0, 2.0, 4.0, 0.0, 0.0, 0.0, 0.0]),
    )
    result = score(_trajectory(x, [0.0] * 5), LINE, speed_mps=2.0, commands=commands)
    assert result.completed
    assert result.n_scored == 4
    # |Δω| / Δt = 2, 2, 4 over the four commands up to t = 3; saturated: 2 of 4.
    assert result.mean_abs_angular_accel_radps2 == pytest.approx(8.0 / 3.0)
    assert result.saturation_fraction == pytest.approx(0.5)


def test_no_or_one_command_gives_nan_and_json_null() -> None:
    result = score(_trajectory([0.0], [0.0]), LINE, speed_mps=2.0)
    assert math.isnan(result.saturation_fraction)
    assert math.isnan(result.mean_abs_angular_accel_radps2)
    one = CommandLog(t_s=np.zeros(1), linear_vel=np.ones(1), angular_vel=np.full(1, 4.0))
    result = score(_trajectory([0.0], [0.0]), LINE, speed_mps=2.0, commands=one)
    assert result.saturation_fraction == 1.0
    assert result.to_dict()['mean_abs_angular_accel_radps2'] is None


def test_to_dict_has_stable_keys_and_is_json() -> None:
    result = score(_trajectory([0.0, 1.0], [0.0, 0.1]), LINE, speed_mps=2.0)
    data = result.to_dict()
    assert list(data) == [
        'rmse_m',
        'max_error_m',
        'cct_s',
        'rmse_time_weighted_m',
        'rms_nearest_m',
        'max_nearest_m',
        'completion_time_s',
        'completed',
        'path_length_m',
        'saturation_fraction',
        'mean_abs_angular_accel_radps2',
        'n_samples',
        'n_scored',
    ]
    assert data['completion_time_s'] is None
    assert data['completed'] is False
    assert data['n_samples'] == 2
    json.dumps(data, allow_nan=False)
    assert isinstance(result, Score)


@pytest.mark.parametrize(
    ('kwargs', 'match'),
    [
        (
            {'t_s': [0.0, 1.0], 'x_m': [0.0], 'y_m': [0.0, 0.0], 'yaw_rad': [0.0, 0.0]},
            r'trajectory: .*x_m=1',
        ),
        (
            {'t_s': [0.0, 2.0, 1.0], 'x_m': [0.0] * 3, 'y_m': [0.0] * 3, 'yaw_rad': [0.0] * 3},
            r'trajectory\.t_s\[2\]: time stamps must not decrease',
        ),
        (
            {'t_s': [0.0, 1.0], 'x_m': [0.0, 0.0], 'y_m': [0.0, math.nan], 'yaw_rad': [0.0, 0.0]},
            r'trajectory\.y_m\[1\]: must be finite, got nan',
        ),
        (
            {'t_s': [0.0, 1.0], 'x_m': [0.0, 0.0], 'y_m': [0.0, 0.0], 'yaw_rad': [math.inf, 0.0]},
            r'trajectory\.yaw_rad\[0\]',
        ),
        (
            {'t_s': [[0.0]], 'x_m': [0.0], 'y_m': [0.0], 'yaw_rad': [0.0]},
            r'trajectory\.t_s: must be one-dimensional',
        ),
        (
            {'t_s': ['a'], 'x_m': [0.0], 'y_m': [0.0], 'yaw_rad': [0.0]},
            r'trajectory\.t_s: must be an array of numbers',
        ),
    ],
)
def test_trajectory_validation(kwargs: dict[str, list[float]], match: str) -> None:
    with pytest.raises(InputError, match=match):
        Trajectory(**kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ('kwargs', 'match'),
    [
        (
            {'t_s': [0.0, 1.0], 'linear_vel': [1.0], 'angular_vel': [0.0, 0.0]},
            'commands: .*linear_vel=1',
        ),
        (
            {'t_s': [1.0, 0.0], 'linear_vel': [1.0, 1.0], 'angular_vel': [0.0, 0.0]},
            r'commands\.t_s\[1\]',
        ),
        (
            {'t_s': [0.0, 1.0], 'linear_vel': [1.0, 1.0], 'angular_vel': [0.0, math.nan]},
            r'commands\.angular_vel\[1\]',
        ),
    ],
)
def test_command_log_validation(kwargs: dict[str, list[float]], match: str) -> None:
    with pytest.raises(InputError, match=match):
        CommandLog(**kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ('speed_mps', 'max_angular_velocity', 'match'),
    [
        (0.0, 4.0, 'speed_mps'),
        (math.nan, 4.0, 'speed_mps'),
        (2.0, 0.0, 'max_angular_velocity'),
        (2.0, math.inf, 'max_angular_velocity'),
    ],
)
def test_score_argument_validation(
    speed_mps: float, max_angular_velocity: float, match: str
) -> None:
    with pytest.raises(InputError, match=match):
        score(
            _trajectory([0.0], [0.0]),
            LINE,
            speed_mps=speed_mps,
            max_angular_velocity=max_angular_velocity,
        )


def test_score_rejects_bad_waypoints() -> None:
    with pytest.raises(InputError, match='at least 2 points'):
        score(_trajectory([0.0], [0.0]), [(0.0, 0.0)], speed_mps=2.0)


def test_trajectory_arrays_are_read_only_copies() -> None:
    x = np.array([0.0, 1.0])
    trajectory = Trajectory(t_s=np.array([0.0, 1.0]), x_m=x, y_m=np.zeros(2), yaw_rad=np.zeros(2))
    x[0] = 7.0
    assert trajectory.x_m[0] == 0.0
    assert len(trajectory) == 2
    with pytest.raises(ValueError, match='read-only'):
        trajectory.x_m[0] = 1.0


def test_distance_to_polyline_by_hand() -> None:
    course = np.array(L_COURSE)
    x = np.array([2.0, 5.0, -3.0, 4.0])
    y = np.array([1.0, 2.0, -4.0, 6.0])
    # (2, 1): 1 to segment 0; (5, 2): 1 to segment 1; (−3, −4): 5 to A; (4, 6): 2 to the end.
    np.testing.assert_allclose(distance_to_polyline(x, y, course), [1.0, 1.0, 5.0, 2.0])


def test_a_tiny_error_gives_an_rmse_no_larger_than_the_max_error() -> None:
    # Issue 9 §1, found by test_score_of_finite_input_is_finite_and_consistent: e² of a value
    # this small is subnormal and loses digits, so √(mean e²) came out above max |e|.
    y_m = 9.56477496e-158
    trajectory = Trajectory(
        t_s=np.array([0.0]), x_m=np.array([0.0]), y_m=np.array([y_m]), yaw_rad=np.zeros(1)
    )
    result = score(trajectory, [[0.0, 0.0], [0.05, 0.0]], speed_mps=1.0)
    assert result.max_error_m == y_m
    assert result.rmse_m == y_m
    assert result.rmse_time_weighted_m == y_m
    assert result.rms_nearest_m == result.max_nearest_m == y_m
