"""The Jackal's drive: command mapping and one PID speed loop per wheel (PAPER.md §5).

The delayed (v, ω) command (the delay FIFO is :class:`sim_jackal.delay.CommandDelay`) maps to
rim speed targets v_l = g v − c ω and v_r = g v + c ω (g = 0.9782, c = 0.275 m), each clamped to
±2.2 m/s; the wheel's angular speed target is that ÷ r. Each wheel's PID acts on its surface
speed error e = v_target − r θ̇ (θ̇: wheel joint rate relative to the chassis, what an encoder
measures):

    I ← clamp(I + e h, ±I_max / Ki)            (windup limit: |Ki I| ≤ pid_integral_limit_nm)
    τ = clamp(Kp e + Ki I − Kd (r θ̇ − r θ̇_prev) / h, ±τ_max)

The derivative acts on the measurement (−d(r θ̇)/dt, which equals ė while the target is
constant) so a step of the target does not kick the torque for one step; with the authors'
negative Kd a kick would push the wrong way. The integral is clamped so that the integral term
alone never asks for more than the torque limit (the usual clamp at actuator saturation).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sim_jackal.dynamic.params import JackalParams

__all__ = ['WheelPid', 'command_to_rim_speeds']


def command_to_rim_speeds(
    linear_vel: float,
    angular_vel: float,
    *,
    linear_gain: float,
    angular_gain_m: float,
    speed_limit_mps: float,
) -> tuple[float, float]:
    """Return the (left, right) rim speed targets [m/s] of a (v, ω) command (PAPER.md §5).

    Args:
        linear_vel: commanded forward speed v [m/s].
        angular_vel: commanded yaw rate ω [rad/s], positive counter-clockwise.
        linear_gain: g in v_l,r = g v ∓ c ω [1].
        angular_gain_m: c [m/rad].
        speed_limit_mps: each target is clamped to ±this [m/s].
    """
    left = linear_gain * linear_vel - angular_gain_m * angular_vel
    right = linear_gain * linear_vel + angular_gain_m * angular_vel
    limit = speed_limit_mps
    return (min(limit, max(-limit, left)), min(limit, max(-limit, right)))


class WheelPid:
    """Four wheel PID speed loops (front_left, front_right, rear_left, rear_right).

    Args:
        params: gains, windup limit and torque limit; the wheel radius converts rates to rim
            speeds.
    """

    def __init__(self, params: JackalParams) -> None:
        self._kp = params.pid_kp_nm_per_mps
        self._ki = params.pid_ki_nm_per_m
        self._kd = params.pid_kd_nm_per_mps2
        self._radius_m = params.wheel_radius_m
        self._torque_limit = params.wheel_torque_limit_nm
        ki = params.pid_ki_nm_per_m
        self._integral_limit = params.pid_integral_limit_nm / ki if ki > 0.0 else 0.0
        self.integral_m = [0.0, 0.0, 0.0, 0.0]
        self._speed_prev = [0.0, 0.0, 0.0, 0.0]

    def reset(self) -> None:
        """Zero the integrators and the derivative memory."""
        self.integral_m = [0.0, 0.0, 0.0, 0.0]
        self._speed_prev = [0.0, 0.0, 0.0, 0.0]

    def torques(
        self, left_mps: float, right_mps: float, wheel_rates_radps: list[float], h_s: float
    ) -> list[float]:
        """Advance the loops by one step and return the four wheel torques [N m].

        Args:
            left_mps: rim speed target of the left wheels [m/s].
            right_mps: rim speed target of the right wheels [m/s].
            wheel_rates_radps: the four wheel joint rates θ̇ [rad/s].
            h_s: step length [s].
        """
        kp, ki, kd = self._kp, self._ki, self._kd
        radius, limit, i_limit = self._radius_m, self._torque_limit, self._integral_limit
        integral, prev = self.integral_m, self._speed_prev
        out = [0.0, 0.0, 0.0, 0.0]
        for j in range(4):
            speed = radius * wheel_rates_radps[j]
            error = (left_mps if j % 2 == 0 else right_mps) - speed
            acc = integral[j] + error * h_s
            if acc > i_limit:
                acc = i_limit
            elif acc < -i_limit:
                acc = -i_limit
            integral[j] = acc
            tau = kp * error + ki * acc - kd * (speed - prev[j]) / h_s
            prev[j] = speed
            if tau > limit:
                tau = limit
            elif tau < -limit:
                tau = -limit
            out[j] = tau
        return out
