"""The step-command protocol: fit the kinematic Jackal to the dynamic one or to a bag (issue 3 §1).

The kinematic model (:mod:`sim_jackal.kinematic`) has five free parameters in either of its
modes (:func:`fitted_fields`): the command delay d, the time constants τ_v, τ_ω of its
first-order speed and yaw-rate lags, the speed gain g_v, and what sets the turn: with the wheel
front end (``use_wheel_saturation``, the default) the effective half track b that turns the
clamped rim speeds into a yaw rate, in the pure unicycle the turn gain g_ω. The mode, the limits
and the integration step are kept from the starting parameters. Calibrating means choosing the
free ones so that the kinematic model, given the same commands as the plant (the dynamic model
or the robot), gives the same response.

Protocol (:data:`FULL_PROTOCOL`, 43 s at the 50 Hz odometry rate of PAPER.md §1): from rest,
speed steps 0 → 1 → 2 → 0 m/s, then at v = 1 and at v = 2 m/s the yaw-rate steps
ω = +1, −1, +2, −2, +4, −4 rad/s, each back to back, then rest. Every step is held 2.5 s, more
than ten times the 0.1–0.2 s the dynamic model takes to settle (delay 0.075 s plus the wheel
loop), so both the transients and the steady gains are in the data. :data:`QUICK_PROTOCOL`
(5.2 s) is for tests. The command is given at the start of each 20 ms period and the state is
sampled at its end, as the tracker and the odometry do.

Fit: weighted least squares on the residual vector

    r = [(v_kin − v_plant) / s_v ; (ω_kin − ω_plant) / s_ω] / √N,

with s_v, s_ω the RMS of the plant's recorded v and ω (so that neither channel dominates by its
units) and N the number of samples. v_kin, ω_kin are the response of
:class:`~sim_jackal.kinematic.KinematicJackal` itself to the same commands: no second copy of
its equations. Minimiser: a scan of the delay over [0, 0.3] s in 10 ms steps (other parameters
at their starting values) to start near the global minimum, then
:func:`scipy.optimize.least_squares` (trust-region reflective within the bounds, central
differences).

From a bag (:func:`calibrate_from_bag`): the body speed and yaw rate are derived from the
odometry poses by finite differences over each sample interval, v = (Δx cos θ̄ + Δy sin θ̄)/Δt,
ω = wrap(Δθ)/Δt with θ̄ the mid-interval heading (:func:`pose_rates`), and the kinematic model's
own simulated poses are differenced the same way before comparing, so the interval averaging
of the differences biases nothing. The kinematic model starts at rest at the first pose, so a
calibration recording should start at rest.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.calibration.optimise import bounded_least_squares
from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from hrbr_fuzzy_nav.metrics import root_mean_square
from sim_jackal.errors import SimConfigError
from sim_jackal.kinematic import KinematicJackal, KinematicParams

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from sim_jackal.base import VehicleModel
    from sim_jackal.dynamic.model_builder import FloatArray

__all__ = [
    'FIT_BOUNDS',
    'FIT_FIELDS',
    'FULL_PROTOCOL',
    'ODOMETRY_PERIOD_S',
    'PROTOCOLS',
    'QUICK_PROTOCOL',
    'CalibrationResult',
    'CommandSchedule',
    'Recording',
    'Response',
    'StepCommand',
    'calibrate_dynamic',
    'calibrate_from_bag',
    'fit_kinematic',
    'fitted_fields',
    'kinematic_config_text',
    'pose_rates',
    'protocol_schedule',
    'record_protocol',
    'simulate_kinematic',
]

ODOMETRY_PERIOD_S = 0.02
"""Sampling and command period of the protocol [s]: the Jackal's 50 Hz odometry (PAPER.md §1)."""

FIT_BOUNDS: dict[str, tuple[float, float]] = {
    'delay_s': (0.0, 0.5),
    'speed_time_constant_s': (0.0, 2.0),
    'turn_time_constant_s': (0.0, 2.0),
    'speed_gain': (0.05, 5.0),
    'turn_gain': (0.05, 5.0),
    'effective_half_track_m': (0.02, 2.0),
}
"""Every :class:`KinematicParams` field a fit may adjust, with the box it is kept in."""

