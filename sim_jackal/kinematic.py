"""The kinematic Jackal: a unicycle behind a command delay, the wheel mapping and speed lags.

:class:`KinematicJackal` implements :class:`sim_jackal.base.VehicleModel` (``name =
'kinematic'``). The command (v_c, ω_c) given at time t acts from t + delay
(:class:`sim_jackal.delay.CommandDelay`, 0.075 s by default, PAPER.md §1/§5). It is turned into
targets (v*, ω*) for the lags in one of two ways.

With ``use_wheel_saturation`` (the default), the differential-drive front end of the dynamic
model: the command, clamped to the platform limits (±v_max, ±ω_max), is mapped to rim speed
targets exactly as :func:`sim_jackal.dynamic.drive.command_to_rim_speeds` does for the dynamic
Jackal (PAPER.md §5, constants from :class:`sim_jackal.dynamic.params.JackalParams`: g = 0.9782,
c = 0.275 m, each rim target clamped to ±2.2 m/s), and the two rim speeds are turned back into a
body motion with a fitted effective half track b (``effective_half_track_m``) and the speed gain:

    v_l, v_r = clamp(g v_c ∓ c ω_c, ±2.2 m/s)
    v* = g_v (v_l + v_r) / 2              ω* = (v_r − v_l) / (2 b)

So at v_c = 2 m/s any |ω_c| > (2.2 − 2 g) / c ≈ 0.89 rad/s saturates the outer wheel: the
robot slows down and turns less than commanded, as the dynamic model does; below saturation
ω* = (c / b) ω_c, so c / b plays the part of a turn gain (``turn_gain`` is not used, and must
stay 1, in this mode).

Without it (``use_wheel_saturation = false``), the pure unicycle of the first version, bit for
bit:

    v* = clamp(g_v · v_c, ±v_max)         ω* = clamp(g_ω · ω_c, ±ω_max)

(here ``effective_half_track_m`` is not used and must stay at its default). Then, in both
modes, the first-order lags and the unicycle:

    τ_v v̇ = v* − v                        τ_ω ω̇ = ω* − ω
    ẋ = v cos θ,  ẏ = v sin θ,  θ̇ = ω

g_v, g_ω (``speed_gain``, ``turn_gain``, 1 by default) and b are there for a calibration against
the dynamic model or the robot (:mod:`sim_jackal.calibrate`). In the unicycle mode the limits
(±2 m/s, ±4 rad/s) apply to the gained targets, so the state never exceeds them; in the wheel
mode they apply to the command, and the state is bounded by the rim limit instead
(|v| ≤ 2.2 g_v m/s, |ω| ≤ 2.2 / b rad/s).

Integration, per internal step of length h (``dt_s``, 1 ms by default; the last step of a
``step`` call is the remainder, and steps are also split where a delayed command is released,
so the delay is exact whatever ``dt_s`` is):

* the lags exactly: v(h) = v* + (v₀ − v*) e^(−h/τ_v), and likewise ω;
* the heading and the distance exactly from the lag integrals:
  Δθ = ω* h + (ω₀ − ω*) τ_ω (1 − e^(−h/τ_ω)), s = v* h + (v₀ − v*) τ_v (1 − e^(−h/τ_v));
* the position along the circular arc of length s turning by Δθ:
  Δx = s sinc(Δθ/2) cos(θ + Δθ/2), Δy = s sinc(Δθ/2) sin(θ + Δθ/2).

This is exact for a steady (v, ω) (circles of radius v/ω) and for straight-line lag
transients. A time constant of 0 means no lag. Nothing reads a clock or a random source, so a
command sequence always gives the same trajectory bit for bit.

Default time constants τ_v = τ_ω = 0.1 s: the authors' wheel loop (PAPER.md §5: PI on rim
speed, Kp 4 N m s/m, Ki 500 N m/m, 7 N m torque limit) driving a quarter of the 18.4 kg
robot has a natural frequency of about 33 rad/s, and traction (μ g ≈ 8.3 m/s²) limits a
0 → 2 m/s step to roughly 0.25 s, so the response is of the order of 0.1 s. The shipped
``config/kinematic.yaml`` holds the values calibrated against the dynamic model.

Optionally (``cmd_max_linear_accel_mps2``, ``cmd_max_angular_accel_radps2``, 0 = off by
default) the delayed command is rate-limited as the Jackal's base controller does
(jackal_control/config/control.yaml: 20 m/s², 25 rad/s²), in the one command FIFO both models
share (:class:`sim_jackal.delay.CommandDelay`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from sim_jackal.base import VehicleState
from sim_jackal.delay import CommandDelay
from sim_jackal.dynamic.drive import command_to_rim_speeds
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.errors import SimConfigError

if TYPE_CHECKING:
    from collections.abc import Mapping
    from pathlib import Path

__all__ = ['KinematicJackal', 'KinematicParams', 'step_boundaries']

_TIME_TOL_S = 1e-12
"""Two times closer than this are the same instant (CommandDelay uses the same tolerance)."""


def step_boundaries(t_start: float, duration_s: float, dt_s: float) -> list[float]:
    """The internal step ends of one :meth:`KinematicJackal.step` of ``duration_s`` [s].

    Whole internal steps plus a remainder; the boundaries are t_start + k·dt (computed, not
    accumulated) and the last is t_start + duration_s exactly (the batched tuning plant cuts
    its periods with this too).
    """
    ratio = duration_s / dt_s
    whole = round(ratio) if abs(ratio - round(ratio)) < 1e-9 else math.floor(ratio)
    boundaries = [t_start + k * dt_s for k in range(1, whole + 1)]
    t_end = t_start + duration_s
    if not boundaries or t_end - boundaries[-1] > _TIME_TOL_S:
        boundaries.append(t_end)
    else:
        boundaries[-1] = t_end
    return boundaries


_DRIVE = JackalParams()
"""The dynamic Jackal's command mapping and rim speed limit (PAPER.md §5), shared, not copied."""

