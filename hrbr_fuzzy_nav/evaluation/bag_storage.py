"""Find a bag's storage files and read their messages of the decoded types (no rclpy).

A bag is a rosbag2 directory (MCAP or SQLite 3 storage, as written by ``ros2 bag record`` or by
:class:`~hrbr_fuzzy_nav.evaluation.recorder.BagRecorder`) or a bare ``.mcap`` / ``.db3``
storage file, told apart by its magic bytes. Complete bags are read with the rosbags rosbag2
:class:`~rosbags.rosbag2.Reader`; an MCAP file without its footer (a recording cut off by a
crash), and every storage file of a directory whose ``metadata.yaml`` was never written, is
scanned by :func:`~hrbr_fuzzy_nav.evaluation.mcap_recovery.scan_mcap`. :func:`read_raw` gives
the serialized messages as a :class:`~hrbr_fuzzy_nav.evaluation.messages.RawBag`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from rosbags.rosbag2 import Reader, ReaderError

from hrbr_fuzzy_nav.errors import BagError, BagInputError
from hrbr_fuzzy_nav.evaluation.mcap_recovery import MCAP_MAGIC, has_footer, scan_mcap
from hrbr_fuzzy_nav.evaluation.messages import DECODED_TYPES, RawBag

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

__all__ = ['read_raw']

_SQLITE_MAGIC = b'SQLite format 3\x00'
_STORAGE_SUFFIXES = ('.mcap', '.db3')


def read_raw(path: Path) -> RawBag:
    """Dispatch on what ``path`` is and read the messages of the decoded types."""
    if not path.exists():
        msg = f'{path}: no such file or directory'
        raise BagInputError(msg)
    if path.is_dir():
        files = _storage_files(path)
        if (path / 'metadata.yaml').is_file():
            cut_off = [f.name for f in files if f.suffix == '.mcap' and not has_footer(f)]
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


def _read_storage_files(files: Sequence[Path]) -> RawBag:
    """Read bare storage files one after the other; an MCAP without summary is scanned."""
    merged = RawBag()
    for file in files:
        kind = _sniff(file)
        if kind == 'mcap':
            try:
                part = _read_with_rosbags(file) if has_footer(file) else scan_mcap(file)
            except ReaderError:
                part = scan_mcap(file)
        else:
            try:
                part = _read_with_rosbags(file)
            except ReaderError as err:
                msg = f'{file}: cannot read the SQLite 3 bag: {err}'
                raise BagInputError(msg) from None
        _merge(merged, part, file)
    return merged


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
    if head.startswith(MCAP_MAGIC):
        return 'mcap'
    if head.startswith(_SQLITE_MAGIC):
        return 'db3'
    msg = f'{file}: not a bag: neither an MCAP nor a SQLite 3 (.db3) rosbag2 storage file'
    raise BagInputError(msg)


def _merge(merged: RawBag, part: RawBag, file: Path) -> None:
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


def _read_with_rosbags(path: Path) -> RawBag:
    """Read a complete bag (directory or storage file) with the rosbags rosbag2 Reader.

    Raises:
        ReaderError: rosbags cannot read it (for MCAP: the caller then scans the file).
    """
    raw = RawBag()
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
            wanted = [c for c in reader.connections if c.msgtype in DECODED_TYPES]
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
