"""Geofence: the tracking errors beyond which the controller aborts the run.

Checked by :class:`~hrbr_fuzzy_nav.control.supervisor.Supervisor` on every tracking step with
the errors the law was given (PAPER.md §2):

* cross-track: ``|dist_err_line|`` > ``max_cross_track_error`` [m];
* heading: ``|theta_near|`` (segment heading − robot heading) > ``max_heading_error`` [rad].

A limit of 0 switches that check off. A violation stops the robot (state ``aborted``, latched
until ``~/start`` or ``~/reset``) with a reason that gives the value and the limit.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import ParamError

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.types import TrackingErrors

__all__ = ['Geofence']


@dataclass(frozen=True, slots=True)
class Geofence:
    """The two limits of the fence; 0 = that check is off.

    Attributes:
        max_cross_track_error: largest allowed ``|dist_err_line|`` [m], ≥ 0.
        max_heading_error: largest allowed ``|theta_near|`` [rad], in [0, π].

    Raises:
        ParamError: a negative or non-finite limit, or a heading limit above π.
    """

    max_cross_track_error: float = 0.0
    max_heading_error: float = 0.0

    def __post_init__(self) -> None:
        for name, value, high in (
            ('max_cross_track_error', self.max_cross_track_error, math.inf),
            ('max_heading_error', self.max_heading_error, math.pi),
        ):
            if not (math.isfinite(value) and 0.0 <= value <= high):
                msg = f'{name} must be in [0, {high:g}] (0 = off), got {value!r}'
                raise ParamError(msg)

    @property
    def active(self) -> bool:
        """At least one limit is set."""
        return self.max_cross_track_error > 0.0 or self.max_heading_error > 0.0

    def violation(self, errors: TrackingErrors) -> str:
        """Return why ``errors`` are outside the fence (with the value and the limit), or ''."""
        cross = abs(errors.dist_err_line)
        if 0.0 < self.max_cross_track_error < cross:
            return (
                f'geofence: cross-track error |dist_err_line| = {cross:.3f} m > '
                f'max_cross_track_error = {self.max_cross_track_error:g} m'
            )
        heading = abs(errors.theta_near)
        if 0.0 < self.max_heading_error < heading:
            return (
                f'geofence: heading error |theta_near| = {heading:.3f} rad > '
                f'max_heading_error = {self.max_heading_error:g} rad'
            )
        return ''
