"""Closed-loop calibration of a vehicle model to real runs with scipy.optimize (issue 10 §1).

Objective. For a candidate parameter vector θ every real run is driven again on the model
(:func:`hrbr_fuzzy_nav.calibration.validate.simulate_run`: same law, same course, 50 Hz) and
compared in space. The residual vector is, run by run,

    r = [ (e_sim(s_i) − e_real(s_i)) / RMSE_real        for the grid stations s_i ;
          √N · (L_sim / L_real − 1) / 0.01  ]

with e(s) the cross-track error against the distance along the course on a 0.1 m grid
(:func:`~hrbr_fuzzy_nav.calibration.validate.error_profile`), N the grid size and L the driven
path length (the paper's CCT = L / speed). Each run counts by its length, relative to its own
error level; a 1 % error in path length weighs as much as the whole cross-track term being off
by its own RMSE. Timed runs add √N · (v̄_sim / v̄_real − 1) / 0.01, v̄ the mean speed along the
course (station span / duration: pose noise does not inflate it as it inflates a path length).

What a path can tell. Positions alone fix geometry, not time: at speed v a delay τ shifts the
response along the course by v·τ, a lag τ_ω smooths it over v·τ_ω, and a yaw rate g_ω·ω bends the
path by g_ω·ω/v. So from pose-only logs only v·τ, v·τ_ω and g_ω / v are identifiable; a time base
must come from elsewhere. Here it comes from the assumption that the robot's yaw rate obeys the
command in the steady state (turn gain 1, ``time_base`` in the result): the effective speed is
then what makes the path bend as much as the commanded ω does. A timed recording (monotonic
stamps) carries its own time base, and the turn gain is fitted too.

Optimiser. An optional global stage (:func:`scipy.optimize.differential_evolution` on ½‖r‖²,
Sobol initialisation, fixed seed, small population), then
:func:`~hrbr_fuzzy_nav.calibration.optimise.bounded_least_squares` (scipy's least_squares:
trust-region reflective, within the bounds, forward differences with an absolute step per
parameter, :attr:`FitParameter.step`: the closed loop is smooth at that scale, not below it).
An investigation changes the free parameters, the residual vector or the control rate through
:func:`fit_runs`' arguments (``free``, ``residuals``, ``control_rate_hz``), not by patching
this module.

Uncertainty. σ_θ = √diag(s² (JᵀJ)⁻¹ · τ_int), J the Jacobian at the optimum, s² = ‖r‖²/(n − p),
and τ_int ≥ 1 the integrated autocorrelation length of the cross-track residuals in grid
samples (neighbouring residuals along a path are not independent; τ_int turns n into the
effective n / τ_int). It is a local, linearised, statistical figure: it does not include
biases, such as the few tenths of a percent by which pose noise lengthens a measured path.
Leave-one-run-out fits (:func:`leave_one_out`) are the honest check of how well a fit carries
to an unseen run.

Odometry. A real run's poses are the robot's own estimate, so the dynamic model is fitted with
the odometry a Jackal has (:data:`REAL_ODOMETRY`, ``wheel_imu``: position dead-reckoned along
the IMU yaw at the encoders' speed; the body's sideways slip in turns is not in it), unless the
start of the fit says otherwise (a dynamic start keeps its own ``odometry_model``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
import time
from typing import TYPE_CHECKING, Literal

import numpy as np
from scipy.optimize import differential_evolution

from hrbr_fuzzy_nav.calibration.optimise import bounded_least_squares
from hrbr_fuzzy_nav.calibration.validate import (
    CONTROL_RATE_HZ,
    VehicleParams,
    compare_run,
    with_fast_step,
)
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.errors import SimConfigError
from sim_jackal.kinematic import KinematicParams

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from hrbr_fuzzy_nav.calibration.runs import RealRun
    from hrbr_fuzzy_nav.calibration.validate import Comparison
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'DYNAMIC_PARAMETERS',
    'FIXED_FIELDS',
    'KINEMATIC_PARAMETERS',
    'PATH_LENGTH_TOLERANCE',
    'REAL_ODOMETRY',
    'ClosedLoopFit',
    'FitParameter',
    'FittedValue',
    'dynamic_start',
    'fit_runs',
    'fit_space',
    'fixed_values',
    'leave_one_out',
    'residual_vector',
    'start_of_fit',
]

PATH_LENGTH_TOLERANCE = 0.01
"""The relative path-length (CCT) error that weighs as much as the whole e(s) term [1]."""


@dataclass(frozen=True, slots=True)
class FitParameter:
    """One free parameter: its field, physical bounds and meaning.

    Attributes:
        name: the field of :class:`KinematicParams` or :class:`JackalParams`.
        lower: lower bound.
        upper: upper bound.
        unit: its unit.
        meaning: what it stands for physically, and why the bounds.
        step: the finite-difference step of the Jacobian, absolute (the dynamic model's delay
            moves in 0.5 ms substeps, so a relative step of a small delay can change nothing).
    """

    name: str
    lower: float
    upper: float
    unit: str
    meaning: str
    step: float = 0.005


KINEMATIC_PARAMETERS: tuple[FitParameter, ...] = (
    FitParameter(
        'speed_gain',
        0.5,
        1.1,
        '1',
        'realised / commanded forward speed (1 to 2.2 m/s at the 2 m/s command)',
    ),
    FitParameter(
        'delay_s',
        0.0,
        0.3,
        's',
        'command to wheels transport delay (the sim default is 0.075 s)',
        0.004,
    ),
    FitParameter(
        'turn_time_constant_s',
        0.0,
        0.5,
        's',
        'first-order yaw-rate lag (wheel loop and traction)',
    ),
)
"""Fitted in the pure unicycle (``use_wheel_saturation: false``) from pose-only runs."""

TURN_GAIN = FitParameter(
    'turn_gain', 0.5, 2.0, '1', 'realised / commanded yaw rate (timed runs only)'
)

DYNAMIC_PARAMETERS: tuple[FitParameter, ...] = (
    FitParameter(
        'cmd_linear_gain',
        0.5,
        1.1,
        '1',
        'command mapping factor g of v_l,r = g v ∓ c ω (authors: 0.9782)',
    ),
    FitParameter(
        'delay_s',
        0.0,
        0.3,
        's',
        'command to wheels transport delay (authors: 0.075 s)',
        0.004,
    ),
    FitParameter(
        'cmd_angular_gain_m',
        0.15,
        0.5,
        'm',
        'command mapping factor c of v_l,r = g v ∓ c ω: how hard the wheels turn the robot '
        '(authors: 0.275 m)',
        0.003,
    ),
)
"""Fitted on the dynamic model: the command mapping's factors and the delay."""


