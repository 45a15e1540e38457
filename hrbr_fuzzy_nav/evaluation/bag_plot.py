"""A bag's run as a :class:`~hrbr_fuzzy_nav.plotting.PlotRun` for the run plots (no rclpy)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.plotting import PlotRun

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.evaluation.bag_reader import BagData

__all__ = ['plot_run']


def plot_run(bag: BagData, *, label: str) -> PlotRun:
    """The bag's path and commanded ω as a :class:`~hrbr_fuzzy_nav.plotting.PlotRun`.

    Without a command log the ω panel stays empty.

    Args:
        bag: what :func:`~hrbr_fuzzy_nav.evaluation.bag_reader.read_bag` returned.
        label: the legend text.

    Returns:
        The run to hand to :func:`~hrbr_fuzzy_nav.plotting.plot_runs`.
    """
    empty = np.zeros(0, dtype=np.float64)
    commands = bag.commands
    return PlotRun(
        label=label,
        x_m=bag.trajectory.x_m,
        y_m=bag.trajectory.y_m,
        t_s=empty if commands is None else commands.t_s,
        angular_vel=empty if commands is None else commands.angular_vel,
    )
