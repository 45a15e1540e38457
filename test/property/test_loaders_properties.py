"""Generated input to the loaders: the course file, the ``.fis`` reader and the score (issue 6 §2).

* Course files: generated valid YAML documents load and give back their waypoints exactly;
  mutated ones (a required field removed, a value replaced by text/NaN/inf/None/a list, a point
  repeated, an unknown field) and random text raise :class:`CourseError`, never anything else.
* ``.fis`` files: every generated system written with ``write_fis`` reads back equal with
  ``read_fis`` and rewrites byte for byte; random bytes and damaged valid files raise
  :class:`FisError` (or read as a valid system), never anything else.
* :func:`score`: finite trajectories give finite metrics with rmse ≤ max error and a completed
  flag consistent with the scored window; non-finite or mismatched inputs raise
  :class:`InputError`.
"""

from __future__ import annotations

import copy
import math
from typing import TYPE_CHECKING

from hypothesis import assume, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
import yaml

from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem, read_fis, write_fis
from hrbr_fuzzy_nav.errors import CourseError, FisError, InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory, score

from .strategies import fuzzy_systems

if TYPE_CHECKING:
    from pathlib import Path

coordinate = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False, allow_infinity=False)
step = st.floats(min_value=1e-3, max_value=50.0, allow_nan=False)
heading = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False)
plain_text = st.text(
    alphabet=st.characters(blacklist_categories=('Cc', 'Cs', 'Co', 'Cn')), min_size=1, max_size=20
).filter(lambda s: s.strip() != '')


