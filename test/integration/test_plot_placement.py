"""``closed-loop --plot`` draws the course where the controller placed it (issue 17 §6)."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.plotting import cross_track_errors
from test.unit.hrbr_fuzzy_nav.commands.test_plot_placement import (
    PLACED,
    assert_drawn_over_its_course,
    capture_plots,
)

if TYPE_CHECKING:
    from pathlib import Path

pytestmark = pytest.mark.ros


def test_closed_loop_plots_the_placed_course(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    drawn = capture_plots(monkeypatch)
    argv = ['closed-loop', '--course', 'course1_figure8', '--model', 'kinematic', '--lockstep']
    argv += [*PLACED, '--out', str(tmp_path / 'run'), '--plot', str(tmp_path / 'p.png')]
    assert main([*argv, '--json']) == 0
    score = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert score['completed'] is True
    ((course, runs),) = drawn
    assert_drawn_over_its_course(course, runs[0], max_error_m=0.2)
    _, errors = cross_track_errors(course, runs[0])
    assert float(np.max(np.abs(errors))) == pytest.approx(score['max_error_m'], abs=1e-6)
