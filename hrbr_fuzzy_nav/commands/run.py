"""``hrbr-nav run``: one closed-loop course in this process, scored, optionally plotted."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import sys
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.commands.law_options import add_law_options, law_choices_from_args
from hrbr_fuzzy_nav.commands.outputs import check_output_file, make_parents
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.experiment import (
    DEFAULT_MAX_CROSS_TRACK_ERROR_M,
    RunSpec,
    execute_run,
    placed_course,
    plot_results,
)
from hrbr_fuzzy_nav.types import Pose2D
from sim_jackal import vehicles

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.runner import RunResult

__all__ = [
    'add_anchoring_arguments',
    'add_geofence_argument',
    'add_law_arguments',
    'add_model_arguments',
    'check_geofence_argument',
    'check_run_options',
    'course_frame_argument',
    'format_score_table',
    'register',
    'start_pose_argument',
]

MODEL_NAMES = ('kinematic', 'dynamic')


MAX_GEOFENCE_M = 100.0
"""The largest ``--max-cross-track-error``: the controller's ``max_cross_track_error`` range."""

DEFAULT_COURSE = 'course2_c'
"""The course of ``run`` and ``closed-loop`` without ``--course`` (said in their ``--help``)."""


def default_delays_text() -> str:
    """Say each model's default command delay, read from its shipped config file."""
    import yaml  # noqa: PLC0415 - only for --help

    parts = []
    for model in vehicles.MODEL_NAMES:
        try:
            data = yaml.safe_load(vehicles.default_config_path(model).read_text(encoding='utf-8'))
            value = (data.get('kinematic', data) if isinstance(data, dict) else {}).get('delay_s')
        except (OSError, yaml.YAMLError):
            value = None
        parts.append(f'{model} {value:g} s' if isinstance(value, (int, float)) else model)
    return ', '.join(parts)


def add_law_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the course, the speed and the law options shared by ``run`` and the commands on it."""
    parser.add_argument(
        '--course',
        default=DEFAULT_COURSE,
        help=f'shipped course name or course YAML path (default {DEFAULT_COURSE})',
    )
    parser.add_argument(
        '--speed',
        type=float,
        default=None,
        help="linear velocity [m/s] (default: the course's speed)",
    )
    add_law_options(parser)


def add_model_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the vehicle-model and loop-rate options."""
    parser.add_argument(
        '--model',
        choices=MODEL_NAMES,
        default='kinematic',
        help='vehicle model (default kinematic; dynamic = Pinocchio)',
    )
    parser.add_argument(
        '--rate',
        type=float,
        default=50.0,
        help='control rate [Hz] (default 50, the Jackal odometry rate)',
    )
    parser.add_argument(
        '--delay',
        type=float,
        default=None,
        help=f"command delay [s] (default: the model's config file: {default_delays_text()})",
    )
    parser.add_argument(
        '--vehicle-config',
        type=Path,
        default=None,
        help='vehicle config YAML (default: the shipped one for the model)',
    )
    parser.add_argument(
        '--max-time', type=float, default=None, help='stop after this much simulated time [s]'
    )


def check_run_options(args: argparse.Namespace) -> None:
    """Check the numeric options of ``run`` before anything runs, naming each option.

    ``--speed`` is checked with the course by :func:`~hrbr_fuzzy_nav.params.resolve_speed`;
    the law options by :func:`~hrbr_fuzzy_nav.commands.law_options.law_choices_from_args`.

    Raises:
        InputError: ``error: --rate: must be a finite number > 0, got 0.0`` and the like.
    """
    law_choices_from_args(args)
    for option, value, low_ok in (
        ('--rate', args.rate, False),
        ('--delay', args.delay, True),
        ('--max-time', args.max_time, False),
    ):
        if value is not None and not (
            math.isfinite(value) and (value >= 0.0 if low_ok else value > 0.0)
        ):
            msg = f'{option}: must be a finite number {">=" if low_ok else ">"} 0, got {value!r}'
            raise InputError(msg)


