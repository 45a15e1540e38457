"""``hrbr_controller``: odometry in, velocity commands out, with the law chosen by a parameter.

Thin shell over :mod:`hrbr_fuzzy_nav.control.supervisor`: convert the message, ask the
supervisor, publish. Topics (relative, so a namespace and remapping apply):

* sub ``odometry/filtered`` (nav_msgs/Odometry; parameter ``odom_topic``)
* pub ``cmd_vel`` (geometry_msgs/Twist, or TwistStamped with ``cmd_vel_stamped``; ``cmd_topic``)
* pub ``~/course`` (nav_msgs/Path, transient local), ``~/aim_point`` (geometry_msgs/PointStamped),
  ``~/errors`` (std_msgs/Float64MultiArray: dist_err_line, theta_far, theta_near,
  theta_lookahead, dist_err_target, segment, unsaturated ω), ``~/fired_rules``
  (std_msgs/Int32MultiArray), ``~/status`` (std_msgs/String holding JSON, transient local)
* service ``~/reset`` (std_srvs/Trigger): restart the course (``Supervisor.reset``)
* services ``~/start`` and ``~/stop`` (std_srvs/Trigger): allow tracking (needed once with
  ``autostart: false``) and stop the robot ("stopped by request") until the next start
* with ``dry_run`` the commands go to ``~/cmd_vel_dry`` and nothing to the command topic
* with ``course_frame: start_pose`` ``~/course`` is the course as placed at the start pose,
  published once it is placed; the status then holds the placement (``x``, ``y``, ``yaw``)

The robot is told to stop (a zero command, several times) when the course is complete, when
odometry is stale or unusable, and on SIGINT/SIGTERM.
"""

from __future__ import annotations

import json
import math
import sys
import time
from typing import TYPE_CHECKING

from geometry_msgs.msg import PointStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.clock import Clock, ClockType, ROSClock
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import Float64MultiArray, Int32MultiArray, String
from std_srvs.srv import Trigger

from hrbr_fuzzy_nav.control.settings import (
    ControllerSettings,
    build_controller,
    controller_settings_schema,
)
from hrbr_fuzzy_nav.control.supervisor import STOP_COMMAND, Status
from hrbr_fuzzy_nav.errors import ControlError, HrbrFuzzyNavError
from hrbr_fuzzy_nav.geometry.placement import pose_to_mapping
from hrbr_fuzzy_nav.ros.conversions import (
    command_to_twist,
    command_to_twist_stamped,
    odometry_to_pose2d,
    stamp_to_ns,
    waypoints_to_path,
)
from hrbr_fuzzy_nav.ros.parameters import declare_settings, parameter_values
from hrbr_fuzzy_nav.ros.spin import StopRequested, spin, stop_on_signals
from hrbr_fuzzy_nav.types import Command

if TYPE_CHECKING:
    from builtin_interfaces.msg import Time
    from rclpy.parameter import Parameter
    from rclpy.timer import Timer

    from hrbr_fuzzy_nav.control.base import Diagnostics
    from hrbr_fuzzy_nav.control.supervisor import SupervisorOutput
    from hrbr_fuzzy_nav.types import Pose2D

__all__ = ['ControllerNode', 'main']

LATCHED = QoSProfile(
    depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
)
STOP_REPEATS = 3
"""How many zero commands are sent on every transition into a stop and at shutdown."""
ODOM_QUEUE_DEPTH = 1000
"""Odometry subscription depth: 1 s of 1 kHz odometry, so a scheduler or GC stall of the node
shorter than that delays messages instead of dropping them (latency grows only while a backlog
exists). A depth of 100 lost messages at 1 kHz on a loaded 2-core machine
(``docs/performance.md``)."""
MAX_DRAIN = 100
"""At most this many queued odometry messages are answered in one wake before timers and
services get their turn."""


