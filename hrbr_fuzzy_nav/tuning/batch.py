"""N closed-loop course runs in lock-step: the batch form of ``runner.run_course``.

All candidates drive the same course on the kinematic model at the same control rate; each has
its own law parameters (membership functions and far-point k for ``hrbr_fuzzy``, lookahead
distance for ``pure_pursuit``) and its own plant (:class:`~sim_jackal.kinematic.KinematicParams`:
delay, lags, gains). Each control step, as in ``run_course``: the law sees the pose, its command
is recorded and held on the vehicle for one period; a candidate's run ends at the first step
its segment tracker reports the course complete (that sample included), or at the time limit.
A candidate stays in the arrays after it has finished (its later samples are not scored), so
the batch runs until the last one is done.

The scores are the paper's metrics (PAPER.md §7) over each run's scored window, computed from
the dist_err_line samples of the controller's own tracker — the samples
:func:`hrbr_fuzzy_nav.metrics.score` rebuilds from the poses with the same tracker, so the
numbers are the same (tested to 1e-9 against ``run_course``).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.runner import default_max_time_s
from hrbr_fuzzy_nav.tuning.batch_laws import BatchFis, BatchPurePursuit, BatchTracker
from hrbr_fuzzy_nav.tuning.batch_plant import BatchKinematic

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.kinematic import KinematicParams

__all__ = ['BatchResult', 'run_batch']


@dataclass(frozen=True)
class BatchResult:
    """The scores of N runs (arrays of shape (N,)) and, if recorded, their traces.

    Attributes:
        rmse_m: √(mean dist_err_line²) over the scored window [m] (paper RMSE).
        max_error_m: max |dist_err_line| [m] (paper ME).
        cct_s: driven length / speed [s] (paper CCT).
        path_length_m: driven length over the window [m].
        completed: the course was completed.
        aborted: the run was stopped early because |dist_err_line| exceeded the abort limit.
        completion_time_s: time of the first complete sample [s]; NaN if not completed.
        n_scored: samples in each run's scored window.
        mean_abs_angular_accel_radps2: mean |Δω/Δt| of the commands over the window [rad/s²]
            (``Score.mean_abs_angular_accel_radps2``); NaN with fewer than two samples.
        t_s: sample times, shape (steps,) [s].
        x_m: positions, shape (N, steps) [m] (empty unless recorded).
        y_m: positions, shape (N, steps) [m].
        yaw_rad: headings, shape (N, steps) [rad].
        angular_vel: commanded ω, shape (N, steps) [rad/s].
        dist_err_line: the tracker's dist_err_line, shape (N, steps) [m].
    """

    rmse_m: FloatArray
    max_error_m: FloatArray
    cct_s: FloatArray
    path_length_m: FloatArray
    completed: np.ndarray[tuple[int], np.dtype[np.bool_]]
    aborted: np.ndarray[tuple[int], np.dtype[np.bool_]]
    completion_time_s: FloatArray
    n_scored: np.ndarray[tuple[int], np.dtype[np.int64]]
    mean_abs_angular_accel_radps2: FloatArray
    t_s: FloatArray
    x_m: FloatArray
    y_m: FloatArray
    yaw_rad: FloatArray
    angular_vel: FloatArray
    dist_err_line: FloatArray

    @property
    def size(self) -> int:
        """Number of runs."""
        return int(self.rmse_m.size)


def _broadcast(value: float | Sequence[float] | FloatArray, size: int, name: str) -> FloatArray:
    array: FloatArray = np.asarray(value, dtype=np.float64)
    if array.ndim == 0:
        filled: FloatArray = np.full(size, float(array))
        return filled
    if array.shape != (size,):
        msg = f'{name}: needs one value or {size}, got shape {array.shape}'
        raise ParamError(msg)
    copied: FloatArray = array.copy()
    return copied


def run_batch(  # noqa: PLR0912, PLR0915 - one loop, the runner's steps in order
    course: Course,
    *,
    law: str,
    plants: Sequence[KinematicParams],
    systems: Sequence[FuzzySystem] | None = None,
    far_point_k: float | Sequence[float] | FloatArray = 0.95,
    lookahead_distance: float | Sequence[float] | FloatArray = 0.5,
    speed_mps: float | None = None,
    max_angular_velocity: float = 4.0,
    control_rate_hz: float = 50.0,
    max_time_s: float | None = None,
    abort_error_m: float | None = None,
    record: bool = False,
) -> BatchResult:
    """Drive ``course`` with N candidates in lock-step on the kinematic model (module doc).

    Args:
        course: the course; every vehicle starts at ``course.start``.
        law: ``hrbr_fuzzy`` or ``pure_pursuit``.
        plants: the kinematic parameters of each candidate (N of them).
        systems: for ``hrbr_fuzzy``, one fuzzy system per candidate (or one for all).
        far_point_k: the segment tracker's k, one for all or one per candidate [1].
        lookahead_distance: pure pursuit's L_d, one for all or one per candidate [m].
        speed_mps: the commanded speed [m/s]; the course's if None.
        max_angular_velocity: the ω limit [rad/s].
        control_rate_hz: control rate [Hz].
        max_time_s: time limit [s]; :func:`~hrbr_fuzzy_nav.runner.default_max_time_s` if None.
        abort_error_m: stop a run (not completed) once |dist_err_line| exceeds this [m]; None:
            never (the one-by-one runner's behaviour).
        record: keep the per-step traces.

    Raises:
        ParamError: an unknown law, a missing fuzzy system, mismatched sizes or a bad rate.
    """
    size = len(plants)
    if law not in ('hrbr_fuzzy', 'pure_pursuit'):
        msg = f'law must be hrbr_fuzzy or pure_pursuit, got {law!r}'
        raise ParamError(msg)
    if not math.isfinite(control_rate_hz) or control_rate_hz <= 0.0:
        msg = f'control_rate_hz must be > 0, got {control_rate_hz!r}'
        raise ParamError(msg)
    speed = course.speed_mps if speed_mps is None else float(speed_mps)
    limit_s = default_max_time_s(course, speed) if max_time_s is None else float(max_time_s)
    period_s = 1.0 / control_rate_hz
    max_steps = math.ceil(limit_s * control_rate_hz)
    k = _broadcast(far_point_k, size, 'far_point_k')
    plant = BatchKinematic(plants)
    tracker = BatchTracker(course.waypoints, k)
    fis: BatchFis | None = None
    pursuit: BatchPurePursuit | None = None
    if law == 'hrbr_fuzzy':
        if systems is None:
            from hrbr_fuzzy_nav.control.fuzzy import load_shipped_controller  # noqa: PLC0415

            systems = [load_shipped_controller()]
        if len(systems) == 1 and size > 1:
            systems = list(systems) * size
        if len(systems) != size:
            msg = f'systems: needs one or {size} fuzzy systems, got {len(systems)}'
            raise ParamError(msg)
        fis = BatchFis(systems)
    else:
        pursuit = BatchPurePursuit(
            course.waypoints,
            _broadcast(lookahead_distance, size, 'lookahead_distance'),
            desired_linear_velocity=speed,
            max_angular_velocity=max_angular_velocity,
        )
    start = course.start
    state = plant.reset(x_m=start.x, y_m=start.y, yaw_rad=start.yaw)
    rows = max_steps + 1
    errors = np.zeros((rows, size))
    xs = np.zeros((rows, size))
    ys = np.zeros((rows, size))
    yaws = np.zeros((rows, size)) if record else np.zeros((0, size))
    omegas = np.zeros((rows, size)) if record else np.zeros((0, size))
    last = np.full(size, -1, dtype=np.int64)  # the last scored sample of finished runs
    previous_omega = np.zeros(size)
    omega_steps = np.zeros(size)  # Σ |ω_k − ω_{k−1}| over each run's window
    completed = np.zeros(size, dtype=bool)
    aborted = np.zeros(size, dtype=bool)
    steps_taken = 0
    moving = np.full(size, speed)
    for step in range(max_steps + 1):
        x, y, yaw = state.x_m, state.y_m, state.yaw_rad
        tracked = tracker.update(x, y, yaw)
        complete = tracked.complete
        if fis is not None:
            raw = fis.evaluate(tracked.fis_inputs())
            omega = np.maximum(-max_angular_velocity, np.minimum(max_angular_velocity, raw))
        else:
            assert pursuit is not None  # noqa: S101 - one of the two laws is set
            omega = pursuit.compute(x, y, yaw)
        if complete.any():
            omega = np.where(complete, 0.0, omega)
            linear = np.where(complete, 0.0, speed)
        else:
            linear = moving
        errors[step] = tracked.dist_err_line
        xs[step] = x
        ys[step] = y
        if record:
            yaws[step] = yaw
            omegas[step] = omega
        steps_taken = step + 1
        active = last < 0
        if step:
            omega_steps += np.where(active, np.abs(omega - previous_omega), 0.0)
        previous_omega = omega
        newly = active & complete
        completed |= newly
        if abort_error_m is not None:
            bad = active & ~complete & (np.abs(tracked.dist_err_line) > abort_error_m)
            aborted |= bad
            newly |= bad
        if newly.any():
            last = np.where(newly, step, last)
            if not (last < 0).any():
                break
        if step == max_steps:
            break
        state = plant.step(linear, omega, period_s)
    last = np.where(last < 0, steps_taken - 1, last)
    index = np.arange(steps_taken)[:, None]
    window = index <= last[None, :]
    e = errors[:steps_taken]
    n_scored = last + 1
    rmse = np.sqrt(np.sum(np.where(window, e * e, 0.0), axis=0) / n_scored)
    max_error = np.max(np.where(window, np.abs(e), 0.0), axis=0)
    hops = np.hypot(np.diff(xs[:steps_taken], axis=0), np.diff(ys[:steps_taken], axis=0))
    path = np.sum(np.where(window[1:], hops, 0.0), axis=0)
    t_s: FloatArray = np.arange(steps_taken, dtype=np.float64) * period_s
    completion = np.where(completed, last * period_s, np.nan)
    with np.errstate(invalid='ignore', divide='ignore'):
        accel = np.where(n_scored > 1, omega_steps / ((n_scored - 1) * period_s), np.nan)
    return BatchResult(
        rmse_m=rmse,
        max_error_m=max_error,
        cct_s=path / speed,
        path_length_m=path,
        completed=completed,
        aborted=aborted,
        completion_time_s=completion,
        n_scored=n_scored,
        mean_abs_angular_accel_radps2=accel,
        t_s=t_s,
        x_m=xs[:steps_taken].T.copy() if record else np.zeros((size, 0)),
        y_m=ys[:steps_taken].T.copy() if record else np.zeros((size, 0)),
        yaw_rad=yaws[:steps_taken].T.copy() if record else np.zeros((size, 0)),
        angular_vel=omegas[:steps_taken].T.copy() if record else np.zeros((size, 0)),
        dist_err_line=e.T.copy() if record else np.zeros((size, 0)),
    )
