"""Settings of the controller node as one validated snapshot, and how to build its core.

:func:`controller_settings_schema` gives every node parameter its default, range or choices and
description: the node's own, then every registered law's parameters under their names (as
Nav2 declares its plugins' parameters), then the field-operation ones. :func:`build_controller`
turns a snapshot into the course and the
:class:`~hrbr_fuzzy_nav.control.supervisor.Supervisor`, raising an
:class:`~hrbr_fuzzy_nav.errors.InputError` that names the parameter when anything is wrong. The
ROS parameter layer uses the same schema and the same builder for start-up and live updates.

The law's parameters are, in order of precedence: the node's parameter where it differs from
the law's default (``-p``, a ROS parameter file, ``ros2 param set``), the ``law_params_file``
(a law-parameter YAML, :func:`~hrbr_fuzzy_nav.control.registry.read_law_params_file`), the
law's default.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
import math
from pathlib import Path
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.control.registry import (
    DEFAULT_LAW,
    all_law_specs,
    get_law,
    law_names,
    law_params,
    make_law,
    read_law_params_file,
)
from hrbr_fuzzy_nav.errors import InputError, ParamError
from hrbr_fuzzy_nav.geometry.placement import COURSE_FRAMES
from hrbr_fuzzy_nav.params import MAX_SPEED_MPS, resolve_speed
from hrbr_fuzzy_nav.schema import ParamSpec, check_value

if TYPE_CHECKING:
    from collections.abc import Mapping

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.control.supervisor import Supervisor
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.schema import ParamValue

__all__ = [
    'FIELD_SETTINGS_SCHEMA',
    'NODE_SETTINGS_SCHEMA',
    'ControllerSettings',
    'build_controller',
    'controller_settings_schema',
]


FIELD_SETTINGS_SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec('autostart', True, 'track as soon as odometry arrives; false = wait for ~/start'),
    ParamSpec(
        'course_frame',
        'odom',
        'odom = the course as written; start_pose = placed at the robot pose at the start',
        choices=COURSE_FRAMES,
    ),
    ParamSpec(
        'max_cross_track_error',
        0.0,
        'geofence: |dist_err_line| beyond this aborts the run [m]; 0 = off',
        0.0,
        100.0,
    ),
    ParamSpec(
        'max_heading_error',
        0.0,
        'geofence: |theta_near| beyond this aborts the run [rad]; 0 = off',
        0.0,
        math.pi,
    ),
    ParamSpec(
        'speed_ramp_time',
        0.0,
        'ramp v (and ω) from 0 to the set speed over this time [s]; 0 = off',
        0.0,
        60.0,
    ),
    ParamSpec(
        'speed_ramp_distance',
        0.0,
        'or over this distance of the nominal profile [m]; 0 = off',
        0.0,
        100.0,
    ),
    ParamSpec(
        'dry_run',
        False,
        'publish the commands on ~/cmd_vel_dry only, never on the command topic',
        read_only=True,
    ),
)
"""The parameters of field operation (issue 12); defaults keep the simulation behaviour."""

NODE_SETTINGS_SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec('course', 'course2_c', 'shipped course name or course YAML path'),
    ParamSpec(
        'law_params_file',
        '',
        "law-parameter YAML (hrbr-nav laws NAME --yaml); empty = the law's defaults",
    ),
    ParamSpec(
        'linear_velocity',
        0.0,
        f"commanded speed [m/s], at most {MAX_SPEED_MPS:g}; 0 = the course file's speed",
        0.0,
        MAX_SPEED_MPS,
    ),
    ParamSpec(
        'control_rate', 0.0, 'control rate [Hz]; 0 = one command per odometry message', 0.0, 1000.0
    ),
    ParamSpec('odom_timeout', 0.5, 'odometry older than this stops the robot [s]', 0.01, 10.0),
    ParamSpec(
        'diagnostics_rate',
        50.0,
        'rate of ~/errors, ~/fired_rules, ~/aim_point [Hz]; 0 = with every command',
        0.0,
        1000.0,
    ),
    ParamSpec(
        'start_at_nearest_segment',
        True,
        'start at the segment nearest the robot (a restarted controller resumes)',
    ),
    ParamSpec('cmd_vel_stamped', False, 'publish geometry_msgs/TwistStamped', read_only=True),
    ParamSpec(
        'odom_topic',
        'odometry/filtered',
        'odometry topic (relative to the namespace)',
        read_only=True,
    ),
    ParamSpec(
        'cmd_topic',
        'cmd_vel',
        'velocity command topic (relative to the namespace)',
        read_only=True,
    ),
    ParamSpec('odom_frame_id', 'odom', 'frame of the course and the aim point'),
    ParamSpec('base_frame_id', 'base_link', 'frame id of stamped commands'),
)
"""The controller node's own parameters (``law`` and the laws' parameters are added)."""


def controller_settings_schema() -> tuple[ParamSpec, ...]:
    """Every parameter of the controller node: ``law``, the node's, every law's, the field's."""
    law = ParamSpec('law', DEFAULT_LAW, 'control law', choices=law_names())
    return (
        law,
        *NODE_SETTINGS_SCHEMA,
        *(
            ParamSpec(
                s.name,
                s.default,
                s.describe(),
                s.min_value,
                s.max_value,
                s.choices,
                s.read_only,
                s.unit,
                s.tune_range,
                s.path,
            )
            for s in all_law_specs()
        ),
        *FIELD_SETTINGS_SCHEMA,
    )