_FLAGS = ('use_wheel_saturation',)
"""The boolean fields of :class:`KinematicParams`; every other field is a number."""


@dataclass(frozen=True, slots=True)
class KinematicParams:
    """Parameters of :class:`KinematicJackal` (module docstring), validated on construction.

    Attributes:
        use_wheel_saturation: put the dynamic model's wheel mapping and rim speed clamp in
            front of the lags (module docstring); False gives the pure unicycle.
        delay_s: command transport delay [s], ≥ 0 (PAPER.md §1: 0.075 s in simulation).
        speed_time_constant_s: time constant τ_v of the forward-speed lag [s], ≥ 0.
        turn_time_constant_s: time constant τ_ω of the yaw-rate lag [s], ≥ 0.
        speed_gain: g_v, realised / commanded forward speed [1], > 0.
        turn_gain: g_ω, realised / commanded yaw rate [1], > 0; unicycle mode only (must be 1
            with ``use_wheel_saturation``).
        effective_half_track_m: b, half the effective track that turns the rim speed
            difference into a yaw rate, ω* = (v_r − v_l) / (2 b) [m], > 0; wheel mode only
            (must stay at its default, the mapping's c = 0.275 m, without it).
        max_linear_vel_mps: forward speed limit [m/s], > 0.
        max_angular_vel_radps: yaw rate limit [rad/s], > 0.
        dt_s: internal integration step [s], in (0, 0.1].
        cmd_max_linear_accel_mps2: command acceleration limit on v [m/s²], ≥ 0, 0 = none
            (:class:`sim_jackal.delay.CommandDelay`; the Jackal's controller: 20 m/s²).
        cmd_max_angular_accel_radps2: command acceleration limit on ω [rad/s²], ≥ 0, 0 = none
            (the Jackal's controller: 25 rad/s²).

    Raises:
        SimConfigError: a value is not finite or out of range, or a parameter of the other
            mode is set; the message names the field.
    """

    use_wheel_saturation: bool = True
    delay_s: float = 0.075
    speed_time_constant_s: float = 0.1
    turn_time_constant_s: float = 0.1
    speed_gain: float = 1.0
    turn_gain: float = 1.0
    effective_half_track_m: float = _DRIVE.cmd_angular_gain_m
    max_linear_vel_mps: float = 2.0
    max_angular_vel_radps: float = 4.0
    dt_s: float = 0.001
    cmd_max_linear_accel_mps2: float = 0.0
    cmd_max_angular_accel_radps2: float = 0.0

    def __post_init__(self) -> None:
        flag: object = self.use_wheel_saturation  # typed bool, but callers may pass anything
        if not isinstance(flag, bool):
            msg = f'use_wheel_saturation must be true or false, got {flag!r}'
            raise SimConfigError(msg)
        for item in fields(self):
            if item.name in _FLAGS:
                continue
            value = getattr(self, item.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                msg = f'{item.name} must be a number, got {value!r}'
                raise SimConfigError(msg)
            if not math.isfinite(value):
                msg = f'{item.name} must be finite, got {value!r}'
                raise SimConfigError(msg)
        for name in (
            'delay_s',
            'speed_time_constant_s',
            'turn_time_constant_s',
            'cmd_max_linear_accel_mps2',
            'cmd_max_angular_accel_radps2',
        ):
            if getattr(self, name) < 0.0:
                msg = f'{name} must be >= 0, got {getattr(self, name)!r}'
                raise SimConfigError(msg)
        positive = (
            'speed_gain',
            'turn_gain',
            'effective_half_track_m',
            'max_linear_vel_mps',
            'max_angular_vel_radps',
        )
        for name in positive:
            if getattr(self, name) <= 0.0:
                msg = f'{name} must be > 0, got {getattr(self, name)!r}'
                raise SimConfigError(msg)
        # A parameter the chosen mode does not use must keep its neutral value, so that a
        # config written for the other mode is refused instead of silently meaning less.
        if self.use_wheel_saturation and self.turn_gain != 1.0:
            msg = (
                f'turn_gain must be 1 with use_wheel_saturation (the turn is set by '
                f'effective_half_track_m; use_wheel_saturation: false for the unicycle), '
                f'got {self.turn_gain!r}'
            )
            raise SimConfigError(msg)
        if (
            not self.use_wheel_saturation
            and self.effective_half_track_m != _DRIVE.cmd_angular_gain_m
        ):
            msg = (
                f'effective_half_track_m is used only with use_wheel_saturation; leave it at '
                f'{_DRIVE.cmd_angular_gain_m!r}, got {self.effective_half_track_m!r}'
            )
            raise SimConfigError(msg)
        if not 0.0 < self.dt_s <= 0.1:
            msg = f'dt_s must be in (0, 0.1], got {self.dt_s!r}'
            raise SimConfigError(msg)

    @classmethod
    def from_mapping(cls, data: Mapping[str, object], *, source: str | Path) -> KinematicParams:
        """Build the parameters from a mapping (for example a YAML section); missing keys default.

        Args:
            data: field name → number (``use_wheel_saturation``: true or false).
            source: where the mapping came from (a file name), used in error messages.

        Returns:
            The validated parameters.

        Raises:
            SimConfigError: a key is unknown or a value is invalid; the message names ``source``
                and the key.
        """
        names = [item.name for item in fields(cls)]
        unknown = sorted(str(key) for key in data if key not in names)
        if unknown:
            msg = f'{source}: unknown key {unknown[0]!r} (known: {", ".join(names)})'
            raise SimConfigError(msg)
        values: dict[str, float | bool] = {}
        for name in names:
            if name not in data:
                continue
            raw = data[name]
            if name in _FLAGS:
                if not isinstance(raw, bool):
                    msg = f'{source}: {name} must be true or false, got {raw!r}'
                    raise SimConfigError(msg)
                values[name] = raw
                continue
            if isinstance(raw, bool) or not isinstance(raw, (int, float)):
                msg = f'{source}: {name} must be a number, got {raw!r}'
                raise SimConfigError(msg)
            values[name] = float(raw)
        try:
            return cls(**values)  # type: ignore[arg-type]
        except SimConfigError as err:
            msg = f'{source}: {err}'
            raise SimConfigError(msg) from None


class KinematicJackal:
    """A unicycle behind a delay, the wheel mapping and lags (module docstring: the equations).

    Keyword arguments are the fields of :class:`KinematicParams` (same names, same defaults);
    ``params`` gives them all at once instead.

    Args:
        params: all parameters; exclusive with the keyword arguments below.
        use_wheel_saturation: wheel mapping and rim clamp in front of the lags.
        delay_s: command transport delay [s].
        speed_time_constant_s: forward-speed lag τ_v [s].
        turn_time_constant_s: yaw-rate lag τ_ω [s].
        speed_gain: forward-speed gain g_v [1].
        turn_gain: yaw-rate gain g_ω [1] (unicycle mode).
        effective_half_track_m: effective half track b [m] (wheel mode).
        max_linear_vel_mps: forward speed limit [m/s].
        max_angular_vel_radps: yaw rate limit [rad/s].
        dt_s: internal integration step [s].
        cmd_max_linear_accel_mps2: command acceleration limit on v [m/s²] (0: none).
        cmd_max_angular_accel_radps2: command acceleration limit on ω [rad/s²] (0: none).

    Raises:
        SimConfigError: a parameter is invalid (named in the message), or ``params`` is given
            together with keyword parameters.
    """

    name = 'kinematic'

    def __init__(
        self,
        *,
        params: KinematicParams | None = None,
        use_wheel_saturation: bool | None = None,
        delay_s: float | None = None,
        speed_time_constant_s: float | None = None,
        turn_time_constant_s: float | None = None,
        speed_gain: float | None = None,
        turn_gain: float | None = None,
        effective_half_track_m: float | None = None,
        max_linear_vel_mps: float | None = None,
        max_angular_vel_radps: float | None = None,
        dt_s: float | None = None,
        cmd_max_linear_accel_mps2: float | None = None,
        cmd_max_angular_accel_radps2: float | None = None,
    ) -> None:
        given: dict[str, float | bool] = {
            key: value
            for key, value in (
                ('use_wheel_saturation', use_wheel_saturation),
                ('delay_s', delay_s),
                ('speed_time_constant_s', speed_time_constant_s),
                ('turn_time_constant_s', turn_time_constant_s),
                ('speed_gain', speed_gain),
                ('turn_gain', turn_gain),
                ('effective_half_track_m', effective_half_track_m),
                ('max_linear_vel_mps', max_linear_vel_mps),
                ('max_angular_vel_radps', max_angular_vel_radps),
                ('dt_s', dt_s),
                ('cmd_max_linear_accel_mps2', cmd_max_linear_accel_mps2),
                ('cmd_max_angular_accel_radps2', cmd_max_angular_accel_radps2),
            )
            if value is not None
        }
        if params is not None and given:
            msg = f'give either params or keyword parameters, not both (got {sorted(given)})'
            raise SimConfigError(msg)
        self.params = params if params is not None else KinematicParams(**given)  # type: ignore[arg-type]
        self._delay = CommandDelay(
            self.params.delay_s,
            cmd_max_linear_accel_mps2=self.params.cmd_max_linear_accel_mps2,
            cmd_max_angular_accel_radps2=self.params.cmd_max_angular_accel_radps2,
        )
        self._t_s = 0.0
        self._x_m = 0.0
        self._y_m = 0.0
        self._yaw_rad = 0.0  # unwrapped internally; wrapped in the reported state
        self._v_mps = 0.0
        self._omega_radps = 0.0
        self._state = self._make_state()

    @property
    def state(self) -> VehicleState:
        """Return the current state."""
        return self._state

    def reset(self, *, x_m: float, y_m: float, yaw_rad: float) -> VehicleState:
        """Put the vehicle at rest at the given pose, time 0, with an empty delay line.

        Args:
            x_m: position [m].
            y_m: position [m].
            yaw_rad: heading [rad] (any range; reported wrapped to (−π, π]).

        Returns:
            The state after the reset.

        Raises:
            SimConfigError: the pose is not finite.
        """
        if not (math.isfinite(x_m) and math.isfinite(y_m) and math.isfinite(yaw_rad)):
            msg = f'reset pose must be finite, got x_m={x_m!r}, y_m={y_m!r}, yaw_rad={yaw_rad!r}'
            raise SimConfigError(msg)
        self._delay.reset()
        self._t_s = 0.0
        self._x_m = float(x_m)
        self._y_m = float(y_m)
        self._yaw_rad = float(yaw_rad)
        self._v_mps = 0.0
        self._omega_radps = 0.0
        self._state = self._make_state()
        return self._state

    def step(
        self, linear_vel_cmd: float, angular_vel_cmd: float, duration_s: float
    ) -> VehicleState:
        """Give the command (v, ω) now and advance exactly ``duration_s`` of simulated time.

        Args:
            linear_vel_cmd: commanded forward speed [m/s] (acts after the delay).
            angular_vel_cmd: commanded yaw rate [rad/s] (acts after the delay).
            duration_s: simulated time to advance [s], ≥ 0.

        Returns:
            The state at the end of the interval.

        Raises:
            SimConfigError: a command or ``duration_s`` is not finite, or ``duration_s`` < 0.
        """
        if not (math.isfinite(linear_vel_cmd) and math.isfinite(angular_vel_cmd)):
            msg = f'command must be finite, got v={linear_vel_cmd!r}, ω={angular_vel_cmd!r}'
            raise SimConfigError(msg)
        if not math.isfinite(duration_s) or duration_s < 0.0:
            msg = f'duration_s must be a finite number >= 0, got {duration_s!r}'
            raise SimConfigError(msg)
        self._delay.push(
            self._t_s, float(linear_vel_cmd), float(angular_vel_cmd), period_s=duration_s
        )
        t_start = self._t_s
        dt_s = self.params.dt_s
        for t_next in step_boundaries(t_start, duration_s, dt_s):
            self._advance_to(t_next)
        self._state = self._make_state()
        return self._state

    def _advance_to(self, t_next: float) -> None:
        """Integrate to ``t_next``, splitting the interval where a delayed command is released."""
        delay = self._delay
        while t_next - self._t_s > _TIME_TOL_S:
            t_now = self._t_s
            linear_cmd, angular_cmd = delay.active(t_now)
            release = delay.next_release_s()
            t_stop = t_next
            if release is not None and t_now + _TIME_TOL_S < release < t_next - _TIME_TOL_S:
                t_stop = release
            self._integrate(linear_cmd, angular_cmd, t_stop - t_now)
            self._t_s = t_stop
        self._t_s = t_next

    def _integrate(self, linear_cmd: float, angular_cmd: float, h: float) -> None:
        """Advance the lags and the pose by ``h`` seconds under a constant delayed command."""
        p = self.params
        v_max = p.max_linear_vel_mps
        w_max = p.max_angular_vel_radps
        if p.use_wheel_saturation:
            v_target, w_target = self._wheel_targets(linear_cmd, angular_cmd)
        else:
            v_target = min(v_max, max(-v_max, p.speed_gain * linear_cmd))
            w_target = min(w_max, max(-w_max, p.turn_gain * angular_cmd))
        v0 = self._v_mps
        w0 = self._omega_radps
        v1, distance_m = _lag(v0, v_target, p.speed_time_constant_s, h)
        w1, dyaw_rad = _lag(w0, w_target, p.turn_time_constant_s, h)
        half = 0.5 * dyaw_rad
        sinc = 1.0 - half * half / 6.0 if abs(half) < 1e-4 else math.sin(half) / half
        chord_m = distance_m * sinc
        heading = self._yaw_rad + half
        self._x_m += chord_m * math.cos(heading)
        self._y_m += chord_m * math.sin(heading)
        self._yaw_rad += dyaw_rad
        self._v_mps = v1
        self._omega_radps = w1

    def _wheel_targets(self, linear_cmd: float, angular_cmd: float) -> tuple[float, float]:
        """Lag targets (v*, ω*) of a command through the wheel front end (module docstring)."""
        p = self.params
        v_max = p.max_linear_vel_mps
        w_max = p.max_angular_vel_radps
        left_mps, right_mps = command_to_rim_speeds(
            min(v_max, max(-v_max, linear_cmd)),
            min(w_max, max(-w_max, angular_cmd)),
            linear_gain=_DRIVE.cmd_linear_gain,
            angular_gain_m=_DRIVE.cmd_angular_gain_m,
            speed_limit_mps=_DRIVE.wheel_speed_limit_mps,
        )
        return (
            p.speed_gain * 0.5 * (left_mps + right_mps),
            (right_mps - left_mps) / (2.0 * p.effective_half_track_m),
        )

    def _make_state(self) -> VehicleState:
        return VehicleState(
            t_s=self._t_s,
            x_m=self._x_m,
            y_m=self._y_m,
            yaw_rad=wrap_to_pi(self._yaw_rad),
            v_mps=self._v_mps,
            omega_radps=self._omega_radps,
        )


def _lag(value: float, target: float, time_constant_s: float, h: float) -> tuple[float, float]:
    """Exact first-order lag over ``h``: the end value and the integral of the value.

    Args:
        value: value at the start of the interval.
        target: constant target over the interval.
        time_constant_s: τ ≥ 0 (0: the value jumps to the target at once).
        h: interval length [s], > 0.

    Returns:
        (value after h, ∫ value dt over the interval).
    """
    if time_constant_s == 0.0:
        return target, target * h
    decay_minus_one = math.expm1(-h / time_constant_s)  # e^(−h/τ) − 1, precise when h ≪ τ
    gap = value - target
    return value + gap * decay_minus_one, target * h - gap * time_constant_s * decay_minus_one
