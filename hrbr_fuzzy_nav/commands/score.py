"""``hrbr-nav score BAG --course NAME``: score a recorded run (issue 4 §4).

Reads any rosbag2 directory or bare ``.mcap``/``.db3`` file holding nav_msgs/Odometry (a bag
from the evaluator node, or one recorded on a real Jackal with ``ros2 bag record``) and prints
the metrics of :func:`hrbr_fuzzy_nav.metrics.score`. Warnings (a recording cut off by a crash,
dropped messages) go to stderr as ``warning: ...`` lines. Bad input (missing file, not a bag,
no Odometry topic, unknown course, a bad option value) exits 2 with one ``error:`` line.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import sys
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.commands.outputs import check_output_file, make_parents
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.params import resolve_speed

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.evaluation.bag_reader import BagData
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.metrics import Score
    from hrbr_fuzzy_nav.types import Pose2D

__all__ = [
    'COURSE_TOLERANCE_M',
    'course_mismatch',
    'format_bag_score',
    'placement_mismatch',
    'register',
    'score_command',
]

COURSE_TOLERANCE_M = 1e-6
"""A recorded course farther than this from ``--course`` is another course [m]."""


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``score`` to the ``hrbr-nav`` parser."""
    parser = subparsers.add_parser(
        'score',
        help='score a recorded bag against a course',
        description=(
            'Score the odometry of a rosbag2 directory or a bare .mcap/.db3 file against a '
            'course, with the same metrics as hrbr-nav run.'
        ),
    )
    parser.add_argument('bag', type=Path, metavar='BAG', help='rosbag2 directory, .mcap or .db3')
    parser.add_argument('--course', required=True, help='shipped course name or course YAML path')
    parser.add_argument(
        '--odom-topic',
        default=None,
        help='nav_msgs/Odometry topic (default: the only one in the bag)',
    )
    parser.add_argument(
        '--cmd-topic',
        default=None,
        help='Twist/TwistStamped command topic (default: the only one in the bag)',
    )
    parser.add_argument(
        '--speed',
        type=float,
        default=None,
        help="commanded speed for CCT [m/s] (default: the course's speed)",
    )
    parser.add_argument(
        '--max-angular-velocity',
        type=float,
        default=4.0,
        help='ω limit for the saturation metric [rad/s] (default 4.0)',
    )
    parser.add_argument(
        '--far-point-k', type=float, default=0.95, help='far point factor k (default 0.95)'
    )
    parser.add_argument(
        '--strict',
        action='store_true',
        help="refuse (exit 2) when the bag's recorded course (the controller's ~/course) "
        'differs from --course, instead of warning',
    )
    parser.add_argument(
        '--course-frame',
        choices=('odom', 'start_pose'),
        default=None,
        help='where the course lies (default: as the controller recorded it in the bag, '
        'else odom); start_pose without a recorded placement puts the course start on the '
        'first odometry sample',
    )
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--plot', type=Path, default=None, help='write a PNG of the run')
    parser.set_defaults(handler=score_command)


