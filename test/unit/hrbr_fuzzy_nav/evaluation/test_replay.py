"""read_bag / score_bag: recorder → MCAP (or SQLite 3) → arrays → the one score()."""

from __future__ import annotations

import math
import shutil
from typing import TYPE_CHECKING

from mcap.reader import make_reader
import numpy as np
import pytest
from rosbags.rosbag2 import Reader, Writer
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.errors import BagError, BagInputError, CourseError, InputError
from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag
from hrbr_fuzzy_nav.evaluation.bag_score import score_bag
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from hrbr_fuzzy_nav.geometry.angles import quaternion_to_yaw
from hrbr_fuzzy_nav.geometry.course import load_course, make_course
from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory, score

from .bag_builders import (
    ODOMETRY,
    TWIST,
    TWIST_STAMPED,
    RecordedRun,
    odometry_cdr,
    record_run,
    twist_cdr,
    yaw_quaternion,
)

if TYPE_CHECKING:
    from pathlib import Path

    from hrbr_fuzzy_nav.evaluation.bag_reader import BagData
    from hrbr_fuzzy_nav.types import FloatArray


def _assert_same_run(bag: BagData, run: RecordedRun, n_odom: int | None = None) -> None:
    """The bag's arrays are the first ``n_odom`` recorded samples, exactly (yaw to 1e-12)."""
    n = run.x_m.size if n_odom is None else n_odom
    np.testing.assert_array_equal(bag.trajectory.t_s, run.stamp_ns[:n] / 1e9)
    np.testing.assert_array_equal(bag.trajectory.x_m, run.x_m[:n])
    np.testing.assert_array_equal(bag.trajectory.y_m, run.y_m[:n])
    np.testing.assert_allclose(bag.trajectory.yaw_rad, run.yaw_rad[:n], rtol=0.0, atol=1e-12)


def _assert_same_commands(bag: BagData, run: RecordedRun, n_cmd: int | None = None) -> None:
    n = run.linear_vel.size if n_cmd is None else n_cmd
    assert bag.commands is not None
    expected_ns = run.cmd_stamp_ns[:n]
    if bag.time_source == 'header' and bag.cmd_topic and bag.topics[bag.cmd_topic] == TWIST:
        # Plain Twist has only its log time; replay moves it onto the odometry header clock,
        # which the recorder logged 0.5 ms late (record_run).
        np.testing.assert_allclose(bag.commands.t_s, (expected_ns - 500_000) / 1e9, atol=1e-9)
        return
    np.testing.assert_array_equal(bag.commands.t_s, expected_ns / 1e9)
    np.testing.assert_array_equal(bag.commands.linear_vel, run.linear_vel[:n])
    np.testing.assert_array_equal(bag.commands.angular_vel, run.angular_vel[:n])


# --------------------------------------------------------------------------- round trips


@pytest.fixture(scope='module')
def recorded_run(tmp_path_factory: pytest.TempPathFactory) -> RecordedRun:
    """One bag shared by the read-only tests of this module."""
    return record_run(tmp_path_factory.mktemp('bags') / 'run')


def test_round_trip_gives_back_the_same_arrays(recorded_run: RecordedRun) -> None:
    bag = read_bag(recorded_run.path)
    _assert_same_run(bag, recorded_run)
    _assert_same_commands(bag, recorded_run)
    assert bag.odom_topic == '/odom'
    assert bag.cmd_topic == '/cmd_vel'
    assert bag.topics == {'/odom': ODOMETRY, '/cmd_vel': TWIST}
    assert bag.counts == {'/odom': 200, '/cmd_vel': 100}
    assert bag.time_source == 'header'
    assert bag.complete
    assert bag.warnings == ()
    assert bag.bytes_read == bag.bytes_total == (recorded_run.path / 'run.mcap').stat().st_size


def test_the_yaw_crosses_pi_and_comes_back_wrapped(recorded_run: RecordedRun) -> None:
    yaw = read_bag(recorded_run.path).trajectory.yaw_rad
    assert yaw.max() > 3.1
    assert yaw.min() < -3.0
    assert np.all(np.abs(yaw) <= math.pi)


def test_a_bare_mcap_file_reads_the_same(recorded_run: RecordedRun) -> None:
    bag = read_bag(recorded_run.path / 'run.mcap')
    _assert_same_run(bag, recorded_run)
    _assert_same_commands(bag, recorded_run)
    assert bag.complete
    assert bag.warnings == ()


