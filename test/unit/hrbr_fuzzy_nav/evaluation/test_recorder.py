"""BagRecorder: rosbag2 MCAP bags that rosbags and the mcap library both read back."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mcap.reader import make_reader
import pytest
from rosbags.rosbag2 import Reader
import yaml

from hrbr_fuzzy_nav.errors import BagError, BagInputError, InputError
from hrbr_fuzzy_nav.evaluation.recorder import BAG_VERSION, CHUNK_SIZE_BYTES, BagRecorder

from .bag_builders import ODOMETRY, TWIST, TYPESTORE, odometry_cdr, twist_cdr, yaw_quaternion

if TYPE_CHECKING:
    from pathlib import Path

TOPICS = {'/odom': ODOMETRY, '/cmd_vel': TWIST}


def _odom(k: int) -> bytes:
    return odometry_cdr(
        stamp_ns=k * 20_000_000, x_m=0.1 * k, y_m=-0.05 * k, quaternion_xyzw=yaw_quaternion(0.01)
    )


def _write_some(recorder: BagRecorder, n: int) -> dict[str, list[tuple[int, bytes]]]:
    written: dict[str, list[tuple[int, bytes]]] = {'/odom': [], '/cmd_vel': []}
    for k in range(n):
        odom = _odom(k)
        recorder.write('/odom', k * 20_000_000, odom)
        written['/odom'].append((k * 20_000_000, odom))
        if k % 2 == 0:
            cmd = twist_cdr(1.0 + k, -0.5 * k)
            recorder.write('/cmd_vel', k * 20_000_000 + 1, memoryview(cmd))
            written['/cmd_vel'].append((k * 20_000_000 + 1, cmd))
    return written


def _read_rosbags(path: Path) -> dict[str, list[tuple[int, bytes]]]:
    found: dict[str, list[tuple[int, bytes]]] = {}
    with Reader(path) as reader:
        for connection, timestamp, data in reader.messages():
            found.setdefault(connection.topic, []).append((timestamp, bytes(data)))
    return found


def test_round_trip_gives_back_every_message_byte_for_byte(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics=TOPICS) as recorder:
        written = _write_some(recorder, 300)
    assert recorder.closed
    assert recorder.counts == {'/odom': 300, '/cmd_vel': 150}
    assert _read_rosbags(tmp_path / 'bag') == written


def test_bag_is_a_rosbag2_directory_with_metadata_and_one_mcap(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'run_1', topics=TOPICS) as recorder:
        _write_some(recorder, 10)
    assert sorted(p.name for p in (tmp_path / 'run_1').iterdir()) == [
        'metadata.yaml',
        'run_1.mcap',
    ]
    assert recorder.mcap_path == tmp_path / 'run_1' / 'run_1.mcap'
    info = yaml.safe_load((tmp_path / 'run_1' / 'metadata.yaml').read_text())
    info = info['rosbag2_bagfile_information']
    assert info['version'] == BAG_VERSION == 9
    assert info['storage_identifier'] == 'mcap'
    assert info['relative_file_paths'] == ['run_1.mcap']
    assert info['message_count'] == 15
    counts = {
        t['topic_metadata']['name']: (t['topic_metadata']['type'], t['message_count'])
        for t in info['topics_with_message_count']
    }
    assert counts == {'/odom': (ODOMETRY, 10), '/cmd_vel': (TWIST, 5)}


def test_mcap_library_reads_the_file_and_its_summary_has_the_schemas(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics=TOPICS) as recorder:
        written = _write_some(recorder, 400)
    with recorder.mcap_path.open('rb') as stream:
        reader = make_reader(stream)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        assert summary is not None
        schemas = {s.name: s for s in summary.schemas.values()}
        assert set(schemas) == {ODOMETRY, TWIST}
        assert schemas[ODOMETRY].encoding == 'ros2msg'
        expected_def, _ = TYPESTORE.generate_msgdef(ODOMETRY, ros_version=2)
        assert schemas[ODOMETRY].data.decode() == expected_def
        assert 'geometry_msgs/PoseWithCovariance pose' in schemas[ODOMETRY].data.decode()
        channels = {c.topic: c for c in summary.channels.values()}
        assert set(channels) == set(TOPICS)
        assert all(c.message_encoding == 'cdr' for c in channels.values())
        assert summary.statistics is not None
        assert summary.statistics.message_count == 600
        # small chunks: 400 odometry messages of ~724 bytes span several chunks
        assert len(summary.chunk_indexes) >= 400 * 700 // CHUNK_SIZE_BYTES
        found: dict[str, list[tuple[int, bytes]]] = {}
        for _, channel, message in reader.iter_messages(log_time_order=True):
            found.setdefault(channel.topic, []).append((message.log_time, message.data))
    assert found == written


def test_messages_decode_with_the_jazzy_typestore(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics=TOPICS) as recorder:
        recorder.write('/cmd_vel', 5, twist_cdr(1.5, -0.25))
    [(_, data)] = _read_rosbags(tmp_path / 'bag')['/cmd_vel']
    twist = TYPESTORE.deserialize_cdr(data, TWIST)
    assert (twist.linear.x, twist.angular.z) == (1.5, -0.25)  # type: ignore[attr-defined]


def test_an_existing_directory_is_never_overwritten(tmp_path: Path) -> None:
    target = tmp_path / 'bag'
    target.mkdir()
    (target / 'keep.txt').write_text('mine')
    with pytest.raises(BagInputError, match=rf'{target}: exists already') as info:
        BagRecorder(target, topics=TOPICS)
    assert isinstance(info.value, InputError)
    assert [p.name for p in target.iterdir()] == ['keep.txt']
    assert (target / 'keep.txt').read_text() == 'mine'


def test_an_existing_file_is_never_overwritten(tmp_path: Path) -> None:
    target = tmp_path / 'bag'
    target.write_bytes(b'data')
    with pytest.raises(BagInputError, match='exists already'):
        BagRecorder(target, topics=TOPICS)
    assert target.read_bytes() == b'data'


def test_a_finished_bag_is_not_overwritten_by_a_second_recorder(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics=TOPICS) as recorder:
        written = _write_some(recorder, 5)
    with pytest.raises(BagInputError, match='exists already'):
        BagRecorder(tmp_path / 'bag', topics=TOPICS)
    assert _read_rosbags(tmp_path / 'bag') == written


def _record_then_raise(
    path: Path, error: BaseException, written: dict[str, list[tuple[int, bytes]]]
) -> None:
    """Record 120 odometry steps into ``written``, then fail inside the ``with`` block."""
    with BagRecorder(path, topics=TOPICS) as recorder:
        written.update(_write_some(recorder, 120))
        raise error


@pytest.mark.parametrize('error', [RuntimeError('node crashed'), KeyboardInterrupt()])
def test_an_exception_inside_the_context_still_leaves_a_readable_bag(
    tmp_path: Path, error: BaseException
) -> None:
    written: dict[str, list[tuple[int, bytes]]] = {}
    with pytest.raises(type(error)):
        _record_then_raise(tmp_path / 'bag', error, written)
    assert (tmp_path / 'bag' / 'metadata.yaml').is_file()
    assert len(written['/odom']) == 120
    assert _read_rosbags(tmp_path / 'bag') == written


def test_an_empty_recording_is_a_valid_bag(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics=TOPICS):
        pass
    with Reader(tmp_path / 'bag') as reader:
        assert sorted(c.topic for c in reader.connections) == sorted(TOPICS)
        assert reader.message_count == 0


def test_close_is_idempotent_and_write_after_close_is_refused(tmp_path: Path) -> None:
    recorder = BagRecorder(tmp_path / 'bag', topics=TOPICS)
    recorder.write('/odom', 0, _odom(0))
    recorder.close()
    recorder.close()
    with pytest.raises(BagError, match='recorder is closed'):
        recorder.write('/odom', 1, _odom(1))
    with pytest.raises(BagError, match='recorder is closed'):
        recorder.flush()
    assert recorder.counts == {'/odom': 1, '/cmd_vel': 0}


def test_unknown_topic_and_negative_stamp_are_refused(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics=TOPICS) as recorder:
        with pytest.raises(BagError, match=r'topic /tf was not registered'):
            recorder.write('/tf', 0, b'')
        with pytest.raises(BagError, match=r'stamp_ns must be >= 0, got -1'):
            recorder.write('/odom', -1, _odom(0))
        assert recorder.counts == {'/odom': 0, '/cmd_vel': 0}


@pytest.mark.parametrize(
    ('topics', 'match'),
    [
        ({'odom': ODOMETRY}, "topic 'odom' must be an absolute ROS name"),
        ({'/odom/': ODOMETRY}, 'must be an absolute ROS name'),
        ({'/odom': 'nav_msgs/Odometry'}, "'nav_msgs/Odometry' is not in the ROS 2 Jazzy"),
        ({'/odom': 'my_msgs/msg/Nope'}, 'my_msgs/msg/Nope'),
    ],
)
def test_bad_topics_are_refused_before_anything_is_created(
    tmp_path: Path, topics: dict[str, str], match: str
) -> None:
    with pytest.raises(BagInputError, match=match):
        BagRecorder(tmp_path / 'bag', topics=topics)
    assert not (tmp_path / 'bag').exists()


def test_flush_puts_the_messages_on_disk_before_close(tmp_path: Path) -> None:
    recorder = BagRecorder(tmp_path / 'bag', topics=TOPICS)
    recorder.write('/odom', 0, _odom(0))
    size_before = recorder.mcap_path.stat().st_size
    recorder.flush()
    recorder.flush()  # nothing pending: no empty chunk
    on_disk = recorder.mcap_path.read_bytes()
    assert len(on_disk) > size_before
    assert _odom(0) in on_disk
    recorder.close()
    with recorder.mcap_path.open('rb') as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    assert len(summary.chunk_indexes) == 1
    assert _read_rosbags(tmp_path / 'bag') == {'/odom': [(0, _odom(0))]}


def test_full_chunks_reach_the_disk_without_flush(tmp_path: Path) -> None:
    recorder = BagRecorder(tmp_path / 'bag', topics=TOPICS)
    n = 2 * CHUNK_SIZE_BYTES // len(_odom(0)) + 1
    for k in range(n):
        recorder.write('/odom', k, _odom(k))
    on_disk = recorder.mcap_path.read_bytes()
    assert _odom(0) in on_disk
    assert _odom(n // 2) in on_disk
    recorder.close()
