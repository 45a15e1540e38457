"""Physical and numerical parameters of the dynamic Jackal model (PAPER.md §5).

One frozen :class:`JackalParams` holds every number of the authors' simulation: the chassis and
wheel bodies, the compliant ground, the per-wheel PID speed loop, the command mapping and delay,
and the integration step. Its defaults are the PAPER.md §5 values; ``config/jackal.yaml`` ships the
same values (a test keeps the two equal) and :func:`load_jackal_params` reads such a file.

Every value is checked when the object is built (ranges, shapes, finiteness, and the time step
against the stability bound of the ground contact, :func:`max_stable_dt_s`), so a
``JackalParams`` that exists is usable.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
import math
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from sim_jackal.errors import SimConfigError

if TYPE_CHECKING:
    from collections.abc import Mapping

__all__ = [
    'ODOMETRY_MODELS',
    'WHEEL_NAMES',
    'JackalParams',
    'load_jackal_params',
    'max_stable_dt_s',
    'params_from_mapping',
    'static_penetration_m',
]

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]

WHEEL_NAMES: tuple[str, str, str, str] = ('front_left', 'front_right', 'rear_left', 'rear_right')
"""Order of the four wheels everywhere in sim_jackal (hub positions, joints, torques)."""

MIN_DT_S = 1e-6
"""Smaller steps are refused as absurd (a million steps per simulated second)."""

DYNAMIC_LOAD_FACTOR = 3.0
"""The stability bound is evaluated at this multiple of the static wheel penetration."""


@dataclass(frozen=True, slots=True)
class JackalParams:
    """Validated parameters of the dynamic Jackal (PAPER.md §5); body frame x forward, z up.

    Attributes:
        chassis_mass_kg: chassis mass [kg].
        chassis_box_size_m: chassis box (length x, width y, height z) centred on the body
            frame [m]; its 8 corners are ground contact points.
        chassis_com_m: chassis centre of mass in the body frame [m].
        chassis_inertia_kgm2: chassis inertia about its centre of mass, body axes [kg m²].
        wheel_mass_kg: mass of one wheel [kg].
        wheel_radius_m: wheel (rim) radius r [m].
        wheel_width_m: wheel width [m] (documentation only: the rim points lie in the hub plane).
        wheel_inertia_kgm2: diagonal of one wheel's inertia about its hub, wheel axes [kg m²];
            the wheel spins about y.
        wheel_hub_positions_m: hub centres in the body frame, ordered front_left, front_right,
            rear_left, rear_right [m].
        rim_points: number of evenly spaced contact points on each wheel rim.
        ground_stiffness_npm1p5: contact stiffness K of f_n = √δ (K δ − D ż) [N/m^1.5].
        ground_damping_nspm1p5: contact damping D [N s/m^1.5].
        ground_friction_mu: Coulomb friction coefficient μ [1].
        gravity_mps2: gravitational acceleration, along −z [m/s²].
        pid_kp_nm_per_mps: wheel PID proportional gain, torque per surface-speed error [N s].
        pid_ki_nm_per_m: integral gain, torque per integrated speed error [N].
        pid_kd_nm_per_mps2: derivative gain, torque per rate of speed error [N s²]
            (negative in the authors' model).
        pid_integral_limit_nm: windup limit: the integral term Ki ∫e is clamped to ±this [N m].
        wheel_speed_limit_mps: the rim speed targets are clamped to ±this [m/s].
        wheel_torque_limit_nm: each wheel torque is clamped to ±this [N m].
        cmd_linear_gain: factor on v in the command mapping v_l,r = g v ∓ c ω [1].
        cmd_angular_gain_m: factor c on ω in the same mapping [m/rad].
        delay_s: transport delay between a command and the wheels [s].
        dt_s: fixed integration step [s], at most :func:`max_stable_dt_s`.
        cmd_max_linear_accel_mps2: command acceleration limit on v [m/s²], ≥ 0, 0 = none
            (:class:`sim_jackal.delay.CommandDelay`; the Jackal's base controller,
            jackal_control/config/control.yaml: 20 m/s²).
        cmd_max_angular_accel_radps2: command acceleration limit on ω [rad/s²], ≥ 0, 0 = none
            (the same file: 25 rad/s²).
        odometry_model: what the model's pose (its odometry) is, one of
            :data:`ODOMETRY_MODELS`: ``ground_truth`` (the body's pose, the authors' simulation)
            or ``wheel_imu`` (the pose as the Jackal's own EKF estimates it: yaw from the body,
            position dead-reckoned along it at the wheels' mean rim speed, no lateral motion;
            :class:`sim_jackal.dynamic.jackal.DynamicJackal`).
    """

    chassis_mass_kg: float = 16.523
    chassis_box_size_m: Vec3 = (0.420, 0.310, 0.184)
    chassis_com_m: Vec3 = (0.012, 0.002, 0.067)
    chassis_inertia_kgm2: Mat3 = (
        (0.3136, -0.0008, 0.0164),
        (-0.0008, 0.3922, 0.0009),
        (0.0164, 0.0009, 0.4485),
    )
    wheel_mass_kg: float = 0.477
    wheel_radius_m: float = 0.098
    wheel_width_m: float = 0.040
    wheel_inertia_kgm2: Vec3 = (0.0013, 0.0024, 0.0013)
    wheel_hub_positions_m: tuple[Vec3, Vec3, Vec3, Vec3] = (
        (0.131, 0.187795, -0.0345),
        (0.131, -0.187795, -0.0345),
        (-0.131, 0.187795, -0.0345),
        (-0.131, -0.187795, -0.0345),
    )
    rim_points: int = 32
    ground_stiffness_npm1p5: float = 1.0e6
    ground_damping_nspm1p5: float = 1000.0
    ground_friction_mu: float = 0.85
    gravity_mps2: float = 9.81
    pid_kp_nm_per_mps: float = 4.0
    pid_ki_nm_per_m: float = 500.0
    pid_kd_nm_per_mps2: float = -0.002
    pid_integral_limit_nm: float = 7.0
    wheel_speed_limit_mps: float = 2.2
    wheel_torque_limit_nm: float = 7.0
    cmd_linear_gain: float = 0.9782
    cmd_angular_gain_m: float = 0.275
    delay_s: float = 0.075
    dt_s: float = 0.0005
    cmd_max_linear_accel_mps2: float = 0.0
    cmd_max_angular_accel_radps2: float = 0.0
    odometry_model: str = 'ground_truth'

    def __post_init__(self) -> None:
        _validate(self)

    @property
    def total_mass_kg(self) -> float:
        """Chassis plus four wheels [kg]."""
        return self.chassis_mass_kg + 4.0 * self.wheel_mass_kg


ODOMETRY_MODELS: tuple[str, ...] = ('ground_truth', 'wheel_imu')
"""Values of :attr:`JackalParams.odometry_model`.

``wheel_imu`` is the Jackal's odometry: its ``/odometry/filtered`` is a robot_localization EKF
(jackal/jackal jackal_control/config/robot_localization.yaml) fusing the base controller's wheel
odometry (vx, vy, vz and vyaw; a differential-drive odometry reports vy = 0) with the IMU's
orientation and rates, so the estimated position moves along the estimated heading at the
encoders' speed: a skid-steer robot's sideways slip in turns is not in it."""

# Field kinds for checking a loaded file: 'float', 'int', 'vec3', 'mat3', 'hubs', 'choice'.
_FIELD_KINDS: dict[str, str] = {
    'odometry_model': 'choice',
    'chassis_box_size_m': 'vec3',
    'chassis_com_m': 'vec3',
    'chassis_inertia_kgm2': 'mat3',
    'wheel_inertia_kgm2': 'vec3',
    'wheel_hub_positions_m': 'hubs',
    'rim_points': 'int',
}

# Inclusive scalar ranges; values outside are refused as absurd for a Jackal-sized robot.
_RANGES: dict[str, tuple[float, float]] = {
    'chassis_mass_kg': (1e-3, 1000.0),
    'wheel_mass_kg': (1e-3, 100.0),
    'wheel_radius_m': (1e-3, 1.0),
    'wheel_width_m': (1e-3, 1.0),
    'rim_points': (3, 4096),
    'ground_stiffness_npm1p5': (1.0, 1e10),
    'ground_damping_nspm1p5': (1e-3, 1e8),
    'ground_friction_mu': (1e-3, 5.0),
    'gravity_mps2': (0.1, 100.0),
    'pid_kp_nm_per_mps': (0.0, 1e4),
    'pid_ki_nm_per_m': (0.0, 1e6),
    'pid_kd_nm_per_mps2': (-1.0, 1.0),
    'pid_integral_limit_nm': (0.0, 1e4),
    'wheel_speed_limit_mps': (1e-3, 100.0),
    'wheel_torque_limit_nm': (1e-3, 1e4),
    'cmd_linear_gain': (1e-3, 2.0),
    'cmd_angular_gain_m': (0.0, 2.0),
    'delay_s': (0.0, 10.0),
    'cmd_max_linear_accel_mps2': (0.0, 1e6),
    'cmd_max_angular_accel_radps2': (0.0, 1e6),
}


def _check_range(name: str, value: float) -> None:
    low, high = _RANGES[name]
    if not (math.isfinite(value) and low <= value <= high):
        msg = f'{name} must be a finite number in [{low:g}, {high:g}], got {value!r}'
        raise SimConfigError(msg)


def _check_vec(name: str, vec: tuple[float, ...], *, positive: bool = False) -> None:
    for i, value in enumerate(vec):
        if not math.isfinite(value) or abs(value) > 100.0:
            msg = f'{name}[{i}] must be a finite number of magnitude <= 100, got {value!r}'
            raise SimConfigError(msg)
        if positive and value <= 0.0:
            msg = f'{name}[{i}] must be > 0, got {value!r}'
            raise SimConfigError(msg)


def _validate(p: JackalParams) -> None:
    """Check every field of ``p``; raise SimConfigError naming the first bad field."""
    if isinstance(p.rim_points, bool) or not isinstance(p.rim_points, int):
        msg = f'rim_points must be an integer, got {p.rim_points!r}'
        raise SimConfigError(msg)
    for name in _RANGES:
        _check_range(name, float(getattr(p, name)))
    if p.odometry_model not in ODOMETRY_MODELS:
        allowed = ', '.join(ODOMETRY_MODELS)
        msg = f'odometry_model must be one of {allowed}, got {p.odometry_model!r}'
        raise SimConfigError(msg)
    _check_vec('chassis_box_size_m', p.chassis_box_size_m, positive=True)
    _check_vec('chassis_com_m', p.chassis_com_m)
    _check_vec('wheel_inertia_kgm2', p.wheel_inertia_kgm2, positive=True)
    for i, row in enumerate(p.chassis_inertia_kgm2):
        _check_vec(f'chassis_inertia_kgm2[{i}]', row)
    _check_inertia(p.chassis_inertia_kgm2)
    for i, hub in enumerate(p.wheel_hub_positions_m):
        _check_vec(f'wheel_hub_positions_m[{i}]', hub)
    fl, fr, rl, rr = p.wheel_hub_positions_m
    if not (fl[1] > 0.0 and rl[1] > 0.0 and fr[1] < 0.0 and rr[1] < 0.0):
        msg = (
            'wheel_hub_positions_m must list front_left, front_right, rear_left, rear_right '
            f'(left y > 0, right y < 0), got {p.wheel_hub_positions_m!r}'
        )
        raise SimConfigError(msg)
    if not (fl[0] > rl[0] and fr[0] > rr[0]):
        msg = f'wheel_hub_positions_m: front wheels must have larger x than rear, got {p!r}'
        raise SimConfigError(msg)
    bound = max_stable_dt_s(p)
    if not (math.isfinite(p.dt_s) and MIN_DT_S <= p.dt_s <= bound):
        msg = (
            f'dt_s must be in [{MIN_DT_S:g}, {bound:.6g}] s (the upper end is the stability '
            f'bound of the ground contact, see max_stable_dt_s), got {p.dt_s!r}'
        )
        raise SimConfigError(msg)


def _check_inertia(inertia: Mat3) -> None:
    """Refuse an inertia that is not symmetric positive definite (Sylvester's criterion)."""
    (a, b, c), (d, e, f), (g, h, i) = inertia
    if not (math.isclose(b, d) and math.isclose(c, g) and math.isclose(f, h)):
        msg = f'chassis_inertia_kgm2 must be symmetric, got {inertia!r}'
        raise SimConfigError(msg)
    minor2 = a * e - b * d
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    if not (a > 0.0 and minor2 > 0.0 and det > 0.0):
        msg = f'chassis_inertia_kgm2 must be positive definite, got {inertia!r}'
        raise SimConfigError(msg)


def static_penetration_m(params: JackalParams) -> float:
    """Return the penetration δ of one wheel carrying a quarter of the weight at rest [m].

    At rest f_n = K δ^1.5 (PAPER.md §5 with ż = 0), so δ = (m g / (4 K))^(2/3).

    Args:
        params: the vehicle parameters.
    """
    load_n = params.total_mass_kg * params.gravity_mps2 / 4.0
    return float((load_n / params.ground_stiffness_npm1p5) ** (2.0 / 3.0))


def max_stable_dt_s(params: JackalParams) -> float:
    """Return the largest integration step for which the ground contact stays stable [s].

    The semi-implicit Euler step of :mod:`sim_jackal.dynamic.integrator` is stable for a
    spring-damper of stiffness k, damping c and mass m when ω h < 2 (ω = √(k/m)) and c h / m < 2;
    the tangential deformation relaxes with rate K/D, stable when h K / D < 2. The contact is
    linearised at :data:`DYNAMIC_LOAD_FACTOR` times the static wheel penetration δ_s (dynamic
    loads): tangential stiffness K √δ and damping D √δ act on the wheel's rolling mass
    I_yy / r², the normal stiffness 1.5 K √δ on a quarter of the vehicle. The smallest of these
    limits is returned (about 2 ms for the Jackal).

    Args:
        params: the vehicle parameters (``dt_s`` is not used).
    """
    stiffness = params.ground_stiffness_npm1p5
    damping = params.ground_damping_nspm1p5
    sqrt_delta = math.sqrt(DYNAMIC_LOAD_FACTOR * static_penetration_m(params))
    rolling_mass_kg = params.wheel_inertia_kgm2[1] / params.wheel_radius_m**2
    quarter_mass_kg = params.total_mass_kg / 4.0
    limits = (
        2.0 * damping / stiffness,
        2.0 / math.sqrt(stiffness * sqrt_delta / rolling_mass_kg),
        2.0 / math.sqrt(1.5 * stiffness * sqrt_delta / quarter_mass_kg),
        2.0 * rolling_mass_kg / (damping * sqrt_delta),
    )
    return min(limits)


def _to_float(path: Path, name: str, raw: object) -> float:
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        msg = f'{path}: {name} must be a number, got {raw!r}'
        raise SimConfigError(msg)
    value = float(raw)
    if not math.isfinite(value):
        msg = f'{path}: {name} must be finite, got {raw!r}'
        raise SimConfigError(msg)
    return value


def _to_vec3(path: Path, name: str, raw: object) -> Vec3:
    if not isinstance(raw, list) or len(raw) != 3:
        msg = f'{path}: {name} must be a list of 3 numbers, got {raw!r}'
        raise SimConfigError(msg)
    x, y, z = (_to_float(path, f'{name}[{i}]', item) for i, item in enumerate(raw))
    return (x, y, z)


def _convert(path: Path, name: str, raw: object) -> object:
    kind = _FIELD_KINDS.get(name, 'float')
    if kind == 'choice':
        if not isinstance(raw, str):
            msg = f'{path}: {name} must be one of {", ".join(ODOMETRY_MODELS)}, got {raw!r}'
            raise SimConfigError(msg)
        return raw
    if kind == 'int':
        if isinstance(raw, bool) or not isinstance(raw, int):
            msg = f'{path}: {name} must be an integer, got {raw!r}'
            raise SimConfigError(msg)
        return raw
    if kind == 'vec3':
        return _to_vec3(path, name, raw)
    if kind in {'mat3', 'hubs'}:
        count = 3 if kind == 'mat3' else 4
        if not isinstance(raw, list) or len(raw) != count:
            msg = f'{path}: {name} must be a list of {count} lists of 3 numbers, got {raw!r}'
            raise SimConfigError(msg)
        return tuple(_to_vec3(path, f'{name}[{i}]', row) for i, row in enumerate(raw))
    return _to_float(path, name, raw)


_OPTIONAL = frozenset(
    {'cmd_max_linear_accel_mps2', 'cmd_max_angular_accel_radps2', 'odometry_model'}
)
"""Fields a file may leave out: the command acceleration limits (default 0, off) and the
odometry model (default ``ground_truth``)."""


def params_from_mapping(data: Mapping[str, object], *, source: Path) -> JackalParams:
    """Build :class:`JackalParams` from a mapping with one entry per field (but :data:`_OPTIONAL`).

    Args:
        data: field name → value (numbers, lists of numbers), as read from YAML.
        source: where the mapping came from, used in error messages.

    Returns:
        The validated parameters.

    Raises:
        SimConfigError: a field is unknown, missing, of the wrong shape, not finite or out of
            range; the message names ``source`` and the field.
    """
    names = [f.name for f in fields(JackalParams)]
    unknown = sorted(set(data) - set(names))
    if unknown:
        msg = f'{source}: unknown field {unknown[0]!r} (known: {", ".join(names)})'
        raise SimConfigError(msg)
    missing = [name for name in names if name not in data and name not in _OPTIONAL]
    if missing:
        msg = f'{source}: missing field {missing[0]!r}'
        raise SimConfigError(msg)
    values = {name: _convert(source, name, data[name]) for name in names if name in data}
    try:
        return JackalParams(**values)  # type: ignore[arg-type]
    except SimConfigError as err:
        msg = f'{source}: {err}'
        raise SimConfigError(msg) from None


def load_jackal_params(path: Path | str) -> JackalParams:
    """Read a vehicle configuration such as ``config/jackal.yaml``.

    The file is a YAML mapping with one key per :class:`JackalParams` field (all required),
    and optionally a ``calibration`` mapping (the record of a fit), which is skipped.

    Args:
        path: the YAML file.

    Returns:
        The validated parameters.

    Raises:
        SimConfigError: the file cannot be read or parsed, or a field is unknown, missing,
            non-finite or out of range; the message names the file and the field.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding='utf-8')
    except PermissionError:
        raise
    except OSError as err:
        msg = f'{path}: cannot read the vehicle configuration: {err.strerror or err}'
        raise SimConfigError(msg) from err
    except UnicodeDecodeError as err:
        msg = f'{path}: cannot read the vehicle configuration: not UTF-8 text ({err.reason})'
        raise SimConfigError(msg) from None
    try:
        data: object = yaml.safe_load(text)
    except yaml.YAMLError as err:
        msg = f'{path}: invalid YAML: {err}'
        raise SimConfigError(msg) from None
    if not isinstance(data, dict) or not all(isinstance(key, str) for key in data):
        msg = f'{path}: the vehicle configuration must be a mapping of field names to values'
        raise SimConfigError(msg)
    # A calibrated preset (config/jackal_real.yaml) carries the record of its fit under
    # ``calibration``; it describes the values, it is not one.
    data = {key: value for key, value in data.items() if key != 'calibration'}
    return params_from_mapping(data, source=path)
