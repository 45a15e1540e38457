"""Tests of the PNG figures: files are written and are valid PNG images."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.plotting import PlotRun, plot_course, plot_runs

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
