"""N closed-loop course runs in lock-step: the batch form of ``runner.run_course``.

All candidates drive the same course on the kinematic model at the same control rate; each has
its own law record (membership functions and far-point k for ``hrbr_fuzzy``, lookahead distance
for ``pure_pursuit``; the law's batched form steps them together) and its own plant
(:class:`~sim_jackal.kinematic.KinematicParams`: delay, lags, gains). Each control step, as in
``run_course``: the law sees the pose, its command is recorded and held on the vehicle for one
period; a candidate's run ends at the first step its segment tracker reports the course
complete (that sample included), or at the time limit. A candidate stays in the arrays after it
has finished (its later samples are not scored), so the batch runs until the last one is done.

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

from hrbr_fuzzy_nav.control.registry import get_law
from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.runner import control_steps, run_law
from hrbr_fuzzy_nav.tuning.batch_laws import BatchTracker
from hrbr_fuzzy_nav.tuning.batch_plant import BatchKinematic
from sim_jackal.kinematic import KinematicJackal

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.kinematic import KinematicParams

__all__ = ['BatchResult', 'run_batch', 'run_one_by_one']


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


def run_batch(
    course: Course,
    candidates: Sequence[LawParams],
    plants: Sequence[KinematicParams],
    *,
    control_rate_hz: float = 50.0,
    max_time_s: float | None = None,
    abort_error_m: float | None = None,
    record: bool = False,
) -> BatchResult:
    """Drive ``course`` with N candidates in lock-step on the kinematic model (module doc).

    The candidates are records of one law (:func:`~hrbr_fuzzy_nav.control.registry.law_params`)
    at one speed; a law without a batched form
    (:attr:`~hrbr_fuzzy_nav.control.base.LawDefinition.batch`) is run one candidate at a
    time with :func:`~hrbr_fuzzy_nav.runner.run_course` instead (:func:`run_one_by_one`).

    Args:
        course: the course; every vehicle starts at ``course.start``.
        candidates: the law records, one per run (N of them), or one for every plant.
        plants: the kinematic parameters of each run (N of them).
        control_rate_hz: control rate [Hz].
        max_time_s: time limit [s]; :func:`~hrbr_fuzzy_nav.runner.default_max_time_s` if None.
        abort_error_m: stop a run (not completed) once |dist_err_line| exceeds this [m]; None:
            never (the one-by-one runner's behaviour).
        record: keep the per-step traces.

    Raises:
        ParamError: candidates of several laws or speeds, mismatched sizes or a bad rate.
    """
    candidates = _checked_candidates(candidates, plants)
    size = len(plants)
    definition = get_law(candidates[0].law)
    if definition.batch is None:
        return run_one_by_one(
            course,
            candidates,
            plants,
            control_rate_hz=control_rate_hz,
            max_time_s=max_time_s,
            record=record,
        )
    speed = candidates[0].linear_velocity
    period_s, max_steps = control_steps(course, speed, control_rate_hz, max_time_s)
    k = np.array([c.far_point_k for c in candidates], dtype=np.float64)
    plant = BatchKinematic(plants)
    tracker = BatchTracker(course.waypoints, k)
    law = definition.batch(course, candidates)
    start = course.start
    state = plant.reset(x_m=start.x, y_m=start.y, yaw_rad=start.yaw)
    log = _StepLog(max_steps + 1, size, record=record)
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
        omega = law.step(x, y, yaw, tracked)
        if complete.any():
            omega = np.where(complete, 0.0, omega)
            linear = np.where(complete, 0.0, speed)
        else:
            linear = moving
        log.write(step, x, y, yaw, omega, tracked.dist_err_line)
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
    return _window_result(
        log,
        steps_taken,
        last,
        completed=completed,
        aborted=aborted,
        omega_steps=omega_steps,
        period_s=period_s,
        speed_mps=speed,
    )


def _checked_candidates(
    candidates: Sequence[LawParams], plants: Sequence[KinematicParams]
) -> list[LawParams]:
    """One record per plant, of one law at one speed.

    Raises:
        ParamError: naming what is wrong.
    """
    size = len(plants)
    if len(candidates) == 1 and size > 1:
        candidates = list(candidates) * size
    if len(candidates) != size or not size:
        msg = f'candidates: needs one or {size} law records, got {len(candidates)}'
        raise ParamError(msg)
    laws = {c.law for c in candidates}
    speeds = {c.linear_velocity for c in candidates}
    if len(laws) != 1 or len(speeds) != 1:
        msg = f'candidates: a batch is one law at one speed, got {sorted(laws)} at {speeds}'
        raise ParamError(msg)
    return list(candidates)


class _StepLog:
    """The per-step samples of every run: positions and errors always, the rest if recorded."""

    def __init__(self, rows: int, size: int, *, record: bool) -> None:
        self.record = record
        self.size = size
        self.errors = np.zeros((rows, size))
        self.xs = np.zeros((rows, size))
        self.ys = np.zeros((rows, size))
        self.yaws = np.zeros((rows, size)) if record else np.zeros((0, size))
        self.omegas = np.zeros((rows, size)) if record else np.zeros((0, size))

    def write(  # noqa: PLR0917 - one step's samples
        self,
        step: int,
        x: FloatArray,
        y: FloatArray,
        yaw: FloatArray,
        omega: FloatArray,
        dist_err_line: FloatArray,
    ) -> None:
        """Store the samples of ``step``."""
        self.errors[step] = dist_err_line
        self.xs[step] = x
        self.ys[step] = y
        if self.record:
            self.yaws[step] = yaw
            self.omegas[step] = omega

    def traces(self, steps: int, name: str) -> FloatArray:
        """Return the first ``steps`` samples of ``name`` per run, shape (N, steps)."""
        if not self.record:
            empty: FloatArray = np.zeros((self.size, 0))
            return empty
        values: FloatArray = getattr(self, name)[:steps].T.copy()
        return values


def _window_result(
    log: _StepLog,
    steps_taken: int,
    last: npt.NDArray[np.int64],
    *,
    completed: npt.NDArray[np.bool_],
    aborted: npt.NDArray[np.bool_],
    omega_steps: FloatArray,
    period_s: float,
    speed_mps: float,
) -> BatchResult:
    """The paper's metrics over each run's scored window, samples 0 … ``last`` (module doc)."""
    index = np.arange(steps_taken)[:, None]
    window = index <= last[None, :]
    e = log.errors[:steps_taken]
    n_scored = last + 1
    rmse = np.sqrt(np.sum(np.where(window, e * e, 0.0), axis=0) / n_scored)
    max_error = np.max(np.where(window, np.abs(e), 0.0), axis=0)
    hops = np.hypot(np.diff(log.xs[:steps_taken], axis=0), np.diff(log.ys[:steps_taken], axis=0))
    path = np.sum(np.where(window[1:], hops, 0.0), axis=0)
    t_s: FloatArray = np.arange(steps_taken, dtype=np.float64) * period_s
    completion = np.where(completed, last * period_s, np.nan)
    with np.errstate(invalid='ignore', divide='ignore'):
        accel = np.where(n_scored > 1, omega_steps / ((n_scored - 1) * period_s), np.nan)
    return BatchResult(
        rmse_m=rmse,
        max_error_m=max_error,
        cct_s=path / speed_mps,
        path_length_m=path,
        completed=completed,
        aborted=aborted,
        completion_time_s=completion,
        n_scored=n_scored,
        mean_abs_angular_accel_radps2=accel,
        t_s=t_s,
        x_m=log.traces(steps_taken, 'xs'),
        y_m=log.traces(steps_taken, 'ys'),
        yaw_rad=log.traces(steps_taken, 'yaws'),
        angular_vel=log.traces(steps_taken, 'omegas'),
        dist_err_line=log.traces(steps_taken, 'errors'),
    )


def run_one_by_one(
    course: Course,
    candidates: Sequence[LawParams],
    plants: Sequence[KinematicParams],
    *,
    control_rate_hz: float = 50.0,
    max_time_s: float | None = None,
    record: bool = False,
) -> BatchResult:
    """The batch's result from N in-process runs (a law without a batched form).

    Each run is :func:`~hrbr_fuzzy_nav.runner.run_law` on its own
    :class:`~sim_jackal.kinematic.KinematicJackal`; the traces, when recorded, are padded with
    their last sample to the longest run.
    """
    results = [
        run_law(
            course,
            params,
            KinematicJackal(params=plant),
            control_rate_hz=control_rate_hz,
            max_time_s=max_time_s,
        )
        for params, plant in zip(candidates, plants, strict=True)
    ]
    steps = max(len(r.trace) for r in results)

    def column(name: str) -> FloatArray:
        if not record:
            return np.zeros((len(results), 0))
        padded = [
            np.concatenate([r.column(name), np.full(steps - len(r.trace), r.column(name)[-1])])
            for r in results
        ]
        stacked: FloatArray = np.vstack(padded)
        return stacked

    scores = [r.score for r in results]
    return BatchResult(
        rmse_m=np.array([s.rmse_m for s in scores]),
        max_error_m=np.array([s.max_error_m for s in scores]),
        cct_s=np.array([s.cct_s for s in scores]),
        path_length_m=np.array([s.path_length_m for s in scores]),
        completed=np.array([s.completed for s in scores], dtype=bool),
        aborted=np.zeros(len(scores), dtype=bool),
        completion_time_s=np.array(
            [s.completion_time_s if s.completed else math.nan for s in scores]
        ),
        n_scored=np.array([s.n_scored for s in scores], dtype=np.int64),
        mean_abs_angular_accel_radps2=np.array([s.mean_abs_angular_accel_radps2 for s in scores]),
        t_s=np.arange(steps, dtype=np.float64) / control_rate_hz,
        x_m=column('x_m'),
        y_m=column('y_m'),
        yaw_rad=column('yaw_rad'),
        angular_vel=column('omega_cmd'),
        dist_err_line=column('dist_err_line'),
    )
