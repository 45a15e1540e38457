"""Read odometry and commands back from a rosbag2 recording and score them (no rclpy).

Accepts a rosbag2 directory (MCAP or SQLite 3 storage, as written by ``ros2 bag record`` or by
:class:`~hrbr_fuzzy_nav.evaluation.recorder.BagRecorder`) or a bare ``.mcap`` / ``.db3`` storage
file. Complete bags are read with the rosbags rosbag2 :class:`~rosbags.rosbag2.Reader`; messages
are decoded with the ROS 2 Jazzy typestore's ``deserialize_cdr``.

A recording cut off by a crash (an MCAP file without its summary section and footer, or a bag
directory whose ``metadata.yaml`` was never written) is read record by record with the ``mcap``
library's :class:`~mcap.stream_reader.StreamReader` up to its last complete record; a record
torn by the cut (typically the last chunk) is dropped, and :attr:`BagData.warnings` says how many
bytes and messages were read.

Arrays handed to the one :func:`hrbr_fuzzy_nav.metrics.score` (via :func:`score_bag`):

* odometry (``nav_msgs/msg/Odometry``) → :class:`~hrbr_fuzzy_nav.metrics.Trajectory`:
  ``t_s = stamp_ns / 1e9`` from the header stamp (the log time when every header stamp is zero),
  ``x_m``, ``y_m`` the position in the odometry frame, ``yaw_rad`` from the orientation
  quaternion (:func:`~hrbr_fuzzy_nav.geometry.angles.quaternion_to_yaw`). Messages with a
  non-finite position or a quaternion that cannot be normalised are dropped, with a warning.
* commands (``geometry_msgs/msg/Twist`` → log time; ``geometry_msgs/msg/TwistStamped`` → header
  stamp, or log time when every stamp is zero) → :class:`~hrbr_fuzzy_nav.metrics.CommandLog`
  of ``linear.x`` [m/s] and ``angular.z`` [rad/s].
* the controller's status (``std_msgs/msg/String`` holding JSON, any String topic whose
  messages parse as such) → :attr:`BagData.placement` (the course's placement with
  ``course_frame: start_pose``, issue 12) and :attr:`BagData.abort_reason` (a geofence abort).
  :func:`score_bag` scores against the recorded placement unless told otherwise
  (:func:`resolve_placement`), so a bag scores the same without being told it again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import io
import json
import math
from pathlib import Path
import struct
from typing import TYPE_CHECKING, Literal, Protocol, cast

from mcap.exceptions import EndOfFile, InvalidMagic, McapError, UnsupportedCompressionError
from mcap.records import Channel, Chunk, Footer, McapRecord, Message, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
import numpy as np
from rosbags.rosbag2 import Reader, ReaderError
from rosbags.serde import SerdeError
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.errors import BagError, BagInputError
from hrbr_fuzzy_nav.geometry.angles import quaternion_to_yaw
from hrbr_fuzzy_nav.geometry.placement import (
    IDENTITY,
    place_course,
    placement_for_start,
    pose_from_mapping,
)
from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory, score
from hrbr_fuzzy_nav.params import resolve_speed
from hrbr_fuzzy_nav.types import Pose2D

if TYPE_CHECKING:
    from collections.abc import Iterator, Mapping, Sequence

    import numpy.typing as npt

    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.metrics import Score
    from hrbr_fuzzy_nav.plotting import PlotRun
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'COMMAND_TYPES',
    'ODOMETRY_TYPE',
    'BagData',
    'plot_run',
    'read_bag',
    'resolve_placement',
    'score_bag',
]

ODOMETRY_TYPE = 'nav_msgs/msg/Odometry'
TWIST_TYPE = 'geometry_msgs/msg/Twist'
TWIST_STAMPED_TYPE = 'geometry_msgs/msg/TwistStamped'
COMMAND_TYPES = (TWIST_TYPE, TWIST_STAMPED_TYPE)
"""Message types accepted as the command topic."""
PATH_TYPE = 'nav_msgs/msg/Path'
"""The controller's ``~/course`` (latched): the waypoints it tracked."""
CLOCK_TOPIC = '/clock'
"""A bag holding this topic was recorded in simulation: its clock is the simulated one."""

