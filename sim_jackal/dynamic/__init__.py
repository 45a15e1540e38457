"""The dynamic Jackal (PAPER.md §5), one concept a module.

- :mod:`~sim_jackal.dynamic.params`: the vehicle's physical parameters (``JackalParams``).
- :mod:`~sim_jackal.dynamic.model_builder`: the Pinocchio model (free-flyer chassis, 4 wheels).
- :mod:`~sim_jackal.dynamic.terrain`: the ground surface (flat, plane).
- :mod:`~sim_jackal.dynamic.contact`: compliant ground contact with stick/slip friction.
- :mod:`~sim_jackal.dynamic.drive`: command mapping and the per-wheel PID speed loops.
- :mod:`~sim_jackal.dynamic.integrator`: one rigid-body step (``pin.aba`` + ``pin.integrate``).
- :mod:`~sim_jackal.dynamic.jackal`: ``DynamicJackal``, the vehicle model that ties them together.

Nothing is imported here, so that the kinematic model can use the parameters and the command
mapping without loading Pinocchio.
"""

from __future__ import annotations

__all__: list[str] = []