FIT_FIELDS: tuple[str, ...] = tuple(FIT_BOUNDS)
"""The fields a fit may adjust (both modes); :func:`fitted_fields` gives one mode's five."""
_UNUSED_IN_WHEEL_MODE = 'turn_gain'
_UNUSED_IN_UNICYCLE_MODE = 'effective_half_track_m'
_DELAY_SCAN_S = np.arange(0.0, 0.3001, 0.01)
_MIN_SAMPLES = 10


@dataclass(frozen=True, slots=True)
class StepCommand:
    """One step of a protocol: hold (v, ω) for ``hold_s``.

    Attributes:
        linear_vel: forward speed command [m/s].
        angular_vel: yaw rate command [rad/s].
        hold_s: how long the command is held [s], a multiple of the odometry period.
    """

    linear_vel: float
    angular_vel: float
    hold_s: float


def _turns(linear_vel: float, hold_s: float) -> tuple[StepCommand, ...]:
    return tuple(
        StepCommand(linear_vel, angular_vel, hold_s)
        for angular_vel in (1.0, -1.0, 2.0, -2.0, 4.0, -4.0)
    )


FULL_PROTOCOL: tuple[StepCommand, ...] = (
    StepCommand(0.0, 0.0, 0.5),
    StepCommand(1.0, 0.0, 2.5),
    StepCommand(2.0, 0.0, 2.5),
    StepCommand(0.0, 0.0, 2.5),
    *_turns(1.0, 2.5),
    StepCommand(0.0, 0.0, 2.5),
    *_turns(2.0, 2.5),
    StepCommand(0.0, 0.0, 2.5),
)
"""Speed steps 0 → 1 → 2 → 0 m/s, turn steps ω ∈ {±1, ±2, ±4} at v = 1 and 2 m/s (43 s)."""

QUICK_PROTOCOL: tuple[StepCommand, ...] = (
    StepCommand(0.0, 0.0, 0.2),
    StepCommand(1.0, 0.0, 1.0),
    StepCommand(2.0, 0.0, 1.0),
    StepCommand(1.0, 2.0, 1.0),
    StepCommand(1.0, -2.0, 1.0),
    StepCommand(0.0, 0.0, 1.0),
)
"""A 5.2 s protocol for tests: two speed steps and a turn step each way at v = 1 m/s."""

PROTOCOLS: dict[str, tuple[StepCommand, ...]] = {'full': FULL_PROTOCOL, 'quick': QUICK_PROTOCOL}


@dataclass(frozen=True, slots=True)
class CommandSchedule:
    """Piecewise-constant commands: command k acts (after the delay) from ``t_s[k]`` on.

    Attributes:
        t_s: times the commands are given [s], ≥ 0 from the start of the run, non-decreasing.
        linear_vel: forward speed commands [m/s].
        angular_vel: yaw rate commands [rad/s].
    """

    t_s: FloatArray
    linear_vel: FloatArray
    angular_vel: FloatArray


@dataclass(frozen=True, slots=True)
class Response:
    """Sampled body speed and yaw rate of a vehicle.

    Attributes:
        t_s: sample times [s] from the start of the run.
        v_mps: forward speed [m/s].
        omega_radps: yaw rate [rad/s].
    """

    t_s: FloatArray
    v_mps: FloatArray
    omega_radps: FloatArray


@dataclass(frozen=True, slots=True)
class Recording:
    """Sampled state of a vehicle (poses and velocities) from the start of a run.

    Attributes:
        t_s: sample times [s].
        x_m: positions x [m].
        y_m: positions y [m].
        yaw_rad: headings [rad], wrapped to (−π, π].
        v_mps: forward speed [m/s].
        omega_radps: yaw rate [rad/s].
    """

    t_s: FloatArray
    x_m: FloatArray
    y_m: FloatArray
    yaw_rad: FloatArray
    v_mps: FloatArray
    omega_radps: FloatArray

    def response(self) -> Response:
        """Return the sampled velocities."""
        return Response(self.t_s, self.v_mps, self.omega_radps)