STRING_TYPE = 'std_msgs/msg/String'
"""The controller's ``~/status`` (JSON text): its ``law`` names the law that drove."""
_DECODED_TYPES = frozenset({ODOMETRY_TYPE, PATH_TYPE, STRING_TYPE, *COMMAND_TYPES})
_MCAP_MAGIC = b'\x89MCAP0\r\n'
_FOOTER_OPCODE = b'\x02'
_FOOTER_RECORD_SIZE = 1 + 8 + 8 + 8 + 4  # opcode, length, summary start/offset, crc
_SQLITE_MAGIC = b'SQLite format 3\x00'
_STORAGE_SUFFIXES = ('.mcap', '.db3')
_MIN_QUATERNION_NORM = 1e-9
_NS_PER_S = 1e9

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


@dataclass(frozen=True, slots=True)
class BagData:
    """What :func:`read_bag` found in a bag.

    Attributes:
        path: the bag as given.
        trajectory: the odometry as metrics arrays (module docstring).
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


@dataclass
class _RawBag:
    """Serialized messages of the decoded types, in log-time order, and what was seen."""

    topics: dict[str, str] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    messages: list[tuple[str, int, bytes]] = field(default_factory=list)
    complete: bool = True
    bytes_read: int = 0
    bytes_total: int = 0
    warnings: list[str] = field(default_factory=list)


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
    raw = _read_raw(bag_path)
    try:
        odom = _choose_odom_topic(bag_path, raw.topics, odom_topic)
        cmd, cmd_warnings = _choose_cmd_topic(bag_path, raw.topics, cmd_topic)
        trajectory, time_source, odom_warnings, odom_log_s, twist = _decode_odometry(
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
    law, course_frame, placement, abort_reason = _controller_status(bag_path, raw)
    commands: CommandLog | None = None
    if cmd is not None:
        commands, command_warnings, cmd_from_log = _decode_commands(
            bag_path, cmd, raw.topics[cmd], raw.messages
        )
        warnings.extend(command_warnings)
        if commands is not None and cmd_from_log and time_source == 'header':
            commands = _to_odometry_clock(
                commands, odom_log_s, trajectory.t_s, simulated=CLOCK_TOPIC in raw.topics
            )
    course_topic, course_waypoints = _decode_course(bag_path, raw.topics, raw.messages)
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


def _controller_status(
    path: Path, raw: _RawBag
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


def resolve_placement(bag: BagData, course: Course, course_frame: str | None = None) -> Pose2D:
    """Return the placement ``oMc`` of the course to score ``bag`` against.

    Args:
        bag: what :func:`read_bag` returned.
        course: the course as written.
        course_frame: ``odom`` (the course as written), ``start_pose`` (the placement the
            controller recorded, else the one that puts the course's start on the first
            odometry sample), or None: the recorded placement if there is one, else ``odom``.

    Raises:
        BagInputError: an unknown ``course_frame``.
    """
    if course_frame is None:
        return IDENTITY if bag.placement is None else bag.placement
    if course_frame == 'odom':
        return IDENTITY
    if course_frame != 'start_pose':
        msg = f'course_frame: must be odom or start_pose, got {course_frame!r}'
        raise BagInputError(msg)
    if bag.placement is not None:
        return bag.placement
    traj = bag.trajectory
    first = Pose2D(float(traj.x_m[0]), float(traj.y_m[0]), float(traj.yaw_rad[0]))
    return placement_for_start(course.start, first)


def score_bag(
    path: Path | str,
    *,
    course: Course | Path | str,
    speed_mps: float | None = None,
    odom_topic: str | None = None,
    cmd_topic: str | None = None,
    max_angular_velocity: float = 4.0,
    far_point_k: float = 0.95,
    course_frame: str | None = None,
) -> tuple[Score, BagData]:
    """Score a recorded run against a course with the one :func:`hrbr_fuzzy_nav.metrics.score`.

    Args:
        path: the bag (see :func:`read_bag`).
        course: a :class:`~hrbr_fuzzy_nav.geometry.course.Course`, or a shipped course name or
            course file path for :func:`~hrbr_fuzzy_nav.geometry.course.load_course`.
        speed_mps: the commanded speed for the course completion time [m/s]; None uses the
            course's own speed.
        odom_topic: see :func:`read_bag`.
        cmd_topic: see :func:`read_bag`.
        max_angular_velocity: the controller's yaw-rate limit [rad/s], for the saturation
            metrics.
        far_point_k: the far-point ratio k of PAPER.md §2, for the reconstructed errors.
        course_frame: where the course lies (:func:`resolve_placement`); None = as recorded.

    Returns:
        The score and the bag description.

    Raises:
        CourseError: the course is unknown or invalid (checked before the bag is read).
        BagInputError: see :func:`read_bag`.
        BagError: see :func:`read_bag`.
    """
    if isinstance(course, (str, Path)):
        from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415 (lazy: optional)

        course = load_course(course)
    bag = read_bag(path, odom_topic=odom_topic, cmd_topic=cmd_topic)
    course = place_course(course, resolve_placement(bag, course, course_frame))
    result = score(
        bag.trajectory,
        course.waypoints,
        speed_mps=resolve_speed(speed_mps, course=course, option='speed_mps'),
        commands=bag.commands,
        max_angular_velocity=max_angular_velocity,
        far_point_k=far_point_k,
    )
    return result, bag


def plot_run(bag: BagData, *, label: str) -> PlotRun:
    """The bag's path and commanded ω as a :class:`~hrbr_fuzzy_nav.plotting.PlotRun`.

    Without a command log the ω panel stays empty.

    Args:
        bag: what :func:`read_bag` returned.
        label: the legend text.

    Returns:
        The run to hand to :func:`~hrbr_fuzzy_nav.plotting.plot_runs`.
    """
    from hrbr_fuzzy_nav.plotting import PlotRun  # noqa: PLC0415 (plotting is optional here)

    empty = np.zeros(0, dtype=np.float64)
    commands = bag.commands
    return PlotRun(
        label=label,
        x_m=bag.trajectory.x_m,
        y_m=bag.trajectory.y_m,
        t_s=empty if commands is None else commands.t_s,
        angular_vel=empty if commands is None else commands.angular_vel,
    )


# --------------------------------------------------------------------------- locating storage


def _read_raw(path: Path) -> _RawBag:
    """Dispatch on what ``path`` is and read the messages of the decoded types."""
    if not path.exists():
        msg = f'{path}: no such file or directory'
        raise BagInputError(msg)
    if path.is_dir():
        files = _storage_files(path)
        if (path / 'metadata.yaml').is_file():
            cut_off = [f.name for f in files if f.suffix == '.mcap' and not _has_footer(f)]
            if cut_off:
                raw = _read_storage_files(files)
                raw.warnings.insert(0, f'{path}: {", ".join(cut_off)} has no MCAP footer')
                return raw
            try:
                return _read_with_rosbags(path)
            except ReaderError as err:
                msg = f'{path}: cannot read the bag: {err}'
                raise BagInputError(msg) from None
        if not files:
            msg = (
                f'{path}: not a bag: a rosbag2 directory holds metadata.yaml or '
                'a .mcap/.db3 storage file'
            )
            raise BagInputError(msg)
        raw = _read_storage_files(files)
        raw.complete = False
        raw.warnings.insert(
            0,
            f'{path}: no metadata.yaml (the recording was not closed); read '
            f'{", ".join(f.name for f in files)} directly',
        )
        return raw
    return _read_storage_files([path])


def _storage_files(directory: Path) -> list[Path]:
    """The storage files of a bag directory, in name order (split bags are numbered)."""
    return sorted(p for p in directory.iterdir() if p.suffix in _STORAGE_SUFFIXES and p.is_file())


def _read_storage_files(files: Sequence[Path]) -> _RawBag:
    """Read bare storage files one after the other; an MCAP without summary is scanned."""
    merged = _RawBag()
    for file in files:
        kind = _sniff(file)
        if kind == 'mcap':
            try:
                part = _read_with_rosbags(file) if _has_footer(file) else _scan_mcap(file)
            except ReaderError:
                part = _scan_mcap(file)
        else:
            try:
                part = _read_with_rosbags(file)
            except ReaderError as err:
                msg = f'{file}: cannot read the SQLite 3 bag: {err}'
                raise BagInputError(msg) from None
        _merge(merged, part, file)
    return merged


def _has_footer(file: Path) -> bool:
    """True when an MCAP file ends with a footer record and the closing magic."""
    size = file.stat().st_size
    if size < 2 * len(_MCAP_MAGIC) + _FOOTER_RECORD_SIZE:
        return False
    with file.open('rb') as stream:
        stream.seek(size - len(_MCAP_MAGIC) - _FOOTER_RECORD_SIZE)
        tail = stream.read()
    return tail[:1] == _FOOTER_OPCODE and tail.endswith(_MCAP_MAGIC)


def _sniff(file: Path) -> Literal['mcap', 'db3']:
    """Tell MCAP from SQLite 3 by the file's magic bytes (not by its name)."""
    try:
        with file.open('rb') as stream:
            head = stream.read(len(_SQLITE_MAGIC))
    except PermissionError:
        raise
    except OSError as err:
        msg = f'{file}: cannot read: {err.strerror}'
        raise BagInputError(msg) from None
    if head.startswith(_MCAP_MAGIC):
        return 'mcap'
    if head.startswith(_SQLITE_MAGIC):
        return 'db3'
    msg = f'{file}: not a bag: neither an MCAP nor a SQLite 3 (.db3) rosbag2 storage file'
    raise BagInputError(msg)