def add_anchoring_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--course-frame`` and ``--start-pose`` (issue 12), shared by run and closed-loop."""
    parser.add_argument(
        '--course-frame',
        choices=('odom', 'start_pose'),
        default=None,
        help='odom: the course as written (default); start_pose: placed so that its start '
        'pose is the robot pose at the start',
    )
    parser.add_argument(
        '--start-pose',
        type=float,
        nargs=3,
        default=None,
        metavar=('X', 'Y', 'YAW'),
        help="where the simulated robot starts [m m rad] (default: the course's start pose)",
    )


def course_frame_argument(args: argparse.Namespace) -> str:
    """Return ``--course-frame`` (``odom`` when not given), warning when it is ambiguous.

    ``--start-pose`` without ``--course-frame`` starts the robot off a course left as written
    (issue 17 §6: it scored a 3 m max error without a word): said on stderr, the behaviour is
    kept (a start off the course is a test of its own).
    """
    if args.course_frame is None and args.start_pose is not None:
        print(
            'warning: --start-pose: the course stays as written (--course-frame odom, the '
            'default), so the robot starts off it; give --course-frame start_pose to place '
            'the course at the start pose (or --course-frame odom to keep it and silence this)',
            file=sys.stderr,
        )
    return 'odom' if args.course_frame is None else str(args.course_frame)


def start_pose_argument(args: argparse.Namespace) -> Pose2D | None:
    """Return ``--start-pose`` as a pose, or None.

    Raises:
        InputError: a non-finite number, or a yaw outside [−π, π].
    """
    if args.start_pose is None:
        return None
    x, y, yaw = (float(v) for v in args.start_pose)
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        msg = f'--start-pose: X Y YAW must be finite numbers, got {x!r} {y!r} {yaw!r}'
        raise InputError(msg)
    if not -math.pi <= yaw <= math.pi:
        msg = f'--start-pose: YAW must be in [-pi, pi] rad, got {yaw!r}'
        raise InputError(msg)
    return Pose2D(x, y, yaw)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``run`` to the ``hrbr-nav`` parser."""
    parser = subparsers.add_parser(
        'run',
        help='drive a course in-process and print its score',
        description='Drive a course with a law on a simulated vehicle, in this process.',
    )
    add_law_arguments(parser)
    add_model_arguments(parser)
    parser.add_argument('--plot', type=Path, default=None, help='write a PNG of the run')
    parser.add_argument('--json', action='store_true', help='print the metrics as one JSON object')
    parser.add_argument('--trace', type=Path, default=None, help='write a per-step CSV trace')
    add_anchoring_arguments(parser)
    ramp = parser.add_mutually_exclusive_group()
    ramp.add_argument(
        '--speed-ramp-time',
        type=float,
        default=0.0,
        metavar='S',
        help='ramp v and ω from 0 to the set speed over S seconds (default 0 = off)',
    )
    ramp.add_argument(
        '--speed-ramp-distance',
        type=float,
        default=0.0,
        metavar='M',
        help='... or over M metres of the nominal profile (default 0 = off)',
    )
    add_geofence_argument(parser)
    parser.set_defaults(handler=run_command)


def add_geofence_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--max-cross-track-error`` (issue 17 §6), shared by run and closed-loop."""
    parser.add_argument(
        '--max-cross-track-error',
        type=float,
        default=DEFAULT_MAX_CROSS_TRACK_ERROR_M,
        metavar='M',
        help='geofence: abort the run (reported as aborted) when |dist_err_line| exceeds M '
        f'metres (default {DEFAULT_MAX_CROSS_TRACK_ERROR_M:g}; 0 = off)',
    )


def check_geofence_argument(args: argparse.Namespace) -> float:
    """Return ``--max-cross-track-error`` [m], checked.

    Raises:
        InputError: a negative or non-finite value.
    """
    value = float(args.max_cross_track_error)
    if not (math.isfinite(value) and 0.0 <= value <= MAX_GEOFENCE_M):
        msg = (
            f'--max-cross-track-error: must be a finite number in [0, {MAX_GEOFENCE_M:g}] m '
            f'(0 = off), got {value!r}'
        )
        raise InputError(msg)
    return value


def format_score_table(result: RunResult) -> str:
    """Format a run's headline metrics as aligned text lines."""
    s = result.score
    lines = [
        f'course {result.course}  law {result.law}  model {result.model}  '
        f'rate {result.control_rate_hz:g} Hz',
        f'  completed            {s.completed}',
        f'  RMSE (paper)         {s.rmse_m:.4f} m',
        f'  max error (paper)    {s.max_error_m:.4f} m',
        f'  CCT (paper)          {s.cct_s:.4f} s',
        f'  completion time      {s.completion_time_s:.3f} s',
        f'  RMSE time-weighted   {s.rmse_time_weighted_m:.4f} m',
        f'  RMS nearest-point    {s.rms_nearest_m:.4f} m',
        f'  saturation fraction  {s.saturation_fraction:.3f}',
        f'  sim / wall time      {result.sim_time_s:.2f} s / {result.wall_time_s:.2f} s',
    ]
    if result.abort_reason:
        lines.append(f'  aborted              {result.abort_reason}')
    return '\n'.join(lines)


def run_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav run``."""
    check_run_options(args)
    if args.plot is not None:
        check_output_file(args.plot, '--plot')
    if args.trace is not None:
        check_output_file(args.trace, '--trace')
    start = start_pose_argument(args)
    args.course_frame = course_frame_argument(args)
    geofence_m = check_geofence_argument(args)
    for option, value in (
        ('--speed-ramp-time', args.speed_ramp_time),
        ('--speed-ramp-distance', args.speed_ramp_distance),
    ):
        if not (math.isfinite(value) and value >= 0.0):
            msg = f'{option}: must be a finite number >= 0 (0 = off), got {value!r}'
            raise InputError(msg)
    spec = RunSpec.from_args(args).with_field_options(
        course_frame=args.course_frame,
        start_pose=None if start is None else (start.x, start.y, start.yaw),
        speed_ramp_time_s=args.speed_ramp_time,
        speed_ramp_distance_m=args.speed_ramp_distance,
        max_cross_track_error_m=geofence_m,
    )
    result = execute_run(spec, show_progress=not args.json)
    if args.trace is not None:
        from hrbr_fuzzy_nav.runner import write_trace_csv  # noqa: PLC0415 - keeps --help fast

        write_trace_csv(result, make_parents(args.trace))
    if args.plot is not None:
        plot_results(placed_course(spec)[0], [result], args.plot)
    if args.json:
        print(json.dumps(result.to_dict(), sort_keys=True))
    else:
        print(format_score_table(result))
        if args.plot is not None:
            print(f'plot: {args.plot}', file=sys.stderr)
    return 0