@dataclass(frozen=True, slots=True)
class CalibrationResult:
    """The fitted kinematic parameters and how well they and the starting ones fit.

    Attributes:
        params: the fitted parameters (limits and ``dt_s`` as in ``initial_params``).
        initial_params: the parameters the fit started from (the uncalibrated defaults).
        rms_v_mps: RMS residual of the forward speed with ``params`` [m/s].
        rms_omega_radps: RMS residual of the yaw rate with ``params`` [rad/s].
        initial_rms_v_mps: the same with ``initial_params`` [m/s].
        initial_rms_omega_radps: the same with ``initial_params`` [rad/s].
        source: what was fitted (the dynamic model and protocol, or the bag path).
        n_samples: samples in the fit.
        iterations: function evaluations of the least-squares stage.
        plant: the plant's response that was fitted.
        fitted: the fitted kinematic model's response (same samples).
    """

    params: KinematicParams
    initial_params: KinematicParams
    rms_v_mps: float
    rms_omega_radps: float
    initial_rms_v_mps: float
    initial_rms_omega_radps: float
    source: str
    n_samples: int
    iterations: int
    plant: Response
    fitted: Response

    def to_dict(self) -> dict[str, object]:
        """Return the numbers as a JSON-ready mapping (no arrays)."""
        return {
            'params': {item.name: getattr(self.params, item.name) for item in fields(self.params)},
            'initial_params': {
                item.name: getattr(self.initial_params, item.name)
                for item in fields(self.initial_params)
            },
            'rms_v_mps': self.rms_v_mps,
            'rms_omega_radps': self.rms_omega_radps,
            'initial_rms_v_mps': self.initial_rms_v_mps,
            'initial_rms_omega_radps': self.initial_rms_omega_radps,
            'source': self.source,
            'n_samples': self.n_samples,
            'iterations': self.iterations,
        }


def fitted_fields(params: KinematicParams) -> tuple[str, ...]:
    """Return the fields fitted for the mode of ``params``, in parameter-vector order.

    With ``use_wheel_saturation`` the turn is set by ``effective_half_track_m`` and
    ``turn_gain`` stays 1; in the unicycle it is the other way round (fitting both would fit
    one ratio twice).

    Args:
        params: the starting parameters (their mode is kept).

    Returns:
        Five of :data:`FIT_FIELDS`.
    """
    unused = _UNUSED_IN_WHEEL_MODE if params.use_wheel_saturation else _UNUSED_IN_UNICYCLE_MODE
    return tuple(name for name in FIT_FIELDS if name != unused)


def protocol_schedule(
    protocol: Sequence[StepCommand], *, period_s: float = ODOMETRY_PERIOD_S
) -> tuple[CommandSchedule, FloatArray]:
    """Expand a protocol into one command per period, and the sample times.

    Args:
        protocol: the steps.
        period_s: command and sampling period [s].

    Returns:
        The schedule (a command at the start of every period) and the sample times (the end of
        every period) [s].

    Raises:
        SimConfigError: a step is not finite, a hold is not a positive multiple of the period,
            or the protocol is empty.
    """
    if not (math.isfinite(period_s) and period_s > 0.0):
        msg = f'period_s must be a finite number > 0, got {period_s!r}'
        raise SimConfigError(msg)
    linear: list[float] = []
    angular: list[float] = []
    for index, step in enumerate(protocol):
        values = (step.linear_vel, step.angular_vel, step.hold_s)
        if not all(math.isfinite(value) for value in values):
            msg = f'protocol[{index}]: values must be finite, got {step!r}'
            raise SimConfigError(msg)
        count = round(step.hold_s / period_s)
        if count < 1 or abs(count * period_s - step.hold_s) > 1e-9:
            msg = (
                f'protocol[{index}].hold_s must be a positive multiple of {period_s} s, '
                f'got {step.hold_s!r}'
            )
            raise SimConfigError(msg)
        linear.extend([step.linear_vel] * count)
        angular.extend([step.angular_vel] * count)
    if not linear:
        msg = 'protocol is empty'
        raise SimConfigError(msg)
    t_s = period_s * np.arange(len(linear), dtype=np.float64)
    schedule = CommandSchedule(t_s, np.array(linear), np.array(angular))
    return schedule, t_s + period_s


