"""The three processes of ``closed-loop`` drive the course file's speed (issue 9).

Before, the controller and the evaluator took ``linear_velocity`` = 2.0 m/s whatever the course
said, so a course with ``speed: 1.0`` was driven at 2 m/s across processes (and at 1 m/s by
``hrbr-nav run``), and one with ``speed: 5.0`` was driven at 2 m/s instead of being refused.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrbr_fuzzy_nav.closed_loop import run_closed_loop
from hrbr_fuzzy_nav.errors import CourseError
from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run

if TYPE_CHECKING:
    from pathlib import Path

pytestmark = pytest.mark.ros

COURSE = """\
name: slow_line
description: a 2 m straight with a 0.3 m offset start, driven at 1 m/s
speed: {speed}
waypoints: [[0.0, 0.0], [2.0, 0.0]]
start: {{x: 0.0, y: 0.3, yaw_deg: 0.0}}
"""


def _course(tmp_path: Path, speed: float) -> Path:
    path = tmp_path / f'slow_line_{speed:g}.yaml'
    path.write_text(COURSE.format(speed=speed), encoding='utf-8')
    return path


def test_the_three_processes_drive_the_course_files_speed(tmp_path: Path) -> None:
    course = _course(tmp_path, 1.0)
    result = run_closed_loop(
        course=str(course),
        law='hrbr_fuzzy',
        out_dir=tmp_path / 'run',
        model='kinematic',
        lockstep=True,
        timeout_s=120.0,
    )
    assert result.score['completed'] is True
    assert result.score['speed_mps'] == 1.0  # the evaluator's scoring speed
    controller_log = (tmp_path / 'run' / 'hrbr_controller.log').read_text(encoding='utf-8')
    assert 'v = 1.0 m/s' in controller_log, controller_log
    commands = read_bag(result.bag_path).commands
    assert commands is not None
    moving = commands.linear_vel[commands.linear_vel != 0.0]
    assert moving.size > 50
    np.testing.assert_array_equal(moving, 1.0)
    # The evaluator scores CCT at the same speed: driven length / 1 m/s.
    path_length_m = result.score['path_length_m']
    assert isinstance(path_length_m, float)
    assert result.score['cct_s'] == pytest.approx(path_length_m / 1.0, rel=1e-12)
    local = execute_run(RunSpec(course_name=str(course), law='hrbr_fuzzy')).score.to_dict()
    for key in ('rmse_m', 'cct_s', 'n_scored'):
        assert result.score[key] == pytest.approx(local[key], abs=1e-6), key


def test_a_course_faster_than_the_jackal_is_refused_before_any_process_starts(
    tmp_path: Path,
) -> None:
    course = _course(tmp_path, 5.0)
    with pytest.raises(CourseError, match=r'slow_line_5\.yaml: speed: .*\(0, 2\] m/s.*5\.0'):
        run_closed_loop(course=str(course), law='hrbr_fuzzy', out_dir=tmp_path / 'run')
    assert not (tmp_path / 'run').exists()
