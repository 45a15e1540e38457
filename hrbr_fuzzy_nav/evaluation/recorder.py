"""Record serialized ROS 2 messages into a rosbag2 directory with MCAP storage (no rclpy).

The evaluator node subscribes with ``raw=True`` and hands the CDR bytes it receives straight to
:meth:`BagRecorder.write`; nothing is serialised by hand. The bag is written with the rosbags
rosbag2 :class:`~rosbags.rosbag2.Writer` (``StoragePlugin.MCAP``, rosbag2 format version 9, the
one ROS 2 Jazzy writes): a directory ``<path>/`` holding ``metadata.yaml`` and
``<path>.mcap``, with the message definitions of the ROS 2 Jazzy typestore embedded as MCAP
schemas, so ``ros2 bag info``, ``ros2 bag play`` and Foxglove open it.

Crash safety. rosbags keeps the open MCAP chunk in memory (up to 1 MiB) and writes the summary
only on close. Here chunks are closed at :data:`CHUNK_SIZE_BYTES` and on :meth:`BagRecorder.flush`
and handed to the operating system at once, so a process killed mid-run leaves an MCAP file
without a summary whose complete chunks :func:`hrbr_fuzzy_nav.evaluation.bag_reader.read_bag` still
scores. :meth:`BagRecorder.close` (also run when the ``with`` block exits by an exception) writes
the summary and ``metadata.yaml``, so every orderly exit leaves a complete bag.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, ClassVar, Final

from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.rosbag2.storage_mcap import McapWriter
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.errors import BagError, BagInputError

if TYPE_CHECKING:
    from collections.abc import Mapping
    from types import TracebackType

    from rosbags.interfaces import Connection

__all__ = ['BAG_VERSION', 'CHUNK_SIZE_BYTES', 'BagRecorder']

BAG_VERSION: Final = 9
"""rosbag2 metadata format version written (the version ROS 2 Jazzy writes)."""

CHUNK_SIZE_BYTES = 64 * 1024
"""An MCAP chunk is closed and written out once it holds more than this many bytes.

