"""The evaluator node's parameters: one schema, in a pure module (the node declares it)."""

from __future__ import annotations

from hrbr_fuzzy_nav.geometry.placement import COURSE_FRAMES
from hrbr_fuzzy_nav.geometry.tracking import DEFAULT_FAR_POINT_K
from hrbr_fuzzy_nav.params import DEFAULT_MAX_ANGULAR_VELOCITY, MAX_SPEED_MPS
from hrbr_fuzzy_nav.schema import ParamSpec

__all__ = ['EVALUATOR_SETTINGS_SCHEMA']

EVALUATOR_SETTINGS_SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec(
        'bag_path', '', 'new bag directory; empty = runs/<course>_<law>_<time>', read_only=True
    ),
    ParamSpec('course', 'course2_c', 'course to score against (name or path)', read_only=True),
    ParamSpec('law', '', 'law name, for the record only', read_only=True),
    ParamSpec(
        'linear_velocity',
        0.0,
        "commanded speed, for the paper CCT [m/s]; 0 = the course file's speed",
        0.0,
        MAX_SPEED_MPS,
        read_only=True,
    ),
    ParamSpec(
        'max_angular_velocity',
        DEFAULT_MAX_ANGULAR_VELOCITY,
        'ω limit, for the saturation fraction [rad/s]',
        0.01,
        10.0,
        read_only=True,
    ),
    ParamSpec(
        'far_point_k',
        DEFAULT_FAR_POINT_K,
        'far point factor of the scoring tracker',
        0.0,
        1.0,
        read_only=True,
    ),
    ParamSpec(
        'time_limit',
        0.0,
        'stop after this much odometry time [s]; 0 = no limit',
        0.0,
        1e6,
        read_only=True,
    ),
    ParamSpec('odom_topic', 'odometry/filtered', 'odometry topic', read_only=True),
    ParamSpec('cmd_topic', 'cmd_vel', 'command topic', read_only=True),
    ParamSpec('cmd_vel_stamped', False, 'the command is TwistStamped', read_only=True),
    ParamSpec('status_topic', '/hrbr_controller/status', 'controller status', read_only=True),
    ParamSpec('course_topic', '/hrbr_controller/course', 'controller course', read_only=True),
    ParamSpec('plot', False, 'draw score.png beside the bag', read_only=True),
    ParamSpec(
        'stop_on_complete',
        True,
        'stop recording when the status says complete (or aborted)',
        read_only=True,
    ),
    ParamSpec(
        'course_frame',
        'odom',
        "where the course lies: as written, or placed at the start (the controller's placement)",
        choices=COURSE_FRAMES,
        read_only=True,
    ),
)
"""Every parameter of ``hrbr_evaluator`` (README "ROS 2 nodes")."""
