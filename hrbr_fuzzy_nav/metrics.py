"""The one run score, used for in-process runs, the evaluator node and bag replay alike.

Inputs are time-stamped positions (:class:`Trajectory`) and, optionally, the commands sent
(:class:`CommandLog`), so a run recorded on the real robot is scored exactly like a simulated
one. :func:`score` replays the :class:`~hrbr_fuzzy_nav.geometry.tracking.SegmentTracker` over
the samples to rebuild dist_err_line with the controller's own segment tracking (PAPER.md §2).

The *scored window* is every sample from the first one up to and including the first sample at
which the tracker reports the course complete (all samples if it never does). Over it:

* the paper's metrics (PAPER.md §7): ``rmse_m`` = √(mean e²), ``max_error_m`` = max |e| of the
  dist_err_line samples e, and ``cct_s`` = driven path length / commanded speed;
* ``rmse_time_weighted_m`` = √(∫e² dt / T), trapezoid rule over the window's time stamps
  (equals ``rmse_m`` for a zero-length window); unlike the sample mean it does not depend on
  the sampling rate being uniform;
* ``rms_nearest_m`` / ``max_nearest_m``: RMS and max distance to the nearest point of the whole
  course polyline — free of the jumps dist_err_line makes when the segment switches;
* ``path_length_m``: the driven length Σ|p_{j+1} − p_j| over the window.

Every RMS is :func:`root_mean_square`: the values are divided by their largest magnitude before
squaring, so no square underflows into subnormal numbers (or overflows), and the result never
exceeds max |value| — not even by a rounding error (issue 9 §1).

``completion_time_s`` = t(first complete sample) − t_start, where t_start is the time of the
first command with non-zero linear velocity when commands are given (else the first sample);
NaN when the course was not completed. Over the commands up to the end of the scored window
(all of them when the course was not completed; the stops sent after completion are not part
of the run): ``saturation_fraction`` (share with |ω| ≥ ``max_angular_velocity`` − 1e-9) and
``mean_abs_angular_accel_radps2`` (mean |Δω/Δt| over consecutive commands with Δt > 0, in the
time base of the samples: simulated time for a simulated run); NaN without commands (or with
fewer than two for the latter).
:meth:`Score.to_dict` turns NaN into None (JSON null).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import check_waypoints
from hrbr_fuzzy_nav.geometry.tracking import DEFAULT_FAR_POINT_K, SegmentTracker
from hrbr_fuzzy_nav.params import DEFAULT_MAX_ANGULAR_VELOCITY
from hrbr_fuzzy_nav.types import FloatArray, Pose2D

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = [
    'SATURATION_TOLERANCE_RADPS',
    'CommandLog',
    'Score',
    'Trajectory',
    'distance_to_polyline',
    'polyline_difference_m',
    'root_mean_square',
    'score',
    'trapezoid_weights',
]

SATURATION_TOLERANCE_RADPS = 1e-9
"""A command counts as saturated when |ω| ≥ max_angular_velocity − this [rad/s]."""


def _column(owner: str, name: str, values: npt.ArrayLike) -> FloatArray:
    try:
        array = np.array(values, dtype=np.float64)
    except (TypeError, ValueError) as err:
        msg = f'{owner}.{name}: must be an array of numbers ({err})'
        raise InputError(msg) from None
    if array.ndim != 1:
        msg = f'{owner}.{name}: must be one-dimensional, got shape {array.shape}'
        raise InputError(msg)
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        msg = f'{owner}.{name}[{int(bad[0])}]: must be finite, got {float(array[bad[0]])!r}'
        raise InputError(msg)
    array.setflags(write=False)
    return array


def _check_columns(owner: str, columns: dict[str, FloatArray]) -> None:
    lengths = {name: len(values) for name, values in columns.items()}
    if len(set(lengths.values())) > 1:
        text = ', '.join(f'{name}={n}' for name, n in lengths.items())
        msg = f'{owner}: the arrays must have equal lengths, got {text}'
        raise InputError(msg)
    t_s = columns['t_s']
    backwards = np.flatnonzero(np.diff(t_s) < 0.0)
    if backwards.size:
        j = int(backwards[0]) + 1
        msg = (
            f'{owner}.t_s[{j}]: time stamps must not decrease, got {t_s[j]!r} after {t_s[j - 1]!r}'
        )
        raise InputError(msg)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Time-stamped robot poses (odometry or motion capture).

    Attributes:
        t_s: sample times [s], non-decreasing.
        x_m: positions x [m].
        y_m: positions y [m].
        yaw_rad: headings [rad].

    Raises:
        InputError: unequal lengths, decreasing time or a non-finite value (names the field).
    """

    t_s: FloatArray
    x_m: FloatArray
    y_m: FloatArray
    yaw_rad: FloatArray

    def __post_init__(self) -> None:
        columns = {
            f.name: _column('trajectory', f.name, getattr(self, f.name)) for f in fields(self)
        }
        _check_columns('trajectory', columns)
        for name, values in columns.items():
            object.__setattr__(self, name, values)

    def __len__(self) -> int:
        return len(self.t_s)


