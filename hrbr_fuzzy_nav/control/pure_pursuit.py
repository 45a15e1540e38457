"""MATLAB ``controllerPurePursuit``: the paper's comparator, step for step (PAPER.md §4).

The algorithm keeps a projection point P on the path and the index i of the segment
[w_i, w_{i+1}] that P lies on. Each call:

1. Projection (§4.2). R (the robot) is projected, clamped, on the *partial* segment
   [P, w_{i+1}], so P never moves backwards along its segment; d = |P_new − w_{i+1}|. Then, for
   each later segment j = i+1 … n−2: stop once d > L_d (unless this is the first call after a
   reset, the "full search"); d += |w_{j+1} − w_j|; if R's clamped projection on segment j is
   *strictly* closer to R than the best so far, it becomes P and i = j.
2. Lookahead (§4.3), measured along the path from P: d = |P − w_{i+1}|, walk to later segments
   while d < L_d, then interpolate back from the end of the segment reached by the overshoot
   a = (d − L_d) / |start − end|; when the path is too short the point clamps to the last
   waypoint.
3. Law (§4.4): α = wrap(atan2(lookahead − R) − θ_R) to (−π, π]; κ = 2 sin α / L_d with the
   *nominal* L_d (not the actual distance |lookahead − R|); ω = κ (MATLAB, no v factor);
   if ||α| − π| < √eps: ω = sign(ω)·1; then |ω| ≤ ω_max; v = the desired linear velocity.

Reading of the α ≈ π rule: MATLAB computes ``w = 2*sin(alpha)/L`` first and then replaces it
by ``sign(w)``, so the rule keeps the side of the turn that sin α gives and sets the magnitude to
1 rad/s (before saturation). MATLAB's ``sign(0)`` is 0, so an exactly zero sin α would leave
ω = 0; that branch is kept, but it cannot be reached with a finite double α: no double equals
±π, and sin of the doubles within √eps of ±π is never exactly 0 (sin(fl(π)) = +1.22e−16). So
α = fl(π) (for example a robot facing exactly away from the lookahead point) gives ω = +1
(counter-clockwise), and α = π − δ / −π + δ give +1 / −1.

Where this module departs from MATLAB (documented, measure-zero cases):

* Wrapping: MATLAB's ``wrapToPi`` leaves α = −π as it is (its range is [−π, π]); PAPER.md §4
  fixes (−π, π], so α = −π is reported as +π here and the α ≈ π rule then turns
  counter-clockwise (+1) where MATLAB would turn clockwise (−1). Example: robot at the path's
  start with yaw exactly π facing away from a path along +x.
* Non-finite input: MATLAB propagates NaN; here a NaN/inf pose raises
  :class:`~hrbr_fuzzy_nav.errors.ControlError`, and inf waypoints are rejected at reset.
* Segment lengths are precomputed once per waypoint list (MATLAB recomputes the same norms).

``use_textbook=True`` gives the textbook law ω = v·κ (κ = 2 sin α / L_d, the α ≈ π rule then
applied to κ); it is **not** the paper's comparator and exists only for comparison.

There is no goal detection: the caller stops the robot (PAPER.md §4.4).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import sys
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import ControlError, ParamError
from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from hrbr_fuzzy_nav.params import DEFAULT_MAX_ANGULAR_VELOCITY

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['DEFAULT_LOOKAHEAD_DISTANCE', 'PurePursuit', 'PurePursuitOutput']

DEFAULT_LOOKAHEAD_DISTANCE: float = 0.5
"""The lookahead distance L_d of the paper's pure pursuit [m] (PAPER.md §4)."""

SQRT_EPS = math.sqrt(sys.float_info.epsilon)
"""MATLAB's ``sqrt(eps)`` = 1.4901161193847656e−08, the tolerance of the α ≈ π rule."""

_PI = math.pi


