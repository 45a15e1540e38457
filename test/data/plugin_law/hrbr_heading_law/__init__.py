"""``heading_pd``: ω = sat(k_θ · theta_near + k_e · dist_err_line), an example third-party law.

The whole law: its parameters, its step and its registration entry. It uses only the public
interface of hrbr_fuzzy_nav (``control.base``, ``laws.tracked``, ``schema``, ``types``).
Signs (PAPER.md §2): theta_near > 0 and dist_err_line > 0 (right of the segment) both need a
counter-clockwise turn.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.control.base import LawDefinition
from hrbr_fuzzy_nav.laws.tracked import STOP, TrackedLaw, saturate
from hrbr_fuzzy_nav.schema import ParamSpec
from hrbr_fuzzy_nav.types import Command

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.types import Pose2D

__all__ = ['LAW', 'HeadingPdLaw']


class HeadingPdLaw(TrackedLaw):
    """Heading and cross-track feedback on the segment tracker's errors."""

    name = 'heading_pd'

    def step(
        self,
        pose: Pose2D,
        t_s: float,  # noqa: ARG002 - time-invariant
        twist: Command | None = None,  # noqa: ARG002 - no use for the measured twist
    ) -> Command:
        """Return (v, sat(k_θ θ_near + k_e e))."""
        state = self._track(pose)
        errors = state.errors
        raw = (
            self.params.number('gain_heading') * errors.theta_near
            + self.params.number('gain_cross_track') * errors.dist_err_line
        )
        angular_vel = saturate(raw, self.params.max_angular_velocity)
        self._diagnose(
            state,
            aim_point=(float(state.far_point[0]), float(state.far_point[1])),
            raw=raw,
            angular_vel=angular_vel,
        )
        if state.complete:
            return STOP
        return Command(self.params.linear_velocity, angular_vel)


LAW = LawDefinition(
    name='heading_pd',
    summary='heading and cross-track PD (an example law from another package)',
    schema=(
        ParamSpec(
            'gain_heading',
            3.0,
            'ω per rad of theta_near',
            0.0,
            50.0,
            unit='1/s',
            tune_range=(0.75, 12.0),
        ),
        ParamSpec(
            'gain_cross_track',
            4.0,
            'ω per m of dist_err_line',
            0.0,
            50.0,
            unit='rad/(s m)',
            tune_range=(1.0, 16.0),
        ),
    ),
    build=HeadingPdLaw,
)
