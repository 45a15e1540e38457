"""Settings of the controller node as one validated snapshot, and how to build its core.

:data:`CONTROLLER_SETTINGS_SCHEMA` gives every node parameter its default, range or choices and
description; :func:`build_controller` turns a snapshot into the course and the
:class:`~hrbr_fuzzy_nav.control.supervisor.Supervisor`, raising an
:class:`~hrbr_fuzzy_nav.errors.InputError` that names the parameter when anything is wrong. The
ROS parameter layer uses the same schema and the same builder for start-up and live updates.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
import math
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import InputError, ParamError
from hrbr_fuzzy_nav.geometry.placement import COURSE_FRAMES
from hrbr_fuzzy_nav.params import (
    LAW_NAMES,
    LAW_PARAM_SCHEMA,
    MAX_SPEED_MPS,
    LawParams,
    resolve_speed,
)

if TYPE_CHECKING:
    from collections.abc import Mapping

    from hrbr_fuzzy_nav.control.supervisor import Supervisor
    from hrbr_fuzzy_nav.geometry.course import Course

__all__ = [
    'CONTROLLER_SETTINGS_SCHEMA',
    'FIELD_SETTINGS_SCHEMA',
    'ControllerSettings',
    'SettingSpec',
    'build_controller',
    'check_setting',
]


@dataclass(frozen=True, slots=True)
class SettingSpec:
    """One node parameter: its default (which fixes its type) and its allowed values."""

    name: str
    default: float | str | bool
    description: str
    min_value: float | None = None
    max_value: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False


FIELD_SETTINGS_SCHEMA: tuple[SettingSpec, ...] = (
    SettingSpec('autostart', True, 'track as soon as odometry arrives; false = wait for ~/start'),
    SettingSpec(
        'course_frame',
        'odom',
        'odom = the course as written; start_pose = placed at the robot pose at the start',
        choices=COURSE_FRAMES,
    ),
    SettingSpec(
        'max_cross_track_error',
        0.0,
        'geofence: |dist_err_line| beyond this aborts the run [m]; 0 = off',
        0.0,
        100.0,
    ),
    SettingSpec(
        'max_heading_error',
        0.0,
        'geofence: |theta_near| beyond this aborts the run [rad]; 0 = off',
        0.0,
        math.pi,
    ),
    SettingSpec(
        'speed_ramp_time',
        0.0,
        'ramp v (and ω) from 0 to the set speed over this time [s]; 0 = off',
        0.0,
        60.0,
    ),
    SettingSpec(
        'speed_ramp_distance',
        0.0,
        'or over this distance of the nominal profile [m]; 0 = off',
        0.0,
        100.0,
    ),
    SettingSpec(
        'dry_run',
        False,
        'publish the commands on ~/cmd_vel_dry only, never on the command topic',
        read_only=True,
    ),
)
"""The parameters of field operation (issue 12); defaults keep the simulation behaviour."""

CONTROLLER_SETTINGS_SCHEMA: tuple[SettingSpec, ...] = (
    SettingSpec('law', 'hrbr_fuzzy', 'control law', choices=LAW_NAMES),
    SettingSpec('course', 'course2_c', 'shipped course name or course YAML path'),
    SettingSpec('fis_file', '', '.fis file for hrbr_fuzzy; empty = the shipped controller'),
    SettingSpec(
        'linear_velocity',
        0.0,
        f"commanded speed [m/s], at most {MAX_SPEED_MPS:g}; 0 = the course file's speed",
        0.0,
        MAX_SPEED_MPS,
    ),
    *(
        SettingSpec(p.name, p.default, f'{p.description} [{p.unit}]', p.min_value, p.max_value)
        for p in LAW_PARAM_SCHEMA
        if p.name != 'linear_velocity'
    ),
    SettingSpec('use_textbook_pure_pursuit', False, 'ω = v·2 sin α / L_d (not the paper)'),
    SettingSpec(
        'control_rate', 0.0, 'control rate [Hz]; 0 = one command per odometry message', 0.0, 1000.0
    ),
    SettingSpec('odom_timeout', 0.5, 'odometry older than this stops the robot [s]', 0.01, 10.0),
    SettingSpec(
        'diagnostics_rate',
        50.0,
        'rate of ~/errors, ~/fired_rules, ~/aim_point [Hz]; 0 = with every command',
        0.0,
        1000.0,
    ),
    SettingSpec(
        'start_at_nearest_segment',
        True,
        'start at the segment nearest the robot (a restarted controller resumes)',
    ),
    SettingSpec('cmd_vel_stamped', False, 'publish geometry_msgs/TwistStamped', read_only=True),
    SettingSpec(
        'odom_topic',
        'odometry/filtered',
        'odometry topic (relative to the namespace)',
        read_only=True,
    ),
    SettingSpec(
        'cmd_topic',
        'cmd_vel',
        'velocity command topic (relative to the namespace)',
        read_only=True,
    ),
    SettingSpec('odom_frame_id', 'odom', 'frame of the course and the aim point'),
    SettingSpec('base_frame_id', 'base_link', 'frame id of stamped commands'),
    *FIELD_SETTINGS_SCHEMA,
)


@dataclass(frozen=True, slots=True)
class ControllerSettings:
    """A snapshot of the controller node's parameters (see the schema for units)."""

    law: str = 'hrbr_fuzzy'
    course: str = 'course2_c'
    fis_file: str = ''
    linear_velocity: float = 0.0
    max_angular_velocity: float = 4.0
    lookahead_distance: float = 0.5
    far_point_k: float = 0.95
    use_textbook_pure_pursuit: bool = False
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

    def with_values(self, values: Mapping[str, object]) -> ControllerSettings:
        """Return a copy with ``values`` applied after checking each against the schema.

        Raises:
            ParamError: an unknown name, a wrong type, a value out of range or not a choice.
        """
        specs = {spec.name: spec for spec in CONTROLLER_SETTINGS_SCHEMA}
        for name, value in values.items():
            spec = specs.get(name)
            if spec is None:
                msg = f'unknown controller parameter {name!r}'
                raise ParamError(msg)
            check_setting(spec, value)
        return replace(self, **values)  # type: ignore[arg-type]

    def speed_mps(self, course: Course) -> float:
        """Return the commanded speed on ``course``: ``linear_velocity``, or (0) the course's.

        Raises:
            ParamError: naming ``linear_velocity``; CourseError: naming the course's ``speed``.
        """
        requested = self.linear_velocity if self.linear_velocity > 0.0 else None
        return resolve_speed(requested, course=course, option='linear_velocity')

    def law_params(self, speed_mps: float) -> LawParams:
        """Return the law's parameters at ``speed_mps`` (validated by :class:`LawParams`)."""
        return LawParams(
            linear_velocity=speed_mps,
            max_angular_velocity=self.max_angular_velocity,
            lookahead_distance=self.lookahead_distance,
            far_point_k=self.far_point_k,
            use_textbook_pure_pursuit=self.use_textbook_pure_pursuit,
        )

    def as_mapping(self) -> dict[str, float | str | bool]:
        """Return the snapshot as ``{name: value}``."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def check_setting(spec: SettingSpec, value: object) -> None:
    """Check ``value`` against ``spec``: its type (an int is a float), range and choices.

    Raises:
        ParamError: naming the parameter, what it must be and the value given.
    """
    expected = type(spec.default)
    ok_type = isinstance(value, expected) and not (expected is float and isinstance(value, bool))
    if expected is float and isinstance(value, int) and not isinstance(value, bool):
        ok_type = True
    if not ok_type:
        msg = f'{spec.name} must be a {expected.__name__}, got {value!r}'
        raise ParamError(msg)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        low = -math.inf if spec.min_value is None else spec.min_value
        high = math.inf if spec.max_value is None else spec.max_value
        if not math.isfinite(value) or not low <= value <= high:
            msg = f'{spec.name} must be in [{low}, {high}], got {value!r}'
            raise ParamError(msg)
    if spec.choices and value not in spec.choices:
        msg = f'{spec.name} must be one of {", ".join(spec.choices)}, got {value!r}'
        raise ParamError(msg)


def build_controller(settings: ControllerSettings) -> tuple[Course, Supervisor]:
    """Load the course and the law named in ``settings`` and wrap them in a supervisor.

    Raises:
        InputError: naming the parameter whose value cannot be used (course, fis_file, ...).
    """
    from hrbr_fuzzy_nav.control.laws import make_law  # noqa: PLC0415 - heavy, loaded on use
    from hrbr_fuzzy_nav.control.supervisor import Supervisor  # noqa: PLC0415
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415

    try:
        course = load_course(settings.course)
    except InputError as err:
        msg = f'course: {err}'
        raise type(err)(msg) from None
    speed_mps = settings.speed_mps(course)
    try:
        law = make_law(
            settings.law, settings.law_params(speed_mps), fis_path=settings.fis_file or None
        )
    except InputError as err:
        field = 'fis_file' if settings.fis_file and settings.law == 'hrbr_fuzzy' else 'law'
        msg = f'{field}: {err}'
        raise type(err)(msg) from None
    from hrbr_fuzzy_nav.control.geofence import Geofence  # noqa: PLC0415
    from hrbr_fuzzy_nav.control.ramp import SpeedRamp  # noqa: PLC0415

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
