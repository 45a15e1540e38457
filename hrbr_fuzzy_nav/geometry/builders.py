"""Course builders: the authors' corner generator and readable segment paths for tests.

Corner generator (:func:`corner_path`): the authors built their courses from *corner points*
``(x, y, radius)`` — straights between the corner points, each interior corner rounded by a
circular arc of the given radius tangent to both neighbouring straights, and the arc cut into
equal chords (their ``generateWaypoints.m``; PAPER.md §6). At a corner P with incoming unit
direction u₁, outgoing unit direction u₂ and turn angle Δ = wrap(∠u₂ − ∠u₁), the arc of
radius r touches the straights at the tangent points P − t·u₁ and P + t·u₂, with the tangent
length t = r·tan(|Δ|/2). The arc fits when the tangent lengths of both ends of every straight
add up to no more than its length (equal: the arcs are flush and share a waypoint).

This module discretises each arc into n equal chords with the chord length 2r·sin(|Δ|/(2n)) no
longer than ``chord_step_m``; the authors' generator bounds the arc length r·|Δ|/n instead.
Both give the same waypoints for the shipped courses (tested against course2_c).

Segment builders (:class:`Straight`, :class:`Arc`, :class:`LeftTurn`, :class:`RightTurn`,
:class:`LeftCircle`, :class:`RightCircle` and :func:`generate_path`) follow Nav2's
``test/path_utils``: a path is a start pose plus a list of readable segments, sampled at a
spacing. Arc angles are positive counter-clockwise (left), as REP-103 yaw is.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING, Protocol

import numpy as np

from hrbr_fuzzy_nav.errors import CourseError
from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from hrbr_fuzzy_nav.types import Pose2D

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'Arc',
    'Corner',
    'LeftCircle',
    'LeftTurn',
    'PathSegment',
    'RightCircle',
    'RightTurn',
    'Straight',
    'arc_chord_count',
    'corner_path',
    'generate_path',
]

_FIT_TOLERANCE_M = 1e-6
"""Slack when comparing tangent lengths with a straight's length (flush arcs are allowed)."""

_REVERSAL_TOLERANCE_RAD = 1e-9
"""A corner whose turn is within this of ±π is a reversal: no tangent arc exists."""


def _check_positive(value: float, field: str) -> float:
    number = float(value)
    if not math.isfinite(number) or number <= 0.0:
        msg = f'{field}: must be a finite number > 0, got {value!r}'
        raise CourseError(msg)
    return number


def arc_chord_count(radius_m: float, angle_rad: float, chord_step_m: float) -> int:
    """Return the fewest equal chords with length ≤ ``chord_step_m`` that cut an arc.

    A chord spanning the angle φ on a circle of radius r has the length 2r·sin(φ/2).

    Args:
        radius_m: arc radius [m], > 0.
        angle_rad: swept angle [rad]; its magnitude is used.
        chord_step_m: the longest allowed chord [m], > 0.

    Returns:
        The chord count n ≥ 1.

    Raises:
        CourseError: a non-positive or non-finite radius or chord step.
    """
    radius = _check_positive(radius_m, 'radius')
    step = _check_positive(chord_step_m, 'chord_step')
    sweep = abs(float(angle_rad))
    # A chord can span at most a half circle; beyond that every chord is shorter than 2r.
    max_chord_angle = math.pi if step >= 2.0 * radius else 2.0 * math.asin(step / (2.0 * radius))
    # Tolerate round-off so that an exact fit (e.g. 90° in two 45° chords) is not split again.
    return max(1, math.ceil(sweep / max_chord_angle - 1e-9))


def _append(points: list[tuple[float, float]], x: float, y: float) -> None:
    """Append (x, y) unless it coincides with the last point (flush arcs, zero straights)."""
    if points and math.hypot(x - points[-1][0], y - points[-1][1]) <= _FIT_TOLERANCE_M:
        return
    points.append((x, y))


Corner = tuple[float, float, float]
"""A corner point ``(x, y, radius)`` [m]."""


def _corner_rows(corners: Sequence[Sequence[float]]) -> list[Corner]:
    """Check the corner rows: shape, finiteness, radius rules (module doc)."""
    rows: list[Corner] = []
    for index, raw in enumerate(corners):
        row = tuple(float(v) for v in raw)
        if len(row) != 3 or not all(math.isfinite(v) for v in row):
            msg = f'corners[{index}]: must be [x, y, radius] of finite numbers, got {list(row)}'
            raise CourseError(msg)
        rows.append((row[0], row[1], row[2]))
    if len(rows) < 2:
        msg = f'corners: needs at least 2 corner points, got {len(rows)}'
        raise CourseError(msg)
    for index, (_, _, radius) in enumerate(rows):
        interior = 0 < index < len(rows) - 1
        if interior and radius <= 0.0:
            msg = f'corners[{index}][2]: an interior corner needs a radius > 0, got {radius!r}'
            raise CourseError(msg)
        if not interior and radius != 0.0:
            msg = f'corners[{index}][2]: an end point takes radius 0, got {radius!r}'
            raise CourseError(msg)
    return rows