def _law_defaults() -> dict[str, ParamValue]:
    return {spec.name: spec.default for spec in all_law_specs()}


@dataclass(frozen=True, slots=True)
class ControllerSettings:
    """A snapshot of the controller node's parameters (see the schema for units).

    ``law_values`` holds every law parameter of every registered law by name (the node
    declares them all); the law of ``law`` takes its own from there.
    """

    law: str = DEFAULT_LAW
    course: str = 'course2_c'
    law_params_file: str = ''
    linear_velocity: float = 0.0
    control_rate: float = 0.0
    odom_timeout: float = 0.5
    diagnostics_rate: float = 50.0
    start_at_nearest_segment: bool = True
    cmd_vel_stamped: bool = False
    odom_topic: str = 'odometry/filtered'
    cmd_topic: str = 'cmd_vel'
    odom_frame_id: str = 'odom'
    base_frame_id: str = 'base_link'
    autostart: bool = True
    course_frame: str = 'odom'
    max_cross_track_error: float = 0.0
    max_heading_error: float = 0.0
    speed_ramp_time: float = 0.0
    speed_ramp_distance: float = 0.0
    dry_run: bool = False
    law_values: Mapping[str, ParamValue] = field(default_factory=_law_defaults)

    def with_values(self, values: Mapping[str, object]) -> ControllerSettings:
        """Return a copy with ``values`` applied after checking each against the schema.

        Raises:
            ParamError: an unknown name, a wrong type, a value out of range or not a choice.
        """
        specs = {spec.name: spec for spec in controller_settings_schema()}
        own = {f.name for f in fields(self)} - {'law_values'}
        node_values: dict[str, object] = {}
        law_values = dict(self.law_values)
        for name, value in values.items():
            spec = specs.get(name)
            if spec is None:
                msg = f'unknown controller parameter {name!r}'
                raise ParamError(msg)
            check_value(spec, value)
            if name in own:
                node_values[name] = value
            else:
                law_values[name] = value  # type: ignore[assignment]
        return replace(self, **node_values, law_values=law_values)  # type: ignore[arg-type]

    def speed_mps(self, course: Course) -> float:
        """Return the commanded speed on ``course``: ``linear_velocity``, or (0) the course's.

        Raises:
            ParamError: naming ``linear_velocity``; CourseError: naming the course's ``speed``.
        """
        requested = self.linear_velocity if self.linear_velocity > 0.0 else None
        return resolve_speed(requested, course=course, option='linear_velocity')

    def law_params(self, speed_mps: float) -> LawParams:
        """Return the law's record at ``speed_mps``: node values over the file over defaults.

        Raises:
            InputError: naming ``law_params_file`` when the file is unusable.
        """
        definition = get_law(self.law)
        from_file: Mapping[str, object] = {}
        if self.law_params_file:
            try:
                from_file = read_law_params_file(Path(self.law_params_file), self.law).values
            except InputError as err:
                msg = f'law_params_file: {err}'
                raise type(err)(msg) from None
        values: dict[str, object] = {}
        for spec in definition.full_schema:
            value = self.law_values.get(spec.name, spec.default)
            values[spec.name] = (
                from_file[spec.name] if value == spec.default and spec.name in from_file else value
            )
        return law_params(self.law, values, speed_mps=speed_mps)

    def as_mapping(self) -> dict[str, object]:
        """Return the snapshot as ``{name: value}``, the law parameters flattened in."""
        own = {f.name: getattr(self, f.name) for f in fields(self) if f.name != 'law_values'}
        return {**own, **self.law_values}


def build_controller(settings: ControllerSettings) -> tuple[Course, Supervisor]:
    """Load the course and the law named in ``settings`` and wrap them in a supervisor.

    Raises:
        InputError: naming the parameter whose value cannot be used (course, fis_file, ...).
    """
    from hrbr_fuzzy_nav.control.geofence import Geofence  # noqa: PLC0415 - supervisor stack loaded on use
    from hrbr_fuzzy_nav.control.ramp import SpeedRamp  # noqa: PLC0415 - idem
    from hrbr_fuzzy_nav.control.supervisor import Supervisor  # noqa: PLC0415 - idem
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415 - idem

    try:
        course = load_course(settings.course)
    except InputError as err:
        msg = f'course: {err}'
        raise type(err)(msg) from None
    speed_mps = settings.speed_mps(course)
    params = settings.law_params(speed_mps)
    try:
        law = make_law(params)
    except InputError as err:
        path_specs = [s for s in get_law(settings.law).full_schema if s.path]
        named = [s.name for s in path_specs if params.values.get(s.name)]
        msg = f'{named[0] if named else "law"}: {err}'
        raise type(err)(msg) from None
    ramp = SpeedRamp.from_settings(
        ramp_time_s=settings.speed_ramp_time,
        ramp_distance_m=settings.speed_ramp_distance,
        speed_mps=speed_mps,
    )
    return course, Supervisor(
        law,
        course.waypoints,
        odom_timeout_s=settings.odom_timeout,
        start_at_nearest=settings.start_at_nearest_segment,
        autostart=settings.autostart,
        anchor_start=course.start if settings.course_frame == 'start_pose' else None,
        geofence=Geofence(settings.max_cross_track_error, settings.max_heading_error),
        ramp=ramp,
    )
