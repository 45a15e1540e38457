"""Tests of the PNG figures: files are written and are valid PNG images."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.plotting import (
    OMEGA_LABEL,
    PlotRun,
    cross_track_errors,
    plot_course,
    plot_runs,
    runs_figure,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.figure import Figure

    from hrbr_fuzzy_nav.geometry.course import Course

PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


def _assert_png(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    assert data[12:16] == b'IHDR'
    width, height = int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')
    assert width > 100
    assert height > 100
    return width, height


def test_plot_course_writes_png(tmp_path: Path) -> None:
    out = tmp_path / 'sub' / 'course.png'
    written = plot_course(load_course('course2_c'), out)
    assert written == out
    _assert_png(out)


def test_plot_runs_writes_png_with_two_panels(tmp_path: Path) -> None:
    course = load_course('line_offset_1m')
    t = np.linspace(0.0, 2.5, 50)
    runs = [
        PlotRun.from_arrays('fuzzy', 2.0 * t, np.exp(-t), t, -np.exp(-t)),
        PlotRun.from_arrays('pure pursuit', 2.0 * t, np.exp(-2 * t), t, -2 * np.exp(-2 * t)),
    ]
    out = plot_runs(course, runs, tmp_path / 'runs.png', title='offset 1 m')
    width, height = _assert_png(out)
    assert height > width  # the path panel sits above the ω(t) panel


def test_plot_runs_without_runs(tmp_path: Path) -> None:
    _assert_png(plot_runs(load_course('step_3m'), [], tmp_path / 'empty.png'))


def test_plot_run_rejects_unequal_lengths() -> None:
    with pytest.raises(InputError, match='x_m and y_m'):
        PlotRun.from_arrays('bad', [0.0, 1.0], [0.0], [0.0], [0.0])
    with pytest.raises(InputError, match='t_s and angular_vel'):
        PlotRun.from_arrays('bad', [0.0], [0.0], [0.0, 1.0], [0.0])


def test_the_run_figure_has_a_cross_track_error_panel_and_a_commanded_omega_axis() -> None:
    course = load_course('line_offset_1m')
    t = np.linspace(0.0, 2.5, 50)
    run = PlotRun.from_arrays('hrbr_fuzzy (RMSE 0.1 m)', 2.0 * t, np.exp(-t), t, -np.exp(-t))
    figure = runs_figure(course, [run], title='line_offset_1m: hrbr_fuzzy')
    path_axes, error_axes, omega_axes = figure.axes
    assert figure.get_suptitle() == 'line_offset_1m: hrbr_fuzzy'
    assert (error_axes.get_xlabel(), error_axes.get_ylabel()) == (
        'distance driven [m]',
        'dist_err_line [m]',
    )
    assert omega_axes.get_ylabel() == OMEGA_LABEL == 'commanded ω [rad/s]'
    legend = path_axes.get_legend()
    assert legend is not None
    assert [text.get_text() for text in legend.get_texts()][-1] == run.label
    # The error panel's curve is the run's dist_err_line against the distance it drove.
    distance_m, dist_err_line = cross_track_errors(course, run)
    curve = error_axes.get_lines()[0]
    np.testing.assert_array_equal(curve.get_xdata(), distance_m)
    np.testing.assert_array_equal(curve.get_ydata(), dist_err_line)
    assert curve.get_color() == path_axes.get_lines()[-1].get_color()


def test_cross_track_errors_follow_the_sign_convention_and_stop_at_completion() -> None:
    course = load_course('line_offset_1m')  # a straight along +x from (0, 0)
    x = np.linspace(0.0, course.waypoints[-1, 0] + 3.0, 200)
    run = PlotRun.from_arrays('right of the line', x, np.full(200, -0.2), [], [])
    distance_m, dist_err_line = cross_track_errors(course, run)
    assert dist_err_line[5] == pytest.approx(0.2)  # right of the segment direction: positive
    assert len(dist_err_line) < 200  # the poses past completion are not drawn
    assert distance_m[-1] == pytest.approx(x[len(dist_err_line) - 1] - x[0])


def test_the_run_plot_titles_the_law(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from hrbr_fuzzy_nav import plotting
    from hrbr_fuzzy_nav.experiment import RunSpec, execute_run, plot_results

    titles: list[str] = []
    original = plotting.runs_figure

    def spy(course: Course, runs: Sequence[PlotRun], *, title: str = '') -> Figure:
        titles.append(title)
        return original(course, runs, title=title)

    monkeypatch.setattr(plotting, 'runs_figure', spy)
    result = execute_run(RunSpec(course_name='step_3m', law='pure_pursuit'))
    plot_results('step_3m', [result], tmp_path / 'run.png')
    assert titles == ['step_3m: pure_pursuit (kinematic model, in-process)']
    _assert_png(tmp_path / 'run.png')