@dataclass(frozen=True, slots=True)
class PurePursuitOutput:
    """The result of one :meth:`PurePursuit.compute` call.

    Attributes:
        linear_vel: commanded forward speed [m/s] (the desired linear velocity, or 0 with no
            waypoints).
        angular_vel: commanded yaw rate [rad/s], saturated to ±max_angular_velocity.
        unsaturated_angular_vel: the yaw rate before saturation [rad/s] (after the α ≈ π rule).
        lookahead_point: the lookahead point (x, y) [m].
        projection_point: the projection point P (x, y) [m] (the robot position with no
            waypoints).
        segment: index i of the segment [w_i, w_{i+1}] holding P (0 with fewer than 2 waypoints).
        alpha_rad: bearing of the lookahead point minus the robot heading [rad], in (−π, π].
    """

    linear_vel: float
    angular_vel: float
    unsaturated_angular_vel: float
    lookahead_point: tuple[float, float]
    projection_point: tuple[float, float]
    segment: int
    alpha_rad: float

    @property
    def saturated(self) -> bool:
        """Return True when the yaw rate was clipped to ±max_angular_velocity."""
        return self.angular_vel != self.unsaturated_angular_vel


def _closest_point_on_segment(  # noqa: PLR0917 - plain floats keep the hot loop allocation-free
    ax: float, ay: float, bx: float, by: float, px: float, py: float
) -> tuple[float, float, float]:
    """Return the point of segment [a, b] closest to p, and its distance to p.

    The arithmetic follows MATLAB's ``closestPointOnLine``: the parameter t is measured from b,
    t = (b − a)·(b − p) / |b − a|², clamped (t > 1 → a, t < 0 → b); a degenerate segment
    (a == b exactly) gives a. So does a segment whose |b − a|² underflows to 0, where MATLAB
    would divide by zero and return NaN.

    Args:
        ax: segment start x [m].
        ay: segment start y [m].
        bx: segment end x [m].
        by: segment end y [m].
        px: query point x [m].
        py: query point y [m].

    Returns:
        (x, y, distance) of the closest point [m].
    """
    v12x = bx - ax
    v12y = by - ay
    length_sq = v12x * v12x + v12y * v12y
    if length_sq == 0.0:  # a == b, or a segment so short that |b − a|² underflows
        return ax, ay, math.hypot(px - ax, py - ay)
    t = (v12x * (bx - px) + v12y * (by - py)) / length_sq
    if t > 1.0:
        cx, cy = ax, ay
    elif t < 0.0:
        cx, cy = bx, by
    else:
        cx = t * ax + (1.0 - t) * bx
        cy = t * ay + (1.0 - t) * by
    return cx, cy, math.hypot(px - cx, py - cy)


