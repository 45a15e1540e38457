"""Figures of predicted vs real runs: paths over the course, and e against distance along it."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    from hrbr_fuzzy_nav.calibration.validate import Comparison

__all__ = ['plot_comparisons']


def plot_comparisons(
    comparisons: Sequence[Comparison], out_path: Path, *, title: str, max_models: int = 6
) -> None:
    """One PNG: per real run, the paths over the course (left) and e(s) (right).

    Comparisons of the same run (several models) share a row; the real run is drawn once, in
    black.

    Args:
        comparisons: what to draw (grouped by run name, in order).
        out_path: the PNG to write.
        title: the figure title.
        max_models: at most this many models per run are drawn.
    """
    import matplotlib as mpl  # noqa: PLC0415 - matplotlib: heavy, only when plotting

    mpl.use('Agg')
    import matplotlib.pyplot as plt  # noqa: PLC0415 - after mpl.use('Agg'), and heavy

    runs: dict[str, list[Comparison]] = {}
    for c in comparisons:
        runs.setdefault(c.run.name, []).append(c)
    fig, axes = plt.subplots(
        len(runs), 2, figsize=(15, 4.2 * len(runs)), squeeze=False, width_ratios=(1, 2.2)
    )
    colours = ('tab:red', 'tab:blue', 'tab:green', 'tab:orange', 'tab:purple', 'tab:brown')
    for row, (name, group) in enumerate(runs.items()):
        path_ax, err_ax = axes[row]
        first = group[0]
        course = first.run.course
        path_ax.plot(*course.waypoints.T, color='0.75', lw=3.0, label='course')
        path_ax.plot(first.run.x_m, first.run.y_m, 'k', lw=1.0, label='real')
        err_ax.plot(first.grid_m, first.real_profile, 'k', lw=1.0, label='real')
        for colour, c in zip(colours, group[:max_models], strict=False):
            path_ax.plot(c.simulated.x_m, c.simulated.y_m, color=colour, lw=0.8)
            err_ax.plot(
                c.grid_m,
                c.sim_profile,
                color=colour,
                lw=0.8,
                label=f'{c.model_label} (RMSE {c.simulated.score.rmse_m:.4f} m)',
            )
        path_ax.set_aspect('equal')
        path_ax.set_title(f'{name} ({first.run.law}): driven paths')
        path_ax.set_xlabel('x [m]')
        path_ax.set_ylabel('y [m]')
        err_ax.set_title(
            f'{name}: dist_err_line along the course (real RMSE {first.run.score.rmse_m:.4f} m)'
        )
        err_ax.set_xlabel('distance along the course [m]')
        err_ax.set_ylabel('dist_err_line [m] (+ right)')
        err_ax.grid(visible=True, alpha=0.3)
        err_ax.legend(fontsize=8, loc='best')
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out_path, dpi=90)
    plt.close(fig)