@dataclass(frozen=True, slots=True)
class FittedValue:
    """A fitted parameter: value, 1σ uncertainty, start and bounds.

    Attributes:
        parameter: what was fitted.
        value: the fitted value.
        sigma: its 1σ uncertainty (module docstring); NaN when J is singular.
        start: where the local stage started.
    """

    parameter: FitParameter
    value: float
    sigma: float
    start: float

    def to_dict(self) -> dict[str, object]:
        """JSON/YAML-ready mapping."""
        p = self.parameter
        return {
            'value': round(self.value, 6),
            'sigma': None if not math.isfinite(self.sigma) else round(self.sigma, 6),
            'bounds': [p.lower, p.upper],
            'unit': p.unit,
            'meaning': p.meaning,
        }


@dataclass(frozen=True, eq=False)
class ClosedLoopFit:
    """The result of :func:`fit_runs`.

    Attributes:
        model: ``kinematic`` or ``dynamic``.
        params: the fitted model parameters (everything not fitted as in the base).
        values: the fitted parameters.
        correlation: their correlation matrix (rows in ``values`` order).
        time_base: where the time base came from (module docstring).
        run_names: the runs fitted.
        run_kinds: their kinds (``timed``/``pose-only``).
        comparisons: each run predicted with ``params``.
        start_cost: ½‖r‖² at the start of the local stage.
        cost: ½‖r‖² at the optimum.
        n_residuals: length of r.
        autocorrelation_samples: τ_int (module docstring).
        evaluations: closed-loop evaluations (each drives every run once).
        wall_time_s: wall-clock time of the fit [s].
    """

    model: Literal['kinematic', 'dynamic']
    params: VehicleParams
    values: tuple[FittedValue, ...]
    correlation: FloatArray
    time_base: str
    run_names: tuple[str, ...]
    run_kinds: tuple[str, ...]
    comparisons: tuple[Comparison, ...]
    start_cost: float
    cost: float
    n_residuals: int
    autocorrelation_samples: float
    evaluations: int
    wall_time_s: float

    def value(self, name: str) -> FittedValue:
        """The fitted value of the parameter called ``name``."""
        for item in self.values:
            if item.parameter.name == name:
                return item
        raise KeyError(name)

    def residuals(self) -> dict[str, dict[str, float]]:
        """Per run: RMS of the e(s) difference [m] and path length ratio − 1 [1]."""
        return {
            c.run.name: {
                'profile_rms_m': round(c.profile_rms_m, 5),
                'path_length_error': round(
                    c.simulated.score.path_length_m / c.run.score.path_length_m - 1.0, 5
                ),
            }
            for c in self.comparisons
        }

    def to_dict(self) -> dict[str, object]:
        """JSON/YAML-ready summary (no arrays)."""
        return {
            'model': self.model,
            'runs': [
                {'name': name, 'kind': kind}
                for name, kind in zip(self.run_names, self.run_kinds, strict=True)
            ],
            'time_base': self.time_base,
            'fitted': {v.parameter.name: v.to_dict() for v in self.values},
            'correlation': [[round(float(x), 3) for x in row] for row in self.correlation],
            'residuals': self.residuals(),
            'cost': round(self.cost, 6),
            'start_cost': round(self.start_cost, 6),
            'n_residuals': self.n_residuals,
            'autocorrelation_samples': round(self.autocorrelation_samples, 2),
            'evaluations': self.evaluations,
            'wall_time_s': round(self.wall_time_s, 1),
        }


