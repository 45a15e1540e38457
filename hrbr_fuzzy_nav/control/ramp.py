"""Speed ramp: bring the linear velocity from 0 to the set speed at the start of tracking.

A real robot that is commanded its full speed from rest spins its wheels (and the 75 ms delay
and the wheel loops of the dynamic model make the start of course 1 where our errors are
largest, ``docs/results.md``). The ramp is a constant acceleration from rest, given either as a
time ``T`` or as the distance ``D`` the nominal profile covers while ramping (``T = 2 D / v``):

    s(t) = min(1, (t − t₀) / T)        (t₀: the first tracking step)

and the law's command ``(v, ω)`` becomes ``(s v, s ω)``: both are scaled, so the path's
curvature ``ω / v`` — what the law asked for — is kept while the robot is slower. ``T = 0`` (and
``D = 0``) is off: the command is returned unchanged, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.types import Command

__all__ = ['SpeedRamp']


@dataclass(frozen=True, slots=True)
class SpeedRamp:
    """A constant-acceleration start from rest (module docstring).

    Attributes:
        ramp_time_s: time to reach the set speed [s], ≥ 0 (0 = off).

    Raises:
        ParamError: a negative or non-finite time.
    """

    ramp_time_s: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.ramp_time_s) and self.ramp_time_s >= 0.0):
            msg = f'speed_ramp_time must be a finite number >= 0 s, got {self.ramp_time_s!r}'
            raise ParamError(msg)

    @classmethod
    def from_settings(
        cls, *, ramp_time_s: float, ramp_distance_m: float, speed_mps: float
    ) -> SpeedRamp:
        """Build the ramp from a time or a distance (at most one of them > 0).

        Args:
            ramp_time_s: time to reach ``speed_mps`` [s]; 0 = not given.
            ramp_distance_m: distance the nominal profile covers while ramping [m]; 0 = not
                given.
            speed_mps: the set speed [m/s], > 0.

        Raises:
            ParamError: both given, or a negative value; the message names the parameters.
        """
        if not (math.isfinite(ramp_distance_m) and ramp_distance_m >= 0.0):
            msg = f'speed_ramp_distance must be a finite number >= 0 m, got {ramp_distance_m!r}'
            raise ParamError(msg)
        if ramp_time_s > 0.0 and ramp_distance_m > 0.0:
            msg = (
                'speed_ramp_time and speed_ramp_distance: give at most one of them '
                f'(got {ramp_time_s!r} s and {ramp_distance_m!r} m)'
            )
            raise ParamError(msg)
        if ramp_distance_m > 0.0:
            if not (math.isfinite(speed_mps) and speed_mps > 0.0):
                msg = f'linear_velocity must be > 0 for a speed ramp, got {speed_mps!r}'
                raise ParamError(msg)
            return cls(2.0 * ramp_distance_m / speed_mps)
        return cls(ramp_time_s)

    @property
    def active(self) -> bool:
        """The ramp is on."""
        return self.ramp_time_s > 0.0

    def scale(self, elapsed_s: float) -> float:
        """Return ``s`` in [0, 1] at ``elapsed_s`` [s] since tracking started."""
        if self.ramp_time_s <= 0.0:
            return 1.0
        return min(1.0, max(0.0, elapsed_s) / self.ramp_time_s)

    def apply(self, command: Command, elapsed_s: float) -> Command:
        """Return ``command`` scaled by :meth:`scale` (both v and ω: the curvature is kept)."""
        s = self.scale(elapsed_s)
        if s >= 1.0:
            return command
        return Command(command.linear_vel * s, command.angular_vel * s)
