"""Builders for the bag tests: messages serialized with the rosbags Jazzy typestore."""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from pathlib import Path

    from rosbags.typesys.store import Typestore

    from hrbr_fuzzy_nav.types import FloatArray

TYPESTORE: Typestore = get_typestore(Stores.ROS2_JAZZY)
ODOMETRY = 'nav_msgs/msg/Odometry'
TWIST = 'geometry_msgs/msg/Twist'
TWIST_STAMPED = 'geometry_msgs/msg/TwistStamped'
PATH = 'nav_msgs/msg/Path'
COURSE_TOPIC = '/hrbr_controller/course'


def _t(name: str) -> type:
    return TYPESTORE.types[name]


def stamp(stamp_ns: int) -> object:
    """builtin_interfaces/Time for ``stamp_ns``."""
    return _t('builtin_interfaces/msg/Time')(sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)


def odometry_cdr(
    *, stamp_ns: int, x_m: float, y_m: float, quaternion_xyzw: tuple[float, float, float, float]
) -> bytes:
    """Serialize a nav_msgs/Odometry with the given pose."""
    qx, qy, qz, qw = quaternion_xyzw
    msg = _t(ODOMETRY)(
        header=_t('std_msgs/msg/Header')(stamp=stamp(stamp_ns), frame_id='odom'),
        child_frame_id='base_link',
        pose=_t('geometry_msgs/msg/PoseWithCovariance')(
            pose=_t('geometry_msgs/msg/Pose')(
                position=_t('geometry_msgs/msg/Point')(x=x_m, y=y_m, z=0.0),
                orientation=_t('geometry_msgs/msg/Quaternion')(x=qx, y=qy, z=qz, w=qw),
            ),
            covariance=np.zeros(36),
        ),
        twist=_t('geometry_msgs/msg/TwistWithCovariance')(
            twist=twist_msg(0.0, 0.0), covariance=np.zeros(36)
        ),
    )
    return bytes(TYPESTORE.serialize_cdr(msg, ODOMETRY))


def path_cdr(waypoints: Sequence[tuple[float, float]]) -> bytes:
    """Serialize a nav_msgs/Path through ``waypoints`` (as the controller's ``~/course``)."""
    header = _t('std_msgs/msg/Header')(stamp=stamp(0), frame_id='odom')
    poses = [
        _t('geometry_msgs/msg/PoseStamped')(
            header=header,
            pose=_t('geometry_msgs/msg/Pose')(
                position=_t('geometry_msgs/msg/Point')(x=float(x), y=float(y), z=0.0),
                orientation=_t('geometry_msgs/msg/Quaternion')(x=0.0, y=0.0, z=0.0, w=1.0),
            ),
        )
        for x, y in waypoints
    ]
    return bytes(TYPESTORE.serialize_cdr(_t(PATH)(header=header, poses=poses), PATH))


def twist_msg(linear_vel: float, angular_vel: float) -> object:
    """geometry_msgs/Twist with forward speed and yaw rate."""
    vector3 = _t('geometry_msgs/msg/Vector3')
    return _t(TWIST)(
        linear=vector3(x=linear_vel, y=0.0, z=0.0), angular=vector3(x=0.0, y=0.0, z=angular_vel)
    )


def twist_cdr(linear_vel: float, angular_vel: float) -> bytes:
    """Serialize a geometry_msgs/Twist."""
    return bytes(TYPESTORE.serialize_cdr(twist_msg(linear_vel, angular_vel), TWIST))


def twist_stamped_cdr(stamp_ns: int, linear_vel: float, angular_vel: float) -> bytes:
    """Serialize a geometry_msgs/TwistStamped."""
    msg = _t(TWIST_STAMPED)(
        header=_t('std_msgs/msg/Header')(stamp=stamp(stamp_ns), frame_id='base_link'),
        twist=twist_msg(linear_vel, angular_vel),
    )
    return bytes(TYPESTORE.serialize_cdr(msg, TWIST_STAMPED))


def yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of a pure yaw rotation."""
    return (0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0))


@dataclass(frozen=True)
class RecordedRun:
    """What :func:`record_run` wrote: integer stamps and the poses and commands."""

    path: Path
    stamp_ns: npt.NDArray[np.int64]
    x_m: FloatArray
    y_m: FloatArray
    yaw_rad: FloatArray
    cmd_stamp_ns: npt.NDArray[np.int64]
    linear_vel: FloatArray
    angular_vel: FloatArray


def record_run(
    path: Path,
    *,
    n_odom: int = 200,
    odom_topic: str = '/odom',
    cmd_topic: str | None = '/cmd_vel',
    cmd_type: str = TWIST,
    header_stamps: bool = True,
    extra_topics: Mapping[str, str] | None = None,
    t0_ns: int = 1_700_000_000_123_456_789,
    course_waypoints: Sequence[tuple[float, float]] | None = None,
) -> RecordedRun:
    """Record a drive along y = 0.1 x with a yaw that wraps past ±π; 50 Hz odometry.

    With ``header_stamps`` False the odometry header stamps are zero (log time only). With
    ``course_waypoints`` the controller's course is recorded first on :data:`COURSE_TOPIC`.
    """
    dt_ns = 20_000_000
    stamp_ns = t0_ns + dt_ns * np.arange(n_odom, dtype=np.int64)
    x_m = 0.04 * np.arange(n_odom, dtype=np.float64)
    y_m = 0.1 * x_m
    # Heading sweeps from 3.0 rad to beyond π, so wrapping is exercised.
    yaw_rad = np.array(
        [math.remainder(3.0 + 0.01 * k, 2.0 * math.pi) for k in range(n_odom)], dtype=np.float64
    )
    cmd_stamp_ns = stamp_ns[::2] + 1_000_000
    linear_vel = 2.0 + 0.001 * np.arange(cmd_stamp_ns.size, dtype=np.float64)
    angular_vel = np.linspace(-4.0, 4.0, cmd_stamp_ns.size)
    topics = {odom_topic: ODOMETRY}
    if cmd_topic is not None:
        topics[cmd_topic] = cmd_type
    topics.update(extra_topics or {})
    if course_waypoints is not None:
        topics[COURSE_TOPIC] = PATH
    with BagRecorder(path, topics=topics) as recorder:
        if course_waypoints is not None:
            recorder.write(COURSE_TOPIC, t0_ns - 1_000_000, path_cdr(course_waypoints))
        k_cmd = 0
        for k in range(n_odom):
            while (
                cmd_topic is not None
                and k_cmd < cmd_stamp_ns.size
                and cmd_stamp_ns[k_cmd] < stamp_ns[k]
            ):
                data = (
                    twist_cdr(linear_vel[k_cmd], angular_vel[k_cmd])
                    if cmd_type == TWIST
                    else twist_stamped_cdr(
                        int(cmd_stamp_ns[k_cmd]), linear_vel[k_cmd], angular_vel[k_cmd]
                    )
                )
                recorder.write(cmd_topic, int(cmd_stamp_ns[k_cmd]), data)
                k_cmd += 1
            recorder.write(
                odom_topic,
                int(stamp_ns[k]) + 500_000,  # received 0.5 ms after the stamp
                odometry_cdr(
                    stamp_ns=int(stamp_ns[k]) if header_stamps else 0,
                    x_m=float(x_m[k]),
                    y_m=float(y_m[k]),
                    quaternion_xyzw=yaw_quaternion(float(yaw_rad[k])),
                ),
            )
        cmd_stamp_ns = cmd_stamp_ns[:k_cmd]
    return RecordedRun(
        path=path,
        stamp_ns=stamp_ns if header_stamps else stamp_ns + 500_000,
        x_m=x_m,
        y_m=y_m,
        yaw_rad=yaw_rad,
        cmd_stamp_ns=cmd_stamp_ns,
        linear_vel=linear_vel[:k_cmd],
        angular_vel=angular_vel[:k_cmd],
    )
