"""The controller node's decisions as a pure state machine: when to track and when to stop.

The ROS node feeds it odometry (already converted, or the reason it could not be) and asks
for a command; every safety rule of the controller lives here, so it is tested without ROS:

* no odometry yet → ``waiting``, zero command;
* odometry older than ``odom_timeout_s`` (by receive time) → ``stopped``, zero command;
* odometry that cannot be used (NaN, a quaternion that cannot be normalised) → ``stopped``;
* odometry stamped at or before the last accepted stamp (duplicate, out of order) → ignored;
* the law raises :class:`~hrbr_fuzzy_nav.errors.ControlError` → ``stopped``;
* the course is complete → ``complete``, zero command from then on;
* a non-finite command is never returned: it becomes zero and ``stopped``.

Field operation (issue 12):

* without ``autostart`` nothing is commanded (``waiting``) until :meth:`Supervisor.start`;
  :meth:`Supervisor.stop` stops the robot at any time (``stopped``, "stopped by request")
  until the next :meth:`Supervisor.start`;
* with an ``anchor_start`` pose the course is placed once, when tracking first begins, so that
  this pose of the course lands on the robot's pose then
  (:func:`~hrbr_fuzzy_nav.geometry.placement.placement_for_start`);
* the :class:`~hrbr_fuzzy_nav.control.geofence.Geofence` aborts the run (``aborted``, the values
  in the reason) when the errors leave it; :meth:`Supervisor.start` or :meth:`Supervisor.reset`
  clears it;
* the :class:`~hrbr_fuzzy_nav.control.ramp.SpeedRamp` scales the command from rest whenever
  tracking (re)starts.

Tracking resumes by itself when good, fresh odometry returns (the Jackal's own command timeout
behaves the same way), except after ``complete``, which only :meth:`Supervisor.reset` clears.
"""

from __future__ import annotations

from dataclasses import dataclass
import enum
import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.control.geofence import Geofence
from hrbr_fuzzy_nav.control.ramp import SpeedRamp
from hrbr_fuzzy_nav.errors import ControlError, ParamError
from hrbr_fuzzy_nav.geometry.placement import IDENTITY, place_waypoints, placement_for_start
from hrbr_fuzzy_nav.types import Command

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.control.base import Diagnostics, PathTracker
    from hrbr_fuzzy_nav.types import FloatArray, Pose2D

__all__ = [
    'STOPPED_BY_REQUEST',
    'STOP_COMMAND',
    'WAITING_FOR_START',
    'Status',
    'Supervisor',
    'SupervisorOutput',
]

STOP_COMMAND = Command(0.0, 0.0)


class Status(enum.Enum):
    """The controller's state, as published on its status topic."""

    WAITING = 'waiting'
    RUNNING = 'running'
    COMPLETE = 'complete'
    STOPPED = 'stopped'
    ABORTED = 'aborted'
    """The geofence stopped the run (the evaluator marks it aborted)."""


STOPPED_BY_REQUEST = 'stopped by request'
WAITING_FOR_START = 'waiting for ~/start'


@dataclass(frozen=True, slots=True)
class SupervisorOutput:
    """The command to publish and why.

    Attributes:
        command: what to send (zero unless ``status`` is RUNNING).
        status: the state after this decision.
        reason: why the robot is not tracking (empty while RUNNING).
        diagnostics: the law's diagnostics when it was stepped, else None.
        changed: ``status`` or ``reason`` differs from the previous decision.
    """

    command: Command
    status: Status
    reason: str
    diagnostics: Diagnostics | None
    changed: bool


