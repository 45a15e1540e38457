"""sim_jackal: a headless simulator of the Clearpath Jackal (kinematic and Pinocchio dynamic).

Physics modules import no ROS; the simulator node lives in :mod:`sim_jackal.ros`.
"""

from __future__ import annotations

from sim_jackal.base import VehicleModel, VehicleState
from sim_jackal.errors import SimJackalError

__all__ = ['SimJackalError', 'VehicleModel', 'VehicleState']
