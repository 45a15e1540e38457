"""PNG figures of courses and runs (matplotlib, drawn off-screen with the Agg canvas).

matplotlib is imported inside the functions, so importing this module stays cheap, and no
global backend is changed: figures are built with :class:`matplotlib.figure.Figure` and an
explicit Agg canvas, never with ``pyplot``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import InputError

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    import numpy.typing as npt

    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['PlotRun', 'plot_course', 'plot_runs']


@dataclass(frozen=True, eq=False)
class PlotRun:
    """One run to draw.

    Attributes:
        label: legend text.
        x_m: positions x [m].
        y_m: positions y, same length as ``x_m`` [m].
        t_s: command times [s].
        angular_vel: commanded ω at ``t_s``, same length [rad/s].

    Raises:
        InputError: arrays of unequal length.
    """

    label: str
    x_m: FloatArray
    y_m: FloatArray
    t_s: FloatArray
    angular_vel: FloatArray

    def __post_init__(self) -> None:
        for name in ('x_m', 'y_m', 't_s', 'angular_vel'):
            object.__setattr__(self, name, np.asarray(getattr(self, name), dtype=np.float64))
        if len(self.x_m) != len(self.y_m):
            msg = f'PlotRun {self.label!r}: x_m and y_m differ in length'
            raise InputError(msg)
        if len(self.t_s) != len(self.angular_vel):
            msg = f'PlotRun {self.label!r}: t_s and angular_vel differ in length'
            raise InputError(msg)

    @classmethod
    def from_arrays(
        cls,
        label: str,
        x_m: npt.ArrayLike,
        y_m: npt.ArrayLike,
        t_s: npt.ArrayLike,
        angular_vel: npt.ArrayLike,
    ) -> PlotRun:
        """Build a run from any array-likes (converted to float64)."""
        return cls(
            label,
            np.asarray(x_m, dtype=np.float64),
            np.asarray(y_m, dtype=np.float64),
            np.asarray(t_s, dtype=np.float64),
            np.asarray(angular_vel, dtype=np.float64),
        )


def _draw_course(axes: Axes, course: Course) -> None:
    points = course.waypoints
    axes.plot(points[:, 0], points[:, 1], 'k--', linewidth=1.0, label=f'course {course.name}')
    axes.plot(points[:, 0], points[:, 1], 'k.', markersize=3)
    start = course.start
    axes.plot([start.x], [start.y], 'ks', markersize=7, fillstyle='none', label='start')
    arrow_m = max(0.05 * course.length_m, 0.3)
    axes.annotate(
        '',
        xy=(start.x + arrow_m * math.cos(start.yaw), start.y + arrow_m * math.sin(start.yaw)),
        xytext=(start.x, start.y),
        arrowprops={'arrowstyle': '->', 'color': 'k'},
    )
    axes.set_aspect('equal', adjustable='datalim')
    axes.set_xlabel('x [m]')
    axes.set_ylabel('y [m]')
    axes.grid(visible=True, alpha=0.3)


def _save(figure: Figure, out_path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415

    FigureCanvasAgg(figure)
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out_path, format='png', dpi=120)
    return out_path


def plot_course(course: Course, out_path: Path) -> Path:
    """Draw a course (waypoints, start pose) to a PNG file.

    Args:
        course: the course.
        out_path: the PNG file to write (parent folders are created).

    Returns:
        The path written.
    """
    from matplotlib.figure import Figure as FigureClass  # noqa: PLC0415 - heavy, only here

    figure = FigureClass(figsize=(7.0, 6.0), layout='constrained')
    axes = figure.add_subplot()
    _draw_course(axes, course)
    axes.set_title(
        f'{course.name}: {course.n_waypoints} waypoints, {course.length_m:.2f} m, '
        f'{course.speed_mps:g} m/s'
    )
    axes.legend(loc='best', fontsize='small')
    return _save(figure, out_path)


def plot_runs(course: Course, runs: Sequence[PlotRun], out_path: Path, *, title: str = '') -> Path:
    """Draw runs over their course and their ω(t) commands below, to a PNG file.

    Args:
        course: the course the runs drove.
        runs: the runs, each with a label.
        out_path: the PNG file to write (parent folders are created).
        title: figure title (default: the course name).

    Returns:
        The path written.
    """
    from matplotlib.figure import Figure as FigureClass  # noqa: PLC0415 - heavy, only here

    figure = FigureClass(figsize=(8.0, 9.0), layout='constrained')
    path_axes, omega_axes = figure.subplots(2, 1, height_ratios=[3.0, 1.2])
    _draw_course(path_axes, course)
    for run in runs:
        (line,) = path_axes.plot(run.x_m, run.y_m, linewidth=1.4, label=run.label)
        omega_axes.plot(run.t_s, run.angular_vel, linewidth=1.0, color=line.get_color())
    path_axes.legend(loc='best', fontsize='small')
    omega_axes.set_xlabel('t [s]')
    omega_axes.set_ylabel('ω [rad/s]')
    omega_axes.grid(visible=True, alpha=0.3)
    figure.suptitle(title or course.name)
    return _save(figure, out_path)
