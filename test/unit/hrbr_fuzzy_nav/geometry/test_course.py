"""Tests of the course file format, its loader and the shipped courses."""

from __future__ import annotations

import csv
import math
from pathlib import Path
import re

import numpy as np
import pytest

from hrbr_fuzzy_nav.errors import CourseError
from hrbr_fuzzy_nav.geometry.course import (
    Course,
    check_waypoints,
    list_courses,
    load_course,
    make_course,
    polyline_length,
)
from hrbr_fuzzy_nav.resources import courses_dir
from hrbr_fuzzy_nav.types import Pose2D

REFERENCE_COURSES = Path(__file__).resolve().parents[5] / 'shared' / 'reference' / 'courses'
PAPER_COURSES = ('course1_figure8', 'course2_c', 'course3_b')
TUNING_COURSES = ('line_offset_1m', 'line_offset_2m', 'step_3m')


def _write(tmp_path: Path, text: str, name: str = 'x.yaml') -> Path:
    path = tmp_path / name
    path.write_text(text, encoding='utf-8')
    return path


def _error_for(path: Path) -> str:
    with pytest.raises(CourseError) as info:
        load_course(path)
    return str(info.value)


# --- good files --------------------------------------------------------------------------


def test_load_waypoint_file_with_defaults(tmp_path: Path) -> None:
    path = _write(tmp_path, 'name: l\nwaypoints: [[0, 0], [3, 4], [3, 10]]\n')
    course = load_course(path)
    assert course.name == 'l'
    assert course.description == ''
    assert course.speed_mps == 2.0
    np.testing.assert_array_equal(course.waypoints, [[0, 0], [3, 4], [3, 10]])
    assert course.waypoints.dtype == np.float64
    assert course.length_m == pytest.approx(5.0 + 6.0)
    # Default start: first waypoint, facing the first segment (atan2(4, 3)).
    assert course.start == Pose2D(0.0, 0.0, math.atan2(4.0, 3.0))
    assert course.source == path
    assert course.n_waypoints == 3


def test_load_file_with_speed_description_and_start(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        'name: s\ndescription: a line\nspeed: 1.5\nwaypoints: [[0, 0], [5, 0]]\n'
        'start: {x: 0.5, y: -2, yaw_deg: 90}\n',
    )
    course = load_course(path)
    assert course.description == 'a line'
    assert course.speed_mps == 1.5
    assert course.start.x == 0.5
    assert course.start.y == -2.0
    assert course.start.yaw == pytest.approx(math.pi / 2.0)


def test_load_corner_file_builds_arcs(tmp_path: Path) -> None:
    # An L with a 1 m radius corner at (4, 0): tangent points (3, 0) and (4, 1).
    path = _write(tmp_path, 'name: c\ncorners: [[0, 0, 0], [4, 0, 1], [4, 4, 0]]\nchord_step: 2\n')
    course = load_course(path)
    # 90° at r = 1: one chord is 2 sin 45° = 1.414 m <= 2 m.
    np.testing.assert_allclose(course.waypoints, [[0, 0], [3, 0], [4, 1], [4, 4]], atol=1e-12)


def test_waypoints_are_read_only(tmp_path: Path) -> None:
    course = load_course(_write(tmp_path, 'name: l\nwaypoints: [[0, 0], [1, 0]]\n'))
    with pytest.raises(ValueError, match='read-only'):
        course.waypoints[0, 0] = 1.0


def test_non_consecutive_repeated_points_are_allowed(tmp_path: Path) -> None:
    # A closed lap returns to its start (course2_c does).
    course = load_course(
        _write(tmp_path, 'name: l\nwaypoints: [[0, 0], [1, 0], [1, 1], [0, 0]]\n')
    )
    assert course.length_m == pytest.approx(2.0 + math.sqrt(2.0))


# --- bad files: every message names the file and the field -------------------------------