def _check_positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise ParamError naming ``name`` if not finite > 0."""
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        msg = f'{name} must be a finite number > 0, got {value!r}'
        raise ParamError(msg)
    return value


class PurePursuit:
    """MATLAB's ``controllerPurePursuit`` (PAPER.md §4): state P, i and the windowed search.

    Call :meth:`reset` with the waypoints, then :meth:`compute` once per control step. Without
    a :meth:`reset` the controller has no waypoints and commands v = ω = 0.

    Args:
        desired_linear_velocity: constant forward speed v [m/s] (finite).
        max_angular_velocity: saturation ω_max of the yaw-rate command [rad/s] (> 0).
        lookahead_distance: lookahead distance L_d along the path [m] (> 0).
        use_textbook: False (default, the paper's comparator): ω = 2 sin α / L_d as MATLAB;
            True: the textbook ω = v·2 sin α / L_d (not the paper's comparator).

    Raises:
        ParamError: a parameter is not finite or out of range; the message names it.
    """

    def __init__(
        self,
        *,
        desired_linear_velocity: float = 2.0,
        max_angular_velocity: float = DEFAULT_MAX_ANGULAR_VELOCITY,
        lookahead_distance: float = DEFAULT_LOOKAHEAD_DISTANCE,
        use_textbook: bool = False,
    ) -> None:
        desired_linear_velocity = float(desired_linear_velocity)
        if not math.isfinite(desired_linear_velocity):
            msg = f'desired_linear_velocity must be finite, got {desired_linear_velocity!r}'
            raise ParamError(msg)
        self.desired_linear_velocity = desired_linear_velocity
        self.max_angular_velocity = _check_positive('max_angular_velocity', max_angular_velocity)
        self.lookahead_distance = _check_positive('lookahead_distance', lookahead_distance)
        self.use_textbook = bool(use_textbook)
        self._raw_waypoints: FloatArray = np.zeros((0, 2))
        self._xs: list[float] = []
        self._ys: list[float] = []
        self._seg_len: list[float] = []
        self._proj_x = 0.0
        self._proj_y = 0.0
        self._segment = 0
        self._full_search = True

    @property
    def waypoints(self) -> FloatArray:
        """Return the waypoints in use (NaN rows dropped), shape (N, 2) [m] (a copy)."""
        return np.column_stack((self._xs, self._ys)) if self._xs else np.zeros((0, 2))

    @property
    def projection_point(self) -> tuple[float, float]:
        """Return the current projection point P (x, y) [m]."""
        return (self._proj_x, self._proj_y)

    @property
    def segment(self) -> int:
        """Return the index i of the segment [w_i, w_{i+1}] holding P."""
        return self._segment

    def reset(self, waypoints: FloatArray) -> None:
        """Use ``waypoints`` and restart: P = w_0, i = 0, the next call is a full search.

        Rows holding a NaN are dropped (PAPER.md §4.1); an empty array is allowed (the
        controller then commands v = ω = 0).

        Args:
            waypoints: shape (N, 2) [m], N ≥ 0; a size-0 array of any shape means no waypoints.

        Raises:
            ControlError: the array is not (N, 2) or holds ±inf.
        """
        raw = np.array(waypoints, dtype=np.float64)
        if raw.size == 0:
            raw = np.zeros((0, 2))
        if raw.ndim != 2 or raw.shape[1] != 2:
            msg = f'waypoints must have shape (N, 2), got {raw.shape}'
            raise ControlError(msg)
        if np.isinf(raw).any():
            row = int(np.flatnonzero(np.isinf(raw).any(axis=1))[0])
            msg = f'waypoints[{row}] is not finite: {raw[row].tolist()}'
            raise ControlError(msg)
        self._raw_waypoints = raw
        kept = raw[~np.isnan(raw).any(axis=1)]
        self._xs = [float(x) for x in kept[:, 0]]
        self._ys = [float(y) for y in kept[:, 1]]
        self._seg_len = [
            math.hypot(self._xs[k + 1] - self._xs[k], self._ys[k + 1] - self._ys[k])
            for k in range(len(self._xs) - 1)
        ]
        self._proj_x = self._xs[0] if self._xs else 0.0
        self._proj_y = self._ys[0] if self._ys else 0.0
        self._segment = 0
        self._full_search = True

    def set_waypoints(self, waypoints: FloatArray) -> bool:
        """Reset with ``waypoints`` only if they differ from the current ones (MATLAB's rule).

        MATLAB's block compares its waypoint input with the previous one each step
        (``isequal``, NaN equal to NaN) and resets the state when it changed. Use this when the
        same path may be delivered again (a path topic); :meth:`reset` always restarts.

        Args:
            waypoints: shape (N, 2) [m].

        Returns:
            True if the waypoints changed and the state was reset.

        Raises:
            ControlError: the array is not (N, 2) or holds ±inf.
        """
        raw = np.asarray(waypoints, dtype=np.float64)
        if raw.shape == self._raw_waypoints.shape and np.array_equal(
            raw, self._raw_waypoints, equal_nan=True
        ):
            return False
        self.reset(raw)
        return True

    def compute(self, x_m: float, y_m: float, yaw_rad: float) -> PurePursuitOutput:
        """Return the command for the robot pose (x_m, y_m, yaw_rad) and advance the state.

        Args:
            x_m: robot position x [m].
            y_m: robot position y [m].
            yaw_rad: robot heading [rad], counter-clockwise from +x (any range).

        Returns:
            The command and what the algorithm saw (PAPER.md §4).

        Raises:
            ControlError: the pose holds NaN or ±inf.
        """
        if not (math.isfinite(x_m) and math.isfinite(y_m) and math.isfinite(yaw_rad)):
            msg = f'pose must be finite, got x_m={x_m!r}, y_m={y_m!r}, yaw_rad={yaw_rad!r}'
            raise ControlError(msg)
        xs = self._xs
        ys = self._ys
        n = len(xs)
        if n == 0:
            # §4.1: no waypoints ⇒ v = ω = 0, lookahead = robot position.
            return PurePursuitOutput(0.0, 0.0, 0.0, (x_m, y_m), (x_m, y_m), 0, 0.0)
        if n == 1:
            # §4.1: one waypoint is both the projection and the lookahead point.
            self._proj_x, self._proj_y = xs[0], ys[0]
            self._full_search = False
            look_x, look_y = xs[0], ys[0]
        else:
            self._project(x_m, y_m)
            look_x, look_y = self._lookahead()
        return self._law(x_m, y_m, yaw_rad, look_x, look_y)

    def _project(self, x_m: float, y_m: float) -> None:
        """Advance P and i (PAPER.md §4.2): partial segment, then the windowed search."""
        xs = self._xs
        ys = self._ys
        seg_len = self._seg_len
        lookahead_distance = self.lookahead_distance
        full_search = self._full_search
        i = self._segment
        end_x = xs[i + 1]
        end_y = ys[i + 1]
        proj_x, proj_y, min_dist = _closest_point_on_segment(
            self._proj_x, self._proj_y, end_x, end_y, x_m, y_m
        )
        dist = math.hypot(proj_x - end_x, proj_y - end_y)
        best = i
        for j in range(i + 1, len(xs) - 1):
            if not full_search and dist > lookahead_distance:
                break
            dist += seg_len[j]
            cx, cy, cdist = _closest_point_on_segment(xs[j], ys[j], xs[j + 1], ys[j + 1], x_m, y_m)
            if cdist < min_dist:
                min_dist = cdist
                proj_x, proj_y = cx, cy
                best = j
        self._proj_x = proj_x
        self._proj_y = proj_y
        self._segment = best
        self._full_search = False

    def _lookahead(self) -> tuple[float, float]:
        """Return the lookahead point L_d along the path from P (PAPER.md §4.3)."""
        xs = self._xs
        ys = self._ys
        seg_len = self._seg_len
        lookahead_distance = self.lookahead_distance
        k = self._segment
        start_x, start_y = self._proj_x, self._proj_y
        end_x, end_y = xs[k + 1], ys[k + 1]
        length = math.hypot(start_x - end_x, start_y - end_y)
        dist = length
        overshoot = dist - lookahead_distance
        last = len(xs) - 2
        while overshoot < 0.0 and k < last:
            k += 1
            start_x, start_y = xs[k], ys[k]
            end_x, end_y = xs[k + 1], ys[k + 1]
            length = seg_len[k]
            dist += length
            overshoot = dist - lookahead_distance
        # MATLAB: a = overshoot / |start − end|; a > 0 interpolates, otherwise (a ≤ 0, or the
        # 0/0 NaN of a degenerate segment) the point is the segment end: the clamp to w_{n−1}.
        if overshoot > 0.0 and length > 0.0:
            a = overshoot / length
            return a * start_x + (1.0 - a) * end_x, a * start_y + (1.0 - a) * end_y
        return end_x, end_y

    def _law(
        self, x_m: float, y_m: float, yaw_rad: float, look_x: float, look_y: float
    ) -> PurePursuitOutput:
        """Apply ω = 2 sin α / L_d, the α ≈ π rule and the saturation (PAPER.md §4.4)."""
        alpha = wrap_to_pi(math.atan2(look_y - y_m, look_x - x_m) - yaw_rad)
        curvature = 2.0 * math.sin(alpha) / self.lookahead_distance
        if abs(abs(alpha) - _PI) < SQRT_EPS:
            # MATLAB: w = sign(w); sign(0) = 0 (unreachable for finite doubles, kept for fidelity).
            curvature = math.copysign(1.0, curvature) if curvature != 0.0 else 0.0
        linear_vel = self.desired_linear_velocity
        raw = linear_vel * curvature if self.use_textbook else curvature
        max_angular_velocity = self.max_angular_velocity
        if abs(raw) > max_angular_velocity:
            angular_vel = math.copysign(max_angular_velocity, raw)
        else:
            angular_vel = raw
        return PurePursuitOutput(
            linear_vel,
            angular_vel,
            raw,
            (look_x, look_y),
            (self._proj_x, self._proj_y),
            self._segment,
            alpha,
        )
