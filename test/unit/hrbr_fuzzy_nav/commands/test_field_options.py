"""``hrbr-nav run`` with the field options of issue 12: anchoring, start pose, speed ramp."""

from __future__ import annotations

import json

import pytest

from hrbr_fuzzy_nav.cli import main


def _run(capsys: pytest.CaptureFixture[str], *extra: str) -> dict[str, object]:
    argv = ['run', '--course', 'course2_c', '--law', 'hrbr_fuzzy', '--json', *extra]
    assert main(argv) == 0
    return dict(json.loads(capsys.readouterr().out))


def test_an_anchored_far_start_scores_as_from_the_course_start(
    capsys: pytest.CaptureFixture[str],
) -> None:
    origin = _run(capsys)
    far = _run(capsys, '--course-frame', 'start_pose', '--start-pose', '5', '-3', '2')
    unanchored = _run(capsys, '--start-pose', '5', '-3', '2', '--max-time', '5')
    assert far['completed'] is True
    assert far['rmse_m'] == pytest.approx(origin['rmse_m'], rel=0.0, abs=1e-9)
    assert far['max_error_m'] == pytest.approx(origin['max_error_m'], rel=0.0, abs=1e-9)
    assert unanchored['completed'] is False, 'the course as written is 5.8 m away'


def test_the_speed_ramp_changes_the_start_only(capsys: pytest.CaptureFixture[str]) -> None:
    plain = _run(capsys)
    ramped = _run(capsys, '--speed-ramp-distance', '0.5')
    assert ramped['completed'] is True
    assert ramped['rmse_m'] != plain['rmse_m']
    assert ramped['rmse_m'] == pytest.approx(plain['rmse_m'], abs=0.01)


@pytest.mark.parametrize(
    ('extra', 'named'),
    [
        (('--start-pose', '0', 'nan', '0'), '--start-pose'),
        (('--start-pose', '0', '0', '4'), '--start-pose'),
        (('--speed-ramp-time', '-1'), '--speed-ramp-time'),
        (('--speed-ramp-distance', 'inf'), '--speed-ramp-distance'),
    ],
)
def test_bad_field_options_exit_2_naming_the_option(
    capsys: pytest.CaptureFixture[str], extra: tuple[str, ...], named: str
) -> None:
    assert main(['run', '--course', 'course2_c', *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f'error: {named}: ')


def test_an_unknown_course_frame_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(['run', '--course-frame', 'map'])
    assert exit_info.value.code == 2
    assert "--course-frame: invalid choice: 'map'" in capsys.readouterr().err