@pytest.mark.parametrize(
    ('text', 'field', 'problem'),
    [
        ('waypoints: [[0, 0], [1, 0]]\n', 'name', 'missing required field'),
        ('name: 3\nwaypoints: [[0, 0], [1, 0]]\n', 'name', 'must be text'),
        ("name: ''\nwaypoints: [[0, 0], [1, 0]]\n", 'name', 'must not be empty'),
        ('name: a\ndescription: [1]\nwaypoints: [[0, 0], [1, 0]]\n', 'description', 'text'),
        ('name: a\nspeed: 0\nwaypoints: [[0, 0], [1, 0]]\n', 'speed', 'must be > 0'),
        ('name: a\nspeed: -1\nwaypoints: [[0, 0], [1, 0]]\n', 'speed', 'must be > 0'),
        (
            'name: a\nspeed: fast\nwaypoints: [[0, 0], [1, 0]]\n',
            'speed',
            "finite number, got 'fast'",
        ),
        ('name: a\nspeed: .nan\nwaypoints: [[0, 0], [1, 0]]\n', 'speed', 'finite number, got nan'),
        (
            'name: a\nspeed: true\nwaypoints: [[0, 0], [1, 0]]\n',
            'speed',
            'finite number, got True',
        ),
        ('name: a\n', 'waypoints/corners', r'exactly one of the two is required \(missing\)'),
        (
            'name: a\nwaypoints: [[0, 0], [1, 0]]\ncorners: [[0, 0, 0], [1, 0, 0]]\n',
            'waypoints/corners',
            'both given',
        ),
        ('name: a\nwaypoints: [[0, 0]]\n', 'waypoints', 'needs at least 2 points, got 1'),
        ('name: a\nwaypoints: []\n', 'waypoints', 'needs at least 2 points, got 0'),
        ('name: a\nwaypoints: 5\n', 'waypoints', 'must be a list'),
        ('name: a\nwaypoints: [[0, 0], [1, 0], [1, 0]]\n', r'waypoints\[2\]', 'duplicates'),
        ('name: a\nwaypoints: [[0, 0], [0, 0]]\n', r'waypoints\[1\]', 'duplicates'),
        ('name: a\nwaypoints: [[0, 0], [1, 0, 2]]\n', r'waypoints\[1\]', r'must be \[x, y\]'),
        ('name: a\nwaypoints: [[0, 0], 7]\n', r'waypoints\[1\]', r'must be \[x, y\]'),
        (
            "name: a\nwaypoints: [[0, 0], [1, 0], [2, 0], [3, 'abc']]\n",
            r'waypoints\[3\]\[1\]',
            "must be a finite number, got 'abc'",
        ),
        ('name: a\nwaypoints: [[0, 0], [.inf, 0]]\n', r'waypoints\[1\]\[0\]', 'got inf'),
        ('name: a\nwaypoints: [[0, 0], [1, .nan]]\n', r'waypoints\[1\]\[1\]', 'got nan'),
        ('name: a\nwaypoints: [[0, 0], [1, null]]\n', r'waypoints\[1\]\[1\]', 'got None'),
        ('name: a\nwaypoints: [[0, 0], [1, 0]]\ncolour: red\n', 'colour', 'unknown field'),
        ('name: a\nwaypoints: [[0, 0], [1, 0]]\nchord_step: 1\n', 'chord_step', 'only used'),
        ('name: a\ncorners: [[0, 0, 0], [1, 0, 0]]\n', 'chord_step', 'missing required field'),
        (
            'name: a\ncorners: [[0, 0, 0], [1, 0, 0]]\nchord_step: 0\n',
            'chord_step',
            'must be > 0',
        ),
        (
            'name: a\ncorners: [[0, 0, 0], [1, 0]]\nchord_step: 1\n',
            r'corners\[1\]',
            r'must be \[x, y, radius\]',
        ),
        (
            'name: a\ncorners: [[0, 0, 0], [4, 0, 0], [4, 4, 0]]\nchord_step: 1\n',
            r'corners\[1\]\[2\]',
            'interior corner needs a radius > 0',
        ),
        (
            'name: a\ncorners: [[0, 0, 0], [1, 0, 3], [1, 4, 0]]\nchord_step: 1\n',
            r'corners\[1\]',
            'does not fit',
        ),
        (
            'name: a\nwaypoints: [[0, 0], [1, 0]]\nstart: [0, 0, 0]\n',
            'start',
            'must be a mapping',
        ),
        (
            'name: a\nwaypoints: [[0, 0], [1, 0]]\nstart: {x: 0, y: 0}\n',
            r'start\.yaw_deg',
            'missing required field',
        ),
        (
            'name: a\nwaypoints: [[0, 0], [1, 0]]\nstart: {x: 0, y: 0, yaw: 0}\n',
            r'start\.yaw',
            'unknown field',
        ),
        (
            "name: a\nwaypoints: [[0, 0], [1, 0]]\nstart: {x: 0, y: '1', yaw_deg: 0}\n",
            r'start\.y',
            "finite number, got '1'",
        ),
        ('- 1\n- 2\n', r'\(top level\)', 'must be a mapping'),
        ('', r'\(top level\)', 'got None'),
        ('just text\n', r'\(top level\)', 'must be a mapping'),
    ],
)
def test_bad_course_file_names_file_and_field(
    tmp_path: Path, text: str, field: str, problem: str
) -> None:
    path = _write(tmp_path, text)
    message = _error_for(path)
    assert re.match(rf'{re.escape(str(path))}: {field}: .*{problem}', message), message


