"""Tests of the command delay FIFO shared by the vehicle models (PAPER.md §1, §5)."""

from __future__ import annotations

import math

import pytest

from sim_jackal.delay import CommandDelay
from sim_jackal.errors import SimConfigError


@pytest.mark.parametrize('delay_s', [-0.001, math.nan, math.inf])
def test_invalid_delay_raises(delay_s: float) -> None:
    with pytest.raises(SimConfigError, match='delay_s'):
        CommandDelay(delay_s)


def test_rest_before_the_first_command() -> None:
    delay = CommandDelay(0.075)
    assert delay.active(0.0) == (0.0, 0.0)
    assert delay.next_release_s() is None


def test_command_released_exactly_after_the_delay() -> None:
    delay = CommandDelay(0.075)
    delay.push(0.0, 1.0, 0.5)
    assert delay.next_release_s() == 0.075
    assert delay.active(0.0749) == (0.0, 0.0)
    assert delay.active(0.075) == (1.0, 0.5)  # release time is inclusive
    assert delay.next_release_s() is None
    assert delay.active(10.0) == (1.0, 0.5)  # the last command holds


def test_release_tolerates_float_rounding_of_time() -> None:
    # Times accumulated in floats (0.1 + 0.2 = 0.30000000000000004) must not shift a release.
    delay = CommandDelay(0.1)
    delay.push(0.2, 1.0, 0.0)
    assert delay.active(0.1 + 0.2 - 1e-13) == (1.0, 0.0)
    delay2 = CommandDelay(0.1)
    delay2.push(0.2, 1.0, 0.0)
    assert delay2.active(0.3 - 1e-9) == (0.0, 0.0)


def test_newest_released_command_wins() -> None:
    delay = CommandDelay(0.05)
    delay.push(0.00, 1.0, 0.0)
    delay.push(0.01, 2.0, 0.0)
    delay.push(0.02, 3.0, 0.0)
    assert delay.active(0.065) == (2.0, 0.0)  # releases at 0.05 and 0.06 have passed
    assert delay.next_release_s() == pytest.approx(0.07)
    assert delay.active(0.2) == (3.0, 0.0)


def test_zero_delay_acts_at_once() -> None:
    delay = CommandDelay(0.0)
    delay.push(1.0, 0.3, -0.2)
    assert delay.active(1.0) == (0.3, -0.2)


def test_reset_drops_pending_commands() -> None:
    delay = CommandDelay(0.075)
    delay.push(0.0, 1.0, 1.0)
    delay.active(0.1)
    delay.push(0.1, 2.0, 2.0)
    delay.reset()
    assert delay.next_release_s() is None
    assert delay.active(1.0) == (0.0, 0.0)
    delay.push(0.0, 0.5, 0.0)  # time may restart after a reset
    assert delay.active(0.075) == (0.5, 0.0)


def test_equal_times_are_allowed() -> None:
    delay = CommandDelay(0.075)
    delay.push(0.5, 1.0, 0.0)
    delay.push(0.5, 2.0, 0.0)
    assert delay.active(0.575) == (2.0, 0.0)


def test_time_going_backwards_raises() -> None:
    delay = CommandDelay(0.075)
    delay.push(1.0, 1.0, 0.0)
    with pytest.raises(SimConfigError, match='backwards'):
        delay.push(0.5, 2.0, 0.0)


def test_time_going_backwards_raises_after_release() -> None:
    # Regression: the check used to look only at pending commands, so once the queue had
    # drained an earlier time was accepted.
    delay = CommandDelay(0.075)
    delay.push(1.0, 1.0, 0.0)
    assert delay.active(2.0) == (1.0, 0.0)
    with pytest.raises(SimConfigError, match='backwards'):
        delay.push(0.5, 2.0, 0.0)


def test_non_finite_time_raises() -> None:
    delay = CommandDelay(0.075)
    with pytest.raises(SimConfigError, match='not finite'):
        delay.push(math.nan, 1.0, 0.0)


# The Jackal base controller's command acceleration limits (jackal_control/config/control.yaml).
@pytest.mark.parametrize(
    'name', ['delay_s', 'cmd_max_linear_accel_mps2', 'cmd_max_angular_accel_radps2']
)
@pytest.mark.parametrize('value', [-1.0, math.nan, math.inf])
def test_invalid_acceleration_limit_raises_naming_the_field(name: str, value: float) -> None:
    values = {'delay_s': 0.0, name: value}
    with pytest.raises(SimConfigError, match=name):
        CommandDelay(
            values['delay_s'],
            cmd_max_linear_accel_mps2=values.get('cmd_max_linear_accel_mps2', 0.0),
            cmd_max_angular_accel_radps2=values.get('cmd_max_angular_accel_radps2', 0.0),
        )


def test_a_step_in_omega_becomes_a_ramp_of_the_angular_limit() -> None:
    delay = CommandDelay(0.0, cmd_max_angular_accel_radps2=25.0)
    released = []
    for k in range(6):
        delay.push(0.02 * k, 0.0, 2.0, period_s=0.02)
        released.append(delay.active(0.02 * k)[1])
    # 25 rad/s² × 20 ms = 0.5 rad/s per command period, up to the commanded 2 rad/s.
    assert released == pytest.approx([0.5, 1.0, 1.5, 2.0, 2.0, 2.0], abs=1e-12)
    delay.push(0.12, 0.0, -2.0, period_s=0.02)  # and down again at the same slope
    assert delay.active(0.12)[1] == pytest.approx(1.5, abs=1e-12)


def test_the_linear_limit_ramps_v_and_leaves_omega_alone() -> None:
    delay = CommandDelay(0.05, cmd_max_linear_accel_mps2=20.0)
    for k in range(3):
        delay.push(0.01 * k, 2.0, 3.0, period_s=0.01)
    assert delay.active(0.05) == pytest.approx((0.2, 3.0))
    assert delay.active(0.07) == pytest.approx((0.6, 3.0))


def test_without_a_period_the_limit_uses_the_time_since_the_previous_command() -> None:
    delay = CommandDelay(0.0, cmd_max_angular_accel_radps2=25.0)
    delay.push(0.0, 0.0, 4.0)  # the first command: no previous one, passes
    delay.push(0.04, 0.0, 0.0)  # 40 ms later: at most 1 rad/s less
    assert delay.active(0.04)[1] == pytest.approx(3.0)


def test_limits_off_pass_commands_bit_for_bit_and_reset_forgets_the_ramp() -> None:
    off = CommandDelay(0.0)
    off.push(0.0, 1.234567, -3.9, period_s=0.02)
    assert off.active(0.0) == (1.234567, -3.9)
    on = CommandDelay(0.0, cmd_max_angular_accel_radps2=25.0)
    on.push(0.0, 0.0, 0.3, period_s=0.02)  # within the limit: exactly the command
    assert on.active(0.0) == (0.0, 0.3)
    on.reset()
    on.push(0.0, 0.0, 2.0, period_s=0.02)
    assert on.active(0.0)[1] == pytest.approx(0.5)  # the ramp restarts from rest
