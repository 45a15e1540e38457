"""Conversions between ROS 2 messages and the core's records (message types only, no rclpy).

Frames and signs follow REP-103/105: the odometry pose is ``base_link`` in ``odom`` (x forward,
y left, z up, yaw counter-clockwise from +x); the odometry twist and the velocity command are
expressed in the body frame ``base_link``. Times are integer nanoseconds (``stamp_ns``) in the
core and ``builtin_interfaces/Time`` on the wire.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Protocol

from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry, Path

from hrbr_fuzzy_nav.errors import ControlError
from hrbr_fuzzy_nav.geometry.angles import quaternion_to_yaw
from hrbr_fuzzy_nav.types import Command, Pose2D

if TYPE_CHECKING:
    from collections.abc import Iterable

    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'OdometryState',
    'command_to_twist',
    'command_to_twist_stamped',
    'ns_to_stamp',
    'odometry_to_pose2d',
    'stamp_to_ns',
    'twist_to_command',
    'vehicle_state_to_odometry',
    'waypoints_to_path',
]

_NS_PER_S = 1_000_000_000
_MIN_QUATERNION_NORM = 1e-9
_COVARIANCE_SIZE = 36


class OdometryState(Protocol):
    """What :func:`vehicle_state_to_odometry` reads from a state (``sim_jackal.VehicleState``).

    A structural type, so that this foundation module imports nothing from the simulator that
    uses it (``test/unit/test_layers.py``).
    """

    @property
    def x_m(self) -> float:
        """Position x in ``odom`` [m]."""

    @property
    def y_m(self) -> float:
        """Position y in ``odom`` [m]."""

    @property
    def z_m(self) -> float:
        """Height of the body frame [m]."""

    @property
    def roll_rad(self) -> float:
        """Roll [rad]."""

    @property
    def pitch_rad(self) -> float:
        """Pitch [rad]."""

    @property
    def yaw_rad(self) -> float:
        """Heading [rad]."""

    @property
    def v_mps(self) -> float:
        """Forward speed in the body frame [m/s]."""

    @property
    def v_lateral_mps(self) -> float:
        """Leftward speed in the body frame [m/s]."""

    @property
    def omega_radps(self) -> float:
        """Yaw rate [rad/s]."""


def ns_to_stamp(stamp_ns: int) -> Time:
    """Integer nanoseconds → ``builtin_interfaces/Time`` (``sec``, ``nanosec`` in [0, 1e9)).

    Args:
        stamp_ns: time [ns], ≥ 0 (a ROS time cannot be negative).

    Returns:
        The message.

    Raises:
        ValueError: ``stamp_ns`` is negative or does not fit the message's int32 seconds.
    """
    stamp_ns = int(stamp_ns)
    sec, nanosec = divmod(stamp_ns, _NS_PER_S)
    if stamp_ns < 0 or sec >= 2**31:
        msg = f'stamp_ns must be in [0, 2**31 s), got {stamp_ns}'
        raise ValueError(msg)
    return Time(sec=sec, nanosec=nanosec)


def stamp_to_ns(stamp: Time) -> int:
    """``builtin_interfaces/Time`` → integer nanoseconds, exactly."""
    return int(stamp.sec) * _NS_PER_S + int(stamp.nanosec)


def odometry_to_pose2d(msg: Odometry) -> Pose2D:
    """The planar pose of a ``nav_msgs/Odometry`` message.

    The yaw is taken from the orientation quaternion (z-y-x Euler yaw; the quaternion need not
    be unit-norm, as long as it can be normalised).

    Args:
        msg: the odometry (pose of ``child_frame_id`` in ``header.frame_id``).

    Returns:
        x, y [m] and yaw [rad] in (−π, π].

    Raises:
        ControlError: the position or the quaternion is not finite, or the quaternion is
            (nearly) zero; the message gives the values.
    """
    position = msg.pose.pose.position
    q = msg.pose.pose.orientation
    x_m, y_m = float(position.x), float(position.y)
    qx, qy, qz, qw = float(q.x), float(q.y), float(q.z), float(q.w)
    if not (math.isfinite(x_m) and math.isfinite(y_m)):
        text = f'odometry position is not finite: x={x_m!r}, y={y_m!r}'
        raise ControlError(text)
    norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if not math.isfinite(norm) or norm < _MIN_QUATERNION_NORM:
        text = (
            'odometry orientation cannot be normalised: quaternion '
            f'(x={qx!r}, y={qy!r}, z={qz!r}, w={qw!r})'
        )
        raise ControlError(text)
    yaw_rad = quaternion_to_yaw(qx, qy, qz, qw)
    if yaw_rad == -math.pi:  # atan2 may return −π; the project's range is (−π, π]
        yaw_rad = math.pi
    return Pose2D(x=x_m, y=y_m, yaw=yaw_rad)


def command_to_twist(cmd: Command, *, into: Twist | None = None) -> Twist:
    """A velocity command → ``geometry_msgs/Twist`` (``linear.x``, ``angular.z``; rest zero).

    Args:
        cmd: the command.
        into: a message to fill in place and return instead of a new one (a publisher sends a
            copy, so one message can carry every command); its other fields are left as they
            are (zero, if only this function ever wrote it).
    """
    twist = Twist() if into is None else into
    twist.linear.x = float(cmd.linear_vel)
    twist.angular.z = float(cmd.angular_vel)
    return twist


def command_to_twist_stamped(
    cmd: Command, *, stamp: Time, frame_id: str = 'base_link', into: TwistStamped | None = None
) -> TwistStamped:
    """A velocity command → ``geometry_msgs/TwistStamped`` (what a Jazzy Jackal subscribes to).

    Args:
        cmd: the command.
        stamp: the header stamp (``node.get_clock().now().to_msg()``, or :func:`ns_to_stamp`).
        frame_id: the header frame (the body frame the command is expressed in).
        into: a message to fill in place and return instead of a new one (as for
            :func:`command_to_twist`).

    Returns:
        The message.
    """
    msg = TwistStamped() if into is None else into
    msg.header.stamp = stamp
    if msg.header.frame_id != frame_id:
        msg.header.frame_id = frame_id
    command_to_twist(cmd, into=msg.twist)
    return msg


def twist_to_command(msg: Twist | TwistStamped) -> Command:
    """``geometry_msgs/Twist`` or ``TwistStamped`` → command (``linear.x``, ``angular.z``)."""
    twist = msg.twist if isinstance(msg, TwistStamped) else msg
    return Command(linear_vel=float(twist.linear.x), angular_vel=float(twist.angular.z))


def _rpy_to_quaternion(
    roll_rad: float, pitch_rad: float, yaw_rad: float
) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103 fixed axes)."""
    cr, sr = math.cos(roll_rad / 2.0), math.sin(roll_rad / 2.0)
    cp, sp = math.cos(pitch_rad / 2.0), math.sin(pitch_rad / 2.0)
    cy, sy = math.cos(yaw_rad / 2.0), math.sin(yaw_rad / 2.0)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def _covariance(values: Iterable[float] | None, name: str) -> list[float]:
    if values is None:
        return [0.0] * _COVARIANCE_SIZE
    result = [float(v) for v in values]
    if len(result) != _COVARIANCE_SIZE:
        msg = f'{name} must hold 36 values (row-major 6x6), got {len(result)}'
        raise ValueError(msg)
    return result