def _turning_corners(rows: list[Corner]) -> list[int]:
    """Return the indices of the end points and of the corners that turn (others add nothing)."""
    kept = [0]
    for index in range(1, len(rows)):
        prev, here = rows[kept[-1]], rows[index]
        if (here[0], here[1]) == (prev[0], prev[1]):
            msg = f'corners[{index}]: coincides with corners[{kept[-1]}]'
            raise CourseError(msg)
        if index == len(rows) - 1:
            kept.append(index)
            break
        nxt = rows[index + 1]
        heading_in = math.atan2(here[1] - prev[1], here[0] - prev[0])
        heading_out = math.atan2(nxt[1] - here[1], nxt[0] - here[0])
        same_as_next = (nxt[0], nxt[1]) == (here[0], here[1])  # reported at the next index
        if same_as_next or abs(wrap_to_pi(heading_out - heading_in)) > 1e-12:
            kept.append(index)
    return kept


def _unit(start: Corner, end: Corner) -> tuple[float, float, float]:
    """Return the unit direction (ux, uy) from ``start`` to ``end`` and the distance [m]."""
    length = math.hypot(end[0] - start[0], end[1] - start[1])
    return (end[0] - start[0]) / length, (end[1] - start[1]) / length, length


def _fit_error(name: str, radius: float, needed: float, length: float, other: str) -> CourseError:
    msg = (
        f'{name}: the arc of radius {radius:g} m does not fit: it needs {needed:.4f} m of the '
        f'{length:.4f} m straight to {other}'
    )
    return CourseError(msg)


def corner_path(corners: Sequence[Sequence[float]], *, chord_step_m: float) -> FloatArray:
    """Build waypoints from corner points joined by tangent arcs (the authors' generator).

    Args:
        corners: rows ``(x, y, radius)`` [m]. The first and last rows are the course's end
            points and need radius 0; every interior corner needs a radius > 0. A corner on a
            straight line (no turn) adds no waypoint.
        chord_step_m: the longest chord of an arc [m], > 0.

    Returns:
        The waypoints, shape (N, 2) [m]: the first corner, for each interior corner the arc's
        first tangent point, the chord ends and the second tangent point, then the last corner
        (points shared by flush arcs appear once).

    Raises:
        CourseError: fewer than two corners, a bad radius, a corner that reverses the direction,
            or an arc that does not fit between its neighbours; the message names the corner
            as ``corners[i]``.
    """
    step = _check_positive(chord_step_m, 'chord_step')
    rows = _corner_rows(corners)
    kept_index = _turning_corners(rows)
    kept = [rows[i] for i in kept_index]
    names = [f'corners[{i}]' for i in kept_index]

    points: list[tuple[float, float]] = [(kept[0][0], kept[0][1])]
    tangent_prev = 0.0  # tangent length already used at the start of the current straight
    for index in range(1, len(kept) - 1):
        here = kept[index]
        ux_in, uy_in, length_in = _unit(kept[index - 1], here)
        ux_out, uy_out, _ = _unit(here, kept[index + 1])
        turn = wrap_to_pi(math.atan2(uy_out, ux_out) - math.atan2(uy_in, ux_in))
        if abs(turn) >= math.pi - _REVERSAL_TOLERANCE_RAD:
            msg = f'{names[index]}: the course reverses here; no arc can join the straights'
            raise CourseError(msg)
        radius = here[2]
        tangent = radius * math.tan(abs(turn) / 2.0)
        if tangent_prev + tangent > length_in + _FIT_TOLERANCE_M:
            needed = tangent_prev + tangent
            raise _fit_error(names[index], radius, needed, length_in, names[index - 1])
        start_x, start_y = here[0] - tangent * ux_in, here[1] - tangent * uy_in
        side = 1.0 if turn > 0.0 else -1.0  # centre on the left of u_in for a left turn
        centre_x, centre_y = start_x - side * radius * uy_in, start_y + side * radius * ux_in
        start_angle = math.atan2(start_y - centre_y, start_x - centre_x)
        _append(points, start_x, start_y)
        count = arc_chord_count(radius, turn, step)
        for k in range(1, count + 1):
            angle = start_angle + turn * k / count
            _append(
                points, centre_x + radius * math.cos(angle), centre_y + radius * math.sin(angle)
            )
        tangent_prev = tangent
    _, _, length_last = _unit(kept[-2], kept[-1])
    if tangent_prev > length_last + _FIT_TOLERANCE_M:
        raise _fit_error(names[-2], kept[-2][2], tangent_prev, length_last, names[-1])
    _append(points, kept[-1][0], kept[-1][1])
    return np.asarray(points, dtype=np.float64)


