"""Command transport delay between the controller and the wheels (PAPER.md §1, §5).

A command issued at simulated time ``t`` takes effect at ``t + delay_s``; before the first
command has arrived the vehicle is commanded to rest. Both vehicle models use this one FIFO.

Optionally the FIFO also applies the Jackal base controller's command acceleration limits: the
stock ``jackal_velocity_controller`` (a ros_control ``diff_drive_controller``, configured in the
jackal/jackal repository's ``jackal_control/config/control.yaml``: ``linear.x``
``max_acceleration: 20.0`` m/s², ``angular.z`` ``max_acceleration: 25.0`` rad/s², both with
``has_acceleration_limits: true``) clamps the change of each commanded component per control
update to ``max_acceleration · dt``. Here, per pushed command, in simulated time:

    v_k = clamp(v_cmd, v_{k−1} − a_v Δt_k, v_{k−1} + a_v Δt_k)    (likewise ω with a_ω)

where Δt_k is the period the command is held for (the controller's update period; the time
since the previous command if the caller does not give it) and v_{k−1} the previous limited
command (0 after a reset). A limit of 0 means none: the commands pass unchanged, bit for bit.
A rate limit commutes with a pure delay, so limiting at the push is limiting at the wheels.
"""

from __future__ import annotations

from collections import deque
import math

from sim_jackal.errors import SimConfigError

__all__ = ['CommandDelay', 'rate_limit']


class CommandDelay:
    """A FIFO that releases (linear_vel, angular_vel) commands ``delay_s`` after they were given.

    Args:
        delay_s: transport delay [s], ≥ 0 (0.075 s in the authors' simulation).
        cmd_max_linear_accel_mps2: command acceleration limit a_v on v [m/s²], ≥ 0, 0 = none
            (module docstring; the Jackal's own: 20 m/s²).
        cmd_max_angular_accel_radps2: command acceleration limit a_ω on ω [rad/s²], ≥ 0,
            0 = none (the Jackal's own: 25 rad/s²).

    Raises:
        SimConfigError: a value is negative or not finite (the message names it).
    """

    def __init__(
        self,
        delay_s: float,
        *,
        cmd_max_linear_accel_mps2: float = 0.0,
        cmd_max_angular_accel_radps2: float = 0.0,
    ) -> None:
        for name, value in (
            ('delay_s', delay_s),
            ('cmd_max_linear_accel_mps2', cmd_max_linear_accel_mps2),
            ('cmd_max_angular_accel_radps2', cmd_max_angular_accel_radps2),
        ):
            if not math.isfinite(value) or value < 0.0:
                msg = f'{name} must be a finite number >= 0, got {value!r}'
                raise SimConfigError(msg)
        self.delay_s = delay_s
        self.cmd_max_linear_accel_mps2 = cmd_max_linear_accel_mps2
        self.cmd_max_angular_accel_radps2 = cmd_max_angular_accel_radps2
        self._pending: deque[tuple[float, float, float]] = deque()
        self._active: tuple[float, float] = (0.0, 0.0)
        self._last_push_s = -math.inf
        self._limited: tuple[float, float] = (0.0, 0.0)

    def reset(self) -> None:
        """Drop every pending command and command rest."""
        self._pending.clear()
        self._active = (0.0, 0.0)
        self._last_push_s = -math.inf
        self._limited = (0.0, 0.0)

    def push(
        self, t_s: float, linear_vel: float, angular_vel: float, *, period_s: float | None = None
    ) -> None:
        """Record a command given at time ``t_s`` [s]; times must not decrease.

        Args:
            t_s: the time the command is given [s].
            linear_vel: commanded forward speed [m/s].
            angular_vel: commanded yaw rate [rad/s].
            period_s: how long the command is held [s] (the Δt of the acceleration limits);
                None: the time since the previous command (unlimited for the first one).

        Raises:
            SimConfigError: ``t_s`` is earlier than the previous command's time (also once that
                command has been released) or not finite.
        """
        if not math.isfinite(t_s) or t_s < self._last_push_s:
            msg = f'command time went backwards or is not finite: {t_s} after {self._last_push_s}'
            raise SimConfigError(msg)
        dt_s = t_s - self._last_push_s if period_s is None else period_s
        self._last_push_s = t_s
        linear_vel = rate_limit(linear_vel, self._limited[0], self.cmd_max_linear_accel_mps2, dt_s)
        angular_vel = rate_limit(
            angular_vel, self._limited[1], self.cmd_max_angular_accel_radps2, dt_s
        )
        self._limited = (linear_vel, angular_vel)
        self._pending.append((t_s + self.delay_s, linear_vel, angular_vel))

    def active(self, t_s: float) -> tuple[float, float]:
        """Return the command acting at time ``t_s`` [s]: the newest one released by then."""
        pending = self._pending
        # A small tolerance keeps float rounding of t from shifting a release by one step.
        while pending and pending[0][0] <= t_s + 1e-12:
            _, linear_vel, angular_vel = pending.popleft()
            self._active = (linear_vel, angular_vel)
        return self._active

    def next_release_s(self) -> float | None:
        """Return the release time of the oldest pending command, or None."""
        return self._pending[0][0] if self._pending else None


def rate_limit(command: float, previous: float, max_accel: float, dt_s: float) -> float:
    """Clamp ``command`` to ``previous ± max_accel · dt_s`` (module docstring); 0: no limit.

    Written min(prev + step, max(prev − step, cmd)) so that a command within the limit passes
    bit for bit (the batched plant, :mod:`hrbr_fuzzy_nav.tuning.batch_plant`, uses the same).
    """
    if max_accel == 0.0:
        return command
    step = max_accel * dt_s
    return min(previous + step, max(previous - step, command))
