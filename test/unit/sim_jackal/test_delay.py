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