def record_protocol(
    vehicle: VehicleModel,
    protocol: Sequence[StepCommand] = FULL_PROTOCOL,
    *,
    period_s: float = ODOMETRY_PERIOD_S,
) -> tuple[CommandSchedule, Recording]:
    """Drive ``vehicle`` from rest at the origin through ``protocol``; sample every period.

    Args:
        vehicle: any vehicle model (the dynamic one, or a kinematic one as a known plant).
        protocol: the steps (module docstring).
        period_s: command and sampling period [s].

    Returns:
        The commands given and the recorded state after each period.

    Raises:
        SimConfigError: an invalid protocol (:func:`protocol_schedule`).
    """
    schedule, sample_t_s = protocol_schedule(protocol, period_s=period_s)
    vehicle.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    rows = np.empty((sample_t_s.size, 5))
    for k in range(sample_t_s.size):
        state = vehicle.step(
            float(schedule.linear_vel[k]), float(schedule.angular_vel[k]), period_s
        )
        rows[k] = (state.x_m, state.y_m, state.yaw_rad, state.v_mps, state.omega_radps)
    recording = Recording(
        t_s=sample_t_s,
        x_m=rows[:, 0],
        y_m=rows[:, 1],
        yaw_rad=rows[:, 2],
        v_mps=rows[:, 3],
        omega_radps=rows[:, 4],
    )
    return schedule, recording


def simulate_kinematic(
    params: KinematicParams, schedule: CommandSchedule, sample_t_s: FloatArray
) -> Recording:
    """Drive a :class:`KinematicJackal` from rest at the origin with ``schedule``.

    The model is stepped from event to event (command times and sample times), giving each
    command when its time comes; its internal step is raised to the sampling scale, which
    changes nothing in v and ω (the lags and the delay are integrated exactly) and little in
    the poses (exact arcs for a steady command).

    Args:
        params: the kinematic parameters.
        schedule: the commands, with times from the start [s].
        sample_t_s: sample times [s], non-decreasing, ≥ 0.

    Returns:
        The state at every sample time.
    """
    gaps_s = np.diff(sample_t_s)
    gaps_s = gaps_s[gaps_s > 0.0]
    step_s = float(np.clip(np.median(gaps_s), 1e-3, 0.1)) if gaps_s.size else ODOMETRY_PERIOD_S
    model = KinematicJackal(params=replace(params, dt_s=step_s))
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    cmd_t = schedule.t_s.tolist()
    cmd_v = schedule.linear_vel.tolist()
    cmd_w = schedule.angular_vel.tolist()
    n_cmd = len(cmd_t)
    current = (0.0, 0.0)
    i_cmd = 0
    rows = np.empty((sample_t_s.size, 5))
    for k, t_sample in enumerate(sample_t_s.tolist()):
        while i_cmd < n_cmd and cmd_t[i_cmd] <= t_sample:
            gap_s = cmd_t[i_cmd] - model.state.t_s
            if gap_s > 0.0:
                model.step(current[0], current[1], gap_s)
            current = (cmd_v[i_cmd], cmd_w[i_cmd])
            i_cmd += 1
        state = model.step(current[0], current[1], max(0.0, t_sample - model.state.t_s))
        rows[k] = (state.x_m, state.y_m, state.yaw_rad, state.v_mps, state.omega_radps)
    return Recording(
        t_s=np.asarray(sample_t_s, dtype=np.float64),
        x_m=rows[:, 0],
        y_m=rows[:, 1],
        yaw_rad=rows[:, 2],
        v_mps=rows[:, 3],
        omega_radps=rows[:, 4],
    )


def pose_rates(t_s: FloatArray, x_m: FloatArray, y_m: FloatArray, yaw_rad: FloatArray) -> Response:
    """Body speed and yaw rate from poses by finite differences over each sample interval.

    v = (Δx cos θ̄ + Δy sin θ̄) / Δt and ω = wrap(Δθ) / Δt, with θ̄ = θ_k + wrap(Δθ)/2 the
    mid-interval heading, placed at the interval's mid time. Intervals with Δt ≤ 0 are dropped.

    Args:
        t_s: sample times [s], non-decreasing.
        x_m: positions x [m].
        y_m: positions y [m].
        yaw_rad: headings [rad] (any wrapping).

    Returns:
        One value per interval of positive length.
    """
    dt_s = np.diff(t_s)
    keep = dt_s > 0.0
    dyaw = wrap_to_pi(np.diff(yaw_rad))
    yaw_mid = yaw_rad[:-1] + 0.5 * dyaw
    forward_m = np.diff(x_m) * np.cos(yaw_mid) + np.diff(y_m) * np.sin(yaw_mid)
    return Response(
        t_s=(0.5 * (t_s[:-1] + t_s[1:]))[keep],
        v_mps=(forward_m[keep] / dt_s[keep]),
        omega_radps=(dyaw[keep] / dt_s[keep]),
    )


