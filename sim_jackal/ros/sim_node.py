"""``jackal_sim``: the headless Jackal simulator as a ROS 2 node.

Owns simulated time: it advances the vehicle model in fixed odometry periods, publishes
``odometry/filtered`` (nav_msgs/Odometry) and ``/clock`` (rosgraph_msgs/Clock) after each,
and applies the latest ``cmd_vel`` (geometry_msgs/Twist, or TwistStamped with
``cmd_vel_stamped``) through :class:`~sim_jackal.command_gate.CommandGate`.

Pacing: ``real_time_factor`` 1.0 runs at wall-clock speed, larger is faster, 0 is as fast as
possible. With ``lockstep`` the simulator waits, after each odometry message, for the next
command (up to ``lockstep_timeout`` of wall time) before advancing, so a closed loop across
processes is deterministic and independent of machine load. ``~/reset`` (std_srvs/Trigger) puts
the robot back at its start pose at time 0.
"""

from __future__ import annotations

import math
import sys
import time
from typing import TYPE_CHECKING, Any

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from hrbr_fuzzy_nav.errors import HrbrFuzzyNavError, InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.ros.conversions import (
    ns_to_stamp,
    twist_to_command,
    vehicle_state_to_odometry,
)
from hrbr_fuzzy_nav.ros.parameters import check_parameters, declare_settings, parameter_values
from hrbr_fuzzy_nav.ros.spin import StopRequested, raise_if_stop_requested, stop_on_signals
from hrbr_fuzzy_nav.types import Pose2D
from sim_jackal.command_gate import CommandGate
from sim_jackal.errors import SimJackalError
from sim_jackal.settings import SIM_SETTINGS_SCHEMA
from sim_jackal.vehicles import make_vehicle

if TYPE_CHECKING:
    from rclpy.parameter import Parameter

__all__ = ['SimNode', 'main']


ODOMETRY_COVARIANCE: tuple[float, ...] = tuple(
    1e-6 if row == col else 0.0 for row in range(6) for col in range(6)
)
"""The simulator's odometry is exact; a small diagonal (1 mm, 1 mrad standard deviation) keeps
consumers that invert the covariance (an EKF) finite."""


