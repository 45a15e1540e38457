"""The messages a bag is read for, and their conversion to metrics arrays (no rclpy).

The storage readers (:mod:`~hrbr_fuzzy_nav.evaluation.bag_reader`,
:mod:`~hrbr_fuzzy_nav.evaluation.mcap_recovery`) hand over a :class:`RawBag`: the serialized
messages of :data:`DECODED_TYPES` in log-time order. They are decoded here with the ROS 2 Jazzy
typestore's ``deserialize_cdr`` into the arrays handed to the one
:func:`hrbr_fuzzy_nav.metrics.score` (via :func:`~hrbr_fuzzy_nav.evaluation.bag_score.score_bag`):

* odometry (``nav_msgs/msg/Odometry``) → :class:`~hrbr_fuzzy_nav.metrics.Trajectory`:
  ``t_s = stamp_ns / 1e9`` from the header stamp (the log time when every header stamp is zero),
  ``x_m``, ``y_m`` the position in the odometry frame, ``yaw_rad`` from the orientation
  quaternion (:func:`~hrbr_fuzzy_nav.geometry.angles.quaternion_to_yaw`). Messages with a
  non-finite position or a quaternion that cannot be normalised are dropped, with a warning.
* commands (``geometry_msgs/msg/Twist`` → log time; ``geometry_msgs/msg/TwistStamped`` → header
  stamp, or log time when every stamp is zero) → :class:`~hrbr_fuzzy_nav.metrics.CommandLog`
  of ``linear.x`` [m/s] and ``angular.z`` [rad/s].
* the controller's status (``std_msgs/msg/String`` holding JSON, any String topic whose
  messages parse as such) → :attr:`~hrbr_fuzzy_nav.evaluation.bag_reader.BagData.placement`
  (the course's placement with ``course_frame: start_pose``, issue 12) and
  :attr:`~hrbr_fuzzy_nav.evaluation.bag_reader.BagData.abort_reason` (a geofence abort).
  :func:`~hrbr_fuzzy_nav.evaluation.bag_score.score_bag` scores against the recorded placement
  unless told otherwise (:func:`~hrbr_fuzzy_nav.evaluation.bag_score.resolve_placement`), so a
  bag scores the same without being told it again.

The message classes are seen through Protocols of the fields read, so that the decoding is
type-checked without the ROS message packages.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import json
import math
import struct
from typing import TYPE_CHECKING, Literal, Protocol, cast

import numpy as np
from rosbags.serde import SerdeError
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.errors import BagError, BagInputError
from hrbr_fuzzy_nav.geometry.angles import quaternion_to_yaw
from hrbr_fuzzy_nav.geometry.placement import pose_from_mapping
from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from pathlib import Path

    from hrbr_fuzzy_nav.types import FloatArray, Pose2D

__all__ = [
    'COMMAND_TYPES',
    'DECODED_TYPES',
    'NS_PER_S',
    'ODOMETRY_TYPE',
    'PATH_TYPE',
    'STRING_TYPE',
    'TWIST_STAMPED_TYPE',
    'TWIST_TYPE',
    'RawBag',
    'controller_status',
    'decode_commands',
    'decode_course',
    'decode_odometry',
]

ODOMETRY_TYPE = 'nav_msgs/msg/Odometry'
TWIST_TYPE = 'geometry_msgs/msg/Twist'
TWIST_STAMPED_TYPE = 'geometry_msgs/msg/TwistStamped'
COMMAND_TYPES = (TWIST_TYPE, TWIST_STAMPED_TYPE)
"""Message types accepted as the command topic."""
PATH_TYPE = 'nav_msgs/msg/Path'
"""The controller's ``~/course`` (latched): the waypoints it tracked."""
STRING_TYPE = 'std_msgs/msg/String'
"""The controller's ``~/status`` (JSON text): its ``law`` names the law that drove."""
DECODED_TYPES = frozenset({ODOMETRY_TYPE, PATH_TYPE, STRING_TYPE, *COMMAND_TYPES})
"""The message types whose messages the storage readers keep for decoding."""
NS_PER_S = 1e9
_MIN_QUATERNION_NORM = 1e-9

_TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


class _Time(Protocol):
    sec: int
    nanosec: int


class _Header(Protocol):
    stamp: _Time


class _Vector3(Protocol):
    x: float
    y: float
    z: float


class _Quaternion(Protocol):
    x: float
    y: float
    z: float
    w: float


class _Pose(Protocol):
    position: _Vector3
    orientation: _Quaternion


class _PoseWithCovariance(Protocol):
    pose: _Pose


class _Twist(Protocol):
    linear: _Vector3
    angular: _Vector3


