"""The controller's safety state machine, driven with a scripted law (no ROS)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.control.base import Diagnostics
from hrbr_fuzzy_nav.control.supervisor import STOP_COMMAND, Status, Supervisor
from hrbr_fuzzy_nav.errors import ControlError, ParamError
from hrbr_fuzzy_nav.types import Command, FloatArray, Pose2D, TrackingErrors

WAYPOINTS = np.array([[0.0, 0.0], [5.0, 0.0]])
ZERO_ERRORS = TrackingErrors(0.0, 0.0, 0.0, 0.0, 1.0)


class ScriptedLaw:
    """A law whose next command, completion or failure the test sets."""

    name = 'scripted'

    def __init__(self) -> None:
        self.resets = 0
        self.command = Command(2.0, 0.5)
        self.complete = False
        self.fail = False
        self.steps: list[tuple[Pose2D, float]] = []
        self._diag: Diagnostics | None = None

    def reset(self, waypoints: FloatArray, *, start_at_nearest: bool = False) -> None:
        assert waypoints.shape == (2, 2)
        self.resets += 1
        self.start_at_nearest = start_at_nearest

    def step(
        self,
        pose: Pose2D,
        t_s: float,
        twist: Command | None = None,  # noqa: ARG002 - the scripted law needs none
    ) -> Command:
        if self.fail:
            msg = 'pose rejected'
            raise ControlError(msg)
        self.steps.append((pose, t_s))
        self._diag = Diagnostics(ZERO_ERRORS, 0, (1.0, 0.0), (), self.complete, False, 0.5)
        return self.command

    @property
    def diagnostics(self) -> Diagnostics:
        assert self._diag is not None
        return self._diag


def make() -> tuple[Supervisor, ScriptedLaw]:
    law = ScriptedLaw()
    return Supervisor(law, WAYPOINTS, odom_timeout_s=0.5), law


def test_waits_for_odometry_with_zero_command() -> None:
    sup, law = make()
    out = sup.decide(now_s=10.0)
    assert out.status is Status.WAITING
    assert out.command == STOP_COMMAND
    assert out.changed
    assert not law.steps
    assert not sup.decide(now_s=10.1).changed


def test_tracks_fresh_odometry_with_the_header_stamp_as_time() -> None:
    sup, law = make()
    assert sup.odometry(Pose2D(1.0, 0.1, 0.0), stamp_s=3.0, received_s=10.0)
    out = sup.decide(now_s=10.01)
    assert out.status is Status.RUNNING
    assert out.command == Command(2.0, 0.5)
    assert out.diagnostics is not None
    assert law.steps == [(Pose2D(1.0, 0.1, 0.0), 3.0)]


def test_odometry_older_than_the_timeout_stops_and_fresh_odometry_resumes() -> None:
    sup, _ = make()
    sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=1.0, received_s=10.0)
    assert sup.decide(now_s=10.5).status is Status.RUNNING  # exactly at the limit: still fresh
    out = sup.decide(now_s=10.51)
    assert out.status is Status.STOPPED
    assert out.command == STOP_COMMAND
    assert 'odometry timeout' in out.reason
    sup.odometry(Pose2D(1.1, 0.0, 0.0), stamp_s=1.02, received_s=11.0)
    assert sup.decide(now_s=11.0).status is Status.RUNNING


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_non_finite_pose_stops_until_good_odometry(bad: float) -> None:
    sup, law = make()
    sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=1.0, received_s=10.0)
    assert not sup.odometry(Pose2D(bad, 0.0, 0.0), stamp_s=1.02, received_s=10.02)
    out = sup.decide(now_s=10.03)
    assert out.status is Status.STOPPED
    assert out.command == STOP_COMMAND
    assert sup.rejected_odometry == 1
    assert len(law.steps) == 0
    sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=1.04, received_s=10.04)
    assert sup.decide(now_s=10.05).status is Status.RUNNING


def test_bad_odometry_reason_is_reported() -> None:
    sup, _ = make()
    sup.bad_odometry('orientation quaternion has zero norm', received_s=1.0)
    out = sup.decide(now_s=1.0)
    assert out.status is Status.STOPPED
    assert out.reason == 'orientation quaternion has zero norm'


def test_duplicate_and_out_of_order_stamps_are_ignored() -> None:
    sup, _ = make()
    assert sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=2.0, received_s=10.0)
    assert not sup.odometry(Pose2D(9.0, 0.0, 0.0), stamp_s=2.0, received_s=10.01)
    assert not sup.odometry(Pose2D(9.0, 0.0, 0.0), stamp_s=1.0, received_s=10.02)
    assert sup.ignored_stamps == 2
    sup.decide(now_s=10.03)


def test_completion_latches_until_reset() -> None:
    sup, law = make()
    law.complete = True
    sup.odometry(Pose2D(5.1, 0.0, 0.0), stamp_s=1.0, received_s=1.0)
    out = sup.decide(now_s=1.0)
    assert out.status is Status.COMPLETE
    assert out.command == STOP_COMMAND
    law.complete = False
    sup.odometry(Pose2D(5.2, 0.0, 0.0), stamp_s=1.1, received_s=1.1)
    assert sup.decide(now_s=1.1).status is Status.COMPLETE
    sup.reset()
    assert law.resets == 2
    assert sup.decide(now_s=1.2).status is Status.WAITING


def test_law_failure_stops() -> None:
    sup, law = make()
    law.fail = True
    sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=1.0, received_s=1.0)
    out = sup.decide(now_s=1.0)
    assert out.status is Status.STOPPED
    assert 'pose rejected' in out.reason


def test_non_finite_command_never_leaves() -> None:
    sup, law = make()
    law.command = Command(2.0, math.nan)
    sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=1.0, received_s=1.0)
    out = sup.decide(now_s=1.0)
    assert out.command == STOP_COMMAND
    assert out.status is Status.STOPPED


@pytest.mark.parametrize('timeout', [0.0, -1.0, math.nan, math.inf])
def test_invalid_timeout_is_refused(timeout: float) -> None:
    with pytest.raises(ParamError, match='odom_timeout'):
        Supervisor(ScriptedLaw(), WAYPOINTS, odom_timeout_s=timeout)


def test_watchdog_only_speaks_when_the_robot_must_stop() -> None:
    sup, law = make()
    waiting = sup.watchdog(now_s=0.0)
    assert waiting is not None
    assert waiting.status is Status.WAITING
    sup.odometry(Pose2D(1.0, 0.0, 0.0), stamp_s=1.0, received_s=1.0)
    sup.decide(now_s=1.0)
    assert sup.watchdog(now_s=1.2) is None
    assert len(law.steps) == 1  # the watchdog never steps the law
    stopped = sup.watchdog(now_s=1.6)
    assert stopped is not None
    assert stopped.status is Status.STOPPED
    assert stopped.command == STOP_COMMAND
    assert len(law.steps) == 1
