"""The two path-tracking laws behind the one :class:`~hrbr_fuzzy_nav.control.base.PathTracker`.

* ``hrbr_fuzzy``: the segment tracker's five error signals (PAPER.md §2) into the HRBR fuzzy
  system (PAPER.md §3), ω saturated to ±max_angular_velocity, v constant.
* ``pure_pursuit``: MATLAB ``controllerPurePursuit`` (PAPER.md §4). The segment tracker runs
  beside it only for diagnostics and completion, so both laws report the same signals and stop
  at the same place.

Both return a zero command once the course is complete.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.control.base import Diagnostics
from hrbr_fuzzy_nav.control.fuzzy import CompiledFis, load_shipped_controller, read_fis
from hrbr_fuzzy_nav.control.pure_pursuit import PurePursuit
from hrbr_fuzzy_nav.errors import ControlError, ParamError
from hrbr_fuzzy_nav.geometry.tracking import SegmentTracker, TrackingState
from hrbr_fuzzy_nav.params import LAW_NAMES, LawParams
from hrbr_fuzzy_nav.types import Command

if TYPE_CHECKING:
    from pathlib import Path

    from hrbr_fuzzy_nav.control.base import PathTracker
    from hrbr_fuzzy_nav.control.fuzzy import FuzzySystem
    from hrbr_fuzzy_nav.types import FloatArray, Pose2D

__all__ = ['HrbrFuzzyLaw', 'PurePursuitLaw', 'make_law']

_STOP = Command(0.0, 0.0)


def _saturate(angular_vel: float, limit: float) -> float:
    """Clip ``angular_vel`` [rad/s] to ±``limit``."""
    return max(-limit, min(limit, angular_vel))


def _check_pose(pose: Pose2D) -> None:
    if not (math.isfinite(pose.x) and math.isfinite(pose.y) and math.isfinite(pose.yaw)):
        msg = f'pose must be finite, got x={pose.x!r} y={pose.y!r} yaw={pose.yaw!r}'
        raise ControlError(msg)


class _TrackedLaw:
    """Shared state of both laws: parameters, the segment tracker and the last diagnostics."""

    name = ''

    def __init__(self, params: LawParams) -> None:
        self.params = params
        self._tracker: SegmentTracker | None = None
        self._diagnostics: Diagnostics | None = None

    def reset(self, waypoints: FloatArray, *, start_at_nearest: bool = False) -> None:
        """Start tracking ``waypoints`` (shape (N, 2), metres); see ``PathTracker.reset``."""
        self._tracker = SegmentTracker(
            waypoints, far_point_k=self.params.far_point_k, start_at_nearest=start_at_nearest
        )
        self._diagnostics = None

    def _track(self, pose: Pose2D) -> TrackingState:
        if self._tracker is None:
            msg = f'{self.name}: reset(waypoints) must be called before step()'
            raise ControlError(msg)
        _check_pose(pose)
        return self._tracker.update(pose)

    @property
    def diagnostics(self) -> Diagnostics:
        """Describe the last call of ``step``."""
        if self._diagnostics is None:
            msg = f'{self.name}: no step() has been taken since reset()'
            raise ControlError(msg)
        return self._diagnostics


class HrbrFuzzyLaw(_TrackedLaw):
    """The HRBR fuzzy law (PAPER.md §3) over the segment tracker's error signals.

    Args:
        params: law parameters (speed, ω limit, far-point k).
        fis: the fuzzy system; the shipped controller (``config/fuzzy/hrbr_fuzzy.fis``) if None.
    """

    name = 'hrbr_fuzzy'

    def __init__(self, params: LawParams, *, fis: FuzzySystem | None = None) -> None:
        super().__init__(params)
        self._fis = CompiledFis(fis if fis is not None else load_shipped_controller())

    def step(self, pose: Pose2D, t_s: float) -> Command:  # noqa: ARG002 - time-invariant law
        """Return (v, ω) for ``pose``: ω = sat(FIS(errors)), v = linear_velocity."""
        state = self._track(pose)
        raw, fired = (
            (0.0, ())
            if state.complete
            else self._fis.evaluate_with_fired(state.errors.as_fis_inputs())
        )
        angular_vel = _saturate(raw, self.params.max_angular_velocity)
        self._diagnostics = Diagnostics(
            errors=state.errors,
            segment=state.segment,
            aim_point=(float(state.far_point[0]), float(state.far_point[1])),
            fired_rules=fired,
            complete=state.complete,
            saturated=angular_vel != raw,
            unsaturated_angular_vel=raw,
        )
        if state.complete:
            return _STOP
        return Command(self.params.linear_velocity, angular_vel)


class PurePursuitLaw(_TrackedLaw):
    """MATLAB ``controllerPurePursuit`` (PAPER.md §4) with the segment tracker for diagnostics.

    Args:
        params: law parameters (speed, ω limit, lookahead distance, textbook variant).
    """

    name = 'pure_pursuit'

    def __init__(self, params: LawParams) -> None:
        super().__init__(params)
        self._pursuit = PurePursuit(
            desired_linear_velocity=params.linear_velocity,
            max_angular_velocity=params.max_angular_velocity,
            lookahead_distance=params.lookahead_distance,
            use_textbook=params.use_textbook_pure_pursuit,
        )

    def reset(self, waypoints: FloatArray, *, start_at_nearest: bool = False) -> None:
        """Start tracking ``waypoints``; the pursuit state restarts with a full search.

        MATLAB's first call searches the whole path for the closest projection, so pure pursuit
        itself always resumes at the nearest point; ``start_at_nearest`` sets where the segment
        tracker (diagnostics and completion) starts.
        """
        super().reset(waypoints, start_at_nearest=start_at_nearest)
        self._pursuit.reset(waypoints)

    def step(self, pose: Pose2D, t_s: float) -> Command:  # noqa: ARG002 - time-invariant law
        """Return MATLAB's pure pursuit (v, ω) for ``pose``; zero once the course is complete."""
        state = self._track(pose)
        out = self._pursuit.compute(pose.x, pose.y, pose.yaw)
        self._diagnostics = Diagnostics(
            errors=state.errors,
            segment=state.segment,
            aim_point=(float(out.lookahead_point[0]), float(out.lookahead_point[1])),
            fired_rules=(),
            complete=state.complete,
            saturated=out.angular_vel != out.unsaturated_angular_vel,
            unsaturated_angular_vel=out.unsaturated_angular_vel,
        )
        if state.complete:
            return _STOP
        return Command(out.linear_vel, out.angular_vel)


def make_law(
    name: str, params: LawParams | None = None, *, fis_path: str | Path | None = None
) -> PathTracker:
    """Build the law called ``name`` (one of :data:`~hrbr_fuzzy_nav.params.LAW_NAMES`).

    Args:
        name: ``hrbr_fuzzy`` or ``pure_pursuit``.
        params: law parameters; the paper's defaults if None.
        fis_path: a ``.fis`` file for ``hrbr_fuzzy`` instead of the shipped controller.

    Raises:
        ParamError: an unknown law name.
        FisError: ``fis_path`` cannot be read.
    """
    params = params if params is not None else LawParams()
    if name == 'hrbr_fuzzy':
        fis = read_fis(fis_path) if fis_path is not None else None
        return HrbrFuzzyLaw(params, fis=fis)
    if name == 'pure_pursuit':
        return PurePursuitLaw(params)
    msg = f'law must be one of {", ".join(LAW_NAMES)}, got {name!r}'
    raise ParamError(msg)