def _merge(merged: _RawBag, part: _RawBag, file: Path) -> None:
    """Append one storage file's messages to the bag read so far."""
    for topic, msgtype in part.topics.items():
        known = merged.topics.setdefault(topic, msgtype)
        if known != msgtype:
            msg = f'{file}: topic {topic} is {msgtype} here but {known} in an earlier file'
            raise BagError(msg)
        merged.counts[topic] = merged.counts.get(topic, 0) + part.counts.get(topic, 0)
    merged.messages.extend(part.messages)
    merged.complete = merged.complete and part.complete
    merged.bytes_read += part.bytes_read
    merged.bytes_total += part.bytes_total
    merged.warnings.extend(part.warnings)


def _read_with_rosbags(path: Path) -> _RawBag:
    """Read a complete bag (directory or storage file) with the rosbags rosbag2 Reader.

    Raises:
        ReaderError: rosbags cannot read it (for MCAP: the caller then scans the file).
    """
    raw = _RawBag()
    try:
        with Reader(path) as reader:
            for connection in reader.connections:
                known = raw.topics.setdefault(connection.topic, connection.msgtype)
                if known != connection.msgtype:
                    msg = (
                        f'{path}: topic {connection.topic} has two types, {known} and '
                        f'{connection.msgtype}'
                    )
                    raise BagError(msg)
                raw.counts[connection.topic] = (
                    raw.counts.get(connection.topic, 0) + connection.msgcount
                )
            wanted = [c for c in reader.connections if c.msgtype in _DECODED_TYPES]
            if wanted:
                raw.messages.extend(
                    (connection.topic, timestamp, bytes(data))
                    for connection, timestamp, data in reader.messages(connections=wanted)
                )
    except PermissionError:
        raise
    except OSError as err:
        msg = f'{path}: cannot read: {err}'
        raise ReaderError(msg) from err
    files = _storage_files(path) if path.is_dir() else [path]
    raw.bytes_read = raw.bytes_total = sum(f.stat().st_size for f in files)
    return raw


