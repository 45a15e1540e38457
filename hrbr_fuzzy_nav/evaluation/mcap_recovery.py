"""Read an MCAP file cut off by a crash up to its last complete record (no rclpy).

A recording cut off by a crash is an MCAP file without its summary section and footer, which
the rosbags reader needs. :func:`scan_mcap` reads such a file record by record with the
``mcap`` library's :class:`~mcap.stream_reader.StreamReader` up to its last complete record;
a record torn by the cut (typically the last chunk) is dropped, and a warning says how many
bytes and messages were read. :func:`has_footer` tells a closed file from a cut-off one.
"""

from __future__ import annotations

import io
import struct
from typing import TYPE_CHECKING

from mcap.exceptions import EndOfFile, InvalidMagic, McapError, UnsupportedCompressionError
from mcap.records import Channel, Chunk, Footer, McapRecord, Message, Schema
from mcap.stream_reader import StreamReader, breakup_chunk

from hrbr_fuzzy_nav.errors import BagError, BagInputError
from hrbr_fuzzy_nav.evaluation.messages import DECODED_TYPES, NS_PER_S, RawBag

if TYPE_CHECKING:
    from collections.abc import Iterator
    from pathlib import Path

__all__ = ['MCAP_MAGIC', 'has_footer', 'scan_mcap']

MCAP_MAGIC = b'\x89MCAP0\r\n'
"""The magic bytes an MCAP file starts and (when closed) ends with."""
_FOOTER_OPCODE = b'\x02'
_FOOTER_RECORD_SIZE = 1 + 8 + 8 + 8 + 4  # opcode, length, summary start/offset, crc


def has_footer(file: Path) -> bool:
    """True when an MCAP file ends with a footer record and the closing magic."""
    size = file.stat().st_size
    if size < 2 * len(MCAP_MAGIC) + _FOOTER_RECORD_SIZE:
        return False
    with file.open('rb') as stream:
        stream.seek(size - len(MCAP_MAGIC) - _FOOTER_RECORD_SIZE)
        tail = stream.read()
    return tail[:1] == _FOOTER_OPCODE and tail.endswith(MCAP_MAGIC)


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


def scan_mcap(file: Path) -> RawBag:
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
            else f', up to log time {scan.last_log_ns / NS_PER_S:.3f} s'
        )
        raw.warnings.append(
            f'{file}: incomplete MCAP (no summary; the recording was cut off?): read '
            f'{raw.bytes_read} of {raw.bytes_total} bytes ({percent:.1f} %), '
            f'{scan.n_messages} messages{until}; stopped at {scan.stop_reason}'
        )
    raw.messages.sort(key=lambda m: m[1])
    return raw


class _McapScan:
    """One pass of :func:`scan_mcap` over a file; the results are attributes."""

    def __init__(self, file: Path) -> None:
        self.file = file
        self.raw = RawBag(complete=False, bytes_total=file.stat().st_size)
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
            if msgtype in DECODED_TYPES:
                if encoding != 'cdr':
                    msg = f'{self.file}: topic {topic} is encoded as {encoding!r}, not cdr'
                    raise BagInputError(msg)
                raw.messages.append((topic, item.log_time, item.data))