def test_yaml_syntax_error_names_file_and_line(tmp_path: Path) -> None:
    path = _write(tmp_path, 'name: a\nwaypoints: [[0, 0], [1, 0]\n')
    message = _error_for(path)
    assert message.startswith(f'{path}: line ')
    assert 'invalid YAML' in message


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / 'nope.yaml'
    assert _error_for(path) == f'{path}: no such course file'


def test_missing_file_given_as_string(tmp_path: Path) -> None:
    path = tmp_path / 'nope.yaml'
    with pytest.raises(CourseError, match='no such course file'):
        load_course(str(path))


def test_directory(tmp_path: Path) -> None:
    assert _error_for(tmp_path) == f'{tmp_path}: is a directory, not a course file'


def test_undecodable_file(tmp_path: Path) -> None:
    path = tmp_path / 'x.yaml'
    path.write_bytes(b'name: \xff\xfe\n')
    assert 'cannot read course file' in _error_for(path)


def test_unknown_name_lists_shipped_courses() -> None:
    with pytest.raises(CourseError, match=r'no_such_course: unknown course; shipped .*course2_c'):
        load_course('no_such_course')


def test_course_error_is_a_value_error(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match='name'):
        load_course(_write(tmp_path, 'waypoints: [[0, 0], [1, 0]]\n'))


# --- make_course / check_waypoints -------------------------------------------------------


def test_make_course_defaults_and_validation() -> None:
    course = make_course('t', [[1.0, 1.0], [1.0, 3.0]])
    assert isinstance(course, Course)
    assert course.start == Pose2D(1.0, 1.0, math.pi / 2.0)
    assert course.length_m == 2.0
    assert course.source is None
    with pytest.raises(CourseError, match='speed'):
        make_course('t', [[0, 0], [1, 0]], speed_mps=math.nan)
    with pytest.raises(CourseError, match='start'):
        make_course('t', [[0, 0], [1, 0]], start=Pose2D(0.0, math.inf, 0.0))


@pytest.mark.parametrize(
    ('waypoints', 'match'),
    [
        ([[0, 0, 0], [1, 0, 0]], r'shape \(N, 2\)'),
        ([0.0, 1.0], r'shape \(N, 2\)'),
        ([[0, 0]], 'at least 2 points'),
        ([[0, 0], [math.nan, 1]], r'waypoints\[1\]\[0\]: must be a finite number, got nan'),
        ([[0, 0], [1e-12, 0]], r'waypoints\[1\]: duplicates'),
        ([['a', 0], [1, 0]], 'array of numbers'),
    ],
)
def test_check_waypoints_rejects(waypoints: object, match: str) -> None:
    with pytest.raises(CourseError, match=match):
        check_waypoints(waypoints)  # type: ignore[arg-type]