# --------------------------------------------------------------------------- cut-off MCAP


class _TornRecordError(Exception):
    """A read ran past the end of the file: the record was cut off."""


class _ExactReads(io.BufferedReader):
    """A buffered file whose reads return exactly the bytes asked for, or raise.

    The mcap ``StreamReader`` does not check the length of what it reads, so a record torn by
    the end of the file would come back short; here it raises instead and is dropped whole.
    """

    def read(self, size: int | None = -1, /) -> bytes:
        """Read ``size`` bytes; raise :class:`_TornRecordError` when fewer are left."""
        data = super().read(size)
        if size is not None and size > 0 and len(data) < size:
            raise _TornRecordError
        return data


def _scan_mcap(file: Path) -> _RawBag:
    """Read an MCAP file record by record up to its last complete record.

    Schemas, channels and messages are taken from chunks and from the data section alike.
    The scan stops at the footer, at the end of the file, or at the first record that is cut
    off or unreadable; everything before that point is kept, and a warning says how much.

    Raises:
        BagInputError: the file does not start with the MCAP magic.
        BagError: a chunk uses a compression this installation cannot decompress.
    """
    scan = _McapScan(file)
    raw = scan.raw
    if not raw.complete:
        percent = 100.0 * raw.bytes_read / raw.bytes_total if raw.bytes_total else 0.0
        until = (
            ''
            if scan.last_log_ns is None
            else f', up to log time {scan.last_log_ns / _NS_PER_S:.3f} s'
        )
        raw.warnings.append(
            f'{file}: incomplete MCAP (no summary; the recording was cut off?): read '
            f'{raw.bytes_read} of {raw.bytes_total} bytes ({percent:.1f} %), '
            f'{scan.n_messages} messages{until}; stopped at {scan.stop_reason}'
        )
    raw.messages.sort(key=lambda m: m[1])
    return raw