class ControllerNode(Node):
    """The path-tracking controller node (module docstring)."""

    def __init__(self) -> None:
        super().__init__('hrbr_controller')
        schema = controller_settings_schema()  # every registered law's parameters too
        declare_settings(self, schema)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._ros_clock = self.get_clock()
        # One command message, refilled per command (publish sends a copy): no new message
        # objects before each publish (docs/performance.md, the controller's latency).
        self._cmd_msg = Twist()
        self._cmd_stamped_msg = TwistStamped()
        self.settings = ControllerSettings().with_values(parameter_values(self, schema))
        self.course, self.supervisor = build_controller(self.settings)  # fails fast
        self._pending: tuple[ControllerSettings, object] | None = None
        self.commands_published = 0
        self.odometry_received = 0
        self._last_log_s: dict[str, float] = {}
        self._diagnostics_slot = -1
        self._status = Status.WAITING
        self._published_placement: Pose2D | None = None

        stamped = self.settings.cmd_vel_stamped
        self._cmd_pub = self.create_publisher(
            TwistStamped if stamped else Twist,
            '~/cmd_vel_dry' if self.settings.dry_run else self.settings.cmd_topic,
            10,
        )
        self._path_pub = self.create_publisher(Path, '~/course', LATCHED)
        self._status_pub = self.create_publisher(String, '~/status', LATCHED)
        self._aim_pub = self.create_publisher(PointStamped, '~/aim_point', 10)
        self._errors_pub = self.create_publisher(Float64MultiArray, '~/errors', 10)
        self._rules_pub = self.create_publisher(Int32MultiArray, '~/fired_rules', 10)
        self._odom_sub = self.create_subscription(
            Odometry, self.settings.odom_topic, self._on_odometry, ODOM_QUEUE_DEPTH
        )
        self._timer: Timer | None = None
        self._configure_timers()
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(Trigger, '~/start', self._on_start)
        self.create_service(Trigger, '~/stop', self._on_stop)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self._publish_course()
        self._publish_status(Status.WAITING, self._waiting_reason())
        self.get_logger().info(
            f'law {self.settings.law} on course {self.course.name} '
            f'({len(self.course.waypoints)} waypoints, {self.course.length_m:.2f} m), '
            f'v = {self.settings.speed_mps(self.course)} m/s'
        )
        self.get_logger().info(
            f'course_frame {self.settings.course_frame}, autostart {self.settings.autostart}'
            + (', dry run: commands on ~/cmd_vel_dry only' if self.settings.dry_run else '')
        )

    # -- time and logging -------------------------------------------------------------
    def _now_s(self) -> float:
        """Steady time [s]: CLOCK_MONOTONIC, the clock of ``self._steady`` and the timers.

        Read with :func:`time.monotonic` rather than through ``self._steady.now()``: the same
        clock without an rclpy ``Time`` object per message (``docs/performance.md``).
        """
        return time.monotonic()

    def _stamp_now(self, stamp: Time) -> Time:
        """Set ``stamp`` to the node clock's now and return it.

        Without simulated time the ROS clock is the system clock (CLOCK_REALTIME), read here
        with :func:`time.time_ns` instead of an rclpy ``Time`` and a new message per command;
        with ``use_sim_time`` it is the clock's ``now()``.
        """
        clock = self._ros_clock
        if isinstance(clock, ROSClock) and not clock.ros_time_is_active:
            now_ns = time.time_ns()
        else:
            now_ns = clock.now().nanoseconds
        stamp.sec, stamp.nanosec = divmod(now_ns, 1_000_000_000)
        return stamp

    def _log_throttled(self, key: str, text: str, period_s: float = 5.0) -> None:
        now_s = self._now_s()
        if now_s - self._last_log_s.get(key, -math.inf) >= period_s:
            self._last_log_s[key] = now_s
            self.get_logger().warning(text)

    # -- parameters -------------------------------------------------------------------
    def _validate_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        values = {p.name: p.value for p in parameters}
        try:
            settings = self.settings.with_values(values)
            built = build_controller(settings)
        except HrbrFuzzyNavError as err:
            return SetParametersResult(successful=False, reason=str(err))
        self._pending = (settings, built)
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters: list[Parameter]) -> None:  # noqa: ARG002
        if self._pending is None:
            return
        settings, built = self._pending
        self._pending = None
        self.settings = settings
        self.course, self.supervisor = built  # type: ignore[misc]
        self._configure_timers()
        self._publish_course()
        self._send_stop()
        self._publish_status(
            Status.WAITING, f'parameters changed: tracking restarted; {self._waiting_reason()}'
        )
        self.get_logger().info(f'now {settings.law} on course {self.course.name}')

    def _configure_timers(self) -> None:
        if self._timer is not None:
            self.destroy_timer(self._timer)
        rate = self.settings.control_rate
        if rate > 0.0:
            self._timer = self.create_timer(1.0 / rate, self._on_control_timer, clock=self._steady)
        else:  # per-message control; a watchdog still stops a robot whose odometry went silent
            period = min(0.05, self.settings.odom_timeout / 4.0)
            self._timer = self.create_timer(period, self._on_watchdog, clock=self._steady)

    # -- services ---------------------------------------------------------------------
    def _on_reset(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:  # noqa: ARG002
        """Restart the course: the supervisor forgets the pose, the last stamp and completion.

        A robot being tracked is stopped first. In every other state the stop went out when the
        state was entered, so nothing is sent: a lockstep simulator takes every command as the
        answer to its last odometry message, and an extra one would advance it
        (``test/integration/test_back_to_back.py``).
        """
        if self._status is Status.RUNNING:
            self._send_stop()
        self.supervisor.reset()
        self._publish_course()
        self._publish_status(Status.WAITING, f'reset: {self._waiting_reason()}')
        self.get_logger().info(f'reset: course {self.course.name} restarted')
        response.success = True
        response.message = f'course {self.course.name} restarted'
        return response

    def _on_start(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:  # noqa: ARG002
        """Allow tracking; it begins with the next control decision (the next odometry)."""
        response.message = self.supervisor.start()
        response.success = bool(response.message)
        if not response.success:
            response.message = 'course complete: call ~/reset to drive it again'
        elif self._status is not Status.RUNNING:
            self._publish_status(Status.WAITING, 'started: waiting for odometry')
        self.get_logger().info(f'~/start: {response.message}')
        return response

    def _on_stop(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:  # noqa: ARG002
        """Stop the robot now (zero command, status "stopped by request") until ~/start."""
        self.supervisor.stop()
        self._act(self.supervisor.decide(self._now_s()))
        response.success = True
        response.message = 'stopped by request'
        self.get_logger().info('~/stop: robot stopped')
        return response

    def _waiting_reason(self) -> str:
        return 'waiting for odometry' if self.supervisor.armed else 'waiting for ~/start'

    # -- callbacks --------------------------------------------------------------------
    def _on_odometry(self, msg: Odometry) -> None:
        self._handle_odometry(msg)
        # rclpy's executor runs one callback per wait and rebuilds its wait set each time,
        # which costs more than a control step; take what queued meanwhile straight from the
        # subscription (as the executor's own take does), so a burst is answered in one wake.
        for _ in range(MAX_DRAIN):
            with self._odom_sub.handle:
                taken = self._odom_sub.handle.take_message(Odometry, False)
            if taken is None:
                return
            self._handle_odometry(taken[0])

    def _handle_odometry(self, msg: Odometry) -> None:
        self.odometry_received += 1
        now_s = self._now_s()
        try:
            pose = odometry_to_pose2d(msg)
        except ControlError as err:
            self.supervisor.bad_odometry(f'bad odometry: {err}', received_s=now_s)
            self._log_throttled('bad_odom', f'bad odometry ignored: {err}')
            if self.settings.control_rate <= 0.0:
                self._act(self.supervisor.decide(now_s))
            return
        stamp_s = stamp_to_ns(msg.header.stamp) * 1e-9
        twist = msg.twist.twist
        measured = Command(twist.linear.x, twist.angular.z)
        if not self.supervisor.odometry(pose, stamp_s=stamp_s, received_s=now_s, twist=measured):
            self._log_throttled(
                'stale_stamp',
                f'odometry with a stamp at or before the last one ignored '
                f'({self.supervisor.ignored_stamps} so far)',
            )
            return
        if self.settings.control_rate <= 0.0:
            self._act(self.supervisor.decide(now_s))

    def _on_control_timer(self) -> None:
        self._act(self.supervisor.decide(self._now_s()))

    def _on_watchdog(self) -> None:
        out = self.supervisor.watchdog(self._now_s())
        if out is not None:
            self._act(out)

    # -- output -----------------------------------------------------------------------
    def _act(self, out: SupervisorOutput) -> None:
        if out.changed:
            if self.supervisor.placement != self._published_placement:
                self._publish_course()  # just anchored at the start pose: before the status
            self._publish_status(out.status, out.reason)
            if out.status in (Status.STOPPED, Status.ABORTED):
                # One line per kind of stop (the text before the first ':'), throttled: a
                # stream that flips between good and bad odometry must not log per message.
                kind = out.reason.split(':', 1)[0]
                self._log_throttled(f'stop:{kind}', f'stopping the robot: {out.reason}')
            elif out.status is Status.COMPLETE:
                self.get_logger().info('course complete: robot stopped')
        if out.status is Status.WAITING:
            return  # nothing was commanded yet: nothing to stop (a stop follows any change)
        if out.status is not Status.RUNNING and out.changed:
            self._send_stop()
            return
        self._publish_command(out.command)
        if out.diagnostics is not None and self._diagnostics_due():
            self._publish_diagnostics(out.diagnostics)

    def _diagnostics_due(self) -> bool:
        """Whether this command's diagnostics go out (at most ``diagnostics_rate`` Hz).

        Steady time is cut into slots of 1 / ``diagnostics_rate`` s and the first command in
        each slot publishes: odometry at or below the rate publishes every time, 1 kHz
        odometry at the default 50 Hz pays three more publishes once in 20 messages.
        """
        rate = self.settings.diagnostics_rate
        if rate <= 0.0:
            return True
        slot = int(self._now_s() * rate)
        if slot == self._diagnostics_slot:
            return False
        self._diagnostics_slot = slot
        return True

    def _publish_diagnostics(self, diag: Diagnostics) -> None:
        e = diag.errors
        self._errors_pub.publish(
            Float64MultiArray(
                data=[
                    e.dist_err_line,
                    e.theta_far,
                    e.theta_near,
                    e.theta_lookahead,
                    e.dist_err_target,
                    float(diag.segment),
                    diag.unsaturated_angular_vel,
                ]
            )
        )
        self._rules_pub.publish(Int32MultiArray(data=list(diag.fired_rules)))
        point = PointStamped()
        point.header.frame_id = self.settings.odom_frame_id
        point.header.stamp = self.get_clock().now().to_msg()
        point.point.x, point.point.y = diag.aim_point
        self._aim_pub.publish(point)

    def _publish_command(self, command: Command) -> None:
        if not (math.isfinite(command.linear_vel) and math.isfinite(command.angular_vel)):
            command = STOP_COMMAND  # the supervisor already guarantees this; never send NaN
        msg: Twist | TwistStamped
        if self.settings.cmd_vel_stamped:
            msg = command_to_twist_stamped(
                command,
                stamp=self._stamp_now(self._cmd_stamped_msg.header.stamp),
                frame_id=self.settings.base_frame_id,
                into=self._cmd_stamped_msg,
            )
        else:
            msg = command_to_twist(command, into=self._cmd_msg)
        self._cmd_pub.publish(msg)
        self.commands_published += 1

    def _send_stop(self) -> None:
        for _ in range(STOP_REPEATS):
            self._publish_command(STOP_COMMAND)

    def _publish_course(self) -> None:
        """Publish the course as the law tracks it (nothing while it waits to be placed)."""
        waypoints = self.supervisor.placed_waypoints
        self._published_placement = self.supervisor.placement
        if waypoints is None:
            return
        self._path_pub.publish(
            waypoints_to_path(
                waypoints,
                frame_id=self.settings.odom_frame_id,
                stamp=self.get_clock().now().to_msg(),
            )
        )

    def _publish_status(self, status: Status, reason: str) -> None:
        self._status = status
        self._status_pub.publish(
            String(
                data=json.dumps(
                    {
                        'state': status.value,
                        'reason': reason,
                        'law': self.settings.law,
                        'course': self.course.name,
                        'commands_published': self.commands_published,
                        'odometry_received': self.odometry_received,
                        **self._field_status(),
                    }
                )
            )
        )

    def _field_status(self) -> dict[str, object]:
        """The anchoring and dry-run part of the status (read back by ``hrbr-nav score``)."""
        placement = self.supervisor.placement
        return {
            'course_frame': self.settings.course_frame,
            'placement': None if placement is None else pose_to_mapping(placement),
            'dry_run': self.settings.dry_run,
        }

    def shutdown(self, reason: str) -> None:
        """Stop the robot and publish the final status (call before the context goes)."""
        self._send_stop()
        self._publish_status(Status.STOPPED, reason)
        self.get_logger().info(
            f'{reason}: {self.commands_published} commands published, '
            f'{self.odometry_received} odometry messages received'
        )
        time.sleep(0.05)  # let the last messages leave before the context shuts down


def main(args: list[str] | None = None) -> int:
    """Run the controller node until SIGINT/SIGTERM; the robot is stopped on the way out."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node: ControllerNode | None = None
    code = 0
    reason = 'shutdown'
    try:
        with stop_on_signals():
            try:
                node = ControllerNode()
                spin(node)
            except StopRequested as stop:
                reason = f'stopped by {stop}'
            except HrbrFuzzyNavError as err:
                print(f'error: {err}', file=sys.stderr)
                code = 2
    finally:  # signals are ignored from here on: the stop always goes out
        if node is not None:
            node.shutdown(reason)
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def entry_point() -> None:
    """Console-script entry point."""
    sys.exit(main())
