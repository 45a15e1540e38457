"""``tune`` says when the tuned controller is worse on hold-out courses (issue 17 §6, defect 4).

``tune --courses line_offset_2m step_3m --budget 200`` wrote a .fis far worse than the paper's
controller on the hold-out courses and printed only the training cost going down.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.tuning.report import ComparisonRow, holdout_regressions

if TYPE_CHECKING:
    from pathlib import Path


def _row(course: str, before: float, after: float, *, role: str = 'hold-out') -> ComparisonRow:
    return ComparisonRow(
        course=course,
        role=role,
        model='kinematic',
        rmse_before_m=before,
        rmse_after_m=after,
        max_error_before_m=0.0,
        max_error_after_m=0.0,
        cct_before_s=0.0,
        cct_after_s=0.0,
        completed_before=True,
        completed_after=True,
    )


def test_only_worse_hold_out_courses_are_named() -> None:
    rows = [_row('a', 0.1, 0.15), _row('b', 0.1, 0.07), _row('t', 0.1, 0.5, role='training')]
    assert holdout_regressions(rows) == [
        'the tuned controller is worse than the default on 1 of 2 hold-out courses '
        '(kinematic preset): a RMSE +50.0 %; hold-out mean +10.0 %'
    ]
    assert holdout_regressions([_row('b', 0.1, 0.05)]) == []


def test_an_over_fitted_tune_warns_on_the_console_and_in_the_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, report = tmp_path / 'tuned.fis', tmp_path / 'report'
    argv = ['tune', '--courses', 'line_offset_2m', 'step_3m', '--budget', '200', '-o', str(out)]
    argv += ['--holdout', 'course2_c', '--report', str(report), '--no-dynamic-report']
    assert main(argv) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if 'warning' in line]
    assert len(warnings) == 1, warnings
    assert warnings[0].startswith(
        f'warning: {out}: the tuned controller is worse than the default on 1 of 1 hold-out '
        'courses (kinematic preset): course2_c RMSE +'
    )
    assert '**Warning**: the tuned controller is worse' in (report / 'report.md').read_text()


def test_the_help_says_the_default_preset_is_not_the_real_one(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        main(['tune', '--help'])
    text = ' '.join(capsys.readouterr().out.split())
    assert '(default: config/kinematic.yaml, the simulation' in text
    assert 'NOT the real-robot preset config/kinematic_real.yaml' in text