class _McapScan:
    """One pass of :func:`_scan_mcap` over a file; the results are attributes."""

    def __init__(self, file: Path) -> None:
        self.file = file
        self.raw = _RawBag(complete=False, bytes_total=file.stat().st_size)
        self.schemas: dict[int, str] = {}
        self.channels: dict[int, tuple[str, str, str]] = {}
        self.n_messages = 0
        self.last_log_ns: int | None = None
        self.stop_reason = 'the end of the file (no footer)'
        with _ExactReads(io.FileIO(file, 'rb')) as stream:
            reader = StreamReader(stream, emit_chunks=True, record_size_limit=self.raw.bytes_total)
            records = iter(reader.records)
            while (batch := self._next(records)) is not None:
                record, inner = batch
                for item in inner:
                    self._take(item)
                self.raw.bytes_read = stream.tell()
                if isinstance(record, Footer):
                    self.raw.complete = True
                    break

    def _next(self, records: Iterator[McapRecord]) -> tuple[McapRecord, list[McapRecord]] | None:
        """The next complete record and the records inside it, or None to stop."""
        good_end = self.raw.bytes_read
        try:
            record = next(records)
        except StopIteration:
            return None
        except InvalidMagic:
            if good_end == 0:
                msg = f'{self.file}: not a bag: the MCAP magic is missing'
                raise BagInputError(msg) from None
            self.stop_reason = f'an invalid closing magic at byte {good_end}'
            return None
        except UnsupportedCompressionError as err:
            msg = f'{self.file}: {err}'
            raise BagError(msg) from None
        except (_TornRecordError, EndOfFile):
            if good_end != self.raw.bytes_total:
                self.stop_reason = f'a record cut off at byte {good_end}'
            return None
        except (McapError, struct.error, ValueError) as err:
            self.stop_reason = f'an unreadable record at byte {good_end} ({err})'
            return None
        if not isinstance(record, Chunk):
            return record, [record]
        inner = self._open_chunk(record)
        return None if inner is None else (record, inner)

    def _open_chunk(self, chunk: Chunk) -> list[McapRecord] | None:
        """The records of a complete chunk, or None (and the reason) when it is corrupt."""
        try:
            records: list[McapRecord] = breakup_chunk(chunk, validate_crc=True)
        except UnsupportedCompressionError as err:
            msg = f'{self.file}: {err}'
            raise BagError(msg) from None
        except Exception as err:  # zstandard, lz4 and CRC errors all mean a corrupt chunk
            self.stop_reason = f'a corrupt chunk after byte {self.raw.bytes_read} ({err})'
            return None
        return records

    def _take(self, item: McapRecord) -> None:
        """Keep what one schema, channel or message record tells."""
        raw = self.raw
        if isinstance(item, Schema):
            self.schemas[item.id] = item.name
        elif isinstance(item, Channel):
            msgtype = self.schemas.get(item.schema_id, '')
            self.channels[item.id] = (item.topic, msgtype, item.message_encoding)
            raw.topics.setdefault(item.topic, msgtype)
            raw.counts.setdefault(item.topic, 0)
        elif isinstance(item, Message) and item.channel_id in self.channels:
            topic, msgtype, encoding = self.channels[item.channel_id]
            raw.counts[topic] += 1
            self.n_messages += 1
            self.last_log_ns = item.log_time
            if msgtype in _DECODED_TYPES:
                if encoding != 'cdr':
                    msg = f'{self.file}: topic {topic} is encoded as {encoding!r}, not cdr'
                    raise BagInputError(msg)
                raw.messages.append((topic, item.log_time, item.data))


