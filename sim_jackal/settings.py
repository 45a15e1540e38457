"""The simulator node's parameters: one schema, in a pure module (the node declares it)."""

from __future__ import annotations

import math

from hrbr_fuzzy_nav.schema import ParamSpec
from sim_jackal.vehicles import MODEL_NAMES

__all__ = ['SIM_SETTINGS_SCHEMA']

SIM_SETTINGS_SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec('model', 'dynamic', 'vehicle model', choices=MODEL_NAMES, read_only=True),
    ParamSpec(
        'dt', 0.0, 'internal physics step [s]; 0 = the model default', 0.0, 0.01, read_only=True
    ),
    ParamSpec(
        'delay',
        -1.0,
        'command delay [s]; negative = the vehicle config (0.075 s)',
        -1.0,
        1.0,
        read_only=True,
    ),
    ParamSpec('vehicle_config', '', 'vehicle config YAML; empty = shipped', read_only=True),
    ParamSpec('course', '', 'start on this course (name or path); empty = initial_* pose'),
    ParamSpec('initial_x', 0.0, 'start x [m]', -1e6, 1e6),
    ParamSpec('initial_y', 0.0, 'start y [m]', -1e6, 1e6),
    ParamSpec('initial_yaw', 0.0, 'start yaw [rad]', -math.pi, math.pi),
    ParamSpec('odom_rate', 50.0, 'odometry rate [Hz]', 1.0, 2000.0, read_only=True),
    ParamSpec(
        'real_time_factor', 1.0, 'simulated s per wall s; 0 = as fast as possible', 0.0, 1000.0
    ),
    ParamSpec('lockstep', False, 'wait for a command after each odometry message'),
    ParamSpec('lockstep_timeout', 1.0, 'longest wait for a command in lockstep [s]', 0.001, 60.0),
    ParamSpec(
        'cmd_timeout', 0.5, 'no command for this long (sim time) stops the wheels [s]', 0.01, 10.0
    ),
    ParamSpec('cmd_vel_stamped', False, 'subscribe to TwistStamped', read_only=True),
    ParamSpec(
        'wait_for_subscribers',
        0,
        'before starting, wait for this many odometry '
        'subscribers (and, in lockstep, a command publisher), then 0.5 s more',
        read_only=True,
    ),
    ParamSpec('odom_frame_id', 'odom', 'odometry frame', read_only=True),
    ParamSpec('base_frame_id', 'base_link', 'robot body frame', read_only=True),
)
"""Every parameter of ``jackal_sim`` (README "ROS 2 nodes")."""
