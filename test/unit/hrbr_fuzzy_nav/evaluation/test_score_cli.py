"""``hrbr-nav score`` through ``cli.main``: metrics of a bag, and one-line errors (exit 2)."""

from __future__ import annotations

import json
import math
import re
from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.evaluation.bag_score import score_bag
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder

from .bag_builders import ODOMETRY, TWIST, RecordedRun, record_run, twist_cdr

if TYPE_CHECKING:
    from pathlib import Path

# record_run drives along y = 0.1 x from x = 0 to 7.96 m.
ON_LINE_COURSE = 'name: on_line\nspeed: 2.0\nwaypoints: [[0, 0], [8, 0.8]]\n'
# The same line moved up by 0.5 m: the robot runs parallel to it, on its right, at
# 0.5 cos(atan 0.1) = 0.5 / √1.01 m.
OFFSET_COURSE = 'name: offset\nspeed: 1.0\nwaypoints: [[0, 0.5], [8, 1.3]]\n'
OFFSET_M = 0.5 / math.sqrt(1.01)


@pytest.fixture(scope='module')
def run(tmp_path_factory: pytest.TempPathFactory) -> RecordedRun:
    return record_run(tmp_path_factory.mktemp('cli') / 'run')


@pytest.fixture(scope='module')
def courses(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp('courses')
    paths = {'on_line': folder / 'on_line.yaml', 'offset': folder / 'offset.yaml'}
    paths['on_line'].write_text(ON_LINE_COURSE)
    paths['offset'].write_text(OFFSET_COURSE)
    return paths


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    captured = capsys.readouterr()
    assert captured.out == ''
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith('error: ')
    assert 'Traceback' not in captured.err
    return lines[0]


def test_a_run_on_its_course_scores_zero_error(
    run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(['score', str(run.path), '--course', str(courses['on_line'])]) == 0
    captured = capsys.readouterr()
    assert captured.err == ''
    out = captured.out
    assert f'bag {run.path}\n' in out
    assert 'odometry             /odom (200 samples, header stamps)' in out
    assert 'commands             /cmd_vel (100 commands)' in out
    assert 'course on_line  speed 2 m/s' in out
    assert 'RMSE (paper)         0.0000 m' in out
    assert 'max error (paper)    0.0000 m' in out


def test_json_holds_the_score_and_the_bag_description(
    run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(['score', str(run.path), '--course', str(courses['offset']), '--json'])
    assert code == 0
    captured = capsys.readouterr()
    [line] = captured.out.splitlines()
    result = json.loads(line)
    assert result['rmse_m'] == pytest.approx(OFFSET_M, abs=1e-9)
    assert result['max_error_m'] == pytest.approx(OFFSET_M, abs=1e-9)
    assert result['cct_s'] == pytest.approx(result['path_length_m'] / 1.0)
    assert result['bag'] == str(run.path)
    assert result['course'] == 'offset'
    assert result['speed_mps'] == 1.0
    assert result['odom_topic'] == '/odom'
    assert result['cmd_topic'] == '/cmd_vel'
    assert result['counts'] == {'/odom': 200, '/cmd_vel': 100}
    assert result['topics'] == {'/odom': ODOMETRY, '/cmd_vel': TWIST}
    assert result['complete'] is True
    assert result['warnings'] == []
    expected, _ = score_bag(run.path, course=courses['offset'])
    for key, value in expected.to_dict().items():
        assert result[key] == value, key


def test_speed_option_sets_the_cct_speed(
    run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ['score', str(run.path), '--course', str(courses['offset']), '--json']
    assert main([*argv, '--speed', '1.5']) == 0
    result = json.loads(capsys.readouterr().out)
    assert result['speed_mps'] == 1.5
    assert result['cct_s'] == pytest.approx(result['path_length_m'] / 1.5)


def test_topics_can_be_named(
    run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ['score', str(run.path / 'run.mcap'), '--course', str(courses['on_line'])]
    assert main([*argv, '--odom-topic', 'odom', '--cmd-topic', '/cmd_vel', '--json']) == 0
    result = json.loads(capsys.readouterr().out)
    assert (result['odom_topic'], result['cmd_topic']) == ('/odom', '/cmd_vel')


def test_a_truncated_bag_scores_with_a_warning(
    tmp_path: Path, run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    data = (run.path / 'run.mcap').read_bytes()
    (tmp_path / 'cut.mcap').write_bytes(data[: int(0.6 * len(data))])
    argv = ['score', str(tmp_path / 'cut.mcap'), '--course', str(courses['offset']), '--json']
    assert main(argv) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert result['complete'] is False
    assert 0 < result['n_samples'] < 200
    assert result['rmse_m'] == pytest.approx(OFFSET_M, abs=1e-9)
    [warning] = captured.err.splitlines()
    assert warning.startswith(f'warning: {tmp_path / "cut.mcap"}: incomplete MCAP')
    assert f'read {result["bytes_read"]} of {int(0.6 * len(data))} bytes' in warning


def test_plot_writes_a_png(
    tmp_path: Path, run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / 'plots' / 'run.png'
    argv = ['score', str(run.path), '--course', str(courses['on_line']), '--plot', str(out)]
    assert main(argv) == 0
    assert out.read_bytes().startswith(b'\x89PNG\r\n\x1a\n')
    assert capsys.readouterr().err == f'plot: {out}\n'


# --------------------------------------------------------------------------- bad input → exit 2


@pytest.fixture(scope='module')
def bad_bags(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp('bad')
    (folder / 'not_a_bag').mkdir()
    (folder / 'not_a_bag' / 'readme.txt').write_text('hello')
    rng = np.random.default_rng(11)
    (folder / 'random.mcap').write_bytes(rng.integers(0, 256, 2048, dtype=np.uint8).tobytes())
    with BagRecorder(folder / 'no_odom', topics={'/cmd_vel': TWIST}) as recorder:
        recorder.write('/cmd_vel', 1, twist_cdr(1.0, 0.0))
    with BagRecorder(folder / 'two_odom', topics={'/a/odom': ODOMETRY, '/b/odom': ODOMETRY}):
        pass
    return {
        'missing': folder / 'missing',
        'not_a_bag': folder / 'not_a_bag',
        'random': folder / 'random.mcap',
        'no_odom': folder / 'no_odom',
        'two_odom': folder / 'two_odom',
    }


@pytest.mark.parametrize(
    ('bag', 'match'),
    [
        ('missing', 'missing: no such file or directory'),
        ('not_a_bag', 'not_a_bag: not a bag'),
        ('random', 'random.mcap: not a bag'),
        ('no_odom', 'no_odom: no nav_msgs/msg/Odometry topic in the bag'),
        ('two_odom', r'two_odom: several nav_msgs/msg/Odometry topics \(/a/odom, /b/odom\)'),
    ],
)
def test_bad_bags_exit_2_with_one_line(
    bad_bags: dict[str, Path],
    courses: dict[str, Path],
    capsys: pytest.CaptureFixture[str],
    bag: str,
    match: str,
) -> None:
    assert main(['score', str(bad_bags[bag]), '--course', str(courses['on_line'])]) == 2
    line = _one_error_line(capsys)
    assert str(bad_bags[bag]) in line
    assert re.search(match, line), line


@pytest.mark.parametrize(
    ('extra', 'match'),
    [
        (['--course', 'no_such_course'], 'error: no_such_course: unknown course; shipped'),
        (['--course', 'on_line', '--odom-topic', '/nope'], r'no topic /nope in the bag'),
        (['--course', 'on_line', '--cmd-topic', '/odom'], 'topic /odom is nav_msgs/msg/Odometry'),
        (['--course', 'on_line', '--speed', '0'], 'error: --speed: must be a speed in'),
        (['--course', 'on_line', '--speed', 'nan'], '--speed: must be .*, got nan'),
        (['--course', 'on_line', '--max-angular-velocity', '-1'], '--max-angular-velocity: m'),
    ],
)
def test_bad_options_exit_2_with_one_line(
    run: RecordedRun,
    courses: dict[str, Path],
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    match: str,
) -> None:
    argv = ['score', str(run.path), *extra]
    argv = [str(courses['on_line']) if a == 'on_line' else a for a in argv]
    assert main(argv) == 2
    line = _one_error_line(capsys)
    assert re.search(match, line), line


def test_an_invalid_course_file_exits_2(
    tmp_path: Path, run: RecordedRun, capsys: pytest.CaptureFixture[str]
) -> None:
    course = tmp_path / 'broken.yaml'
    course.write_text('name: broken\nwaypoints: [[0, 0]]\n')
    assert main(['score', str(run.path), '--course', str(course)]) == 2
    assert str(course) in _one_error_line(capsys)


def test_an_unknown_course_is_reported_even_for_a_missing_bag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(['score', str(tmp_path / 'nope'), '--course', 'no_such_course']) == 2
    assert 'no_such_course: unknown course' in _one_error_line(capsys)


def test_missing_course_option_is_a_usage_error(
    run: RecordedRun, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as info:
        main(['score', str(run.path)])
    assert info.value.code == 2
    assert 'the following arguments are required: --course' in capsys.readouterr().err


def test_an_undecodable_message_is_a_runtime_failure(
    tmp_path: Path, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    with BagRecorder(tmp_path / 'bag', topics={'/odom': ODOMETRY}) as recorder:
        recorder.write('/odom', 1, b'\x00\x01\x00\x00\x07')
    assert main(['score', str(tmp_path / 'bag'), '--course', str(courses['on_line'])]) == 1
    line = _one_error_line(capsys)
    assert f'{tmp_path / "bag"}: /odom: message 0 cannot be decoded as {ODOMETRY}' in line


@pytest.fixture(scope='module')
def run_with_course(tmp_path_factory: pytest.TempPathFactory) -> RecordedRun:
    return record_run(
        tmp_path_factory.mktemp('cli') / 'run', course_waypoints=[(0.0, 0.0), (8.0, 0.8)]
    )


def test_the_course_recorded_in_the_bag_is_checked_against_course(
    run_with_course: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    bag = str(run_with_course.path)
    assert main(['score', bag, '--course', str(courses['on_line'])]) == 0
    assert capsys.readouterr().err == ''  # the controller tracked this very course
    offset = str(courses['offset'])
    assert main(['score', bag, '--course', offset, '--json']) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)['course_topic'] == '/hrbr_controller/course'
    # Warned, naming the option, the topic and how far apart the two courses are (0.5 m).
    assert captured.err == (
        f'warning: {offset}: --course: differs from the course recorded in the bag on '
        '/hrbr_controller/course (2 waypoints vs 2, up to 0.500 m apart)\n'
    )
    assert main(['score', bag, '--course', offset, '--strict']) == 2
    line = _one_error_line(capsys)
    assert line.startswith(f'error: {offset}: --course: differs from the course recorded')
    assert 'up to 0.500 m apart' in line


def test_a_bag_without_a_recorded_course_is_scored_without_a_check(
    run: RecordedRun, courses: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(['score', str(run.path), '--course', str(courses['offset']), '--strict']) == 0
    assert capsys.readouterr().err == ''