@dataclass(frozen=True, eq=False)
class CommandLog:
    """Time-stamped velocity commands sent to the robot.

    Attributes:
        t_s: command times [s], non-decreasing.
        linear_vel: forward speed commands [m/s].
        angular_vel: yaw rate commands [rad/s].

    Raises:
        InputError: unequal lengths, decreasing time or a non-finite value (names the field).
    """

    t_s: FloatArray
    linear_vel: FloatArray
    angular_vel: FloatArray

    def __post_init__(self) -> None:
        columns = {
            f.name: _column('commands', f.name, getattr(self, f.name)) for f in fields(self)
        }
        _check_columns('commands', columns)
        for name, values in columns.items():
            object.__setattr__(self, name, values)

    def __len__(self) -> int:
        return len(self.t_s)


@dataclass(frozen=True, slots=True)
class Score:
    """The metrics of one run (definitions in the module doc).

    Attributes:
        rmse_m: √(mean dist_err_line²) over the scored samples [m] (paper RMSE).
        max_error_m: max |dist_err_line| over the scored samples [m] (paper ME).
        cct_s: path_length_m / speed [s] (paper CCT).
        rmse_time_weighted_m: time-weighted RMS of dist_err_line [m].
        rms_nearest_m: RMS distance to the nearest point of the course polyline [m].
        max_nearest_m: max distance to the nearest point of the course polyline [m].
        completion_time_s: time from the start to completion [s]; NaN if not completed.
        completed: the tracker reported the course complete.
        path_length_m: driven length over the scored samples [m].
        saturation_fraction: share of commands at the angular velocity limit [1]; NaN if none.
        mean_abs_angular_accel_radps2: mean |dω/dt| of the commands [rad/s²]; NaN if < 2.
        n_samples: trajectory samples given.
        n_scored: samples in the scored window.
    """

    rmse_m: float
    max_error_m: float
    cct_s: float
    rmse_time_weighted_m: float
    rms_nearest_m: float
    max_nearest_m: float
    completion_time_s: float
    completed: bool
    path_length_m: float
    saturation_fraction: float
    mean_abs_angular_accel_radps2: float
    n_samples: int
    n_scored: int

    def to_dict(self) -> dict[str, float | int | bool | None]:
        """Return the metrics as a JSON-ready mapping with stable keys (NaN becomes None)."""
        result: dict[str, float | int | bool | None] = {}
        for field in fields(self):
            value = getattr(self, field.name)
            if isinstance(value, float) and math.isnan(value):
                value = None
            result[field.name] = value
        return result


def root_mean_square(values: npt.ArrayLike, weights: npt.ArrayLike | None = None) -> float:
    """Return √(Σ wᵢ vᵢ² / Σ wᵢ), the (weighted) root mean square of ``values``.

    Computed as m · √(Σ wᵢ (vᵢ/m)² / Σ wᵢ) with m = max |vᵢ|: every (vᵢ/m)² is in [0, 1], so no
    square is subnormal or infinite, and since rounding is monotonic the (weighted) sum of the
    squares never exceeds the sum of the weights (N without weights; both summed in the same
    order), so the mean is ≤ 1 and result ≤ max |vᵢ| holds exactly in floating point, which
    √(mean v²) does not for tiny values. Equal magnitudes give exactly that magnitude.

    Args:
        values: finite numbers, at least one, shape (N,).
        weights: non-negative finite weights with a positive sum, shape (N,); None: all equal.

    Returns:
        The RMS [unit of ``values``]; 0.0 when every value is 0.

    Raises:
        InputError: empty or non-finite values, or bad weights.
    """
    v = np.abs(np.asarray(values, dtype=np.float64))
    if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)):
        msg = f'values: must be a non-empty 1-D array of finite numbers, got shape {v.shape}'
        raise InputError(msg)
    peak = float(np.max(v))
    if peak == 0.0:
        return 0.0
    ratio = v / peak
    squares = ratio * ratio
    if weights is None:
        mean = float(np.mean(squares))
    else:
        w = np.asarray(weights, dtype=np.float64)
        total = float(np.sum(w)) if w.shape == v.shape else math.nan
        if not (math.isfinite(total) and total > 0.0 and np.all(w >= 0.0)):
            msg = (
                f'weights: must be {v.size} non-negative finite numbers with a positive sum, '
                f'got shape {w.shape}'
            )
            raise InputError(msg)
        mean = float(np.sum(squares * w)) / total
    return peak * math.sqrt(mean)