About 90 nav_msgs/Odometry messages: a crash loses at most that much (or what arrived since the
last :meth:`BagRecorder.flush`).
"""


class _FlushingMcapWriter(McapWriter):
    """rosbags' MCAP storage writer with small chunks that reach the disk when closed.

    Relies on rosbags' ``McapWriter`` internals (``chunk``, ``close_chunk``, ``bio``); the
    recorder tests exercise them, so a rosbags release that changes them fails loudly.
    """

    chunk_size_bytes: ClassVar[int] = CHUNK_SIZE_BYTES

    def write(self, connection: Connection, timestamp: int, data: bytes | memoryview) -> None:
        """Append one message; close and write out the chunk once it is full."""
        super().write(connection, timestamp, data)
        if self.chunk.bio.tell() > self.chunk_size_bytes:
            self.flush_chunk()

    def flush_chunk(self) -> None:
        """Close the pending chunk if it holds a message, and push the file to the OS."""
        if self.chunk.msgs:
            self.close_chunk()
        self.bio.flush()


class _Writer(Writer):
    """The rosbags rosbag2 writer with :class:`_FlushingMcapWriter` as its MCAP storage."""

    STORAGE_PLUGINS: ClassVar[Mapping[StoragePlugin, type[McapWriter]]] = {  # type: ignore[misc]
        StoragePlugin.MCAP: _FlushingMcapWriter,
    }


class BagRecorder:
    """Write already-serialized (CDR) messages into a new rosbag2 MCAP bag.

    Opens the bag at construction: creates the directory ``path`` and registers one connection
    per topic. Use it as a context manager, or call :meth:`close` yourself; either way the bag
    is closed (summary and ``metadata.yaml`` written) also when an exception interrupts
    recording.

    Args:
        path: the bag directory to create; it must not exist.
        topics: topic name (absolute, e.g. ``/odometry/filtered``) → message type in rosbag2
            form (``nav_msgs/msg/Odometry``); the type must be in the ROS 2 Jazzy typestore.

    Raises:
        BagInputError: ``path`` exists already, a topic name is not absolute, or a message type
            is unknown; nothing is created then.
        BagError: the bag cannot be created (an ``OSError`` from the file system).
    """

    def __init__(self, path: Path | str, *, topics: Mapping[str, str]) -> None:
        self._path = Path(path)
        if self._path.exists() or self._path.is_symlink():
            msg = f'{self._path}: exists already; BagRecorder never overwrites a bag'
            raise BagInputError(msg)
        typestore = get_typestore(Stores.ROS2_JAZZY)
        for topic, msgtype in topics.items():
            if not topic.startswith('/') or topic.endswith('/') or ' ' in topic:
                msg = f'{self._path}: topic {topic!r} must be an absolute ROS name such as /odom'
                raise BagInputError(msg)
            if msgtype not in typestore.types:
                msg = (
                    f'{self._path}: topic {topic}: message type {msgtype!r} is not in the '
                    'ROS 2 Jazzy typestore (write it as package/msg/Name)'
                )
                raise BagInputError(msg)
        self._writer: _Writer | None = _Writer(
            self._path, version=BAG_VERSION, storage_plugin=StoragePlugin.MCAP
        )
        try:
            self._writer.open()
            self._connections: dict[str, Connection] = {
                topic: self._writer.add_connection(topic, msgtype, typestore=typestore)
                for topic, msgtype in topics.items()
            }
        except WriterError as err:
            self._writer = None
            msg = f'{self._path}: {err}'
            raise BagInputError(msg) from None
        except OSError as err:
            self._abort()
            msg = f'{self._path}: cannot create the bag: {err}'
            raise BagError(msg) from err
        self._topics = dict(topics)
        self._counts = dict.fromkeys(topics, 0)

    @property
    def path(self) -> Path:
        """The bag directory."""
        return self._path

    @property
    def mcap_path(self) -> Path:
        """The MCAP storage file inside the bag directory."""
        return self._path / f'{self._path.name}.mcap'

    @property
    def topics(self) -> Mapping[str, str]:
        """Topic name → message type, as registered."""
        return dict(self._topics)

    @property
    def counts(self) -> Mapping[str, int]:
        """Messages written so far, per topic (a copy)."""
        return dict(self._counts)

    @property
    def closed(self) -> bool:
        """True once :meth:`close` has run."""
        return self._writer is None

    def write(self, topic: str, stamp_ns: int, data: bytes | memoryview) -> None:
        """Append one serialized message.

        Args:
            topic: a topic given at construction.
            stamp_ns: the log (receive) time [ns], ≥ 0; readers order messages by it.
            data: the message as CDR bytes, exactly as received from a ``raw=True``
                subscription or produced by a typestore's ``serialize_cdr``.

        Raises:
            BagError: the recorder is closed, the topic was not registered, ``stamp_ns`` is
                negative, or the file system refuses the write.
        """
        if self._writer is None:
            msg = f'{self._path}: recorder is closed; cannot write to {topic}'
            raise BagError(msg)
        connection = self._connections.get(topic)
        if connection is None:
            msg = f'{self._path}: topic {topic} was not registered (known: {sorted(self._topics)})'
            raise BagError(msg)
        if stamp_ns < 0:
            msg = f'{self._path}: {topic}: stamp_ns must be >= 0, got {stamp_ns}'
            raise BagError(msg)
        try:
            self._writer.write(connection, stamp_ns, data)
        except OSError as err:
            msg = f'{self._path}: cannot write to {topic}: {err}'
            raise BagError(msg) from err
        self._counts[topic] += 1

    def flush(self) -> None:
        """Write out the messages buffered so far, so that a crash cannot lose them.

        Costs one MCAP chunk; call it now and then (say once a second), not per message.

        Raises:
            BagError: the recorder is closed or the file system refuses the write.
        """
        if self._writer is None:
            msg = f'{self._path}: recorder is closed; cannot flush'
            raise BagError(msg)
        storage = self._writer.storage
        assert isinstance(storage, _FlushingMcapWriter)  # noqa: S101 (set by our own _Writer)
        try:
            storage.flush_chunk()
        except OSError as err:
            msg = f'{self._path}: cannot flush: {err}'
            raise BagError(msg) from err

    def close(self) -> None:
        """Write the MCAP summary and ``metadata.yaml``; later calls do nothing.

        Raises:
            BagError: the file system refuses the final writes.
        """
        writer, self._writer = self._writer, None
        if writer is None:
            return
        try:
            writer.close()
        except OSError as err:
            writer.abort()
            msg = f'{self._path}: cannot close the bag: {err}'
            raise BagError(msg) from err

    def _abort(self) -> None:
        """Close the storage file without a summary (only when opening failed)."""
        writer, self._writer = self._writer, None
        if writer is not None:
            writer.abort()

    def __enter__(self) -> BagRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc_val: BaseException | None,
        exc_tb: TracebackType | None,
    ) -> None:
        self.close()
