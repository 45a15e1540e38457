"""Command transport delay between the controller and the wheels (PAPER.md §1, §5).

A command issued at simulated time ``t`` takes effect at ``t + delay_s``; before the first
command has arrived the vehicle is commanded to rest. Both vehicle models use this one FIFO.
"""

from __future__ import annotations

from collections import deque
import math

from sim_jackal.errors import SimConfigError

__all__ = ['CommandDelay']


class CommandDelay:
    """A FIFO that releases (linear_vel, angular_vel) commands ``delay_s`` after they were given.

    Args:
        delay_s: transport delay [s], ≥ 0 (0.075 s in the authors' simulation).

    Raises:
        SimConfigError: ``delay_s`` is negative or not finite.
    """

    def __init__(self, delay_s: float) -> None:
        if not math.isfinite(delay_s) or delay_s < 0.0:
            msg = f'delay_s must be a finite number >= 0, got {delay_s!r}'
            raise SimConfigError(msg)
        self.delay_s = delay_s
        self._pending: deque[tuple[float, float, float]] = deque()
        self._active: tuple[float, float] = (0.0, 0.0)
        self._last_push_s = -math.inf

    def reset(self) -> None:
        """Drop every pending command and command rest."""
        self._pending.clear()
        self._active = (0.0, 0.0)
        self._last_push_s = -math.inf

    def push(self, t_s: float, linear_vel: float, angular_vel: float) -> None:
        """Record a command given at time ``t_s`` [s]; times must not decrease.

        Raises:
            SimConfigError: ``t_s`` is earlier than the previous command's time (also once that
                command has been released) or not finite.
        """
        if not math.isfinite(t_s) or t_s < self._last_push_s:
            msg = f'command time went backwards or is not finite: {t_s} after {self._last_push_s}'
            raise SimConfigError(msg)
        self._last_push_s = t_s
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