def trapezoid_weights(t_s: npt.ArrayLike) -> FloatArray:
    """Return the trapezoid rule's weight of each sample: ∫f dt ≈ Σ wⱼ f(tⱼ).

    wⱼ = (t_{j+1} − t_{j−1}) / 2 inside, (t₁ − t₀) / 2 and (t_N − t_{N−1}) / 2 at the ends; with
    them :func:`root_mean_square` gives √(∫e² dt / T), the time-weighted RMS.

    Args:
        t_s: non-decreasing sample times, shape (N,) [s].

    Returns:
        The weights, shape (N,) [s]; they sum to t_N − t₀ (up to rounding).
    """
    t = np.asarray(t_s, dtype=np.float64)
    dt = np.diff(t)
    weights = np.zeros(t.shape)
    weights[:-1] += 0.5 * dt
    weights[1:] += 0.5 * dt
    return weights


def distance_to_polyline(x_m: FloatArray, y_m: FloatArray, waypoints: FloatArray) -> FloatArray:
    """Return each point's distance to the nearest point of a polyline (clamped segments).

    Args:
        x_m: point x, shape (M,) [m].
        y_m: point y, shape (M,) [m].
        waypoints: the polyline, shape (N, 2), N ≥ 2 [m].

    Returns:
        Distances, shape (M,) [m].
    """
    a = waypoints[:-1]
    d = np.diff(waypoints, axis=0)
    length_sq = np.einsum('ij,ij->i', d, d)
    best = np.full(x_m.shape, np.inf)
    for start, step, norm in zip(a, d, length_sq, strict=True):
        ex, ey = x_m - start[0], y_m - start[1]
        t = np.clip((ex * step[0] + ey * step[1]) / norm, 0.0, 1.0)
        best = np.minimum(best, np.hypot(ex - t * step[0], ey - t * step[1]))
    result: FloatArray = best
    return result


def polyline_difference_m(first: FloatArray, second: FloatArray) -> float:
    """Return how far apart two polylines are [m].

    The largest distance of a vertex of either one to the other one (a symmetric Hausdorff
    distance on the vertices).
    The largest distance of a vertex of either one to the other one (a symmetric Hausdorff
    distance on the vertices).

    Args:
        first: shape (N, 2), N ≥ 2 [m].
        second: shape (M, 2), M ≥ 2 [m].
    """
    one = distance_to_polyline(first[:, 0], first[:, 1], second)
    other = distance_to_polyline(second[:, 0], second[:, 1], first)
    return float(max(np.max(one), np.max(other)))


def score(
    trajectory: Trajectory,
    waypoints: npt.ArrayLike,
    *,
    speed_mps: float,
    commands: CommandLog | None = None,
    max_angular_velocity: float = DEFAULT_MAX_ANGULAR_VELOCITY,
    far_point_k: float = DEFAULT_FAR_POINT_K,
) -> Score:
    """Score a run: the paper's RMSE/ME/CCT and this project's extra metrics (module doc).

    Args:
        trajectory: the robot's time-stamped poses, at least one sample.
        waypoints: the course, shape (N, 2) [m].
        speed_mps: the commanded speed for CCT [m/s], > 0.
        commands: the commands sent, for the start time, saturation and dω/dt.
        max_angular_velocity: the law's |ω| limit [rad/s], > 0.
        far_point_k: the tracker's far-point factor (only F depends on it) [1].

    Returns:
        The score.

    Raises:
        InputError: an empty trajectory, a bad speed or limit, or invalid waypoints.
    """
    _check_score_arguments(trajectory, speed_mps, max_angular_velocity)
    course = check_waypoints(waypoints)
    e, completed = _scored_errors(trajectory, course, far_point_k)
    n_scored = len(e)
    t_s = trajectory.t_s[:n_scored]
    x_m = trajectory.x_m[:n_scored]
    y_m = trajectory.y_m[:n_scored]

    rmse = root_mean_square(e)
    time_weights = trapezoid_weights(t_s)
    rmse_time = root_mean_square(e, time_weights) if np.sum(time_weights) > 0.0 else rmse
    nearest = distance_to_polyline(x_m, y_m, course)
    path_length = float(np.sum(np.hypot(np.diff(x_m), np.diff(y_m))))

    t_start = float(trajectory.t_s[0])
    saturation = math.nan
    mean_accel = math.nan
    if commands is not None and len(commands) > 0:
        t_start, saturation, mean_accel = _command_metrics(
            commands,
            t_start,
            end_s=float(t_s[-1]) if completed else None,
            max_angular_velocity=max_angular_velocity,
        )
    completion = float(t_s[-1]) - t_start if completed else math.nan

    return Score(
        rmse_m=rmse,
        max_error_m=float(np.max(np.abs(e))),
        cct_s=path_length / speed_mps,
        rmse_time_weighted_m=rmse_time,
        rms_nearest_m=root_mean_square(nearest),
        max_nearest_m=float(np.max(nearest)),
        completion_time_s=completion,
        completed=completed,
        path_length_m=path_length,
        saturation_fraction=saturation,
        mean_abs_angular_accel_radps2=mean_accel,
        n_samples=len(trajectory),
        n_scored=n_scored,
    )