class SimNode(Node):
    """The simulator node (module docstring)."""

    def __init__(self) -> None:
        super().__init__('jackal_sim')
        declare_settings(self, SIM_SETTINGS_SCHEMA)
        values = parameter_values(self, SIM_SETTINGS_SCHEMA)
        self.values = values
        dt = float(values['dt'])
        self.vehicle = make_vehicle(
            str(values['model']),
            delay_s=float(values['delay']) if float(values['delay']) >= 0.0 else None,
            dt_s=dt if dt > 0.0 else None,
            config_path=str(values['vehicle_config']) or None,
        )
        self.gate = CommandGate(cmd_timeout_s=float(values['cmd_timeout']))
        try:
            self.start_pose = self._start_pose(values)
        except InputError as err:
            msg = f'course: {err}'
            raise type(err)(msg) from None
        self.period_s = 1.0 / float(values['odom_rate'])
        self.odometry_published = 0
        self.commands_received = 0
        self._last_warn_s: dict[str, float] = {}
        stamped = bool(values['cmd_vel_stamped'])
        self._cmd_sub = self.create_subscription(
            TwistStamped if stamped else Twist,
            'cmd_vel',
            self._on_command,
            100,
        )
        self._odom_pub = self.create_publisher(Odometry, 'odometry/filtered', 100)
        self._clock_pub = self.create_publisher(Clock, '/clock', 10)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self._reset_requested = True
        self.get_logger().info(
            f'{self.vehicle.name} model, odometry at {1.0 / self.period_s:g} Hz, '
            f'real-time factor {values["real_time_factor"]}, lockstep {values["lockstep"]}, '
            f'vehicle config {values["vehicle_config"] or "shipped"}'
        )

    # -- parameters -------------------------------------------------------------------
    def _start_pose(self, values: dict[str, Any]) -> Pose2D:

        course = str(values['course'])
        if course:
            return load_course(course).start
        return Pose2D(
            float(values['initial_x']),
            float(values['initial_y']),
            float(values['initial_yaw']),
        )

    def _validate_parameters(self, parameters: list[Parameter]) -> SetParametersResult:

        values = dict(self.values)
        values.update({p.name: p.value for p in parameters})
        try:
            check_parameters(parameters, SIM_SETTINGS_SCHEMA)
        except HrbrFuzzyNavError as err:
            return SetParametersResult(successful=False, reason=str(err))
        try:
            start = self._start_pose(values)
        except HrbrFuzzyNavError as err:
            return SetParametersResult(successful=False, reason=f'course: {err}')
        self.values = values
        self.start_pose = start
        self.gate.cmd_timeout_s = float(values['cmd_timeout'])
        return SetParametersResult(successful=True)

    # -- commands and services --------------------------------------------------------
    def _warn_throttled(self, key: str, text: str) -> None:
        now = time.monotonic()
        if now - self._last_warn_s.get(key, -math.inf) > 5.0:
            self._last_warn_s[key] = now
            self.get_logger().warning(text)

    def _on_command(self, msg: Twist | TwistStamped) -> None:
        self.commands_received += 1
        command = twist_to_command(msg)
        verdict = self.gate.offer(self.vehicle.state.t_s, command.linear_vel, command.angular_vel)
        if verdict.reason:
            self._warn_throttled('rejected' if not verdict.accepted else 'clamped', verdict.reason)

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:  # noqa: ARG002
        self._reset_requested = True
        response.success = True
        response.message = (
            f'reset to x={self.start_pose.x:.3f} y={self.start_pose.y:.3f} '
            f'yaw={self.start_pose.yaw:.3f}'
        )
        return response

    # -- simulation loop --------------------------------------------------------------
    def _publish_state(self) -> None:
        state = self.vehicle.state
        stamp_ns = round(state.t_s * 1e9)
        self._clock_pub.publish(Clock(clock=ns_to_stamp(stamp_ns)))
        self._odom_pub.publish(
            vehicle_state_to_odometry(
                state,
                stamp_ns=stamp_ns,
                frame_id=str(self.values['odom_frame_id']),
                child_frame_id=str(self.values['base_frame_id']),
                pose_covariance=ODOMETRY_COVARIANCE,
                twist_covariance=ODOMETRY_COVARIANCE,
            )
        )
        self.odometry_published += 1

    def _reset(self) -> None:
        pose = self.start_pose
        self.vehicle.reset(x_m=pose.x, y_m=pose.y, yaw_rad=pose.yaw)
        self.gate.reset()
        self._reset_requested = False
        self._wall_origin = time.monotonic()
        self._publish_state()

    def _wait_for_peers(self) -> None:
        wanted = int(self.values['wait_for_subscribers'])
        if wanted <= 0:
            return
        lockstep = bool(self.values['lockstep'])
        while rclpy.ok() and (
            self._odom_pub.get_subscription_count() < wanted
            or (lockstep and self._cmd_sub.get_publisher_count() < 1)
        ):
            raise_if_stop_requested()
            rclpy.spin_once(self, timeout_sec=0.01)
        settle = time.monotonic() + 0.5  # let the rest of the graph (evaluator ↔ controller) match
        while rclpy.ok() and time.monotonic() < settle:
            raise_if_stop_requested()
            rclpy.spin_once(self, timeout_sec=0.01)
        self.get_logger().info(f'{wanted} odometry subscriber(s) matched: starting')

    def run(self) -> None:
        """Step and publish until the context shuts down (or a signal interrupts)."""
        self._wait_for_peers()
        while rclpy.ok():
            raise_if_stop_requested()
            if self._reset_requested:
                self._reset()
            seen = self.commands_received
            if bool(self.values['lockstep']):
                deadline = time.monotonic() + float(self.values['lockstep_timeout'])
                while self.commands_received == seen and time.monotonic() < deadline:
                    raise_if_stop_requested()
                    rclpy.spin_once(self, timeout_sec=0.001)
                if self.commands_received == seen:
                    self._warn_throttled('lockstep', 'lockstep: no command in time, advancing')
            rclpy.spin_once(self, timeout_sec=0.0)
            if self._reset_requested:
                continue
            t_s = self.vehicle.state.t_s
            linear_vel, angular_vel = self.gate.command(t_s)
            state = self.vehicle.step(linear_vel, angular_vel, self.period_s)
            rtf = float(self.values['real_time_factor'])
            if rtf > 0.0:
                target = self._wall_origin + state.t_s / rtf
                while (remaining := target - time.monotonic()) > 0.0:
                    raise_if_stop_requested()
                    rclpy.spin_once(self, timeout_sec=min(remaining, 0.005))
            self._publish_state()


def main(args: list[str] | None = None) -> int:
    """Run the simulator until SIGINT/SIGTERM."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node: SimNode | None = None
    code = 0
    try:
        with stop_on_signals():
            try:
                node = SimNode()
                node.run()
            except StopRequested:
                pass
            except (HrbrFuzzyNavError, SimJackalError) as err:
                print(f'error: {err}', file=sys.stderr)
                code = 2
    finally:  # signals are ignored from here on
        if node is not None:
            time.sleep(0.1)  # let the last odometry reach reliable subscribers
            node.get_logger().info(
                f'{node.odometry_published} odometry messages published, '
                f'{node.commands_received} commands received'
            )
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def entry_point() -> None:
    """Console-script entry point."""
    sys.exit(main())