def test_polyline_length() -> None:
    assert polyline_length(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 0.0]])) == 9.0
    assert polyline_length(np.zeros((1, 2))) == 0.0


# --- shipped courses ---------------------------------------------------------------------


def test_list_courses_returns_every_shipped_course() -> None:
    names = [c.name for c in list_courses()]
    assert names == sorted(names)
    assert set(PAPER_COURSES + TUNING_COURSES) <= set(names)


@pytest.mark.parametrize('name', PAPER_COURSES + TUNING_COURSES)
def test_shipped_course_fields(name: str) -> None:
    course = load_course(name)
    assert course.name == name
    assert course.source == courses_dir() / f'{name}.yaml'
    assert course.speed_mps == 2.0
    assert len(course.description) > 40


@pytest.mark.parametrize(
    ('name', 'count', 'length_m'),
    [('course1_figure8', 25, 18.64), ('course2_c', 26, 105.42), ('course3_b', 46, 59.15)],
)
def test_paper_courses_match_paper_table(name: str, count: int, length_m: float) -> None:
    # PAPER.md §6: waypoint counts and lengths.
    course = load_course(name)
    assert course.n_waypoints == count
    assert course.length_m == pytest.approx(length_m, abs=0.006)
    assert course.start.x == 0.0
    assert course.start.y == 0.0


@pytest.mark.skipif(not REFERENCE_COURSES.is_dir(), reason='../shared/reference is not present')
@pytest.mark.parametrize('name', PAPER_COURSES)
def test_paper_courses_equal_reference_csv(name: str) -> None:
    with (REFERENCE_COURSES / f'{name}.csv').open(encoding='utf-8') as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == ['x_m', 'y_m']
    expected = np.array([[float(x), float(y)] for x, y in rows[1:]])
    np.testing.assert_array_equal(load_course(name).waypoints, expected)


@pytest.mark.parametrize(('name', 'offset_m'), [('line_offset_2m', 2.0), ('line_offset_1m', 1.0)])
def test_line_offset_tuning_courses(name: str, offset_m: float) -> None:
    course = load_course(name)
    np.testing.assert_array_equal(course.waypoints, [[0.0, 0.0], [5.0, 0.0]])
    assert course.length_m == 5.0
    # Chosen side: left of the direction of travel, heading parallel to the line.
    assert course.start == Pose2D(0.0, offset_m, 0.0)


def test_step_tuning_course() -> None:
    course = load_course('step_3m')
    np.testing.assert_array_equal(course.waypoints, [[0, 0], [1, 0], [1, 0.5], [3, 0.5]])
    assert course.waypoints[-1, 0] - course.waypoints[0, 0] == 3.0
    assert course.start == Pose2D(0.0, 0.0, 0.0)


def test_the_shipped_corners_example_is_built_from_its_corners() -> None:
    import yaml

    from hrbr_fuzzy_nav.geometry.builders import corner_path

    course = load_course('corners_example')
    data = yaml.safe_load(course.source.read_text(encoding='utf-8')) if course.source else {}
    assert 'waypoints' not in data
    expected = corner_path(data['corners'], chord_step_m=data['chord_step'])
    np.testing.assert_array_equal(course.waypoints, expected)
    # The arcs are tangent to the straights: a 90° left turn of radius 1.0 m at (8, 0) starts
    # 1.0 m before the corner, and no waypoint lies on an interior corner.
    assert [7.0, 0.0] in course.waypoints.tolist()
    for x, y, _ in data['corners'][1:-1]:
        assert np.min(np.hypot(*(course.waypoints - [x, y]).T)) > 0.25
    chords = np.hypot(*np.diff(course.waypoints, axis=0).T)
    assert np.all((chords <= data['chord_step'] + 1e-12) | (chords >= 1.0))  # arcs | straights
