"""Predict real runs with a vehicle model, closed loop, and compare in space (issue 10 §2).

For each real run (:class:`~hrbr_fuzzy_nav.calibration.runs.RealRun`) the same law drives the same
course on the model (:func:`hrbr_fuzzy_nav.runner.run_law`, 50 Hz control as everywhere in
this project) and the two runs are compared where users compare them:

* the paper's metrics (PAPER.md §7): RMSE and max |dist_err_line|, CCT = path length / speed,
  predicted against real with their ratios;
* the cross-track error as a function of the distance along the course, e(s), on a common
  grid (:func:`error_profile`): its RMS difference is what the closed-loop fit minimises;
* the RMS distance from each real pose to the simulated driven path (and back), in metres.

Nothing here reads a clock: the comparison is in space, which is all a pose-only log supports.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.calibration.runs import course_stations, distinct_poses
from hrbr_fuzzy_nav.control.registry import law_params
from hrbr_fuzzy_nav.metrics import distance_to_polyline
from hrbr_fuzzy_nav.runner import run_law
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.kinematic import KinematicJackal, KinematicParams

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from hrbr_fuzzy_nav.calibration.runs import RealRun
    from hrbr_fuzzy_nav.metrics import Score
    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.base import VehicleModel

__all__ = [
    'CONTROL_RATE_HZ',
    'GRID_STEP_M',
    'Comparison',
    'SimulatedRun',
    'VehicleParams',
    'compare_run',
    'comparison_table',
    'error_profile',
    'make_model',
    'path_distance_m',
    'prediction_row',
    'simulate_run',
]

GRID_STEP_M = 0.1
"""Spacing of the along-course grid on which e(s) is compared [m]."""

CONTROL_RATE_HZ = 50.0
"""The control rate of a prediction [Hz]: 50 Hz, as everywhere in this project (PAPER.md §1)."""

_GRID_MARGIN_M = 0.3

VehicleParams = KinematicParams | JackalParams
"""The parameters of either vehicle model."""


@dataclass(frozen=True, eq=False)
class SimulatedRun:
    """A model's run of the law and course of a real run.

    Attributes:
        x_m: the distinct simulated poses, x [m].
        y_m: the same, y [m].
        station_m: distance along the course [m].
        dist_err_line: cross-track error [m].
        score: the run's metrics (:func:`hrbr_fuzzy_nav.metrics.score`).
        t_s: the simulated time of each distinct pose [s].
    """

    x_m: FloatArray
    y_m: FloatArray
    station_m: FloatArray
    dist_err_line: FloatArray
    score: Score
    t_s: FloatArray


@dataclass(frozen=True, eq=False)
class Comparison:
    """A real run and a model's prediction of it.

    Attributes:
        run: the real run.
        model_label: what predicted it.
        simulated: the prediction.
        grid_m: the along-course grid [m].
        real_profile: real e(s) on the grid [m].
        sim_profile: simulated e(s) on the grid [m].
    """

    run: RealRun
    model_label: str
    simulated: SimulatedRun
    grid_m: FloatArray
    real_profile: FloatArray
    sim_profile: FloatArray

    @property
    def profile_rms_m(self) -> float:
        """RMS of the e(s) difference on the grid [m]."""
        return float(np.sqrt(np.mean(np.square(self.sim_profile - self.real_profile))))

    @property
    def path_rms_m(self) -> float:
        """RMS distance between the real and the simulated driven paths [m]."""
        return path_distance_m(self.run.x_m, self.run.y_m, self.simulated.x_m, self.simulated.y_m)

    def metrics(self) -> dict[str, float | str | bool]:
        """Predicted vs real numbers of the paper's metrics, with ratios (JSON-ready)."""
        real, sim = self.run.score, self.simulated.score
        return {
            'run': self.run.name,
            'law': self.run.law,
            'course': self.run.course.name,
            'kind': self.run.kind,
            'model': self.model_label,
            'rmse_real_m': real.rmse_m,
            'rmse_sim_m': sim.rmse_m,
            'rmse_ratio': sim.rmse_m / real.rmse_m,
            'max_error_real_m': real.max_error_m,
            'max_error_sim_m': sim.max_error_m,
            'max_error_ratio': sim.max_error_m / real.max_error_m,
            'cct_real_s': real.cct_s,
            'cct_sim_s': sim.cct_s,
            'cct_ratio': sim.cct_s / real.cct_s,
            'profile_rms_m': self.profile_rms_m,
            'path_rms_m': self.path_rms_m,
            'completed': sim.completed,
        }