def _check_score_arguments(
    trajectory: Trajectory, speed_mps: float, max_angular_velocity: float
) -> None:
    """Refuse what :func:`score` cannot score (the waypoints are checked apart).

    Raises:
        InputError: an empty trajectory, or a speed or ω limit that is not a finite number > 0.
    """
    if len(trajectory) == 0:
        msg = 'trajectory: needs at least one sample, got none'
        raise InputError(msg)
    if not (math.isfinite(speed_mps) and speed_mps > 0.0):
        msg = f'speed_mps: must be a finite number > 0, got {speed_mps!r}'
        raise InputError(msg)
    if not (math.isfinite(max_angular_velocity) and max_angular_velocity > 0.0):
        msg = f'max_angular_velocity: must be a finite number > 0, got {max_angular_velocity!r}'
        raise InputError(msg)


def _scored_errors(
    trajectory: Trajectory, course: FloatArray, far_point_k: float
) -> tuple[FloatArray, bool]:
    """Rebuild dist_err_line at each pose with the controller's segment tracker.

    Args:
        trajectory: the robot's poses.
        course: the checked waypoints, shape (N, 2) [m].
        far_point_k: the tracker's far-point factor [1].

    Returns:
        dist_err_line [m] of the scored window (up to and including the pose at which the
        course is complete), and whether it was completed.
    """
    tracker = SegmentTracker(course, far_point_k=far_point_k)
    errors: list[float] = []
    completed = False
    for x, y, yaw in zip(
        trajectory.x_m.tolist(), trajectory.y_m.tolist(), trajectory.yaw_rad.tolist(), strict=True
    ):
        state = tracker.update(Pose2D(x, y, yaw))
        errors.append(state.errors.dist_err_line)
        if state.complete:
            completed = True
            break
    return np.asarray(errors, dtype=np.float64), completed


def _command_metrics(
    commands: CommandLog, t_start: float, *, end_s: float | None, max_angular_velocity: float
) -> tuple[float, float, float]:
    """The start time, the saturation fraction and the mean |dω/dt| from the commands sent.

    Args:
        commands: the commands sent, at least one.
        t_start: the start time when no command moves the robot [s].
        end_s: the time of the last scored pose when the course was completed, else None;
            the commands after it (the stop and its repeats, while the recorder still runs)
            are not part of the run.
        max_angular_velocity: the law's |ω| limit [rad/s].

    Returns:
        (start time [s], saturation fraction [1] or NaN, mean |dω/dt| [rad/s²] or NaN).
    """
    moving = np.flatnonzero(commands.linear_vel != 0.0)
    if moving.size:
        t_start = float(commands.t_s[moving[0]])
    in_window = commands.t_s <= end_s if end_s is not None else np.ones(len(commands), bool)
    omega = commands.angular_vel[in_window]
    saturated = np.abs(omega) >= max_angular_velocity - SATURATION_TOLERANCE_RADPS
    saturation = float(np.mean(saturated)) if omega.size else math.nan
    mean_accel = math.nan
    dt = np.diff(commands.t_s[in_window])
    ok = dt > 0.0
    if np.any(ok):
        mean_accel = float(np.mean(np.abs(np.diff(omega)[ok] / dt[ok])))
    return t_start, saturation, mean_accel