class _TwistWithCovariance(Protocol):
    twist: _Twist


class _Odometry(Protocol):
    header: _Header
    pose: _PoseWithCovariance
    twist: _TwistWithCovariance


class _TwistStamped(Protocol):
    header: _Header
    twist: _Twist


class _PoseStamped(Protocol):
    pose: _Pose


class _PathMsg(Protocol):
    poses: list[_PoseStamped]


class _StringMsg(Protocol):
    data: str


@dataclass
class RawBag:
    """Serialized messages of the decoded types, in log-time order, and what was seen.

    What the storage readers (:mod:`~hrbr_fuzzy_nav.evaluation.bag_storage`,
    :mod:`~hrbr_fuzzy_nav.evaluation.mcap_recovery`) hand to the decoding.
    """

    topics: dict[str, str] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    messages: list[tuple[str, int, bytes]] = field(default_factory=list)
    complete: bool = True
    bytes_read: int = 0
    bytes_total: int = 0
    warnings: list[str] = field(default_factory=list)


def _deserialize(path: Path, topic: str, index: int, data: bytes, msgtype: str) -> object:
    """Decode one CDR message with the Jazzy typestore."""
    try:
        return _TYPESTORE.deserialize_cdr(data, msgtype)
    except (SerdeError, IndexError, ValueError, struct.error) as err:
        msg = f'{path}: {topic}: message {index} cannot be decoded as {msgtype}: {err}'
        raise BagError(msg) from None


def _stamp_ns(header: _Header) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _seconds(stamps_ns: Sequence[int]) -> FloatArray:
    """Integer nanoseconds → float seconds, ``stamp_ns / 1e9``."""
    return np.asarray(stamps_ns, dtype=np.int64) / NS_PER_S


def decode_odometry(
    path: Path, topic: str, messages: Sequence[tuple[str, int, bytes]]
) -> tuple[Trajectory, Literal['header', 'log'], list[str], FloatArray, FloatArray]:
    """Odometry messages → Trajectory, each kept sample's log time [s] and twist (v, ω)."""
    header_ns: list[int] = []
    log_ns: list[int] = []
    values: list[tuple[float, float, float, float, float, float]] = []
    twists: list[tuple[float, float]] = []
    n_dropped = 0
    index = 0
    for msg_topic, log_time, data in messages:
        if msg_topic != topic:
            continue
        odom = cast('_Odometry', _deserialize(path, topic, index, data, ODOMETRY_TYPE))
        index += 1
        position = odom.pose.pose.position
        q = odom.pose.pose.orientation
        row = (
            float(position.x),
            float(position.y),
            float(q.x),
            float(q.y),
            float(q.z),
            float(q.w),
        )
        norm = math.sqrt(row[2] ** 2 + row[3] ** 2 + row[4] ** 2 + row[5] ** 2)
        if not all(math.isfinite(v) for v in row) or norm < _MIN_QUATERNION_NORM:
            n_dropped += 1
            continue
        values.append(row)
        twist = odom.twist.twist
        twists.append((float(twist.linear.x), float(twist.angular.z)))
        header_ns.append(_stamp_ns(odom.header))
        log_ns.append(log_time)
    warnings = []
    if n_dropped:
        warnings.append(
            f'{path}: {topic}: dropped {n_dropped} of {index} odometry messages with a '
            'non-finite position or a quaternion that cannot be normalised'
        )
    time_source: Literal['header', 'log'] = 'header' if any(header_ns) else 'log'
    keep, n_stale = _in_time_order(header_ns if time_source == 'header' else log_ns)
    if n_stale:
        warnings.append(
            f'{path}: {topic}: dropped {n_stale} odometry messages stamped before the one '
            'received ahead of them (as the controller ignores them)'
        )
    if not keep:
        msg = f'{path}: topic {topic} holds no usable {ODOMETRY_TYPE} message ({index} read)'
        raise BagInputError(msg)
    stamps_ns = [header_ns[k] if time_source == 'header' else log_ns[k] for k in keep]
    table = np.asarray([values[k] for k in keep], dtype=np.float64).reshape(-1, 6)
    trajectory = Trajectory(
        t_s=_seconds(stamps_ns),
        x_m=np.ascontiguousarray(table[:, 0]),
        y_m=np.ascontiguousarray(table[:, 1]),
        yaw_rad=quaternion_to_yaw(table[:, 2], table[:, 3], table[:, 4], table[:, 5]),
    )
    twist_table = np.asarray([twists[k] for k in keep], dtype=np.float64).reshape(-1, 2)
    return trajectory, time_source, warnings, _seconds([log_ns[k] for k in keep]), twist_table