def make_model(params: VehicleParams) -> VehicleModel:
    """Build the vehicle model of ``params`` (kinematic or dynamic)."""
    if isinstance(params, KinematicParams):
        return KinematicJackal(params=params)
    from sim_jackal.dynamic.jackal import DynamicJackal  # noqa: PLC0415 - Pinocchio: heavy

    return DynamicJackal(params)


def simulate_run(
    run: RealRun, params: VehicleParams, *, control_rate_hz: float = CONTROL_RATE_HZ
) -> SimulatedRun:
    """Drive the real run's law and course on the model of ``params``, closed loop, 50 Hz.

    The model starts at rest where the real run started (:attr:`RealRun.start`), not at the
    course's nominal start: the same initial condition.

    Args:
        run: the real run (its course, law and commanded speed are used).
        params: the vehicle model's parameters.
        control_rate_hz: the control rate of the closed loop [Hz] (another rate is for
            investigations, e.g. the rate the real poses came at).

    Returns:
        The simulated run, reduced like the real one.
    """
    result = run_law(
        replace(run.course, start=run.start),
        law_params(run.law, speed_mps=run.speed_mps),
        make_model(params),
        control_rate_hz=control_rate_hz,
    )
    x_all, y_all = result.column('x_m'), result.column('y_m')
    keep = distinct_poses(x_all, y_all)
    x_m, y_m = x_all[keep], y_all[keep]
    station, error, n = course_stations(run.course, x_m, y_m, result.column('yaw_rad')[keep])
    return SimulatedRun(
        x_m=x_m[:n],
        y_m=y_m[:n],
        station_m=station,
        dist_err_line=error,
        score=result.score,
        t_s=result.column('t_s')[keep][:n],
    )


def error_profile(
    station_m: FloatArray, dist_err_line: FloatArray, grid_m: FloatArray
) -> FloatArray:
    """dist_err_line interpolated at the grid stations (held at the ends).

    Args:
        station_m: stations of the samples [m] (made non-decreasing here).
        dist_err_line: their errors [m].
        grid_m: where to evaluate [m].
    """
    profile: FloatArray = np.interp(grid_m, np.maximum.accumulate(station_m), dist_err_line)
    return profile


def run_grid(run: RealRun) -> FloatArray:
    """The along-course grid of a real run: every :data:`GRID_STEP_M` inside its stations."""
    start = max(float(run.station_m[0]), 0.0) + _GRID_MARGIN_M
    end = float(np.max(run.station_m)) - _GRID_MARGIN_M
    grid: FloatArray = np.arange(start, end, GRID_STEP_M)
    return grid


def compare_run(
    run: RealRun,
    params: VehicleParams,
    *,
    label: str,
    control_rate_hz: float = CONTROL_RATE_HZ,
) -> Comparison:
    """Simulate ``run`` on the model of ``params`` and compare (module docstring).

    Args:
        run: the real run.
        params: the vehicle model's parameters.
        label: what predicts (:attr:`Comparison.model_label`).
        control_rate_hz: the control rate of the closed loop [Hz] (:func:`simulate_run`).

    Returns:
        The comparison.
    """
    simulated = simulate_run(run, params, control_rate_hz=control_rate_hz)
    grid = run_grid(run)
    return Comparison(
        run=run,
        model_label=label,
        simulated=simulated,
        grid_m=grid,
        real_profile=error_profile(run.station_m, run.dist_err_line, grid),
        sim_profile=error_profile(simulated.station_m, simulated.dist_err_line, grid),
    )


def path_distance_m(
    x_real: FloatArray, y_real: FloatArray, x_sim: FloatArray, y_sim: FloatArray
) -> float:
    """Symmetric RMS distance between two driven paths [m].

    The RMS of each real pose's distance to the simulated polyline and of each simulated pose's
    distance to the real polyline, pooled.
    """
    if x_sim.size < 2 or x_real.size < 2:
        return math.inf
    to_sim = distance_to_polyline(x_real, y_real, np.column_stack((x_sim, y_sim)))
    to_real = distance_to_polyline(x_sim, y_sim, np.column_stack((x_real, y_real)))
    pooled = np.concatenate((to_sim, to_real))
    return float(np.sqrt(np.mean(pooled * pooled)))


