"""Messages name the right thing (issue 17 §6, defect 7)."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run, placed_course
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.placement import placement_for_start, pose_to_mapping
from hrbr_fuzzy_nav.resources import config_dir
from hrbr_fuzzy_nav.types import Pose2D
from test.unit.hrbr_fuzzy_nav.evaluation.bag_builders import (
    COURSE_TOPIC,
    ODOMETRY,
    PATH,
    TYPESTORE,
    odometry_cdr,
    path_cdr,
    yaw_quaternion,
)

if TYPE_CHECKING:
    from pathlib import Path

STRING = 'std_msgs/msg/String'
FAR = (5.0, -3.0, 2.0)


def _lines(capsys: pytest.CaptureFixture[str]) -> list[str]:
    return capsys.readouterr().err.splitlines()


def test_a_manifest_speed_is_named_as_the_speed_of_its_entry(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    manifest = tmp_path / 'runs.yaml'
    manifest.write_text(
        'runs:\n  - {bag: bag, course: course2_c, law: pure_pursuit, speed: 5}\n',
        encoding='utf-8',
    )
    assert main(['sim', 'validate', '--runs', str(manifest)]) == 2
    assert _lines(capsys) == [
        f'error: {manifest}: runs[0].speed: must be a speed in (0, 2] m/s, got 5'
    ]


@pytest.mark.parametrize(
    ('model', 'config', 'found', 'example'),
    [
        ('kinematic', 'jackal_real.yaml', 'dynamic', 'kinematic.yaml'),
        ('kinematic', 'jackal.yaml', 'dynamic', 'kinematic.yaml'),
        ('dynamic', 'kinematic_real.yaml', 'kinematic', 'jackal.yaml'),
        ('dynamic', 'kinematic.yaml', 'kinematic', 'jackal.yaml'),
    ],
)
def test_a_preset_of_the_other_model_says_which_model_it_is_for(
    model: str, config: str, found: str, example: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = config_dir() / config
    argv = ['run', '--course', 'step_3m', '--model', model, '--vehicle-config', str(path)]
    assert main(argv) == 2
    assert _lines(capsys) == [
        f'error: {path}: model: a {found} vehicle config, given for the {model} model; use '
        f'--model {found} with it, or a {model} config (e.g. config/{example})'
    ]


def _anchored_bag(path: Path) -> Pose2D:
    """A run anchored at FAR, recorded with the controller's status and placed ~/course."""
    spec = RunSpec(course_name='course2_c', law='hrbr_fuzzy').with_field_options(
        course_frame='start_pose', start_pose=FAR
    )
    run = execute_run(spec)
    placement = placement_for_start(load_course('course2_c').start, Pose2D(*FAR))
    status = json.dumps(
        {
            'state': 'running',
            'reason': '',
            'course_frame': 'start_pose',
            'placement': pose_to_mapping(placement),
        }
    )
    topics = {
        '/odometry/filtered': ODOMETRY,
        '/hrbr_controller/status': STRING,
        COURSE_TOPIC: PATH,
    }
    waypoints = [(float(x), float(y)) for x, y in placed_course(spec)[0].waypoints]
    with BagRecorder(path, topics=topics) as recorder:
        recorder.write(COURSE_TOPIC, 1, path_cdr(waypoints))
        data = TYPESTORE.serialize_cdr(TYPESTORE.types[STRING](data=status), STRING)
        recorder.write('/hrbr_controller/status', 2, bytes(data))
        for t_s, x, y, yaw in zip(
            run.column('t_s'),
            run.column('x_m'),
            run.column('y_m'),
            run.column('yaw_rad'),
            strict=True,
        ):
            stamp_ns = 1_000_000_000 + round(t_s * 1e9)
            odom = odometry_cdr(
                stamp_ns=stamp_ns, x_m=x, y_m=y, quaternion_xyzw=yaw_quaternion(yaw)
            )
            recorder.write('/odometry/filtered', stamp_ns, odom)
    return placement


def test_scoring_an_anchored_bag_in_another_frame_says_the_placement_differs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    placement = _anchored_bag(tmp_path / 'bag')
    assert main(['score', str(tmp_path / 'bag'), '--course', 'course2_c']) == 0
    assert not [line for line in _lines(capsys) if line.startswith('warning')]
    argv = ['score', str(tmp_path / 'bag'), '--course', 'course2_c', '--course-frame', 'odom']
    assert main(argv) == 0
    warnings = [line for line in _lines(capsys) if line.startswith('warning')]
    assert warnings == [
        'warning: course2_c: --course-frame: the placement differs from the one recorded in '
        f'the bag: the controller placed the course at x {placement.x:.3f} m, y '
        f'{placement.y:.3f} m, yaw {placement.yaw:.3f} rad (course_frame start_pose), '
        '--course-frame odom places it at x 0.000 m, y 0.000 m, yaw 0.000 rad; without '
        '--course-frame the bag is scored as recorded'
    ]
    assert main([*argv, '--strict']) == 2
    assert _lines(capsys)[0].startswith('error: course2_c: --course-frame: the placement differs')


def test_a_start_pose_without_a_course_frame_warns(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ['run', '--course', 'step_3m', '--start-pose', '1', '1', '0', '--json']
    assert main(argv) == 0
    assert _lines(capsys) == [
        'warning: --start-pose: the course stays as written (--course-frame odom, the '
        'default), so the robot starts off it; give --course-frame start_pose to place the '
        'course at the start pose (or --course-frame odom to keep it and silence this)'
    ]
    assert main([*argv, '--course-frame', 'odom']) == 0
    assert _lines(capsys) == []
