"""Read odometry and commands back from a rosbag2 recording (no rclpy).

Accepts a rosbag2 directory (MCAP or SQLite 3 storage, as written by ``ros2 bag record`` or by
:class:`~hrbr_fuzzy_nav.evaluation.recorder.BagRecorder`) or a bare ``.mcap`` / ``.db3`` storage
file (:mod:`~hrbr_fuzzy_nav.evaluation.bag_storage`). The messages are decoded into metrics
arrays by :mod:`~hrbr_fuzzy_nav.evaluation.messages`; commands that carry only their log time
are put on the odometry's clock by :mod:`~hrbr_fuzzy_nav.evaluation.alignment`.

A recording cut off by a crash (an MCAP file without its summary section and footer, or a bag
directory whose ``metadata.yaml`` was never written) is read record by record up to its last
complete record (:mod:`~hrbr_fuzzy_nav.evaluation.mcap_recovery`); a record torn by the cut
(typically the last chunk) is dropped, and :attr:`BagData.warnings` says how many bytes and
messages were read.

Without a topic named, :func:`read_bag` reads the only Odometry topic and the only Twist /
TwistStamped topic of the bag.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from hrbr_fuzzy_nav.errors import BagInputError
from hrbr_fuzzy_nav.evaluation.alignment import to_odometry_clock
from hrbr_fuzzy_nav.evaluation.bag_storage import read_raw
from hrbr_fuzzy_nav.evaluation.messages import (
    COMMAND_TYPES,
    ODOMETRY_TYPE,
    controller_status,
    decode_commands,
    decode_course,
    decode_odometry,
)

if TYPE_CHECKING:
    from collections.abc import Mapping

    from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory
    from hrbr_fuzzy_nav.types import FloatArray, Pose2D

__all__ = ['BagData', 'read_bag']

CLOCK_TOPIC = '/clock'
"""A bag holding this topic was recorded in simulation: its clock is the simulated one."""


@dataclass(frozen=True, slots=True)
class BagData:
    """What :func:`read_bag` found in a bag.

    Attributes:
        path: the bag as given.
        trajectory: the odometry as metrics arrays (:mod:`~hrbr_fuzzy_nav.evaluation.messages`).
        commands: the command log, or None without a command topic.
        odom_topic: the odometry topic read.
        cmd_topic: the command topic read, or None.
        topics: every topic of the bag → its message type.
        counts: messages per topic in the part of the bag read.
        time_source: ``'header'`` (odometry header stamps) or ``'log'`` (receive times).
        complete: False when the recording was cut off (no MCAP summary, no metadata.yaml).
        bytes_read: bytes of storage read up to the last complete record.
        bytes_total: size of the storage file(s).
        warnings: one line per problem found (incomplete recording, dropped messages, ...).
        course_topic: the nav_msgs/Path topic of the controller's course, or None.
        course_waypoints: its last message's points, shape (N, 2) [m], or None.
        law: the law named by the controller's status (a topic ending in ``/status``), or None.
        course_frame: the controller's ``course_frame`` from its last status, or None.
        placement: the course's placement ``oMc`` from the controller's last status that has
            one (``course_frame: start_pose``), or None.
        abort_reason: the reason of a geofence abort (status ``aborted``), or ''.
        odom_linear_vel: the odometry's twist ``linear.x`` per trajectory sample [m/s].
        odom_angular_vel: the odometry's twist ``angular.z`` per trajectory sample [rad/s].
    """

    path: Path
    trajectory: Trajectory
    commands: CommandLog | None
    odom_topic: str
    cmd_topic: str | None
    topics: Mapping[str, str]
    counts: Mapping[str, int]
    time_source: Literal['header', 'log']
    complete: bool
    bytes_read: int
    bytes_total: int
    warnings: tuple[str, ...] = ()
    course_topic: str | None = None
    course_waypoints: FloatArray | None = None
    law: str | None = None
    course_frame: str | None = None
    placement: Pose2D | None = None
    abort_reason: str = ''
    odom_linear_vel: FloatArray | None = None
    odom_angular_vel: FloatArray | None = None

    def summary(self) -> dict[str, object]:
        """Return the JSON-ready description of the bag (no arrays)."""
        return {
            'bag': str(self.path),
            'odom_topic': self.odom_topic,
            'cmd_topic': self.cmd_topic,
            'topics': dict(self.topics),
            'counts': dict(self.counts),
            'odometry_samples': int(self.trajectory.t_s.size),
            'command_samples': 0 if self.commands is None else int(self.commands.t_s.size),
            'time_source': self.time_source,
            'complete': self.complete,
            'bytes_read': self.bytes_read,
            'bytes_total': self.bytes_total,
            'warnings': list(self.warnings),
            'course_topic': self.course_topic,
            'recorded_course_frame': self.course_frame,
            'aborted': bool(self.abort_reason),
            'abort_reason': self.abort_reason,
        }


def read_bag(
    path: Path | str, *, odom_topic: str | None = None, cmd_topic: str | None = None
) -> BagData:
    """Read the odometry (and commands) of a bag as metrics arrays.

    Args:
        path: a rosbag2 directory, or a bare ``.mcap`` or ``.db3`` storage file.
        odom_topic: the nav_msgs/msg/Odometry topic; None picks the only one in the bag.
        cmd_topic: the Twist / TwistStamped command topic; None picks the only one in the bag
            (none, or several with a warning, gives no command log).

    Returns:
        The arrays and a description of what was read.

    Raises:
        BagInputError: the path is missing or not a bag; no (or more than one, without
            ``odom_topic``) Odometry topic; a topic asked for is missing or of the wrong
            type; the odometry topic holds no usable message.
        BagError: the bag is damaged in a way that is not a cut-off end (corrupt chunk,
            undecodable message).
    """
    bag_path = Path(path)
    raw = read_raw(bag_path)
    try:
        odom = _choose_odom_topic(bag_path, raw.topics, odom_topic)
        cmd, cmd_warnings = _choose_cmd_topic(bag_path, raw.topics, cmd_topic)
        trajectory, time_source, odom_warnings, odom_log_s, twist = decode_odometry(
            bag_path, odom, raw.messages
        )
    except BagInputError as err:
        if raw.complete:
            raise
        msg = (
            f'{err}; the recording is incomplete (read {raw.bytes_read} of '
            f'{raw.bytes_total} bytes)'
        )
        raise BagInputError(msg) from None
    warnings = [*raw.warnings, *cmd_warnings]
    warnings.extend(odom_warnings)
    law, course_frame, placement, abort_reason = controller_status(bag_path, raw)
    commands: CommandLog | None = None
    if cmd is not None:
        commands, command_warnings, cmd_from_log = decode_commands(
            bag_path, cmd, raw.topics[cmd], raw.messages
        )
        warnings.extend(command_warnings)
        if commands is not None and cmd_from_log and time_source == 'header':
            commands = to_odometry_clock(
                commands, odom_log_s, trajectory.t_s, simulated=CLOCK_TOPIC in raw.topics
            )
    course_topic, course_waypoints = decode_course(bag_path, raw.topics, raw.messages)
    return BagData(
        path=bag_path,
        course_topic=course_topic,
        course_waypoints=course_waypoints,
        law=law,
        trajectory=trajectory,
        commands=commands,
        odom_topic=odom,
        cmd_topic=cmd if commands is not None else None,
        topics=dict(raw.topics),
        counts=dict(raw.counts),
        time_source=time_source,
        complete=raw.complete,
        bytes_read=raw.bytes_read,
        bytes_total=raw.bytes_total,
        warnings=tuple(warnings),
        course_frame=course_frame,
        placement=placement,
        abort_reason=abort_reason,
        odom_linear_vel=twist[:, 0],
        odom_angular_vel=twist[:, 1],
    )


# --------------------------------------------------------------------------- choosing topics


def _normalise_topic(topic: str) -> str:
    """Bags store absolute topic names: accept ``odom`` for ``/odom``."""
    return topic if topic.startswith('/') else f'/{topic}'


def _choose_odom_topic(path: Path, topics: Mapping[str, str], odom_topic: str | None) -> str:
    """The odometry topic asked for, or the only Odometry topic of the bag."""
    odometry = sorted(t for t, msgtype in topics.items() if msgtype == ODOMETRY_TYPE)
    if odom_topic is None:
        if not odometry:
            listing = ', '.join(f'{t} ({m})' for t, m in sorted(topics.items())) or 'none'
            msg = f'{path}: no {ODOMETRY_TYPE} topic in the bag (topics: {listing})'
            raise BagInputError(msg)
        if len(odometry) > 1:
            msg = (
                f'{path}: several {ODOMETRY_TYPE} topics ({", ".join(odometry)}); '
                'name the one to score (--odom-topic)'
            )
            raise BagInputError(msg)
        return odometry[0]
    topic = _normalise_topic(odom_topic)
    if topic not in topics:
        msg = (
            f'{path}: no topic {topic} in the bag (Odometry topics: '
            f'{", ".join(odometry) or "none"})'
        )
        raise BagInputError(msg)
    if topics[topic] != ODOMETRY_TYPE:
        msg = f'{path}: topic {topic} is {topics[topic]}, not {ODOMETRY_TYPE}'
        raise BagInputError(msg)
    return topic


def _choose_cmd_topic(
    path: Path, topics: Mapping[str, str], cmd_topic: str | None
) -> tuple[str | None, list[str]]:
    """The command topic asked for, the only Twist/TwistStamped topic, or None."""
    commands = sorted(t for t, msgtype in topics.items() if msgtype in COMMAND_TYPES)
    if cmd_topic is None:
        if len(commands) == 1:
            return commands[0], []
        if len(commands) > 1:
            return None, [
                f'{path}: several command topics ({", ".join(commands)}); no command '
                'metrics (name one with --cmd-topic)'
            ]
        return None, []
    topic = _normalise_topic(cmd_topic)
    if topic not in topics:
        msg = (
            f'{path}: no topic {topic} in the bag (command topics: '
            f'{", ".join(commands) or "none"})'
        )
        raise BagInputError(msg)
    if topics[topic] not in COMMAND_TYPES:
        msg = f'{path}: topic {topic} is {topics[topic]}, not {" or ".join(COMMAND_TYPES)}'
        raise BagInputError(msg)
    return topic, []