class Supervisor:
    """Gate a :class:`PathTracker` with the controller's safety rules (module docstring).

    Args:
        law: the law; it is reset here for ``waypoints``.
        waypoints: the course, shape (N, 2) [m].
        odom_timeout_s: odometry older than this stops the robot [s], > 0.
        start_at_nearest: begin at the segment nearest the first pose (a restarted controller
            resumes the course instead of starting it over).
        autostart: track as soon as odometry arrives; else wait for :meth:`start`.
        anchor_start: place the course so that this pose (the course's start, in the course's
            frame) lands on the robot's pose when tracking first begins; None = the course as
            written (``course_frame: odom``).
        geofence: the abort limits (default: off).
        ramp: the speed ramp from rest (default: off).

    Raises:
        ParamError: ``odom_timeout_s`` is not a positive finite number.
    """

    def __init__(
        self,
        law: PathTracker,
        waypoints: FloatArray,
        *,
        odom_timeout_s: float,
        start_at_nearest: bool = False,
        autostart: bool = True,
        anchor_start: Pose2D | None = None,
        geofence: Geofence | None = None,
        ramp: SpeedRamp | None = None,
    ) -> None:
        if not math.isfinite(odom_timeout_s) or odom_timeout_s <= 0.0:
            msg = f'odom_timeout must be > 0 s, got {odom_timeout_s!r}'
            raise ParamError(msg)
        self.law = law
        self.waypoints = waypoints
        self.odom_timeout_s = odom_timeout_s
        self.start_at_nearest = start_at_nearest
        self.autostart = autostart
        self.anchor_start = anchor_start
        self.geofence = Geofence() if geofence is None else geofence
        self.ramp = SpeedRamp() if ramp is None else ramp
        self.ignored_stamps = 0
        self.rejected_odometry = 0
        self._armed = autostart
        self._stop_reason = ''
        self.reset()

    def reset(self) -> None:
        """Restart the course: reset the law, forget odometry, completion and the placement.

        The start/stop state is kept: a controller waiting for ``~/start`` still waits.
        """
        self.placement: Pose2D | None = IDENTITY if self.anchor_start is None else None
        self.placed_waypoints: FloatArray | None = (
            self.waypoints if self.anchor_start is None else None
        )
        if self.placed_waypoints is not None:
            self.law.reset(self.placed_waypoints, start_at_nearest=self.start_at_nearest)
        self._abort_reason = ''
        self._ramp_t0_s: float | None = None
        self._pose: Pose2D | None = None
        self._twist: Command | None = None
        self._stamp_s = -math.inf
        self._received_s = -math.inf
        self._bad_reason = ''
        self._complete = False
        self._last: tuple[Status, str] | None = None

    def start(self) -> str:
        """Allow tracking (``~/start``); clear a stop by request or a geofence abort.

        Returns:
            What happened, for the service's answer ('' when the course is complete: only
            :meth:`reset` restarts it).
        """
        if self._complete:
            return ''
        self._armed = True
        self._stop_reason = ''
        self._abort_reason = ''
        return 'started'

    def stop(self, reason: str = STOPPED_BY_REQUEST) -> None:
        """Stop tracking (``~/stop``) until the next :meth:`start`."""
        self._armed = False
        self._stop_reason = reason

    @property
    def armed(self) -> bool:
        """Tracking is allowed (autostart, or :meth:`start` since the last :meth:`stop`)."""
        return self._armed

    def odometry(
        self,
        pose: Pose2D,
        *,
        stamp_s: float,
        received_s: float,
        twist: Command | None = None,
    ) -> bool:
        """Offer a converted odometry sample; return False if it was ignored (stale stamp).

        Args:
            pose: the robot pose from the message.
            stamp_s: the message's header stamp [s].
            received_s: when it arrived, on the clock used for :meth:`decide` [s].
            twist: the measured forward speed [m/s] and yaw rate [rad/s], handed to the law.
        """
        if not (math.isfinite(pose.x) and math.isfinite(pose.y) and math.isfinite(pose.yaw)):
            self.bad_odometry('odometry pose is not finite', received_s=received_s)
            return False
        if stamp_s <= self._stamp_s:
            self.ignored_stamps += 1
            return False
        self._pose = pose
        self._twist = twist
        self._stamp_s = stamp_s
        self._received_s = received_s
        self._bad_reason = ''
        return True

    def bad_odometry(self, reason: str, *, received_s: float) -> None:  # noqa: ARG002
        """Record odometry that could not be used; the robot stops until good odometry returns."""
        self.rejected_odometry += 1
        self._bad_reason = reason

    def watchdog(self, now_s: float) -> SupervisorOutput | None:
        """Return a stop decision if the robot must not be tracking at ``now_s``, else None.

        Called from a timer when control runs once per odometry message, so a silent
        odometry source still stops the robot without stepping the law on an old pose.
        """
        tracking = (
            self._pose is not None
            and self._armed
            and not self._abort_reason
            and not self._complete
            and not self._bad_reason
            and now_s - self._received_s <= self.odom_timeout_s
        )
        return None if tracking else self.decide(now_s)

    def decide(self, now_s: float) -> SupervisorOutput:
        """Return the command for time ``now_s`` [s] (the receive clock of :meth:`odometry`)."""
        diagnostics: Diagnostics | None = None
        command = STOP_COMMAND
        if self._complete:
            status, reason = Status.COMPLETE, 'course complete'
        elif self._abort_reason:
            status, reason = Status.ABORTED, self._abort_reason
        elif self._stop_reason:
            status, reason = Status.STOPPED, self._stop_reason
        elif not self._armed:
            status, reason = Status.WAITING, WAITING_FOR_START
        elif self._bad_reason:
            status, reason = Status.STOPPED, self._bad_reason
        elif self._pose is None:
            status, reason = Status.WAITING, 'waiting for odometry'
        elif now_s - self._received_s > self.odom_timeout_s:
            age_s = now_s - self._received_s
            status = Status.STOPPED
            reason = (
                f'odometry timeout: last message {age_s:.3f} s old (> {self.odom_timeout_s} s)'
            )
        else:
            status, reason, command, diagnostics = self._track(self._pose, self._stamp_s)
        if status is not Status.RUNNING:
            self._ramp_t0_s = None  # the robot is stopped: the next start ramps up again
        changed = self._last != (status, reason)
        self._last = (status, reason)
        return SupervisorOutput(command, status, reason, diagnostics, changed)

    def _track(
        self, pose: Pose2D, stamp_s: float
    ) -> tuple[Status, str, Command, Diagnostics | None]:
        if self.placed_waypoints is None:
            self._place(pose)
        try:
            command = self.law.step(pose, stamp_s, self._twist)
        except Exception as err:
            kind = '' if isinstance(err, ControlError) else f'{type(err).__name__}: '
            return Status.STOPPED, f'control law failed: {kind}{err}', STOP_COMMAND, None
        diagnostics = self.law.diagnostics
        if diagnostics.complete:
            self._complete = True
            return Status.COMPLETE, 'course complete', STOP_COMMAND, diagnostics
        if not (math.isfinite(command.linear_vel) and math.isfinite(command.angular_vel)):
            return Status.STOPPED, 'control law returned a non-finite command', STOP_COMMAND, None
        violation = self.geofence.violation(diagnostics.errors)
        if violation:
            self._abort_reason = violation
            return Status.ABORTED, violation, STOP_COMMAND, diagnostics
        if self.ramp.active:
            if self._ramp_t0_s is None:
                self._ramp_t0_s = stamp_s
            command = self.ramp.apply(command, stamp_s - self._ramp_t0_s)
        return Status.RUNNING, '', command, diagnostics

    def _place(self, pose: Pose2D) -> None:
        """Anchor the course at ``pose`` (the first tracking pose) and reset the law on it."""
        assert self.anchor_start is not None  # noqa: S101 - only called when anchoring
        self.placement = placement_for_start(self.anchor_start, pose)
        self.placed_waypoints = place_waypoints(self.waypoints, self.placement)
        self.law.reset(self.placed_waypoints, start_at_nearest=self.start_at_nearest)