def fit_space(
    model: Literal['kinematic', 'dynamic'], runs: Sequence[RealRun]
) -> tuple[VehicleParams, tuple[FitParameter, ...], str]:
    """The base parameters, the free parameters and the time base for ``model`` and ``runs``.

    Kinematic: the pure unicycle (the real runs show no slow-down in turns: no rim clamp),
    speed lag τ_v = 0.1 s (it only shapes the first few decimetres of a constant-speed run).
    Pose-only runs fit speed gain, delay and yaw lag with turn gain 1; if every run is timed
    the turn gain is fitted too. Dynamic: the authors' model with the command mapping's two
    factors (g on v, c on ω) and the delay free.

    Raises:
        SimConfigError: an unknown model or no runs.
    """
    if not runs:
        msg = 'runs: no runs to fit'
        raise SimConfigError(msg)
    if str(model) not in {'kinematic', 'dynamic'}:
        msg = f'--model: must be kinematic or dynamic, got {model!r}'
        raise SimConfigError(msg)
    timed = all(run.kind == 'timed' for run in runs)
    if model == 'kinematic':
        base: VehicleParams = KinematicParams(
            use_wheel_saturation=False,
            speed_time_constant_s=0.1,
            turn_time_constant_s=0.1,
            delay_s=0.075,
            # Not 1: at 1 × 2 m/s the unicycle sits on its 2 m/s limit, where a forward
            # difference sees no slope and the local stage would never leave the start.
            speed_gain=0.9,
        )
        free = KINEMATIC_PARAMETERS + ((TURN_GAIN,) if timed else ())
    else:
        base = JackalParams(odometry_model=REAL_ODOMETRY)
        free = DYNAMIC_PARAMETERS
    if timed:
        time_base = "the recordings' own stamps (every run is timed)" + (
            ': turn gain fitted' if model == 'kinematic' else ''
        )
    elif model == 'kinematic':
        time_base = (
            'pose-only runs carry no time: turn gain held at 1 (the yaw rate obeys the command '
            'in the steady state), which fixes the speed as the one that bends the path as '
            'much as the commanded ω does'
        )
    else:
        time_base = (
            'pose-only runs carry no time: only the dynamic model itself (its wheel loop and '
            'skid depend on speed) tells speed from turn, weakly (see the correlation of '
            'cmd_linear_gain and cmd_angular_gain_m)'
        )
    return base, free, time_base