class PathSegment(Protocol):
    """One piece of a test path: it samples itself from a start pose."""

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Return poses along the piece after ``start``, the last one at its end."""


def _pieces(length_m: float, spacing_m: float) -> int:
    return max(1, math.ceil(length_m / spacing_m - 1e-9))


@dataclass(frozen=True, slots=True)
class Straight:
    """A straight piece along the current heading.

    Attributes:
        length_m: its length [m], > 0.
    """

    length_m: float

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Return equally spaced poses (spacing ≤ ``spacing_m``) up to the straight's end."""
        length = _check_positive(self.length_m, 'Straight.length_m')
        count = _pieces(length, spacing_m)
        cos_yaw, sin_yaw = math.cos(start.yaw), math.sin(start.yaw)
        return [
            Pose2D(
                start.x + length * k / count * cos_yaw,
                start.y + length * k / count * sin_yaw,
                start.yaw,
            )
            for k in range(1, count + 1)
        ]


@dataclass(frozen=True, slots=True)
class Arc:
    """A circular arc tangent to the current heading.

    Attributes:
        radius_m: its radius [m], > 0.
        angle_rad: the heading change [rad], positive for a left (counter-clockwise) turn.
    """

    radius_m: float
    angle_rad: float

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Return poses at equal angles (arc spacing ≤ ``spacing_m``) up to the arc's end."""
        radius = _check_positive(self.radius_m, 'Arc.radius_m')
        angle = float(self.angle_rad)
        if not math.isfinite(angle) or angle == 0.0:
            msg = f'Arc.angle_rad: must be a finite non-zero angle, got {self.angle_rad!r}'
            raise CourseError(msg)
        side = 1.0 if angle > 0.0 else -1.0
        centre_x = start.x - side * radius * math.sin(start.yaw)
        centre_y = start.y + side * radius * math.cos(start.yaw)
        start_angle = math.atan2(start.y - centre_y, start.x - centre_x)
        count = _pieces(radius * abs(angle), spacing_m)
        poses = []
        for k in range(1, count + 1):
            swept = angle * k / count
            poses.append(
                Pose2D(
                    centre_x + radius * math.cos(start_angle + swept),
                    centre_y + radius * math.sin(start_angle + swept),
                    wrap_to_pi(start.yaw + swept),
                )
            )
        return poses


@dataclass(frozen=True, slots=True)
class LeftTurn:
    """A 90° counter-clockwise arc of radius ``radius_m`` [m]."""

    radius_m: float

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Sample the quarter circle (see :meth:`Arc.sample`)."""
        return Arc(self.radius_m, math.pi / 2.0).sample(start, spacing_m)


@dataclass(frozen=True, slots=True)
class RightTurn:
    """A 90° clockwise arc of radius ``radius_m`` [m]."""

    radius_m: float

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Sample the quarter circle (see :meth:`Arc.sample`)."""
        return Arc(self.radius_m, -math.pi / 2.0).sample(start, spacing_m)


@dataclass(frozen=True, slots=True)
class LeftCircle:
    """A full counter-clockwise circle of radius ``radius_m`` [m], back to its start."""

    radius_m: float

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Sample the circle (see :meth:`Arc.sample`)."""
        return Arc(self.radius_m, 2.0 * math.pi).sample(start, spacing_m)


@dataclass(frozen=True, slots=True)
class RightCircle:
    """A full clockwise circle of radius ``radius_m`` [m], back to its start."""

    radius_m: float

    def sample(self, start: Pose2D, spacing_m: float) -> list[Pose2D]:
        """Sample the circle (see :meth:`Arc.sample`)."""
        return Arc(self.radius_m, -2.0 * math.pi).sample(start, spacing_m)


def generate_path(start: Pose2D, spacing_m: float, segments: Sequence[PathSegment]) -> FloatArray:
    """Build a waypoint path from a start pose and readable segments (Nav2 ``path_utils``).

    Args:
        start: the pose the first segment starts from ([m], [rad]).
        spacing_m: the longest distance along the path between waypoints [m], > 0.
        segments: the pieces, in order; each starts where the previous one ended.

    Returns:
        The waypoints, shape (N, 2) [m], starting with the start position.

    Raises:
        CourseError: a non-positive spacing or a malformed segment.
    """
    spacing = _check_positive(spacing_m, 'spacing_m')
    pose = start
    points = [(start.x, start.y)]
    for segment in segments:
        poses = segment.sample(pose, spacing)
        points.extend((p.x, p.y) for p in poses)
        pose = poses[-1]
    return np.asarray(points, dtype=np.float64)
