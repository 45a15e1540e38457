"""The comparison's figures: the paper's Figs. 4 and 6–13 from the runs (issue 5 §1).

matplotlib is imported (through :mod:`hrbr_fuzzy_nav.plotting`) only when
:func:`write_figures` draws.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.comparison.plan import (
    K_SWEEP_COURSE,
    LOOKAHEAD_SWEEP_COURSE,
    STEP_COURSE,
    CompareSettings,
    Job,
    effective_delay_s,
)
from hrbr_fuzzy_nav.experiment import result_plot_run
from hrbr_fuzzy_nav.geometry.course import load_course

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.plotting import PlotRun
    from hrbr_fuzzy_nav.runner import RunResult

__all__ = ['FIGURE_DPI', 'ZOOM_HALF_WIDTH_M', 'write_figures', 'zoom_center']

FIGURE_DPI = 100
ZOOM_HALF_WIDTH_M = 1.0


def zoom_center(course: Course, results: Sequence[RunResult]) -> tuple[float, float]:
    """Return the waypoint nearest to the largest distance any run strays from the course.

    The representative turn of the paper's zoomed figures: where the laws differ most.
    """
    from hrbr_fuzzy_nav.metrics import distance_to_polyline  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)

    best_distance, best_point = -1.0, course.waypoints[0]
    for result in results:
        x_m, y_m = result.column('x_m'), result.column('y_m')
        distances = distance_to_polyline(x_m, y_m, course.waypoints)
        j = int(np.argmax(distances))
        if distances[j] > best_distance:
            best_distance, best_point = float(distances[j]), np.array([x_m[j], y_m[j]])
    nearest = int(np.argmin(np.hypot(*(course.waypoints - best_point).T)))
    return float(course.waypoints[nearest, 0]), float(course.waypoints[nearest, 1])


def write_figures(
    settings: CompareSettings, jobs: Sequence[Job], results: Sequence[RunResult], folder: Path
) -> dict[str, str]:
    """Draw the comparison's figures into ``folder`` and return name → file name.

    One figure per course (trajectories, a zoom on a representative turn and ω(t) of every
    law: paper Figs. 8–13), the k sweep (Fig. 4), the lookahead sweep (Fig. 6) and the
    pure pursuit ω(t) on the step course (Fig. 7).
    """
    pairs = list(zip(jobs, results, strict=True))
    describe = (
        f'{settings.model} model, {settings.control_rate_hz:g} Hz, '
        f'delay {effective_delay_s(settings):g} s'
    )
    return {
        **_course_figures(settings.courses, pairs, folder, describe),
        **_sweep_figures(pairs, folder, describe),
    }


def _course_figures(
    courses: Sequence[str],
    pairs: Sequence[tuple[Job, RunResult]],
    folder: Path,
    describe: str,
) -> dict[str, str]:
    """Draw one figure per course with the main runs on it (paper Figs. 8–13).

    Args:
        courses: the compared courses, in order; one without main runs gets no figure.
        pairs: every job with its result.
        folder: where the PNGs go.
        describe: the model, rate and delay, for the titles.

    Returns:
        course name → file name.
    """
    from hrbr_fuzzy_nav.plotting import plot_comparison  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)

    figures: dict[str, str] = {}
    for course_name in courses:
        runs = [r for j, r in pairs if j.group == 'main' and j.course == course_name]
        if not runs:
            continue
        course = load_course(course_name)
        plot_runs = [result_plot_run(r) for r in runs]
        name = f'{course.name}.png'
        plot_comparison(
            course,
            plot_runs,
            folder / name,
            zoom_center_m=zoom_center(course, runs),
            zoom_half_width_m=ZOOM_HALF_WIDTH_M,
            title=f'{course.name}: {describe}',
            dpi=FIGURE_DPI,
        )
        figures[course.name] = name
    return figures


def _group_runs(pairs: Sequence[tuple[Job, RunResult]], group: str, label: str) -> list[PlotRun]:
    """The runs of one job group as plot records, labelled by ``label`` (law parameters, rmse)."""
    return [
        result_plot_run(r, label=label.format(**j.spec.law_params().values, rmse=r.score.rmse_m))
        for j, r in pairs
        if j.group == group
    ]


def _sweep_figures(
    pairs: Sequence[tuple[Job, RunResult]], folder: Path, describe: str
) -> dict[str, str]:
    """Draw the k sweep (Fig. 4), the lookahead sweep (Fig. 6) and the step ω(t) (Fig. 7).

    Args:
        pairs: every job with its result; a figure whose group has no runs is not drawn.
        folder: where the PNGs go.
        describe: the model, rate and delay, for the titles.

    Returns:
        figure name → file name.
    """
    from hrbr_fuzzy_nav.plotting import (  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)
        plot_angular_velocities,
        plot_sweep,
    )

    figures: dict[str, str] = {}
    k_runs = _group_runs(pairs, 'k_sweep', 'k = {far_point_k:g}')
    if k_runs:
        plot_sweep(
            load_course(K_SWEEP_COURSE),
            k_runs,
            folder / 'k_sweep.png',
            title=f'Fuzzy law, far-point factor k (Fig. 4): {describe}',
            dpi=FIGURE_DPI,
        )
        figures['k_sweep'] = 'k_sweep.png'
    lookahead_runs = _group_runs(
        pairs, 'lookahead_sweep', 'L = {lookahead_distance:.2f} m (√MSE {rmse:.3f} m)'
    )
    if lookahead_runs:
        plot_sweep(
            load_course(LOOKAHEAD_SWEEP_COURSE),
            lookahead_runs,
            folder / 'lookahead_sweep.png',
            title=f'Pure pursuit lookahead (Fig. 6): {describe}',
            dpi=FIGURE_DPI,
        )
        figures['lookahead_sweep'] = 'lookahead_sweep.png'
    step_runs = _group_runs(pairs, 'step', 'L = {lookahead_distance:.2f} m')
    if step_runs:
        plot_angular_velocities(
            step_runs,
            folder / 'step_omega.png',
            title=f'Pure pursuit ω on {STEP_COURSE} (Fig. 7): {describe}',
            dpi=FIGURE_DPI,
        )
        figures['step_omega'] = 'step_omega.png'
    return figures
