"""A simulated run stops by itself when the robot leaves the course (issue 17 §6, defect 1).

``closed-loop --rate 0`` once free-ran the simulator ahead of the controller: the robot drove
1.3 km off the course and a 131 MB bag was written before a manual stop.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.closed_loop import ClosedLoopResult
from hrbr_fuzzy_nav.experiment import DEFAULT_MAX_CROSS_TRACK_ERROR_M, RunSpec, execute_run

if TYPE_CHECKING:
    from collections.abc import Mapping


@pytest.mark.parametrize('rate', ['0', '-1', 'nan'])
def test_closed_loop_refuses_a_rate_that_free_runs_the_simulator(
    rate: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(['closed-loop', '--rate', rate, '--out', 'never_made']) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert err[0].startswith('error: --rate: must be a finite real-time factor > 0')
    assert not Path('never_made').exists()


def test_an_in_process_run_far_off_the_course_is_aborted_by_the_geofence(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # The course as written, the robot started 8 m to its left: it never gets near.
    argv = ['run', '--course', 'course2_c', '--start-pose', '0', '8', '0', '--json']
    assert main([*argv, '--course-frame', 'odom']) == 0
    result = json.loads(capsys.readouterr().out)
    assert result['aborted'] is True
    assert result['completed'] is False
    assert 'max_cross_track_error = 5 m' in result['abort_reason']
    assert result['sim_time_s'] < 1.0, 'stopped at once, not at the time limit'


def test_the_default_geofence_changes_no_shipped_run() -> None:
    assert DEFAULT_MAX_CROSS_TRACK_ERROR_M == 5.0
    for course in ('course1_figure8', 'course2_c', 'course3_b'):
        fenced = execute_run(RunSpec(course_name=course, law='pure_pursuit'))
        free = execute_run(
            RunSpec(course_name=course, law='pure_pursuit', max_cross_track_error_m=0)
        )
        assert fenced.abort_reason == ''
        assert fenced.score.to_dict() == free.score.to_dict()


def test_the_runner_geofence_names_the_value_and_the_limit() -> None:
    spec = RunSpec(course_name='course2_c', law='hrbr_fuzzy', max_cross_track_error_m=0.05)
    result = execute_run(spec)
    assert result.abort_reason.startswith('geofence: cross-track error |dist_err_line| = ')
    assert result.to_dict()['aborted'] is True
    assert result.abort_reason.endswith('> max_cross_track_error = 0.05 m')


def test_closed_loop_hands_the_geofence_to_the_controller_and_reports_the_abort(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    seen: list[Mapping[str, Mapping[str, object]]] = []

    def fake_run(**kwargs: object) -> ClosedLoopResult:
        extra = kwargs['extra_parameters']
        assert isinstance(extra, dict)
        seen.append(extra)
        score = {
            'law': kwargs['law'],
            'completed': False,
            'aborted': True,
            'abort_reason': 'geofence: cross-track error |dist_err_line| = 5.010 m > '
            'max_cross_track_error = 5 m',
            'rmse_m': 2.0,
            'max_error_m': 5.01,
            'cct_s': 3.0,
        }
        return ClosedLoopResult(score, tmp_path / 'bag', {}, 1.0)

    monkeypatch.setattr('hrbr_fuzzy_nav.closed_loop.run_closed_loop', fake_run)
    assert main(['closed-loop', '--model', 'kinematic', '--out', str(tmp_path / 'r')]) == 0
    assert seen[-1]['hrbr_controller']['max_cross_track_error'] == 5.0
    out = capsys.readouterr().out
    assert 'hrbr_fuzzy     abort' in out
    assert 'hrbr_fuzzy aborted: geofence: cross-track error' in out
    argv = ['closed-loop', '--max-cross-track-error', '0', '--out', str(tmp_path / 'r2')]
    assert main(argv) == 0
    assert seen[-1]['hrbr_controller']['max_cross_track_error'] == 0.0
    assert main(['closed-loop', '--max-cross-track-error', '-1']) == 2
    assert capsys.readouterr().err.startswith('error: --max-cross-track-error: ')


def test_closed_loop_help_shows_the_timeout_and_the_geofence(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        main(['closed-loop', '--help'])
    text = ' '.join(capsys.readouterr().out.split())
    assert 'wall-clock limit [s] (default 1800)' in text
    assert '(default 5; 0 = off)' in text
    assert 'default: a free id in 1-101' in text