REAL_ODOMETRY = 'wheel_imu'
"""The dynamic model's odometry when it is fitted to real runs (module docstring): the Jackal's
robot_localization EKF (:data:`sim_jackal.dynamic.params.ODOMETRY_MODELS`)."""

DYNAMIC_WHEEL_LAG_S = 0.1
"""The dynamic model's own speed response time (its wheel loop, docs/simulator.md) [s]."""

_DYNAMIC_SPEED_RATIO = 1.950 / (2.0 * 0.9782)
"""Steady forward speed of the default dynamic model ÷ (g · v_cmd) at v_cmd = 2 m/s."""


def dynamic_start(kinematic: KinematicParams) -> JackalParams:
    """A start for the dynamic fit from a kinematic fit: same speed, same total delay.

    Its odometry is a real Jackal's (:data:`REAL_ODOMETRY`), as the kinematic model's pose is:
    no sideways motion.

    g = speed_gain / (the dynamic model's speed ÷ g v at 2 m/s), and the delay is the
    kinematic delay plus its yaw lag minus the dynamic model's own response time
    (:data:`DYNAMIC_WHEEL_LAG_S`), at least 0.
    """
    total_s = kinematic.delay_s + kinematic.turn_time_constant_s - DYNAMIC_WHEEL_LAG_S
    return replace(
        JackalParams(odometry_model=REAL_ODOMETRY),
        cmd_linear_gain=kinematic.speed_gain / _DYNAMIC_SPEED_RATIO,
        delay_s=max(0.0, total_s),
        cmd_max_linear_accel_mps2=kinematic.cmd_max_linear_accel_mps2,
        cmd_max_angular_accel_radps2=kinematic.cmd_max_angular_accel_radps2,
    )


FIXED_FIELDS = ('cmd_max_linear_accel_mps2', 'cmd_max_angular_accel_radps2')
"""Fields a fit never frees but takes from its start: the command acceleration limits (the
robot's documented controller settings, jackal_control/config/control.yaml), 0 = off."""


def fixed_values(params: VehicleParams) -> dict[str, float]:
    """The :data:`FIXED_FIELDS` of ``params`` (both models have them)."""
    return {name: float(getattr(params, name)) for name in FIXED_FIELDS}


def start_of_fit(
    model: Literal['kinematic', 'dynamic'], base: VehicleParams, start: VehicleParams | None
) -> tuple[VehicleParams, VehicleParams | None]:
    """The fitted model's fixed part and the start of the local stage.

    A kinematic start of a dynamic fit becomes :func:`dynamic_start`. The start's fixed,
    documented values (the command acceleration limits, :data:`FIXED_FIELDS`) and, for a
    dynamic start, its ``odometry_model`` are part of the model that is fitted, not of the
    fit's free parameters: they replace the base's.

    Args:
        model: ``kinematic`` or ``dynamic``.
        base: the base parameters of :func:`fit_space`.
        start: the start given to :func:`fit_runs`, or None.

    Returns:
        (base, start), both updated.
    """
    if model == 'dynamic' and isinstance(start, KinematicParams):
        start = dynamic_start(start)
    if start is not None:
        base = replace(base, **fixed_values(start))  # type: ignore[arg-type]
        if isinstance(start, JackalParams) and isinstance(base, JackalParams):
            base = replace(base, odometry_model=start.odometry_model)
    return base, start


def _with_values(base: VehicleParams, names: Sequence[str], vector: FloatArray) -> VehicleParams:
    values = {name: float(x) for name, x in zip(names, vector, strict=True)}
    return replace(base, **values)  # type: ignore[arg-type]  # numeric fields only


