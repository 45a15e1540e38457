"""Field operation in the supervisor (issue 12): start/stop, anchoring, geofence, speed ramp."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.control.geofence import Geofence
from hrbr_fuzzy_nav.control.ramp import SpeedRamp
from hrbr_fuzzy_nav.control.registry import law_params, make_law
from hrbr_fuzzy_nav.control.settings import ControllerSettings, build_controller
from hrbr_fuzzy_nav.control.supervisor import (
    STOP_COMMAND,
    STOPPED_BY_REQUEST,
    WAITING_FOR_START,
    Status,
    Supervisor,
)
from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.geometry.placement import compose
from hrbr_fuzzy_nav.types import Command, Pose2D, TrackingErrors

LINE = np.array([[0.0, 0.0], [10.0, 0.0]])
START = Pose2D(0.0, 0.0, 0.0)


def _supervisor(**options: object) -> Supervisor:
    law = make_law(law_params('pure_pursuit'))
    return Supervisor(law, LINE, odom_timeout_s=0.5, **options)  # type: ignore[arg-type]


def _step(sup: Supervisor, pose: Pose2D, t_s: float) -> tuple[Status, str, Command]:
    sup.odometry(pose, stamp_s=t_s, received_s=t_s)
    out = sup.decide(t_s)
    return out.status, out.reason, out.command


# -- geofence and ramp as numbers ------------------------------------------------------------


@pytest.mark.parametrize(
    ('errors', 'expected'),
    [
        (TrackingErrors(0.99, 0.0, 0.0, 0.0, 1.0), ''),
        (TrackingErrors(-1.2, 0.0, 0.0, 0.0, 1.0), '|dist_err_line| = 1.200 m'),
        (TrackingErrors(0.0, 0.0, 0.8, 0.0, 1.0), ''),
        (TrackingErrors(0.0, 0.0, -0.9, 0.0, 1.0), '|theta_near| = 0.900 rad'),
    ],
)
def test_the_geofence_names_the_error_its_value_and_the_limit(
    errors: TrackingErrors, expected: str
) -> None:
    reason = Geofence(max_cross_track_error=1.0, max_heading_error=0.85).violation(errors)
    assert (expected in reason) if expected else reason == ''
    if expected:
        assert 'max_cross_track_error = 1 m' in reason or 'max_heading_error = 0.85 rad' in reason


def test_a_zero_limit_switches_the_check_off() -> None:
    fence = Geofence()
    assert not fence.active
    assert fence.violation(TrackingErrors(50.0, 3.0, 3.0, 3.0, 1.0)) == ''


@pytest.mark.parametrize(
    ('cross', 'heading', 'named'),
    [
        (-0.1, 0.0, 'max_cross_track_error'),
        (0.0, 4.0, 'max_heading_error'),
        (math.nan, 0.0, 'max_cross_track_error'),
    ],
)
def test_bad_fence_limits_are_refused_by_name(cross: float, heading: float, named: str) -> None:
    with pytest.raises(ParamError, match=named):
        Geofence(cross, heading)


def test_the_ramp_is_a_constant_acceleration_that_keeps_the_curvature() -> None:
    ramp = SpeedRamp.from_settings(ramp_time_s=0.0, ramp_distance_m=1.0, speed_mps=2.0)
    assert ramp.ramp_time_s == pytest.approx(1.0)  # T = 2 D / v
    command = Command(2.0, 1.0)
    half = ramp.apply(command, 0.5)
    assert half == Command(1.0, 0.5)
    assert half.angular_vel / half.linear_vel == command.angular_vel / command.linear_vel
    assert ramp.apply(command, 0.0) == Command(0.0, 0.0)
    assert ramp.apply(command, 1.0) is command
    # the distance the profile covers while ramping is D: ∫ v dt = v T / 2
    t_s = np.linspace(0.0, 1.0, 100_001)
    v = np.array([ramp.apply(command, t).linear_vel for t in t_s[::100]])
    assert float(np.trapezoid(v, t_s[::100])) == pytest.approx(1.0, rel=1e-6)


def test_an_off_ramp_returns_the_command_unchanged() -> None:
    command = Command(2.0, -3.0)
    assert SpeedRamp().apply(command, 0.0) is command


def test_ramp_time_and_distance_together_or_negative_are_refused_by_name() -> None:
    with pytest.raises(ParamError, match='speed_ramp_time and speed_ramp_distance'):
        SpeedRamp.from_settings(ramp_time_s=1.0, ramp_distance_m=1.0, speed_mps=2.0)
    with pytest.raises(ParamError, match='speed_ramp_distance'):
        SpeedRamp.from_settings(ramp_time_s=0.0, ramp_distance_m=-1.0, speed_mps=2.0)
    with pytest.raises(ParamError, match='speed_ramp_time'):
        SpeedRamp(-0.5)


# -- in the supervisor -------------------------------------------------------------------------


def test_without_autostart_nothing_is_commanded_until_start() -> None:
    sup = _supervisor(autostart=False)
    status, reason, command = _step(sup, START, 0.0)
    assert (status, reason, command) == (Status.WAITING, WAITING_FOR_START, STOP_COMMAND)
    assert sup.start() == 'started'
    status, _, command = _step(sup, START, 0.02)
    assert status is Status.RUNNING
    assert command.linear_vel == 2.0


def test_stop_holds_until_the_next_start_and_resumes_the_course() -> None:
    sup = _supervisor()
    assert _step(sup, START, 0.0)[0] is Status.RUNNING
    sup.stop()
    status, reason, command = _step(sup, Pose2D(1.0, 0.0, 0.0), 0.02)
    assert (status, reason, command) == (Status.STOPPED, STOPPED_BY_REQUEST, STOP_COMMAND)
    assert sup.watchdog(0.03) is not None, 'the watchdog keeps the stop'
    sup.start()
    assert _step(sup, Pose2D(1.0, 0.0, 0.0), 0.04)[0] is Status.RUNNING


def test_anchoring_places_the_course_at_the_first_tracking_pose() -> None:
    robot = Pose2D(5.0, -3.0, 2.0)
    anchored = _supervisor(anchor_start=START, autostart=False)
    assert (anchored.placement, anchored.placed_waypoints) == (None, None)
    _step(anchored, Pose2D(9.0, 9.0, 0.0), 0.0)  # before ~/start: not placed yet
    assert (anchored.placement, anchored.placed_waypoints) == (None, None)
    anchored.start()
    assert _step(anchored, robot, 0.02)[0] is Status.RUNNING
    placed = anchored.placed_waypoints
    assert placed is not None
    np.testing.assert_allclose(placed[0], [robot.x, robot.y], atol=1e-12)
    # the same pose relative to the course commands the same as on the course as written
    plain = _supervisor()
    offset = Pose2D(2.0, 0.3, -0.2)
    _step(plain, offset, 0.04)
    _, _, here = _step(plain, compose(START, offset), 0.06)
    _, _, there = _step(anchored, compose(robot, offset), 0.06)
    assert there.linear_vel == here.linear_vel
    assert there.angular_vel == pytest.approx(here.angular_vel, abs=1e-9)
    anchored.reset()
    assert anchored.placement is None, 'a reset anchors again'


def test_the_geofence_aborts_and_latches_until_start() -> None:
    sup = _supervisor(geofence=Geofence(max_cross_track_error=1.0))
    assert _step(sup, Pose2D(1.0, -0.5, 0.0), 0.0)[0] is Status.RUNNING
    status, reason, command = _step(sup, Pose2D(1.5, -1.25, 0.0), 0.02)
    assert status is Status.ABORTED
    assert command == STOP_COMMAND
    assert '1.250 m > max_cross_track_error = 1 m' in reason
    assert _step(sup, Pose2D(2.0, 0.0, 0.0), 0.04)[0] is Status.ABORTED, 'latched'
    sup.start()
    assert _step(sup, Pose2D(2.0, 0.0, 0.0), 0.06)[0] is Status.RUNNING


def test_the_ramp_starts_with_tracking_and_again_after_a_stop() -> None:
    sup = _supervisor(ramp=SpeedRamp(1.0))
    speeds = [
        _step(sup, Pose2D(0.01 * k, 0.0, 0.0), 10.0 + 0.25 * k)[2].linear_vel for k in range(6)
    ]
    assert speeds == pytest.approx([0.0, 0.5, 1.0, 1.5, 2.0, 2.0])
    sup.stop()
    _step(sup, Pose2D(0.1, 0.0, 0.0), 12.0)
    sup.start()
    assert _step(sup, Pose2D(0.1, 0.0, 0.0), 12.25)[2].linear_vel == 0.0


def test_the_settings_build_the_field_supervisor() -> None:
    settings = ControllerSettings().with_values(
        {
            'autostart': False,
            'course_frame': 'start_pose',
            'max_cross_track_error': 1.0,
            'max_heading_error': 1.5,
            'speed_ramp_distance': 0.5,
        }
    )
    course, sup = build_controller(settings)
    assert not sup.armed
    assert sup.anchor_start == course.start
    assert sup.geofence == Geofence(1.0, 1.5)
    assert sup.ramp.ramp_time_s == pytest.approx(0.5)
    with pytest.raises(ParamError, match='speed_ramp_time and speed_ramp_distance'):
        build_controller(settings.with_values({'speed_ramp_time': 1.0}))
    with pytest.raises(ParamError, match='course_frame must be one of odom, start_pose'):
        settings.with_values({'course_frame': 'map'})
    with pytest.raises(ParamError, match='max_cross_track_error'):
        settings.with_values({'max_cross_track_error': -1.0})
