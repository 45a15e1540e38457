"""The simulated robot's command guards: reject NaN, clamp, time out."""

from __future__ import annotations

import math

import pytest

from sim_jackal.command_gate import CommandGate
from sim_jackal.errors import SimConfigError


def test_no_command_means_rest() -> None:
    gate = CommandGate()
    assert gate.command(0.0) == (0.0, 0.0)
    assert gate.timed_out(0.0)


def test_a_command_holds_until_the_timeout_then_becomes_zero() -> None:
    gate = CommandGate(cmd_timeout_s=0.5)
    verdict = gate.offer(1.0, 1.5, -0.5)
    assert verdict.accepted
    assert not verdict.clamped
    assert gate.command(1.0) == (1.5, -0.5)
    assert gate.command(1.5) == (1.5, -0.5)
    assert gate.command(1.5001) == (0.0, 0.0)


@pytest.mark.parametrize(('v', 'w'), [(math.nan, 0.0), (0.0, math.inf), (-math.inf, math.nan)])
def test_non_finite_commands_are_rejected_and_the_last_one_stays(v: float, w: float) -> None:
    gate = CommandGate()
    gate.offer(0.0, 1.0, 0.2)
    verdict = gate.offer(0.1, v, w)
    assert not verdict.accepted
    assert 'non-finite' in verdict.reason
    assert gate.command(0.1) == (1.0, 0.2)
    assert gate.rejected == 1


def test_out_of_range_commands_are_clamped() -> None:
    gate = CommandGate(max_linear_vel=2.0, max_angular_vel=4.0)
    verdict = gate.offer(0.0, 3.0, -9.0)
    assert verdict.accepted
    assert verdict.clamped
    assert gate.command(0.0) == (2.0, -4.0)


@pytest.mark.parametrize('name', ['cmd_timeout_s', 'max_linear_vel', 'max_angular_vel'])
@pytest.mark.parametrize('value', [0.0, -1.0, math.nan])
def test_bad_limits_are_refused(name: str, value: float) -> None:
    with pytest.raises(SimConfigError, match=name):
        CommandGate(**{name: value})
