"""The interface every vehicle model of the simulator implements (kinematic and dynamic)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

__all__ = ['VehicleModel', 'VehicleState']


@dataclass(frozen=True, slots=True)
class VehicleState:
    """Planar state of the vehicle's ``base_link`` in the ``odom`` frame (REP-103/105).

    Attributes:
        t_s: simulated time [s].
        x_m: position [m].
        y_m: position [m].
        yaw_rad: heading [rad], wrapped to (−π, π].
        v_mps: forward speed in the body frame [m/s].
        v_lateral_mps: leftward speed in the body frame [m/s] (0 for the kinematic model).
        omega_radps: yaw rate [rad/s], positive counter-clockwise.
        z_m: height of the body frame above the ground [m] (0 for the kinematic model).
        roll_rad: roll angle [rad] (0 for the kinematic model).
        pitch_rad: pitch angle [rad] (0 for the kinematic model).
    """

    t_s: float
    x_m: float
    y_m: float
    yaw_rad: float
    v_mps: float
    omega_radps: float
    v_lateral_mps: float = 0.0
    z_m: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0


class VehicleModel(Protocol):
    """A simulated differential-steer vehicle driven by (v, ω) commands.

    The model owns the command delay: a command given at simulated time t acts from
    t + delay. ``step`` holds the command for ``duration_s`` and advances the model by exactly
    that much simulated time (in as many internal steps as it needs). Models are deterministic.
    """

    name: str

    def reset(self, *, x_m: float, y_m: float, yaw_rad: float) -> VehicleState:
        """Put the vehicle at rest at the given pose, time 0, with an empty delay line."""

    def step(
        self, linear_vel_cmd: float, angular_vel_cmd: float, duration_s: float
    ) -> VehicleState:
        """Apply the command [m/s, rad/s] for ``duration_s`` [s] and return the new state."""

    @property
    def state(self) -> VehicleState:
        """Return the current state."""
