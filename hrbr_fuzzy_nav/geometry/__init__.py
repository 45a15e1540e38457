"""Geometry of path tracking: angles, courses, course builders and the segment tracker.

* :mod:`~hrbr_fuzzy_nav.geometry.angles`: :func:`wrap_to_pi`.
* :mod:`~hrbr_fuzzy_nav.geometry.course`: the :class:`Course` record and the YAML loader.
* :mod:`~hrbr_fuzzy_nav.geometry.builders`: the authors' corner generator and Nav2-style
  segment builders for test paths.
* :mod:`~hrbr_fuzzy_nav.geometry.tracking`: the :class:`SegmentTracker` of PAPER.md §2.
"""

from __future__ import annotations

from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from hrbr_fuzzy_nav.geometry.builders import corner_path, generate_path
from hrbr_fuzzy_nav.geometry.course import (
    Course,
    check_waypoints,
    list_courses,
    load_course,
    make_course,
)
from hrbr_fuzzy_nav.geometry.tracking import SegmentTracker, TrackingState, nearest_segment

__all__ = [
    'Course',
    'SegmentTracker',
    'TrackingState',
    'check_waypoints',
    'corner_path',
    'generate_path',
    'list_courses',
    'load_course',
    'make_course',
    'nearest_segment',
    'wrap_to_pi',
]