def _model_response(
    params: KinematicParams, schedule: CommandSchedule, sample_t_s: FloatArray, *, from_poses: bool
) -> Response:
    recording = simulate_kinematic(params, schedule, sample_t_s)
    if from_poses:
        return pose_rates(recording.t_s, recording.x_m, recording.y_m, recording.yaw_rad)
    return recording.response()


def _minimise(
    residual: Callable[[FloatArray], FloatArray],
    start: FloatArray,
    max_iterations: int,
    *,
    lower: FloatArray,
    upper: FloatArray,
) -> tuple[FloatArray, int]:
    """Minimise ‖residual‖² within [lower, upper]: a delay scan, then scipy's least_squares.

    The delay is the first entry of the parameter vector. The scan starts the local stage near
    the global minimum; :func:`~hrbr_fuzzy_nav.calibration.optimise.bounded_least_squares`
    (trust-region reflective, bounded, central differences: a one-sided difference at a kink
    such as a gain whose target sits on a rim limit would see a zero slope) finishes.

    Returns:
        The best parameter vector and the number of function evaluations of the local stage.
    """
    best = start.copy()
    best_r = residual(best)
    best_cost = float(best_r @ best_r)
    for delay_s in _DELAY_SCAN_S:
        trial = start.copy()
        trial[0] = delay_s
        r = residual(trial)
        cost = float(r @ r)
        if cost < best_cost:
            best, best_cost = trial, cost
    return bounded_least_squares(
        residual,
        np.clip(best, lower, upper),
        lower=lower,
        upper=upper,
        jac='3-point',
        max_evaluations=max_iterations * (2 * best.size + 1),
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
    )


def _channel_scales(plant: Response, source: str) -> tuple[float, float]:
    """s_v, s_ω: the RMS of the plant's v and ω (module docstring), after checking the response.

    Raises:
        SimConfigError: arrays of unequal length, fewer than 10 samples, a value that is not
            finite, or a plant that never moved.
    """
    n = plant.t_s.size
    if not (plant.v_mps.size == n and plant.omega_radps.size == n):
        msg = f'{source}: response arrays differ in length'
        raise SimConfigError(msg)
    if n < _MIN_SAMPLES:
        msg = f'{source}: need at least {_MIN_SAMPLES} response samples, got {n}'
        raise SimConfigError(msg)
    if not (np.all(np.isfinite(plant.v_mps)) and np.all(np.isfinite(plant.omega_radps))):
        msg = f'{source}: the response holds non-finite values'
        raise SimConfigError(msg)
    scale_v = max(root_mean_square(plant.v_mps), 1e-6)
    scale_w = max(root_mean_square(plant.omega_radps), 1e-6)
    if scale_v <= 1e-6 and scale_w <= 1e-6:
        msg = f'{source}: the plant never moved; nothing to fit'
        raise SimConfigError(msg)
    return scale_v, scale_w