def _number(value: float | None, fmt: str, unit: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return 'n/a'
    return f'{value:{fmt}} {unit}'.rstrip()


def format_bag_score(score: Score, bag: BagData, course: Course, speed_mps: float) -> str:
    """Format the score of a bag as aligned text lines."""
    odom = f'{bag.odom_topic} ({bag.trajectory.t_s.size} samples, {bag.time_source} stamps)'
    cmd = 'none' if bag.commands is None else f'{bag.cmd_topic} ({bag.commands.t_s.size} commands)'
    lines = [
        f'bag {bag.path}{"" if bag.complete else "  (incomplete recording)"}',
        f'  odometry             {odom}',
        f'  commands             {cmd}',
        f'course {course.name}  speed {speed_mps:g} m/s',
        f'  completed            {score.completed}',
        f'  RMSE (paper)         {_number(score.rmse_m, ".4f", "m")}',
        f'  max error (paper)    {_number(score.max_error_m, ".4f", "m")}',
        f'  CCT (paper)          {_number(score.cct_s, ".4f", "s")}',
        f'  completion time      {_number(score.completion_time_s, ".3f", "s")}',
        f'  RMSE time-weighted   {_number(score.rmse_time_weighted_m, ".4f", "m")}',
        f'  RMS nearest-point    {_number(score.rms_nearest_m, ".4f", "m")}',
        f'  max nearest-point    {_number(score.max_nearest_m, ".4f", "m")}',
        f'  path length          {_number(score.path_length_m, ".3f", "m")}',
        f'  saturation fraction  {_number(score.saturation_fraction, ".3f", "")}',
        f'  mean |dω/dt|         {_number(score.mean_abs_angular_accel_radps2, ".3f", "rad/s²")}',
        f'  samples scored       {score.n_scored} of {score.n_samples}',
    ]
    return '\n'.join(lines)


def course_mismatch(bag: BagData, course: Course) -> str:
    """Say how the course recorded in ``bag`` differs from ``course`` ('' when it does not).

    The controller publishes the waypoints it tracks on ``~/course`` (nav_msgs/Path,
    latched) and the evaluator records it; a bag without it cannot be checked.
    """
    from hrbr_fuzzy_nav.metrics import polyline_difference_m  # noqa: PLC0415 - keeps --help fast

    recorded = bag.course_waypoints
    if recorded is None or len(recorded) < 2:
        return ''
    difference_m = polyline_difference_m(recorded, course.waypoints)
    if difference_m <= COURSE_TOLERANCE_M and len(recorded) == course.n_waypoints:
        return ''
    return (
        f'differs from the course recorded in the bag on {bag.course_topic} '
        f'({len(recorded)} waypoints vs {course.n_waypoints}, up to {difference_m:.3f} m apart)'
    )


def placement_mismatch(
    bag: BagData, course: Course, placement: Pose2D, course_frame: str | None
) -> str:
    """Say that only the placement differs, when the bag's course is ``course`` placed otherwise.

    Scoring a bag of an anchored run with ``--course-frame odom`` puts the course elsewhere
    than the controller did; the waypoints then differ by metres although the course is the
    same (issue 17 §6). Returns '' when the recorded course is not ``course`` under the
    recorded placement either.
    """
    from hrbr_fuzzy_nav.geometry.placement import IDENTITY, place_course  # noqa: PLC0415 - keeps --help fast

    recorded = bag.placement if bag.placement is not None else IDENTITY
    if recorded == placement or course_mismatch(bag, place_course(course, recorded)):
        return ''
    return (
        'the placement differs from the one recorded in the bag: the controller placed the '
        f'course at {_pose_text(recorded)} (course_frame {bag.course_frame or "odom"}), '
        f'--course-frame {course_frame} places it at {_pose_text(placement)}; without '
        '--course-frame the bag is scored as recorded'
    )


def _pose_text(pose: Pose2D) -> str:
    return f'x {pose.x:.3f} m, y {pose.y:.3f} m, yaw {pose.yaw:.3f} rad'


def score_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav score``."""
    from hrbr_fuzzy_nav.evaluation.bag_score import (  # noqa: PLC0415 - keeps --help fast
        resolve_placement,
        score_bag,
    )
    from hrbr_fuzzy_nav.geometry.placement import place_course, pose_to_mapping  # noqa: PLC0415 - keeps --help fast

    value = args.max_angular_velocity
    if not (math.isfinite(value) and value > 0.0):
        msg = f'--max-angular-velocity: must be a finite number > 0, got {value!r}'
        raise InputError(msg)
    if not (math.isfinite(args.far_point_k) and 0.0 <= args.far_point_k <= 1.0):
        msg = f'--far-point-k: must be a finite number in [0, 1], got {args.far_point_k!r}'
        raise InputError(msg)
    if args.plot is not None:
        check_output_file(args.plot, '--plot')
    course = load_course(args.course)
    speed_mps = resolve_speed(args.speed, course=course)
    score, bag = score_bag(
        args.bag,
        course=course,
        speed_mps=speed_mps,
        odom_topic=args.odom_topic,
        cmd_topic=args.cmd_topic,
        max_angular_velocity=args.max_angular_velocity,
        far_point_k=args.far_point_k,
        course_frame=args.course_frame,
    )
    placement = resolve_placement(bag, course, args.course_frame)
    written = course
    course = place_course(course, placement)
    mismatch = course_mismatch(bag, course)  # the recorded ~/course is the placed one
    field = '--course'
    if mismatch:
        placed_otherwise = placement_mismatch(bag, written, placement, args.course_frame)
        if placed_otherwise:
            mismatch, field = placed_otherwise, '--course-frame'
    if mismatch and args.strict:
        msg = f'{args.course}: {field}: {mismatch} (--strict)'
        raise InputError(msg)
    for warning in (
        *bag.warnings,
        *([f'{args.course}: {field}: {mismatch}'] if mismatch else []),
    ):
        print(f'warning: {warning}', file=sys.stderr)
    if args.plot is not None:
        from hrbr_fuzzy_nav.evaluation.bag_plot import plot_run  # noqa: PLC0415 - with --plot
        from hrbr_fuzzy_nav.plotting import plot_runs  # noqa: PLC0415 - keeps --help fast

        law = bag.law or 'law not recorded'
        plot_runs(
            course,
            [plot_run(bag, label=f'{bag.law or bag.path.name} (RMSE {score.rmse_m:.3f} m)')],
            make_parents(args.plot),
            title=f'{course.name}: {law} (bag {bag.path})',
        )
    if args.json:
        result: dict[str, object] = {
            **score.to_dict(),
            **bag.summary(),
            'course': course.name,
            'speed_mps': speed_mps,
            'placement': pose_to_mapping(placement),
        }
        if args.plot is not None:
            result['plot'] = str(args.plot)
        print(json.dumps(result, sort_keys=True))
    else:
        print(format_bag_score(score, bag, course, speed_mps))
        print(
            f'  course placement     x {placement.x:.4f} m, y {placement.y:.4f} m, '
            f'yaw {placement.yaw:.4f} rad'
            + (f'\n  aborted              {bag.abort_reason}' if bag.abort_reason else '')
        )
        if args.plot is not None:
            print(f'plot: {args.plot}', file=sys.stderr)
    return 0