def _number(value: object) -> float:
    """A table cell's number, NaN when it is missing (None) or not a number."""
    return float(value) if isinstance(value, float | int) else math.nan


def prediction_row(
    model: str,
    run: str,
    law: str,
    sim: Mapping[str, object],
    real: Mapping[str, object],
    *,
    path_rms_m: float = math.nan,
) -> dict[str, float | str | bool]:
    """A row of :func:`comparison_table` from two sets of the paper's metrics.

    For predictions that are not a :class:`Comparison` (the paper's simulation, the runs of
    ``hrbr-nav compare`` against Table 10's experiments).

    Args:
        model: what predicted (the model column).
        run: the run or course (the run column).
        law: the law driven.
        sim: the prediction's ``rmse_m``, ``max_error_m``, ``cct_s`` (missing or None: NaN).
        real: the real run's, the same keys.
        path_rms_m: RMS distance between the driven paths [m], NaN if unknown.

    Returns:
        The keys :meth:`Comparison.metrics` gives the table; ratios NaN where a number is
        missing.
    """
    row: dict[str, float | str | bool] = {'model': model, 'run': run, 'law': law}
    for metric, suffix in (('rmse', 'm'), ('max_error', 'm'), ('cct', 's')):
        predicted = _number(sim.get(f'{metric}_{suffix}'))
        measured = _number(real.get(f'{metric}_{suffix}'))
        row[f'{metric}_sim_{suffix}'] = predicted
        row[f'{metric}_real_{suffix}'] = measured
        row[f'{metric}_ratio'] = predicted / measured if measured else math.nan
    row['path_rms_m'] = path_rms_m
    return row


def _pair(sim: object, real: object, ratio: object, digits: int) -> str:
    """``sim / real (×ratio)``, ``—`` for whatever is missing."""
    cells = [_number(sim), _number(real)]
    text = ' / '.join('—' if not math.isfinite(v) else f'{v:.{digits}f}' for v in cells)
    factor = _number(ratio)
    return text if not math.isfinite(factor) else f'{text} (×{factor:.2f})'


def comparison_table(
    rows: Sequence[Mapping[str, object]],
    *,
    markdown: bool,
    run_header: str = 'run',
    path_rms: bool = True,
) -> str:
    """Predicted vs real as a table (Markdown, or aligned text for a terminal).

    Also the table of ``hrbr-nav compare``'s report where the paper's simulation and this
    project's models stand beside the robot (the paper's Table 10 experiments); a missing
    number (None or NaN, e.g. a CCT the paper does not have) is shown as ``—``.

    Args:
        rows: :meth:`Comparison.metrics` mappings (other keys are ignored), in order.
        markdown: a Markdown table instead of aligned text.
        run_header: the header of the run column.
        path_rms: include the path RMS column (``path_rms_m``).

    Returns:
        The table, one line per row.
    """
    header = [
        'model',
        run_header,
        'RMSE m sim / real (ratio)',
        'max error m sim / real (ratio)',
        'CCT s sim / real (ratio)',
    ]
    if path_rms:
        header.append('path RMS m')
    lines: list[list[str]] = []
    for row in rows:
        cct_ratio = _number(row['cct_ratio'])
        cct = _pair(row['cct_sim_s'], row['cct_real_s'], None, 2)
        if math.isfinite(cct_ratio):
            cct += f' ({100.0 * (cct_ratio - 1.0):+.2f} %)'
        line = [
            str(row['model']),
            f'{row["run"]} ({row["law"]})',
            _pair(row['rmse_sim_m'], row['rmse_real_m'], row['rmse_ratio'], 4),
            _pair(row['max_error_sim_m'], row['max_error_real_m'], row['max_error_ratio'], 4),
            cct,
        ]
        if path_rms:
            path = _number(row['path_rms_m'])
            line.append('—' if not math.isfinite(path) else f'{path:.4f}')
        lines.append(line)
    if markdown:
        out = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
        out.extend('| ' + ' | '.join(line) + ' |' for line in lines)
        return '\n'.join(out)
    widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(header)]
    fmt = '  '.join(f'{{:{w}s}}' for w in widths)
    return '\n'.join([fmt.format(*header), *(fmt.format(*line) for line in lines)])


def with_fast_step(params: VehicleParams) -> VehicleParams:
    """The kinematic parameters with a 5 ms internal step (as exact here; 2× faster to fit)."""
    if isinstance(params, KinematicParams):
        return replace(params, dt_s=0.005)
    return params
