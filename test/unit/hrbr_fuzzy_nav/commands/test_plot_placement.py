"""Plots draw the course where the run placed it (issue 17 §6, defect 2).

``run --start-pose 5 -3 2 --course-frame start_pose --plot P`` drew the course as written, and
its cross-track panel went from -17 m to +3 m beside a legend saying RMSE 0.0456 m.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.plotting import cross_track_errors

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.plotting import PlotRun

PLACED = ['--start-pose', '5', '-3', '2', '--course-frame', 'start_pose']


def capture_plots(monkeypatch: pytest.MonkeyPatch) -> list[tuple[Course, Sequence[PlotRun]]]:
    """Replace plot_runs by a recorder of the course and runs it is given."""
    drawn: list[tuple[Course, Sequence[PlotRun]]] = []

    def record(
        course: Course, runs: Sequence[PlotRun], out_path: Path, *, title: str = ''
    ) -> Path:
        del title
        drawn.append((course, runs))
        return out_path

    monkeypatch.setattr('hrbr_fuzzy_nav.plotting.plot_runs', record)
    return drawn


def assert_drawn_over_its_course(course: Course, run: PlotRun, *, max_error_m: float) -> None:
    assert course.start.x == pytest.approx(5.0, abs=1e-9)
    assert course.start.y == pytest.approx(-3.0, abs=1e-9)
    assert course.start.yaw == pytest.approx(2.0, abs=1e-9)
    _, errors = cross_track_errors(course, run)
    assert float(np.max(np.abs(errors))) < max_error_m


def test_run_plots_the_placed_course(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    drawn = capture_plots(monkeypatch)
    argv = ['run', '--course', 'course2_c', *PLACED, '--plot', str(tmp_path / 'p.png')]
    assert main(argv) == 0
    capsys.readouterr()
    ((course, runs),) = drawn
    assert_drawn_over_its_course(course, runs[0], max_error_m=0.2)  # max error 0.119 m


def test_run_plots_the_course_as_written_in_the_odom_frame(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    drawn = capture_plots(monkeypatch)
    assert main(['run', '--course', 'step_3m', '--plot', str(tmp_path / 'p.png')]) == 0
    capsys.readouterr()
    ((course, _),) = drawn
    assert course.start.x == 0.0
    assert course.start.yaw == 0.0