@pytest.fixture(scope='module')
def scratch(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A file path for the generated inputs; every example rewrites it."""
    return tmp_path_factory.mktemp('loaders') / 'generated'


# ----------------------------------------------------------------------------- course files


@st.composite
def polylines(draw: st.DrawFn, *, min_points: int = 2, max_points: int = 8) -> list[list[float]]:
    """Points with every segment at least 1 mm long (no zero-length segment)."""
    x, y = draw(coordinate), draw(coordinate)
    points = [[x, y]]
    for _ in range(draw(st.integers(min_points - 1, max_points - 1))):
        length, angle = draw(step), draw(heading)
        x, y = x + length * math.cos(angle), y + length * math.sin(angle)
        points.append([x, y])
    return points


@st.composite
def course_documents(draw: st.DrawFn) -> dict[str, object]:
    doc: dict[str, object] = {'name': draw(plain_text), 'waypoints': draw(polylines())}
    if draw(st.booleans()):
        doc['speed'] = draw(st.floats(min_value=0.01, max_value=10.0))
    if draw(st.booleans()):
        doc['description'] = draw(st.text(max_size=40))
    if draw(st.booleans()):
        doc['start'] = {'x': draw(coordinate), 'y': draw(coordinate), 'yaw_deg': draw(coordinate)}
    return doc


def _write_yaml(path: Path, doc: object) -> None:
    path.write_text(yaml.safe_dump(doc, allow_unicode=True), encoding='utf-8')


@given(course_documents())
def test_valid_course_documents_load_and_round_trip_their_waypoints(
    scratch: Path, doc: dict[str, object]
) -> None:
    path = scratch.with_suffix('.yaml')
    _write_yaml(path, doc)
    course = load_course(path)
    assert course.name == doc['name']
    np.testing.assert_array_equal(course.waypoints, np.array(doc['waypoints']))
    assert course.speed_mps == doc.get('speed', 2.0)
    if 'start' in doc:
        start = doc['start']
        assert isinstance(start, dict)
        assert (course.start.x, course.start.y) == (start['x'], start['y'])
        assert course.start.yaw == pytest.approx(math.radians(start['yaw_deg']))


NOT_A_NUMBER = st.one_of(
    st.text(max_size=8),
    st.just(math.nan),
    st.just(math.inf),
    st.just(-math.inf),
    st.none(),
    st.lists(st.integers(-3, 3), max_size=3),
)


@st.composite
def broken_course_documents(draw: st.DrawFn) -> dict[str, object]:
    """A valid document with exactly one change that makes it invalid."""
    doc = copy.deepcopy(draw(course_documents()))
    points = doc['waypoints']
    assert isinstance(points, list)
    kind = draw(
        st.sampled_from(
            ('remove', 'speed', 'name', 'waypoints', 'point', 'coordinate', 'start', 'dup', 'key')
        )
    )
    if kind == 'remove':
        del doc[draw(st.sampled_from(('name', 'waypoints')))]
    elif kind == 'speed':
        doc['speed'] = draw(st.one_of(NOT_A_NUMBER, st.floats(max_value=0.0), st.booleans()))
    elif kind == 'name':
        doc['name'] = draw(
            st.one_of(st.none(), st.just(math.nan), st.integers(), st.lists(st.text(), max_size=2))
        )
    elif kind == 'waypoints':
        doc['waypoints'] = draw(
            st.one_of(
                st.text(max_size=8),
                st.just(math.nan),
                st.none(),
                st.just([]),
                st.lists(coordinate, min_size=1, max_size=3),
            )
        )
    elif kind == 'point':
        index = draw(st.integers(0, len(points) - 1))
        points[index] = draw(
            st.one_of(st.text(max_size=8), st.none(), st.just(math.inf), st.just([1.0]))
        )
    elif kind == 'coordinate':
        index = draw(st.integers(0, len(points) - 1))
        points[index][draw(st.integers(0, 1))] = draw(NOT_A_NUMBER)
    elif kind == 'start':
        start: dict[str, object] = {'x': 0.0, 'y': 0.0, 'yaw_deg': 0.0}
        start[draw(st.sampled_from(('x', 'y', 'yaw_deg')))] = draw(NOT_A_NUMBER)
        doc['start'] = start
    elif kind == 'dup':
        index = draw(st.integers(0, len(points) - 1))
        points.insert(index + 1, list(points[index]))
    else:
        doc[draw(plain_text.filter(lambda k: k not in _COURSE_KEYS))] = 1
    return doc


_COURSE_KEYS = ('name', 'description', 'speed', 'waypoints', 'corners', 'chord_step', 'start')


@given(broken_course_documents())
def test_mutated_course_documents_raise_course_error(scratch: Path, doc: object) -> None:
    path = scratch.with_suffix('.yaml')
    _write_yaml(path, doc)
    with pytest.raises(CourseError, match='generated'):
        load_course(path)


@given(st.one_of(st.binary(max_size=200), st.text(max_size=200).map(str.encode)))
def test_random_bytes_as_a_course_raise_course_error(scratch: Path, data: bytes) -> None:
    path = scratch.with_suffix('.yaml')
    path.write_bytes(data)
    with pytest.raises(CourseError):
        load_course(path)


# ----------------------------------------------------------------------------- .fis files


@settings(max_examples=100)
@given(fuzzy_systems())
def test_write_fis_then_read_fis_round_trips_every_file_exactly(
    scratch: Path, system: FuzzySystem
) -> None:
    path = scratch.with_suffix('.fis')
    write_fis(system, path, overwrite=True)
    again = read_fis(path)
    assert again == system
    copy_path = scratch.with_suffix('.again.fis')
    write_fis(again, copy_path, overwrite=True)
    assert copy_path.read_bytes() == path.read_bytes()


def _read_or_fis_error(path: Path) -> None:
    message = ''
    try:
        system = read_fis(path)
    except FisError as err:
        message = str(err)
    else:
        assert isinstance(system, FuzzySystem)
    assert not message or message.startswith(str(path))


@given(st.binary(max_size=400))
def test_random_bytes_as_a_fis_raise_fis_error(scratch: Path, data: bytes) -> None:
    path = scratch.with_suffix('.fis')
    path.write_bytes(data)
    _read_or_fis_error(path)


@settings(max_examples=100)
@given(
    fuzzy_systems(),
    st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(('drop', 'dup', 'cut', 'edit')))),
    st.text(max_size=12),
)
def test_damaged_valid_fis_files_raise_fis_error(
    scratch: Path, system: FuzzySystem, damage: list[tuple[int, str]], noise: str
) -> None:
    path = scratch.with_suffix('.fis')
    write_fis(system, path, overwrite=True)
    lines = path.read_text(encoding='utf-8').split('\n')
    assume(damage)
    for position, kind in damage:
        if not lines:
            break
        k = position % len(lines)
        if kind == 'drop':
            del lines[k]
        elif kind == 'dup':
            lines.insert(k, lines[k])
        elif kind == 'cut':
            lines[k] = lines[k][: position % (len(lines[k]) + 1)]
        else:
            cut = position % (len(lines[k]) + 1)
            lines[k] = lines[k][:cut] + noise + lines[k][cut:]
    path.write_text('\n'.join(lines), encoding='utf-8')
    _read_or_fis_error(path)


# ----------------------------------------------------------------------------- score


@st.composite
def trajectories(draw: st.DrawFn) -> Trajectory:
    n = draw(st.integers(1, 40))
    dt = draw(st.lists(st.floats(min_value=0.0, max_value=1.0), min_size=n, max_size=n))
    xy = st.floats(min_value=-60.0, max_value=60.0, allow_nan=False)
    return Trajectory(
        t_s=np.cumsum(dt),
        x_m=np.array(draw(st.lists(xy, min_size=n, max_size=n))),
        y_m=np.array(draw(st.lists(xy, min_size=n, max_size=n))),
        yaw_rad=np.array(draw(st.lists(heading, min_size=n, max_size=n))),
    )


@st.composite
def command_logs(draw: st.DrawFn) -> CommandLog:
    n = draw(st.integers(0, 30))
    dt = draw(st.lists(st.floats(min_value=0.0, max_value=1.0), min_size=n, max_size=n))
    speed = st.floats(min_value=-2.0, max_value=2.0)
    omega = st.floats(min_value=-4.0, max_value=4.0)
    return CommandLog(
        t_s=np.cumsum(dt),
        linear_vel=np.array(draw(st.lists(speed, min_size=n, max_size=n))),
        angular_vel=np.array(draw(st.lists(omega, min_size=n, max_size=n))),
    )


@settings(max_examples=150)
@given(
    trajectories(),
    polylines(max_points=6).map(lambda p: [[x / 20.0, y / 20.0] for x, y in p]),
    st.floats(min_value=0.01, max_value=10.0),
    st.none() | command_logs(),
)
def test_score_of_finite_input_is_finite_and_consistent(
    trajectory: Trajectory,
    waypoints: list[list[float]],
    speed_mps: float,
    commands: CommandLog | None,
) -> None:
    try:
        result = score(trajectory, waypoints, speed_mps=speed_mps, commands=commands)
    except CourseError:
        assume(False)  # scaling the polyline down made a segment shorter than the tolerance
        raise
    for value in (
        result.rmse_m,
        result.max_error_m,
        result.cct_s,
        result.rmse_time_weighted_m,
        result.rms_nearest_m,
        result.max_nearest_m,
        result.path_length_m,
    ):
        assert math.isfinite(value)
        assert value >= 0.0
    assert result.rmse_m <= result.max_error_m
    assert result.rmse_time_weighted_m <= result.max_error_m
    assert result.rms_nearest_m <= result.max_nearest_m
    assert result.cct_s == pytest.approx(result.path_length_m / speed_mps)
    assert result.n_samples == len(trajectory)
    assert 1 <= result.n_scored <= result.n_samples
    if result.completed:
        assert math.isfinite(result.completion_time_s)
    else:
        assert math.isnan(result.completion_time_s)
        assert result.n_scored == result.n_samples
    # The command metrics cover the commands of the scored window: up to the completing sample
    # (the stops sent after completion are not part of the run), all of them otherwise.
    if commands is None or len(commands) == 0:
        in_run = 0
    elif result.completed:
        in_run = int(np.sum(commands.t_s <= trajectory.t_s[result.n_scored - 1]))
    else:
        in_run = len(commands)
    if in_run == 0:
        assert math.isnan(result.saturation_fraction)
    else:
        assert 0.0 <= result.saturation_fraction <= 1.0


BAD_NUMBER = st.sampled_from((math.nan, math.inf, -math.inf))


@given(trajectories(), st.sampled_from(('t_s', 'x_m', 'y_m', 'yaw_rad')), BAD_NUMBER, st.data())
def test_non_finite_trajectories_raise_input_error(
    good: Trajectory, column: str, bad: float, data: st.DataObject
) -> None:
    values = {name: np.array(getattr(good, name)) for name in ('t_s', 'x_m', 'y_m', 'yaw_rad')}
    values[column][data.draw(st.integers(0, len(good) - 1))] = bad
    with pytest.raises(InputError, match=column):
        Trajectory(**values)


@given(trajectories(), st.sampled_from(('t_s', 'x_m', 'y_m', 'yaw_rad')))
def test_mismatched_trajectory_columns_raise_input_error(good: Trajectory, column: str) -> None:
    values = {name: np.array(getattr(good, name)) for name in ('t_s', 'x_m', 'y_m', 'yaw_rad')}
    values[column] = np.append(values[column], 0.0 if column != 't_s' else values['t_s'][-1])
    with pytest.raises(InputError, match='equal lengths'):
        Trajectory(**values)


@given(
    trajectories(),
    st.sampled_from(('speed_mps', 'max_angular_velocity', 'far_point_k', 'waypoints')),
    st.one_of(BAD_NUMBER, st.floats(max_value=0.0)),
)
def test_non_finite_score_arguments_raise_input_error(
    trajectory: Trajectory, argument: str, bad: float
) -> None:
    kwargs: dict[str, float] = {'speed_mps': 1.0, 'max_angular_velocity': 4.0, 'far_point_k': 0.95}
    waypoints = [[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]]
    if argument == 'waypoints':
        assume(not math.isfinite(bad))
        waypoints[1][1] = bad
    elif argument == 'far_point_k':
        assume(not math.isfinite(bad) or bad < 0.0)
        kwargs[argument] = bad
    else:
        kwargs[argument] = bad
    with pytest.raises(InputError):
        score(
            trajectory,
            waypoints,
            speed_mps=kwargs['speed_mps'],
            max_angular_velocity=kwargs['max_angular_velocity'],
            far_point_k=kwargs['far_point_k'],
        )


@given(trajectories(), command_logs(), st.sampled_from(('linear_vel', 'angular_vel')), BAD_NUMBER)
def test_non_finite_commands_raise_input_error(
    trajectory: Trajectory, good: CommandLog, column: str, bad: float
) -> None:
    assume(len(good) > 0)
    values = {name: np.array(getattr(good, name)) for name in ('t_s', 'linear_vel', 'angular_vel')}
    values[column][-1] = bad
    with pytest.raises(InputError, match=column):
        score(trajectory, [[0.0, 0.0], [1.0, 0.0]], speed_mps=1.0, commands=CommandLog(**values))
