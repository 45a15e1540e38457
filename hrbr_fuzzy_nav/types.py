"""Shared records of the control core, with their units and signs defined once.

Sign conventions (PAPER.md §2; the shipped rule base depends on them):

* ``dist_err_line`` [m]: signed distance from the robot R to the line through the current
  segment A→B, **positive when the robot is to the right of the direction A→B**. This is the
  authors' convention and the opposite of REP-103's y-left: with the robot at (0, -1) and the
  segment (0, 0)→(1, 0), ``dist_err_line = +1``.
* ``theta_near`` [rad]: heading of A→B minus the robot heading, wrapped to (−π, π].
* ``theta_far`` [rad]: bearing from R to the far point F minus the robot heading, wrapped.
* ``theta_lookahead`` [rad]: heading of B→C (the next segment) minus the robot heading, wrapped.
* ``dist_err_target`` [m]: distance from R to the target waypoint B (≥ 0).

A positive angle error needs a positive (counter-clockwise, REP-103) turn rate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = ['Command', 'FloatArray', 'Pose2D', 'TrackingErrors']

FloatArray = npt.NDArray[np.float64]
"""A float64 numpy array; shapes are given where it is used."""


@dataclass(frozen=True, slots=True)
class Pose2D:
    """Planar pose in the ``odom`` frame.

    Attributes:
        x: position [m].
        y: position [m].
        yaw: heading [rad], counter-clockwise from +x.
    """

    x: float
    y: float
    yaw: float


@dataclass(frozen=True, slots=True)
class Command:
    """Velocity command of a differential-steer vehicle (body frame, REP-103).

    Attributes:
        linear_vel: forward speed [m/s].
        angular_vel: yaw rate [rad/s], positive counter-clockwise.
    """

    linear_vel: float
    angular_vel: float


@dataclass(frozen=True, slots=True)
class TrackingErrors:
    """The five input signals of the HRBR fuzzy law (PAPER.md §2); signs in the module doc.

    Attributes:
        dist_err_line: signed distance to the segment's line [m], positive right of A→B.
        theta_far: bearing of the far point F minus heading [rad].
        theta_near: segment heading minus heading [rad].
        theta_lookahead: next segment heading minus heading [rad].
        dist_err_target: distance to the target waypoint [m].
    """

    dist_err_line: float
    theta_far: float
    theta_near: float
    theta_lookahead: float
    dist_err_target: float

    def as_fis_inputs(self) -> tuple[float, float, float, float, float]:
        """Return the signals in the input order of ``fuzzyControl.fis``."""
        return (
            self.dist_err_line,
            self.theta_far,
            self.theta_near,
            self.theta_lookahead,
            self.dist_err_target,
        )