def test_summary_is_json_ready(recorded_run: RecordedRun) -> None:
    summary = read_bag(recorded_run.path).summary()
    assert summary['bag'] == str(recorded_run.path)
    assert summary['odom_topic'] == '/odom'
    assert summary['counts'] == {'/odom': 200, '/cmd_vel': 100}
    assert summary['odometry_samples'] == 200
    assert summary['command_samples'] == 100
    assert summary['complete'] is True
    assert summary['warnings'] == []


def test_zero_header_stamps_fall_back_to_log_time(tmp_path: Path) -> None:
    run = record_run(tmp_path / 'bag', n_odom=50, header_stamps=False)
    bag = read_bag(run.path)
    assert bag.time_source == 'log'
    _assert_same_run(bag, run)  # run.stamp_ns holds the log times here


def test_twist_stamped_commands_use_their_header_stamps(tmp_path: Path) -> None:
    run = record_run(tmp_path / 'bag', n_odom=50, cmd_type=TWIST_STAMPED)
    bag = read_bag(run.path)
    assert bag.topics['/cmd_vel'] == TWIST_STAMPED
    _assert_same_commands(bag, run)


def _write_db3(path: Path, run: RecordedRun) -> None:
    """Copy a recorded MCAP bag into a SQLite 3 bag with the plain rosbags writer."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with Reader(run.path) as reader, Writer(path, version=9) as writer:
        connections = {
            c.id: writer.add_connection(c.topic, c.msgtype, typestore=typestore)
            for c in reader.connections
        }
        for connection, timestamp, data in reader.messages():
            writer.write(connections[connection.id], timestamp, data)


def test_sqlite3_bags_read_the_same(tmp_path: Path, recorded_run: RecordedRun) -> None:
    _write_db3(tmp_path / 'db3bag', recorded_run)
    for path in (tmp_path / 'db3bag', tmp_path / 'db3bag' / 'db3bag.db3'):
        bag = read_bag(path)
        _assert_same_run(bag, recorded_run)
        _assert_same_commands(bag, recorded_run)
        assert bag.counts == {'/odom': 200, '/cmd_vel': 100}
        assert bag.complete


# --------------------------------------------------------------------------- topic choice


def test_the_only_odometry_topic_is_found_under_a_namespace(tmp_path: Path) -> None:
    run = record_run(
        tmp_path / 'bag',
        n_odom=20,
        odom_topic='/j100_0000/platform/odom/filtered',
        cmd_topic='/j100_0000/cmd_vel',
        cmd_type=TWIST_STAMPED,
        extra_topics={'/j100_0000/platform/cmd_vel_unstamped_viz': 'std_msgs/msg/String'},
    )
    bag = read_bag(run.path)
    assert bag.odom_topic == '/j100_0000/platform/odom/filtered'
    assert bag.cmd_topic == '/j100_0000/cmd_vel'
    _assert_same_run(bag, run)


@pytest.fixture(scope='module')
def two_odometry_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp('two') / 'bag'
    topics = {
        '/odom': ODOMETRY,
        '/odometry/filtered': ODOMETRY,
        '/cmd_vel': TWIST,
        '/teleop/cmd_vel': TWIST,
    }
    with BagRecorder(path, topics=topics) as recorder:
        for k in range(10):
            for topic, x_m in (('/odom', 1.0), ('/odometry/filtered', 2.0)):
                recorder.write(
                    topic,
                    k,
                    odometry_cdr(
                        stamp_ns=k + 1, x_m=x_m, y_m=0.0, quaternion_xyzw=yaw_quaternion(0.0)
                    ),
                )
            recorder.write('/cmd_vel', k, twist_cdr(1.0, 0.0))
            recorder.write('/teleop/cmd_vel', k, twist_cdr(0.0, 0.0))
    return path


def test_several_odometry_topics_need_a_choice(two_odometry_bag: Path) -> None:
    with pytest.raises(BagInputError, match=r'several .*\(/odom, /odometry/filtered\)'):
        read_bag(two_odometry_bag)
    bag = read_bag(two_odometry_bag, odom_topic='/odometry/filtered', cmd_topic='/cmd_vel')
    assert np.all(bag.trajectory.x_m == 2.0)
    assert bag.cmd_topic == '/cmd_vel'
    assert read_bag(two_odometry_bag, odom_topic='odom').odom_topic == '/odom'


def test_several_command_topics_give_no_commands_and_a_warning(two_odometry_bag: Path) -> None:
    bag = read_bag(two_odometry_bag, odom_topic='/odom')
    assert bag.commands is None
    assert bag.cmd_topic is None
    assert any('several command topics (/cmd_vel, /teleop/cmd_vel)' in w for w in bag.warnings)


@pytest.mark.parametrize(
    ('kwargs', 'match'),
    [
        ({'odom_topic': '/nope'}, r'no topic /nope in the bag \(Odometry topics: /odom, /odom'),
        ({'odom_topic': '/cmd_vel'}, 'topic /cmd_vel is geometry_msgs/msg/Twist, not nav_msgs'),
        ({'odom_topic': '/odom', 'cmd_topic': '/x'}, r'no topic /x .*command topics: /cmd_vel'),
        ({'odom_topic': '/odom', 'cmd_topic': '/odom'}, 'topic /odom is nav_msgs/msg/Odometry'),
    ],
)
def test_topics_asked_for_must_exist_with_the_right_type(
    two_odometry_bag: Path, kwargs: dict[str, str], match: str
) -> None:
    with pytest.raises(BagInputError, match=match) as info:
        read_bag(two_odometry_bag, **kwargs)
    assert str(two_odometry_bag) in str(info.value)


def test_a_bag_without_odometry_is_refused_with_its_topics(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics={'/cmd_vel': TWIST}) as recorder:
        recorder.write('/cmd_vel', 1, twist_cdr(1.0, 0.0))
    with pytest.raises(
        BagInputError,
        match=r'bag: no nav_msgs/msg/Odometry topic in the bag \(topics: /cmd_vel \(geometry',
    ):
        read_bag(tmp_path / 'bag')


def test_an_empty_odometry_topic_is_refused(tmp_path: Path) -> None:
    with BagRecorder(tmp_path / 'bag', topics={'/odom': ODOMETRY}):
        pass
    with pytest.raises(BagInputError, match=r'topic /odom holds no usable .*\(0 read\)'):
        read_bag(tmp_path / 'bag')


# --------------------------------------------------------------------------- bad input


def test_missing_paths_are_input_errors(tmp_path: Path) -> None:
    with pytest.raises(BagInputError, match=rf'{tmp_path}/nope: no such file or directory'):
        read_bag(tmp_path / 'nope')


def test_a_directory_that_is_not_a_bag_is_refused(tmp_path: Path) -> None:
    (tmp_path / 'notes.txt').write_text('hello')
    with pytest.raises(BagInputError, match=rf'{tmp_path}: not a bag'):
        read_bag(tmp_path)


@pytest.mark.parametrize('name', ['random.mcap', 'random.db3', 'random.bag', 'random'])
def test_random_bytes_are_not_a_bag(tmp_path: Path, name: str) -> None:
    rng = np.random.default_rng(7)
    (tmp_path / name).write_bytes(rng.integers(0, 256, 4096, dtype=np.uint8).tobytes())
    with pytest.raises(BagInputError, match=rf'{tmp_path / name}: not a bag') as info:
        read_bag(tmp_path / name)
    assert isinstance(info.value, InputError)


def test_random_bytes_after_the_mcap_magic_read_as_an_empty_cut_off_file(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    garbage = rng.integers(0, 256, 4096, dtype=np.uint8).tobytes()
    (tmp_path / 'x.mcap').write_bytes(b'\x89MCAP0\r\n' + garbage)
    with pytest.raises(BagInputError, match=r'no nav_msgs/msg/Odometry .*incomplete \(read'):
        read_bag(tmp_path / 'x.mcap')


def test_non_finite_and_unnormalisable_poses_are_dropped_with_a_warning(tmp_path: Path) -> None:
    poses = [
        (0.0, 0.0, yaw_quaternion(0.0)),
        (math.nan, 0.0, yaw_quaternion(0.0)),
        (1.0, 0.0, (0.0, 0.0, 0.0, 0.0)),
        (2.0, math.inf, yaw_quaternion(0.0)),
        (3.0, 0.5, (0.0, 0.0, 2.0, 2.0)),  # not unit-norm, but fine: yaw π/2
    ]
    with BagRecorder(tmp_path / 'bag', topics={'/odom': ODOMETRY}) as recorder:
        for k, (x_m, y_m, q) in enumerate(poses):
            recorder.write(
                '/odom', k, odometry_cdr(stamp_ns=k + 1, x_m=x_m, y_m=y_m, quaternion_xyzw=q)
            )
    bag = read_bag(tmp_path / 'bag')
    np.testing.assert_array_equal(bag.trajectory.x_m, [0.0, 3.0])
    np.testing.assert_array_equal(bag.trajectory.t_s, [1e-9, 5e-9])
    assert bag.trajectory.yaw_rad[1] == pytest.approx(math.pi / 2, abs=1e-15)
    assert bag.warnings == (
        f'{tmp_path / "bag"}: /odom: dropped 3 of 5 odometry messages with a non-finite '
        'position or a quaternion that cannot be normalised',
    )


def test_odometry_stamped_out_of_order_is_dropped_with_a_warning(tmp_path: Path) -> None:
    stamps = [10, 20, 15, 30, 30, 25, 40]
    with BagRecorder(tmp_path / 'bag', topics={'/odom': ODOMETRY}) as recorder:
        for k, stamp_ns in enumerate(stamps):
            data = odometry_cdr(
                stamp_ns=stamp_ns, x_m=float(k), y_m=0.0, quaternion_xyzw=yaw_quaternion(0.0)
            )
            recorder.write('/odom', 100 + k, data)
    bag = read_bag(tmp_path / 'bag')
    np.testing.assert_array_equal(bag.trajectory.x_m, [0.0, 1.0, 3.0, 4.0, 6.0])
    np.testing.assert_array_equal(bag.trajectory.t_s, np.array([10, 20, 30, 30, 40]) / 1e9)
    assert len(bag.warnings) == 1
    assert 'dropped 2 odometry messages stamped before' in bag.warnings[0]


@pytest.mark.parametrize(
    ('q', 'yaw'),
    [
        ((0.0, 0.0, 0.0, 1.0), 0.0),
        ((0.0, 0.0, math.sin(0.5), math.cos(0.5)), 1.0),
        ((0.0, 0.0, 3 * math.sin(-1.2), 3 * math.cos(-1.2)), -2.4),
        # 90° roll then yaw 0.3: R = Rz(0.3) Rx(π/2) has yaw 0.3
        (
            (
                math.sqrt(0.5) * math.cos(0.15),
                math.sqrt(0.5) * math.sin(0.15),
                math.sqrt(0.5) * math.sin(0.15),
                math.sqrt(0.5) * math.cos(0.15),
            ),
            0.3,
        ),
    ],
)
def test_quaternion_to_yaw_golden_values(q: tuple[float, float, float, float], yaw: float) -> None:
    assert float(quaternion_to_yaw(*q)) == pytest.approx(yaw, abs=1e-14)


# --------------------------------------------------------------------------- cut-off recordings


@pytest.fixture(scope='module')
def long_run(tmp_path_factory: pytest.TempPathFactory) -> RecordedRun:
    """600 odometry messages: about seven 64 KiB chunks."""
    return record_run(tmp_path_factory.mktemp('long') / 'run', n_odom=600)


def _expected_prefix(run: RecordedRun, cut: int) -> tuple[int, int]:
    """Odometry and command messages in the chunks that end at or before byte ``cut``.

    Independent of the scanner: chunk offsets from the mcap library's summary of the complete
    file, message log times from the rosbags reader.
    """
    with (run.path / 'run.mcap').open('rb') as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    complete = [c for c in summary.chunk_indexes if c.chunk_start_offset + c.chunk_length <= cut]
    if not complete:
        return 0, 0
    last_ns = max(c.message_end_time for c in complete)
    log_ns: dict[str, list[int]] = {}
    with Reader(run.path) as reader:
        for connection, timestamp, _ in reader.messages():
            log_ns.setdefault(connection.topic, []).append(timestamp)
    return (
        sum(t <= last_ns for t in log_ns['/odom']),
        sum(t <= last_ns for t in log_ns['/cmd_vel']),
    )


@pytest.mark.parametrize('fraction', [0.15, 0.3, 0.5, 0.62, 0.77, 0.9, 0.97])
def test_a_truncated_mcap_is_read_up_to_its_last_complete_chunk(
    tmp_path: Path, long_run: RecordedRun, fraction: float
) -> None:
    data = (long_run.path / 'run.mcap').read_bytes()
    cut = int(fraction * len(data))
    (tmp_path / 'cut.mcap').write_bytes(data[:cut])
    n_odom, n_cmd = _expected_prefix(long_run, cut)
    assert 0 < n_odom < 600
    bag = read_bag(tmp_path / 'cut.mcap')
    assert not bag.complete
    assert bag.bytes_total == cut
    assert 0 < bag.bytes_read <= cut
    _assert_same_run(bag, long_run, n_odom)
    _assert_same_commands(bag, long_run, n_cmd)
    assert bag.counts == {'/odom': n_odom, '/cmd_vel': n_cmd}
    [warning] = bag.warnings
    assert warning.startswith(f'{tmp_path / "cut.mcap"}: incomplete MCAP')
    assert f'read {bag.bytes_read} of {cut} bytes' in warning
    assert f'{n_odom + n_cmd} messages' in warning


def test_a_cut_exactly_at_a_chunk_boundary_keeps_that_chunk(
    tmp_path: Path, long_run: RecordedRun
) -> None:
    data = (long_run.path / 'run.mcap').read_bytes()
    with (long_run.path / 'run.mcap').open('rb') as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    second = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)[1]
    for cut in (
        second.chunk_start_offset + second.chunk_length,  # chunk complete, its index missing
        second.chunk_start_offset + second.chunk_length - 1,  # chunk torn by one byte
    ):
        (tmp_path / 'cut.mcap').write_bytes(data[:cut])
        n_odom, _ = _expected_prefix(long_run, cut)
        bag = read_bag(tmp_path / 'cut.mcap')
        assert bag.trajectory.x_m.size == n_odom
        _assert_same_run(bag, long_run, n_odom)


@pytest.mark.parametrize('cut', [0, 7, 8, 20, 200, 30_000])
def test_a_recording_cut_before_its_first_chunk_has_no_odometry(
    tmp_path: Path, long_run: RecordedRun, cut: int
) -> None:
    data = (long_run.path / 'run.mcap').read_bytes()
    (tmp_path / 'cut.mcap').write_bytes(data[:cut])
    with pytest.raises(BagInputError, match=str(tmp_path / 'cut.mcap')):
        read_bag(tmp_path / 'cut.mcap')


def test_a_cut_inside_the_summary_loses_nothing(tmp_path: Path, long_run: RecordedRun) -> None:
    data = (long_run.path / 'run.mcap').read_bytes()
    (tmp_path / 'cut.mcap').write_bytes(data[:-100])
    bag = read_bag(tmp_path / 'cut.mcap')
    assert not bag.complete
    _assert_same_run(bag, long_run)
    _assert_same_commands(bag, long_run)


def test_a_truncated_mcap_inside_a_bag_directory_is_scanned(
    tmp_path: Path, long_run: RecordedRun
) -> None:
    shutil.copytree(long_run.path, tmp_path / 'run')
    mcap = tmp_path / 'run' / 'run.mcap'
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) // 2])
    bag = read_bag(tmp_path / 'run')
    n_odom, _ = _expected_prefix(long_run, len(data) // 2)
    _assert_same_run(bag, long_run, n_odom)
    assert not bag.complete
    assert bag.warnings[0] == f'{tmp_path / "run"}: run.mcap has no MCAP footer'
    assert 'incomplete MCAP' in bag.warnings[1]


def test_a_recorder_killed_mid_run_leaves_a_scorable_directory(tmp_path: Path) -> None:
    """Snapshot the bag directory while recording: no metadata.yaml, no MCAP summary."""
    recorder = BagRecorder(tmp_path / 'live', topics={'/odom': ODOMETRY})
    for k in range(150):
        recorder.write(
            '/odom',
            k,
            odometry_cdr(
                stamp_ns=k + 1, x_m=0.1 * k, y_m=0.0, quaternion_xyzw=yaw_quaternion(0.0)
            ),
        )
    recorder.flush()
    shutil.copytree(tmp_path / 'live', tmp_path / 'crashed')
    recorder.close()
    assert not (tmp_path / 'crashed' / 'metadata.yaml').exists()
    bag = read_bag(tmp_path / 'crashed')
    np.testing.assert_array_equal(bag.trajectory.x_m, 0.1 * np.arange(150))
    assert not bag.complete
    assert 'no metadata.yaml' in bag.warnings[0]
    assert 'read 1' in bag.warnings[1]  # "read <n> of <n> bytes"


def test_a_corrupt_chunk_stops_the_scan_there(tmp_path: Path, long_run: RecordedRun) -> None:
    data = bytearray((long_run.path / 'run.mcap').read_bytes()[:-100])
    with (long_run.path / 'run.mcap').open('rb') as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    third = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)[2]
    # overwrite the chunk's record length with a huge value: unreadable from there on
    data[third.chunk_start_offset + 1 : third.chunk_start_offset + 9] = (2**40).to_bytes(
        8, 'little'
    )
    (tmp_path / 'bad.mcap').write_bytes(bytes(data))
    n_odom, _ = _expected_prefix(long_run, third.chunk_start_offset)
    bag = read_bag(tmp_path / 'bad.mcap')
    _assert_same_run(bag, long_run, n_odom)
    assert f'at byte {bag.bytes_read}' in bag.warnings[0]


# --------------------------------------------------------------------------- scoring


@pytest.fixture(scope='module')
def line_course_waypoints() -> FloatArray:
    return np.array([[0.0, 0.0], [4.0, 0.4], [8.0, 0.8]])


def test_score_bag_equals_score_on_the_same_arrays(
    recorded_run: RecordedRun, line_course_waypoints: FloatArray
) -> None:
    course = make_course('line', line_course_waypoints, speed_mps=1.5)
    result, bag = score_bag(recorded_run.path, course=course, max_angular_velocity=3.0)
    trajectory = Trajectory(
        t_s=recorded_run.stamp_ns / 1e9,
        x_m=recorded_run.x_m,
        y_m=recorded_run.y_m,
        yaw_rad=recorded_run.yaw_rad,
    )
    commands = CommandLog(
        t_s=recorded_run.cmd_stamp_ns / 1e9,
        linear_vel=recorded_run.linear_vel,
        angular_vel=recorded_run.angular_vel,
    )
    expected = score(
        trajectory,
        line_course_waypoints,
        speed_mps=1.5,
        commands=commands,
        max_angular_velocity=3.0,
    )
    got, want = result.to_dict(), expected.to_dict()
    assert got.keys() == want.keys()
    for key, value in want.items():  # the yaw differs in the last bit (quaternion round trip)
        assert got[key] == (value if value is None else pytest.approx(value, rel=1e-12)), key
    assert result.n_samples == 200
    assert bag.odom_topic == '/odom'
    # the commands' |ω| runs linearly from 4 to 0 to 4: a quarter of them reach 3 rad/s
    assert result.saturation_fraction == pytest.approx(0.25, abs=0.02)


def test_score_bag_speed_defaults_to_the_course_speed(
    recorded_run: RecordedRun, line_course_waypoints: FloatArray
) -> None:
    course = make_course('line', line_course_waypoints, speed_mps=2.0)
    at_course_speed, _ = score_bag(recorded_run.path, course=course)
    at_one, _ = score_bag(recorded_run.path, course=course, speed_mps=1.0)
    assert at_course_speed.cct_s == pytest.approx(at_course_speed.path_length_m / 2.0)
    assert at_one.cct_s == pytest.approx(at_one.path_length_m / 1.0)


def test_score_bag_loads_shipped_courses_by_name(recorded_run: RecordedRun) -> None:
    result, _ = score_bag(recorded_run.path, course='course2_c')
    course = load_course('course2_c')
    bag = read_bag(recorded_run.path)
    expected = score(
        bag.trajectory, course.waypoints, speed_mps=course.speed_mps, commands=bag.commands
    )
    assert result.to_dict() == expected.to_dict()


def test_an_unknown_course_fails_before_the_bag_is_read(tmp_path: Path) -> None:
    with pytest.raises(CourseError, match='no_such_course: unknown course'):
        score_bag(tmp_path / 'missing', course='no_such_course')


def test_bag_errors_are_bag_errors(tmp_path: Path) -> None:
    assert issubclass(BagInputError, BagError)
    with pytest.raises(BagError):
        read_bag(tmp_path / 'missing')
