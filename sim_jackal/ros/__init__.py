"""ROS 2 shell of the simulator."""

from __future__ import annotations

__all__: list[str] = []