def residual_vector(comparisons: Sequence[Comparison]) -> FloatArray:
    """The objective's residual vector for the runs' comparisons (module docstring)."""
    parts: list[FloatArray] = []
    for c in comparisons:
        n = c.grid_m.size
        parts.append((c.sim_profile - c.real_profile) / c.run.score.rmse_m)
        length_ratio = c.simulated.score.path_length_m / c.run.score.path_length_m - 1.0
        parts.append(np.array([math.sqrt(n) * length_ratio / PATH_LENGTH_TOLERANCE]))
        if c.run.mean_speed_mps is not None and c.simulated.t_s.size > 1:
            duration = float(c.simulated.t_s[-1] - c.simulated.t_s[0])
            span = float(c.simulated.station_m[-1] - c.simulated.station_m[0])
            speed_ratio = span / duration / c.run.mean_speed_mps - 1.0
            parts.append(np.array([math.sqrt(n) * speed_ratio / PATH_LENGTH_TOLERANCE]))
    return np.concatenate(parts)


def _autocorrelation_length(comparisons: Sequence[Comparison]) -> float:
    """Integrated autocorrelation length of the e(s) residuals [grid samples], ≥ 1."""
    lengths: list[float] = []
    for c in comparisons:
        r = c.sim_profile - c.real_profile
        r = r - r.mean()
        denom = float(r @ r)
        if denom <= 0.0 or r.size < 4:
            continue
        tau = 1.0
        for lag in range(1, r.size // 2):
            rho = float(r[:-lag] @ r[lag:]) / denom
            if rho <= 0.0:
                break
            tau += 2.0 * rho
        lengths.append(tau)
    return max(1.0, float(np.mean(lengths))) if lengths else 1.0


class _ClosedLoopObjective:
    """The residual vector of a parameter vector, and its Jacobian, counting evaluations.

    Each evaluation drives every run once on the model of ``base`` with the free parameters
    set. The last residual vector is kept (the Jacobian's base point is the last point tried).
    """

    def __init__(
        self,
        runs: Sequence[RealRun],
        *,
        model: str,
        base: VehicleParams,
        free: Sequence[FitParameter],
        residuals: Callable[[Sequence[Comparison]], FloatArray],
        control_rate_hz: float,
        on_evaluation: Callable[[int, float], None] | None,
    ) -> None:
        self.runs = runs
        self.model = model
        self.base = base
        self.names = [p.name for p in free]
        self.lower = np.array([p.lower for p in free])
        self.upper = np.array([p.upper for p in free])
        self.steps = np.array([p.step for p in free])
        self.residuals = residuals
        self.control_rate_hz = control_rate_hz
        self.on_evaluation = on_evaluation
        self.evaluations = 0
        self._cache: dict[tuple[float, ...], FloatArray] = {}

    def params_at(self, vector: FloatArray) -> VehicleParams:
        """The model parameters with the free ones at ``vector``."""
        return _with_values(self.base, self.names, vector)

    def start_vector(self, origin: VehicleParams) -> FloatArray:
        """The free parameters of ``origin``, just inside the bounds."""
        x0 = np.array([getattr(origin, name) for name in self.names], dtype=float)
        clipped: FloatArray = np.clip(x0, self.lower + 1e-9, self.upper - 1e-9)
        return clipped

    def fitted_params(self, vector: FloatArray) -> VehicleParams:
        """The model at ``vector``, a kinematic one at its own integration step again."""
        final = self.params_at(vector)
        if isinstance(final, KinematicParams):
            final = replace(final, dt_s=KinematicParams().dt_s)
        return final

    def comparisons_at(self, vector: FloatArray) -> list[Comparison]:
        """Every run predicted with the free parameters at ``vector``."""
        params = with_fast_step(self.params_at(vector))
        return [
            compare_run(run, params, label=self.model, control_rate_hz=self.control_rate_hz)
            for run in self.runs
        ]

    def residual(self, vector: FloatArray) -> FloatArray:
        """The residual vector at ``vector`` (clipped to the bounds), one evaluation."""
        key = tuple(float(x) for x in np.clip(vector, self.lower, self.upper))
        if key in self._cache:
            return self._cache[key]
        r = self.residuals(self.comparisons_at(np.array(key)))
        self.evaluations += 1
        if self.on_evaluation is not None:
            self.on_evaluation(self.evaluations, 0.5 * float(r @ r))
        self._cache.clear()  # keep the last one only: the Jacobian's base point
        self._cache[key] = r
        return r

    def jacobian(self, vector: FloatArray) -> FloatArray:
        """Forward differences, one absolute step per parameter (backwards at the upper bound)."""
        base_r = self.residual(vector)
        columns = []
        for i in range(vector.size):
            step = self.steps[i]
            h = step if vector[i] + step <= self.upper[i] else -step
            trial = vector.copy()
            trial[i] += h
            columns.append((self.residuals(self.comparisons_at(trial)) - base_r) / h)
            self.evaluations += 1
        return np.column_stack(columns)

    def cost(self, vector: FloatArray) -> float:
        """½‖r‖² at ``vector`` (the global stage's objective)."""
        return 0.5 * float(np.sum(np.square(self.residual(vector))))


def _global_stage(objective: _ClosedLoopObjective, x0: FloatArray) -> FloatArray:
    """Differential evolution on ½‖r‖² from ``x0`` (Sobol start, fixed seed, small population)."""
    lower, upper = objective.lower, objective.upper
    outcome = differential_evolution(
        objective.cost,
        list(zip(lower, upper, strict=True)),
        popsize=5,
        maxiter=4,
        init='sobol',
        seed=0,
        polish=False,
        tol=1e-3,
        x0=x0,
    )
    x: FloatArray = np.clip(np.asarray(outcome.x, dtype=float), lower + 1e-9, upper - 1e-9)
    return x


def _uncertainty(jac: FloatArray, r: FloatArray, tau: float) -> tuple[FloatArray, FloatArray]:
    """σ_θ and the correlation matrix of the fitted parameters (module docstring).

    Args:
        jac: the Jacobian at the optimum.
        r: the residual vector at the optimum.
        tau: the integrated autocorrelation length τ_int.

    Returns:
        (σ per parameter, correlation matrix); NaN when JᵀJ is singular.
    """
    size = jac.shape[1]
    dof = max(1, r.size - size)
    s2 = float(r @ r) / dof
    try:
        cov = np.linalg.inv(jac.T @ jac) * s2 * tau
        sigma = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        with np.errstate(invalid='ignore', divide='ignore'):
            corr = cov / np.outer(sigma, sigma)
    except np.linalg.LinAlgError:
        sigma = np.full(size, math.nan)
        corr = np.full((size, size), math.nan)
    return sigma, corr


def fit_runs(
    runs: Sequence[RealRun],
    *,
    model: Literal['kinematic', 'dynamic'],
    start: VehicleParams | None = None,
    global_stage: bool | None = None,
    max_evaluations: int = 30,
    on_evaluation: Callable[[int, float], None] | None = None,
    free: Sequence[FitParameter] | None = None,
    residuals: Callable[[Sequence[Comparison]], FloatArray] = residual_vector,
    control_rate_hz: float = CONTROL_RATE_HZ,
) -> ClosedLoopFit:
    """Fit ``model`` to the real runs, closed loop (module docstring).

    Args:
        runs: the real runs (:func:`hrbr_fuzzy_nav.calibration.runs.load_runs`).
        model: ``kinematic`` or ``dynamic``.
        start: parameters to start the local stage from (their fitted fields are used); the
            base of :func:`fit_space` if None. For the dynamic model a kinematic fit may be
            given (:func:`dynamic_start`).
        global_stage: run differential evolution first; default: kinematic yes, dynamic no
            (a dynamic run costs seconds; start it from the kinematic fit instead).
        max_evaluations: evaluation budget of the local stage.
        on_evaluation: called with (evaluation count, ½‖r‖²) after every evaluation.
        free: the free parameters (fields of the model's parameters, with bounds and steps);
            :func:`fit_space`'s for the model and runs if None. For investigations, e.g. one
            more physical parameter of the dynamic model.
        residuals: the objective's residual vector of the runs' comparisons;
            :func:`residual_vector` (the shipped objective) by default.
        control_rate_hz: the control rate of every closed loop of the fit [Hz]
            (:func:`~hrbr_fuzzy_nav.calibration.validate.simulate_run`).

    Returns:
        The fit.

    Raises:
        SimConfigError: no runs, or an unknown model.
    """
    wall_start = time.perf_counter()
    base, default_free, time_base = fit_space(model, runs)
    free = tuple(free) if free is not None else default_free
    base, start = start_of_fit(model, base, start)
    objective = _ClosedLoopObjective(
        runs,
        model=model,
        base=base,
        free=free,
        residuals=residuals,
        control_rate_hz=control_rate_hz,
        on_evaluation=on_evaluation,
    )
    x0 = objective.start_vector(start if start is not None else base)
    if global_stage if global_stage is not None else model == 'kinematic':
        x0 = _global_stage(objective, x0)
    r0 = objective.residual(x0)
    x, _ = bounded_least_squares(
        objective.residual,
        x0,
        lower=objective.lower,
        upper=objective.upper,
        jac=objective.jacobian,
        max_evaluations=max_evaluations,
        xtol=1e-4,
        ftol=1e-6,
    )
    comparisons = objective.comparisons_at(x)
    r = residuals(comparisons)
    tau = _autocorrelation_length(comparisons)
    sigma, corr = _uncertainty(objective.jacobian(x), r, tau)
    values = tuple(
        FittedValue(parameter=p, value=float(v), sigma=float(s), start=float(s0))
        for p, v, s, s0 in zip(free, x, sigma, x0, strict=True)
    )
    return ClosedLoopFit(
        model=model,
        params=objective.fitted_params(x),
        values=values,
        correlation=corr,
        time_base=time_base,
        run_names=tuple(run.name for run in runs),
        run_kinds=tuple(run.kind for run in runs),
        comparisons=tuple(comparisons),
        start_cost=0.5 * float(r0 @ r0),
        cost=0.5 * float(r @ r),
        n_residuals=int(r.size),
        autocorrelation_samples=tau,
        evaluations=objective.evaluations,
        wall_time_s=time.perf_counter() - wall_start,
    )


def leave_one_out(
    runs: Sequence[RealRun],
    *,
    model: Literal['kinematic', 'dynamic'],
    start: VehicleParams | None = None,
    global_stage: bool | None = None,
    max_evaluations: int = 40,
    free: Sequence[FitParameter] | None = None,
    residuals: Callable[[Sequence[Comparison]], FloatArray] = residual_vector,
    control_rate_hz: float = CONTROL_RATE_HZ,
) -> list[tuple[ClosedLoopFit, Comparison]]:
    """Fit on all runs but one and predict the one left out, for every run.

    ``start``, ``global_stage``, ``max_evaluations``, ``free``, ``residuals`` and
    ``control_rate_hz`` go to :func:`fit_runs`; the run left out is predicted at
    ``control_rate_hz`` too.

    Returns:
        One (fit without run k, prediction of run k) per run.

    Raises:
        SimConfigError: fewer than two runs.
    """
    if len(runs) < 2:
        msg = 'runs: leave-one-run-out needs at least two runs'
        raise SimConfigError(msg)
    out: list[tuple[ClosedLoopFit, Comparison]] = []
    for k, held_out in enumerate(runs):
        rest = [run for j, run in enumerate(runs) if j != k]
        fit = fit_runs(
            rest,
            model=model,
            start=start,
            global_stage=global_stage,
            max_evaluations=max_evaluations,
            free=free,
            residuals=residuals,
            control_rate_hz=control_rate_hz,
        )
        names = ', '.join(run.name for run in rest)
        label = f'{model} fitted on {names}'
        prediction = compare_run(
            held_out, fit.params, label=label, control_rate_hz=control_rate_hz
        )
        out.append((fit, prediction))
    return out