def fit_kinematic(
    schedule: CommandSchedule,
    sample_t_s: FloatArray,
    plant: Response,
    *,
    initial: KinematicParams | None = None,
    from_poses: bool = False,
    source: str = 'plant',
    max_iterations: int = 60,
) -> CalibrationResult:
    """Fit delay, time constants, speed gain and turn of the kinematic model to a response.

    The fitted fields are :func:`fitted_fields` of ``initial`` (its mode is kept).

    Args:
        schedule: the commands the plant was given.
        sample_t_s: the times the plant's state was sampled [s] (for ``from_poses`` the pose
            times; ``plant`` then holds their :func:`pose_rates`).
        plant: the plant's response to fit.
        initial: the starting parameters (also the mode, the limits and ``dt_s`` kept); the
            defaults if None.
        from_poses: compare pose-differenced rates (bags) instead of sampled velocities.
        source: a description for the result.
        max_iterations: iteration limit (evaluations ÷ (2 × parameters + 1)).

    Returns:
        The fitted parameters with the residuals before and after.

    Raises:
        SimConfigError: fewer than 10 samples, a plant response that is not finite or is zero
            in both channels, or arrays of unequal length.
    """
    initial = initial if initial is not None else KinematicParams()
    scale_v, scale_w = _channel_scales(plant, source)
    n = plant.t_s.size
    norm = 1.0 / math.sqrt(n)
    names = fitted_fields(initial)
    lower = np.array([FIT_BOUNDS[name][0] for name in names])
    upper = np.array([FIT_BOUNDS[name][1] for name in names])

    def to_params(vector: FloatArray) -> KinematicParams:
        values = dict(zip(names, (float(x) for x in vector), strict=True))
        return replace(initial, **values)  # type: ignore[arg-type]  # numeric fields only

    def residual(vector: FloatArray) -> FloatArray:
        model = _model_response(to_params(vector), schedule, sample_t_s, from_poses=from_poses)
        return np.concatenate(
            (
                (model.v_mps - plant.v_mps) * (norm / scale_v),
                (model.omega_radps - plant.omega_radps) * (norm / scale_w),
            )
        )

    start = np.array([getattr(initial, name) for name in names], dtype=np.float64)
    vector, iterations = _minimise(
        residual, np.clip(start, lower, upper), max_iterations, lower=lower, upper=upper
    )
    fitted_params = to_params(vector)
    fitted = _model_response(fitted_params, schedule, sample_t_s, from_poses=from_poses)
    initial_response = _model_response(initial, schedule, sample_t_s, from_poses=from_poses)
    return CalibrationResult(
        params=fitted_params,
        initial_params=initial,
        rms_v_mps=root_mean_square(fitted.v_mps - plant.v_mps),
        rms_omega_radps=root_mean_square(fitted.omega_radps - plant.omega_radps),
        initial_rms_v_mps=root_mean_square(initial_response.v_mps - plant.v_mps),
        initial_rms_omega_radps=root_mean_square(initial_response.omega_radps - plant.omega_radps),
        source=source,
        n_samples=n,
        iterations=iterations,
        plant=plant,
        fitted=fitted,
    )


def calibrate_dynamic(
    vehicle: VehicleModel | None = None,
    *,
    protocol: Sequence[StepCommand] = FULL_PROTOCOL,
    protocol_name: str = 'full',
    initial: KinematicParams | None = None,
) -> CalibrationResult:
    """Drive the dynamic model through ``protocol`` and fit the kinematic model to it.

    Args:
        vehicle: the plant; a default :class:`~sim_jackal.dynamic.DynamicJackal` if None.
        protocol: the steps (module docstring).
        protocol_name: its name, for the result's ``source``.
        initial: the starting kinematic parameters; the defaults if None.

    Returns:
        The fit, compared on the sampled v and ω (``v_mps``, ``omega_radps`` of the state).
    """
    if vehicle is None:
        from sim_jackal.dynamic.jackal import DynamicJackal  # noqa: PLC0415 - Pinocchio: heavy

        vehicle = DynamicJackal()
    schedule, recording = record_protocol(vehicle, protocol)
    duration_s = float(recording.t_s[-1])
    source = f'{vehicle.name} model, protocol {protocol_name!r} ({duration_s:g} s at 50 Hz)'
    return fit_kinematic(
        schedule, recording.t_s, recording.response(), initial=initial, source=source
    )


