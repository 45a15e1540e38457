"""``closed-loop`` stops by itself when the robot is far off the course (issue 17 §6)."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main

if TYPE_CHECKING:
    from pathlib import Path

pytestmark = pytest.mark.ros


def test_the_default_geofence_aborts_a_run_far_off_the_course(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The course as written, the robot started 8 m to its left: the 5 m default fence trips.
    argv = ['closed-loop', '--course', 'course2_c', '--model', 'kinematic', '--json']
    argv += ['--start-pose', '0', '8', '0', '--course-frame', 'odom', '--out', str(tmp_path)]
    assert main(argv) == 0
    score = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert score['aborted'] is True
    assert score['completed'] is False
    assert 'max_cross_track_error = 5 m' in score['abort_reason']
    assert score['path_length_m'] < 1.0, 'stopped at once, not driven away'
