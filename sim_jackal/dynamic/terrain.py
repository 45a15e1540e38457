"""The ground under the simulated Jackal, as a replaceable height function (PAPER.md §5).

The contact model asks a :class:`Terrain` for the height z = h(x, y) and the unit upward normal
at a point's horizontal position, and treats the ground as the tangent plane there; a point's
penetration is δ = max(0, n_z (h(x, y) − z)), its distance below that plane. The default is the
authors' flat plane z = 0 (:class:`FlatTerrain`); :class:`PlaneTerrain` is an inclined plane.
Other grounds (bumps, height maps) implement the same three methods; they should be smooth
on the scale of a wheel (curvature radius ≫ wheel radius), because the rim points that can
touch are chosen from the tangent plane under the hub.
"""

from __future__ import annotations

import math
from typing import Protocol

from sim_jackal.errors import SimConfigError

__all__ = ['FlatTerrain', 'PlaneTerrain', 'Terrain']


class Terrain(Protocol):
    """Ground surface z = h(x, y) in the world frame [m]."""

    def height(self, x_m: float, y_m: float) -> float:
        """Return the ground height h(x, y) [m]."""

    def normal(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        """Return the unit upward normal of the ground at (x, y)."""

    def max_height_m(self, x_m: float, y_m: float, radius_m: float) -> float:
        """Return an upper bound of h within ``radius_m`` of (x, y) [m] (to skip far contacts)."""


class FlatTerrain:
    """The horizontal plane z = ``height_m`` (the authors' ground: z = 0).

    Args:
        height_m: plane height [m].
    """

    def __init__(self, height_m: float = 0.0) -> None:
        if not math.isfinite(height_m):
            msg = f'height_m must be finite, got {height_m!r}'
            raise SimConfigError(msg)
        self.height_m = float(height_m)

    def height(self, x_m: float, y_m: float) -> float:  # noqa: ARG002
        """Return the plane height [m], the same everywhere."""
        return self.height_m

    def normal(self, x_m: float, y_m: float) -> tuple[float, float, float]:  # noqa: ARG002
        """Return +z."""
        return (0.0, 0.0, 1.0)

    def max_height_m(self, x_m: float, y_m: float, radius_m: float) -> float:  # noqa: ARG002
        """Return the plane height [m]."""
        return self.height_m


class PlaneTerrain:
    """An inclined plane z = z0 + gx x + gy y.

    Args:
        height_m: height z0 at the origin [m].
        slope_x: gradient ∂z/∂x [1] (tan of the inclination along x).
        slope_y: gradient ∂z/∂y [1].

    Raises:
        SimConfigError: a value is not finite or the plane is steeper than 60°.
    """

    def __init__(
        self, *, height_m: float = 0.0, slope_x: float = 0.0, slope_y: float = 0.0
    ) -> None:
        for name, value in (('height_m', height_m), ('slope_x', slope_x), ('slope_y', slope_y)):
            if not math.isfinite(value):
                msg = f'{name} must be finite, got {value!r}'
                raise SimConfigError(msg)
        if math.hypot(slope_x, slope_y) > math.tan(math.radians(60.0)):
            msg = f'the plane must be at most 60° steep, got slopes ({slope_x}, {slope_y})'
            raise SimConfigError(msg)
        self.height_m = float(height_m)
        self.slope_x = float(slope_x)
        self.slope_y = float(slope_y)
        scale = 1.0 / math.sqrt(1.0 + slope_x * slope_x + slope_y * slope_y)
        self._normal = (-slope_x * scale, -slope_y * scale, scale)
        self._grad_norm = math.hypot(slope_x, slope_y)

    def height(self, x_m: float, y_m: float) -> float:
        """Return z0 + gx x + gy y [m]."""
        return self.height_m + self.slope_x * x_m + self.slope_y * y_m

    def normal(self, x_m: float, y_m: float) -> tuple[float, float, float]:  # noqa: ARG002
        """Return the plane's unit upward normal (−gx, −gy, 1)/√(1 + gx² + gy²)."""
        return self._normal

    def max_height_m(self, x_m: float, y_m: float, radius_m: float) -> float:
        """Return h(x, y) + |∇h| radius [m], the highest point of the plane over the disc."""
        return self.height(x_m, y_m) + self._grad_norm * radius_m
