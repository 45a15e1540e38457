"""hrbr_fuzzy_nav: constant-velocity waypoint tracking for a skid-steer Clearpath Jackal.

The control core (laws, geometry, metrics) imports no ROS; the ROS 2 nodes live in
:mod:`hrbr_fuzzy_nav.ros`.
"""

from __future__ import annotations

from hrbr_fuzzy_nav.errors import (
    BagError,
    ControlError,
    CourseError,
    FisError,
    HrbrFuzzyNavError,
    InputError,
    ParamError,
)
from hrbr_fuzzy_nav.types import Command, Pose2D, TrackingErrors

__all__ = [
    'BagError',
    'Command',
    'ControlError',
    'CourseError',
    'FisError',
    'HrbrFuzzyNavError',
    'InputError',
    'ParamError',
    'Pose2D',
    'TrackingErrors',
    '__version__',
]

__version__ = '0.1.0'