def _in_time_order(stamps_ns: Sequence[int]) -> tuple[list[int], int]:
    """Indices of the stamps not before any stamp kept ahead of them; the count of the rest."""
    keep: list[int] = []
    latest = -1
    for k, stamp_ns in enumerate(stamps_ns):
        if stamp_ns >= latest:
            keep.append(k)
            latest = stamp_ns
    return keep, len(stamps_ns) - len(keep)


def decode_commands(
    path: Path, topic: str, msgtype: str, messages: Sequence[tuple[str, int, bytes]]
) -> tuple[CommandLog | None, list[str], bool]:
    """Twist / TwistStamped messages → CommandLog (and whether its times are log times)."""
    stamps_ns: list[int] = []
    log_ns: list[int] = []
    linear: list[float] = []
    angular: list[float] = []
    n_dropped = 0
    index = 0
    for msg_topic, log_time, data in messages:
        if msg_topic != topic:
            continue
        decoded = _deserialize(path, topic, index, data, msgtype)
        index += 1
        if msgtype == TWIST_STAMPED_TYPE:
            stamped = cast('_TwistStamped', decoded)
            twist = stamped.twist
            stamp_ns = _stamp_ns(stamped.header)
        else:
            twist = cast('_Twist', decoded)
            stamp_ns = 0
        linear_vel, angular_vel = float(twist.linear.x), float(twist.angular.z)
        if not (math.isfinite(linear_vel) and math.isfinite(angular_vel)):
            n_dropped += 1
            continue
        stamps_ns.append(stamp_ns)
        log_ns.append(log_time)
        linear.append(linear_vel)
        angular.append(angular_vel)
    warnings = []
    if n_dropped:
        warnings.append(f'{path}: {topic}: dropped {n_dropped} of {index} non-finite commands')
    times_ns = stamps_ns if any(stamps_ns) else log_ns
    keep, n_stale = _in_time_order(times_ns)
    if n_stale:
        warnings.append(
            f'{path}: {topic}: dropped {n_stale} commands stamped before the one received '
            'ahead of them'
        )
    if not keep:
        warnings.append(f'{path}: {topic}: no command message; no command metrics')
        return None, warnings, False
    commands = CommandLog(
        t_s=_seconds([times_ns[k] for k in keep]),
        linear_vel=np.asarray([linear[k] for k in keep], dtype=np.float64),
        angular_vel=np.asarray([angular[k] for k in keep], dtype=np.float64),
    )
    return commands, warnings, not any(stamps_ns)


def decode_course(
    path: Path, topics: Mapping[str, str], messages: Sequence[tuple[str, int, bytes]]
) -> tuple[str | None, FloatArray | None]:
    """The last nav_msgs/Path of the only Path topic (the controller's ``~/course``)."""
    paths = sorted(t for t, msgtype in topics.items() if msgtype == PATH_TYPE)
    if len(paths) != 1:
        return None, None
    topic = paths[0]
    last = [data for msg_topic, _, data in messages if msg_topic == topic]
    if not last:
        return topic, None
    decoded = cast('_PathMsg', _deserialize(path, topic, len(last) - 1, last[-1], PATH_TYPE))
    points = np.asarray(
        [(p.pose.position.x, p.pose.position.y) for p in decoded.poses], dtype=np.float64
    ).reshape(-1, 2)
    return topic, points


def controller_status(
    path: Path, raw: RawBag
) -> tuple[str | None, str | None, Pose2D | None, str]:
    """Read the controller's recorded status JSON (std_msgs/String on ``.../status``).

    Returns:
        The law that drove, the course frame, the last placement and an abort reason.
    """
    law: str | None = None
    course_frame: str | None = None
    placement: Pose2D | None = None
    abort_reason = ''
    for index, (topic, _, data) in enumerate(raw.messages):
        if raw.topics.get(topic) != STRING_TYPE or not topic.endswith('/status'):
            continue
        text = cast('_StringMsg', _deserialize(path, topic, index, data, STRING_TYPE)).data
        try:
            status = json.loads(text)
        except ValueError:
            continue
        if not isinstance(status, dict) or 'state' not in status:
            continue
        named = status.get('law')
        if isinstance(named, str) and named:
            law = named
        frame = status.get('course_frame')
        if isinstance(frame, str):
            course_frame = frame
        placed = pose_from_mapping(status.get('placement'))
        if placed is not None:
            placement = placed
        if status['state'] == 'aborted' and not abort_reason:
            abort_reason = str(status.get('reason', 'aborted'))
    return law, course_frame, placement, abort_reason
