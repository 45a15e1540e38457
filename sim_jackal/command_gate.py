"""What the simulated robot does with incoming velocity commands (the Jackal's own guards).

* A command with a NaN/inf field is rejected (never integrated); the previous one stays.
* Finite commands are clamped to the platform limits (±2.0 m/s, ±4.0 rad/s by default).
* A command older than ``cmd_timeout_s`` (simulated time) is replaced by zero, as the Jackal's
  base stops when ``cmd_vel`` goes silent for 0.5 s.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from sim_jackal.errors import SimConfigError

__all__ = ['CommandGate', 'GateVerdict']


@dataclass(frozen=True, slots=True)
class GateVerdict:
    """How one offered command was handled.

    Attributes:
        accepted: it will be applied (possibly clamped).
        clamped: at least one field was outside the limits.
        reason: why it was rejected or clamped (empty otherwise).
    """

    accepted: bool
    clamped: bool
    reason: str


class CommandGate:
    """Validate, clamp and time out velocity commands (module docstring).

    Args:
        cmd_timeout_s: silence after which the command becomes zero [s], > 0.
        max_linear_vel: linear speed limit [m/s], > 0.
        max_angular_vel: yaw rate limit [rad/s], > 0.

    Raises:
        SimConfigError: a limit or the timeout is not a positive finite number.
    """

    def __init__(
        self,
        *,
        cmd_timeout_s: float = 0.5,
        max_linear_vel: float = 2.0,
        max_angular_vel: float = 4.0,
    ) -> None:
        for name, value in (
            ('cmd_timeout_s', cmd_timeout_s),
            ('max_linear_vel', max_linear_vel),
            ('max_angular_vel', max_angular_vel),
        ):
            if not math.isfinite(value) or value <= 0.0:
                msg = f'{name} must be a finite number > 0, got {value!r}'
                raise SimConfigError(msg)
        self.cmd_timeout_s = cmd_timeout_s
        self.max_linear_vel = max_linear_vel
        self.max_angular_vel = max_angular_vel
        self.reset()

    def reset(self) -> None:
        """Forget every command."""
        self._command = (0.0, 0.0)
        self._t_s = -math.inf
        self.accepted = 0
        self.rejected = 0

    def offer(self, t_s: float, linear_vel: float, angular_vel: float) -> GateVerdict:
        """Offer a command that arrived at simulated time ``t_s`` [s]."""
        if not (math.isfinite(linear_vel) and math.isfinite(angular_vel)):
            self.rejected += 1
            return GateVerdict(
                accepted=False,
                clamped=False,
                reason=f'non-finite command rejected: v={linear_vel!r} ω={angular_vel!r}',
            )
        v = max(-self.max_linear_vel, min(self.max_linear_vel, linear_vel))
        w = max(-self.max_angular_vel, min(self.max_angular_vel, angular_vel))
        clamped = v != linear_vel or w != angular_vel
        self._command = (v, w)
        self._t_s = t_s
        self.accepted += 1
        reason = (
            f'command clamped to the limits: v={linear_vel:.3f}→{v:.3f} m/s, '
            f'ω={angular_vel:.3f}→{w:.3f} rad/s'
            if clamped
            else ''
        )
        return GateVerdict(accepted=True, clamped=clamped, reason=reason)

    def command(self, t_s: float) -> tuple[float, float]:
        """Return the command to apply at simulated time ``t_s`` [s] (zero after the timeout)."""
        if t_s - self._t_s > self.cmd_timeout_s:
            return (0.0, 0.0)
        return self._command

    def timed_out(self, t_s: float) -> bool:
        """Whether no command has been accepted within the timeout before ``t_s``."""
        return t_s - self._t_s > self.cmd_timeout_s