def calibrate_from_bag(
    path: Path | str,
    *,
    odom_topic: str | None = None,
    cmd_topic: str | None = None,
    initial: KinematicParams | None = None,
) -> CalibrationResult:
    """Fit the kinematic model to the odometry and commands of a bag (a real robot's run).

    The bag is read with :func:`hrbr_fuzzy_nav.evaluation.bag_reader.read_bag`; time 0 is the first
    odometry sample (commands given before it act from time 0). The response is
    :func:`pose_rates` of the odometry poses, compared with the same differences of the
    kinematic model's poses.

    Args:
        path: a rosbag2 directory or a bare ``.mcap``/``.db3`` file.
        odom_topic: the odometry topic; the only one in the bag if None.
        cmd_topic: the Twist/TwistStamped command topic; the only one in the bag if None.
        initial: the starting kinematic parameters; the defaults if None.

    Returns:
        The fit.

    Raises:
        BagInputError: the bag cannot be used (from ``read_bag``).
        SimConfigError: the bag has no command topic, its odometry is pose-only
            (:func:`~hrbr_fuzzy_nav.calibration.runs.classify_poses`), or too few samples.
    """
    from hrbr_fuzzy_nav.calibration.runs import classify_poses  # noqa: PLC0415 - runs imports this module
    from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag  # noqa: PLC0415 - rosbags/mcap: heavy

    bag = read_bag(path, odom_topic=odom_topic, cmd_topic=cmd_topic)
    if bag.commands is None or len(bag.commands) == 0:
        msg = f'{path}: no velocity command topic found; a fit needs commands and odometry'
        raise SimConfigError(msg)
    trajectory = bag.trajectory
    kind, reason = classify_poses(trajectory.t_s, trajectory.x_m, trajectory.y_m)
    if kind == 'pose-only':
        # Rates from stamps that are not pose times fit nonsense (on the paper's pp_C log:
        # speed_gain 0.36, a residual of 2.68 m/s); the closed-loop fit compares in space.
        msg = (
            f'{path}: {bag.odom_topic}: a pose-only recording ({reason}), so its velocities '
            'cannot be fitted step by step; fit it closed loop instead: hrbr-nav sim calibrate '
            '--from-runs RUNS.yaml --model kinematic (README "Calibrate the simulator to your '
            'robot")'
        )
        raise SimConfigError(msg)
    t0_s = float(trajectory.t_s[0])
    sample_t_s = trajectory.t_s - t0_s
    schedule = CommandSchedule(
        t_s=np.maximum(bag.commands.t_s - t0_s, 0.0),
        linear_vel=bag.commands.linear_vel,
        angular_vel=bag.commands.angular_vel,
    )
    plant = pose_rates(sample_t_s, trajectory.x_m, trajectory.y_m, trajectory.yaw_rad)
    return fit_kinematic(
        schedule,
        sample_t_s,
        plant,
        initial=initial,
        from_poses=True,
        source=f'bag {path} ({bag.odom_topic}, {bag.cmd_topic})',
    )


_CONFIG_HEADER = (
    '# Kinematic Jackal (sim_jackal/kinematic.py): a unicycle behind the command delay, the\n'
    "# dynamic model's wheel mapping with its 2.2 m/s rim clamp (use_wheel_saturation), and\n"
    '# first-order lags on v and ω. `hrbr-nav sim calibrate` rewrites these from the dynamic'
    ' model\n'
    '# or from a bag of the real robot.\n'
)


def kinematic_config_text(result: CalibrationResult) -> str:
    """Return a ``config/kinematic.yaml``-style file holding the fitted parameters.

    The file starts with the shipped comment header, then says where the numbers come from and
    the residuals before and after; its ``kinematic:`` mapping is what
    :func:`sim_jackal.vehicles.make_vehicle` reads.

    Args:
        result: the calibration.

    Returns:
        The YAML text.
    """
    lines = [
        _CONFIG_HEADER.rstrip('\n'),
        '#',
        f'# Fitted by `hrbr-nav sim calibrate` against the {result.source}',
        f'# ({result.n_samples} samples; docs/simulator.md, '
        '"Calibration of the kinematic model").',
        f'# RMS residual: v {result.rms_v_mps:.4f} m/s, ω {result.rms_omega_radps:.4f} rad/s; '
        f'with the uncalibrated defaults: v {result.initial_rms_v_mps:.4f} m/s, '
        f'ω {result.initial_rms_omega_radps:.4f} rad/s.',
        'kinematic:',
    ]
    for item in fields(result.params):
        raw = getattr(result.params, item.name)
        if isinstance(raw, bool):
            text = 'true' if raw else 'false'
        elif item.name in FIT_FIELDS:
            text = f'{float(raw):.4f}'
        else:
            text = repr(float(raw))
        lines.append(f'  {item.name}: {text}')
    return '\n'.join(lines) + '\n'