def vehicle_state_to_odometry(
    state: OdometryState,
    *,
    stamp_ns: int,
    frame_id: str = 'odom',
    child_frame_id: str = 'base_link',
    pose_covariance: Iterable[float] | None = None,
    twist_covariance: Iterable[float] | None = None,
) -> Odometry:
    """A simulator state → ``nav_msgs/Odometry`` (REP-105: ``base_link`` in ``odom``).

    Pose: position (x_m, y_m, z_m) and the orientation of roll, pitch, yaw. Twist, in the body
    frame ``child_frame_id`` as nav_msgs/Odometry specifies: ``linear.x`` = v_mps,
    ``linear.y`` = v_lateral_mps, ``angular.z`` = omega_radps (roll and pitch rates are not in
    the state and are left zero).

    Args:
        state: the vehicle state (a ``sim_jackal.VehicleState``, or anything with its fields).
        stamp_ns: the header stamp [ns] (the simulated time when the node owns the clock).
        frame_id: the odometry frame.
        child_frame_id: the body frame.
        pose_covariance: 36 values, row-major 6x6 over (x, y, z, roll, pitch, yaw); zeros if
            None.
        twist_covariance: 36 values, as ``pose_covariance``; zeros if None.

    Returns:
        The message.

    Raises:
        ValueError: a covariance does not hold 36 values, or ``stamp_ns`` is negative.
    """
    msg = Odometry()
    msg.header.stamp = ns_to_stamp(stamp_ns)
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    pose = msg.pose.pose
    pose.position.x = float(state.x_m)
    pose.position.y = float(state.y_m)
    pose.position.z = float(state.z_m)
    qx, qy, qz, qw = _rpy_to_quaternion(state.roll_rad, state.pitch_rad, state.yaw_rad)
    pose.orientation.x, pose.orientation.y = qx, qy
    pose.orientation.z, pose.orientation.w = qz, qw
    msg.pose.covariance = _covariance(pose_covariance, 'pose_covariance')
    twist = msg.twist.twist
    twist.linear.x = float(state.v_mps)
    twist.linear.y = float(state.v_lateral_mps)
    twist.angular.z = float(state.omega_radps)
    msg.twist.covariance = _covariance(twist_covariance, 'twist_covariance')
    return msg


def waypoints_to_path(waypoints: FloatArray, *, frame_id: str, stamp: Time) -> Path:
    """Course waypoints (shape (N, 2) [m]) → ``nav_msgs/Path``, each pose facing its segment.

    Args:
        waypoints: the course.
        frame_id: the frame of the path and of every pose (``odom``).
        stamp: the header stamp of the path and its poses.

    Returns:
        The message; the last pose keeps the heading of the last segment.
    """
    path = Path()
    path.header.frame_id = frame_id
    path.header.stamp = stamp
    count = len(waypoints)
    for i in range(count):
        j = min(i, count - 2) if count > 1 else 0
        dx = float(waypoints[j + 1][0] - waypoints[j][0]) if count > 1 else 1.0
        dy = float(waypoints[j + 1][1] - waypoints[j][1]) if count > 1 else 0.0
        yaw = math.atan2(dy, dx)
        pose = PoseStamped()
        pose.header.frame_id = frame_id
        pose.header.stamp = stamp
        pose.pose.position.x = float(waypoints[i][0])
        pose.pose.position.y = float(waypoints[i][1])
        pose.pose.orientation.z = math.sin(yaw / 2.0)
        pose.pose.orientation.w = math.cos(yaw / 2.0)
        path.poses.append(pose)
    return path