# --------------------------------------------------------------------------- topics and decoding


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


def _decode_course(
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
    return np.asarray(stamps_ns, dtype=np.int64) / _NS_PER_S


def _decode_odometry(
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


def _decode_commands(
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


def _to_odometry_clock(
    commands: CommandLog,
    odom_log_s: FloatArray,
    odom_header_s: FloatArray,
    *,
    simulated: bool = False,
) -> CommandLog:
    """Put log-timed commands (plain Twist) on the odometry header clock.

    In simulation (the bag holds ``/clock``) the odometry is stamped in simulated time while
    the recorder logs wall time, and wall time says nothing about simulated time (a lockstep
    run goes as fast as the processes allow): each command is placed at the stamp of the
    odometry sample it answers, as an in-process run times it, found by
    :func:`_align_to_samples`. On a robot (no ``/clock``) wall time is physical time: each
    command is placed after the last odometry sample logged before it by the log time elapsed
    since that sample, at most up to the next sample's stamp (a controller answering each
    pose lands just after that pose, a free-running one keeps its spacing). Commands logged
    before the first sample keep the first sample's offset.
    """
    idx = np.searchsorted(odom_log_s, commands.t_s, side='right') - 1
    prev = np.maximum(idx, 0)
    before = commands.t_s + (odom_header_s[0] - odom_log_s[0])
    if simulated:
        answered = idx >= 0
        same = np.zeros(len(commands), dtype=bool)
        same[1:] = (np.diff(commands.linear_vel) == 0.0) & (np.diff(commands.angular_vel) == 0.0)
        slots = _align_to_samples(idx[answered], same[answered], len(odom_header_s))
        placed = np.array(before)
        placed[answered] = odom_header_s[slots]
        t_s = np.maximum.accumulate(placed)
    else:
        nxt = np.minimum(prev + 1, len(odom_header_s) - 1)
        elapsed_s = commands.t_s - odom_log_s[prev]
        gap_s = np.where(nxt > prev, odom_header_s[nxt] - odom_header_s[prev], np.inf)
        placed = odom_header_s[prev] + np.minimum(elapsed_s, gap_s)
        t_s = np.maximum.accumulate(np.where(idx < 0, before, placed))
    return CommandLog(t_s=t_s, linear_vel=commands.linear_vel, angular_vel=commands.angular_vel)


_SHIFTS = (-3, -2, -1, 0, 1)
"""How far :func:`_align_by_cost` may move a command from the last sample logged before it."""
_SHIFT_COST = 0.01
_SHARED_SAMPLE_COST = 1.0
_REPEAT_SHARED_COST = 0.1


def _align_to_samples(
    last_logged: npt.NDArray[np.intp], repeats: npt.NDArray[np.bool_], n_samples: int
) -> npt.NDArray[np.intp]:
    """The odometry sample each command answers, from the last sample logged before it.

    The recorder takes its messages from several subscriptions, so it can log a command after
    the next sample or several (the simulator, in lockstep, steps as soon as it has the
    command, and a loaded recorder falls behind) or, less often, just before the sample it
    answers. A controller answering each odometry message sends one command per sample, so
    the n-th command answers the n-th sample: commands are matched by count for as long as
    the log order agrees with that (each within :data:`_MAX_EARLY` samples early and
    :data:`_MAX_LAG` late, and with a median lag within one sample, which a controller
    slower or faster than the odometry does not keep); in lockstep that holds up to the stop
    sent at completion.
    The commands after are placed by :func:`_align_by_cost`.

    Args:
        last_logged: per command, in log order, the index of the last odometry sample logged
            before it (≥ 0).
        repeats: per command, whether it repeats the previous one (same v and ω).
        n_samples: the number of odometry samples.

    Returns:
        Per command, the index of its sample, non-decreasing, in [0, n_samples).
    """
    n = len(last_logged)
    count = np.arange(n, dtype=np.intp)
    lag = last_logged - count
    agrees = (lag >= -_MAX_EARLY) & (lag <= _MAX_LAG) & (count < n_samples)
    prefix = n if bool(np.all(agrees)) else int(np.argmin(agrees))
    if prefix and abs(float(np.median(lag[:prefix]))) > 1.0:
        prefix = 0  # mostly out of step: not one command per sample (a slower or faster one)
    out = np.array(count)
    if prefix < n:
        rest = _align_by_cost(last_logged[prefix:], repeats[prefix:], n_samples)
        out[prefix:] = np.maximum(rest, out[prefix - 1] if prefix else 0)
    return out


_MAX_LAG = 100
"""The most samples a command may be logged after the one it answers: a recorder stalled for
2 s of 50 Hz odometry while a lockstep simulator and the controller went on (seen: 69 with
both cores busy)."""
_MAX_EARLY = 25
"""The most samples a command may be logged before the one it answers: the recorder's odometry
subscription fell behind its command subscription (seen: 6 with both cores busy; a lockstep
simulator cannot run ahead of the command, so this is the recorder's order, not the robot's)."""


def _align_by_cost(
    last_logged: npt.NDArray[np.intp], repeats: npt.NDArray[np.bool_], n_samples: int
) -> npt.NDArray[np.intp]:
    """Place commands near ``last_logged`` so that few different commands share a sample.

    Two commands on one sample are what a swap in the log order leaves; each command is moved
    by at most :data:`_SHIFTS` samples so that, in order, as few as possible share one
    (dynamic programming over the shifts; a shared sample costs 1, a sample shared by a
    repeat of the same command 0.1, a shift only 0.01 per sample, so that a run of swapped
    commands moves as a whole; gaps cost nothing, a controller slower than the odometry
    leaves them).
    """
    n = len(last_logged)
    out = np.zeros(n, dtype=np.intp)
    if n == 0:
        return out
    base = last_logged.tolist()
    shared_cost = [_REPEAT_SHARED_COST if r else _SHARED_SAMPLE_COST for r in repeats.tolist()]
    width = len(_SHIFTS)
    cost: list[list[float]] = [[math.inf] * width for _ in range(n)]
    back = [[0] * width for _ in range(n)]
    for s, shift in enumerate(_SHIFTS):
        if 0 <= base[0] + shift < n_samples:
            cost[0][s] = _SHIFT_COST * abs(shift)
    for j in range(1, n):
        for s, shift in enumerate(_SHIFTS):
            slot = base[j] + shift
            if not 0 <= slot < n_samples:
                continue
            for p, prev_shift in enumerate(_SHIFTS):
                prev_slot = base[j - 1] + prev_shift
                if cost[j - 1][p] == math.inf or slot < prev_slot:
                    continue
                total = cost[j - 1][p] + _SHIFT_COST * abs(shift)
                if slot == prev_slot:
                    total += shared_cost[j]
                if total < cost[j][s]:
                    cost[j][s] = total
                    back[j][s] = p
    s = min(range(width), key=lambda k: cost[n - 1][k])
    for j in range(n - 1, -1, -1):
        out[j] = base[j] + _SHIFTS[s]
        s = back[j][s]
    return out
