"""``hrbr-nav closed-loop``: simulator, controller and evaluator as three OS processes."""

from __future__ import annotations

import argparse
import datetime
import json
import math
from pathlib import Path
import sys
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.commands.law_options import add_law_options, law_choices_from_args
from hrbr_fuzzy_nav.commands.outputs import (
    add_force_argument,
    check_output_dir,
    check_output_file,
)
from hrbr_fuzzy_nav.commands.run import (
    DEFAULT_COURSE,
    add_anchoring_arguments,
    add_geofence_argument,
    check_geofence_argument,
    course_frame_argument,
    default_delays_text,
    start_pose_argument,
)
from hrbr_fuzzy_nav.control.registry import make_law
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.paper import COURSE_NUMBERS, TABLE_10
from hrbr_fuzzy_nav.params import resolve_speed

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.closed_loop import ClosedLoopResult

__all__ = ['check_arguments', 'format_closed_loop_table', 'register']

MAX_DOMAIN_ID = 232
"""The largest ROS_DOMAIN_ID DDS can map to ports (ROS 2 docs: "The domain ID")."""


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``closed-loop`` to the ``hrbr-nav`` parser."""
    parser = subparsers.add_parser(
        'closed-loop',
        help='run sim, controller and evaluator as separate processes',
        description='Start jackal_sim, hrbr_controller and hrbr_evaluator as three processes '
        'over DDS, wait for the course to finish, and print the evaluator score.',
    )
    _add_run_arguments(parser)
    _add_output_arguments(parser)
    add_anchoring_arguments(parser)
    add_geofence_argument(parser)
    parser.set_defaults(handler=closed_loop_command)


def _add_run_arguments(parser: argparse.ArgumentParser) -> None:
    """Add what is run: the course, the laws, the simulator's model, pacing, speed and delay."""
    parser.add_argument(
        '--course',
        default=DEFAULT_COURSE,
        help=f'shipped course name or course YAML path (default {DEFAULT_COURSE})',
    )
    add_law_options(parser, multiple=True, option='--law', default_laws=('hrbr_fuzzy',))
    parser.add_argument(
        '--model',
        choices=('dynamic', 'kinematic'),
        default='dynamic',
        help='simulator vehicle model (default dynamic = the Pinocchio Jackal; kinematic is '
        'the fast calibrated stand-in)',
    )
    pacing = parser.add_mutually_exclusive_group()
    pacing.add_argument(
        '--lockstep',
        action='store_true',
        default=True,
        help='simulator waits for each command (default; deterministic)',
    )
    pacing.add_argument(
        '--rate',
        type=float,
        default=None,
        metavar='R',
        help='free-running at real-time factor R > 0 instead of lockstep (1 = real time)',
    )
    parser.add_argument(
        '--speed',
        type=float,
        default=None,
        help="commanded speed [m/s] (default: the course file's speed)",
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
        help='simulator vehicle config or preset (e.g. config/kinematic_real.yaml with '
        '--model kinematic; default: the shipped one for the model)',
    )


def _add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """Add where the run goes and how it reports: the folder, the domain, plot, JSON, timeout."""
    parser.add_argument(
        '--out',
        type=Path,
        default=None,
        help='new folder for the bag and logs (default runs/<course>_<law>_<t>)',
    )
    add_force_argument(parser, 'the bag and logs of a non-empty --out folder')
    parser.add_argument(
        '--domain-id',
        type=int,
        default=None,
        help='ROS_DOMAIN_ID to use (default: a free id in 1-101, reserved for the run)',
    )
    parser.add_argument(
        '--plot',
        type=Path,
        default=None,
        help="write one PNG of every law's run (and score.png beside each bag)",
    )
    parser.add_argument(
        '--json', action='store_true', help='print one JSON object per law, one per line'
    )
    parser.add_argument(
        '--timeout', type=float, default=1800.0, help='wall-clock limit [s] (default 1800)'
    )


def check_arguments(args: argparse.Namespace) -> None:
    """Check the options before any process starts, so bad input exits 2 at once.

    Raises:
        InputError: a number out of range, an unloadable course, or an ``--out`` that is not
            a folder; the message names the option.
    """
    if args.rate is not None and not (math.isfinite(args.rate) and args.rate > 0.0):
        # 0 would be the simulator's "as fast as possible" without lockstep: it free-runs ahead
        # of the controller, and the robot leaves the course (issue 17 §6).
        msg = (
            f'--rate: must be a finite real-time factor > 0 (1 = real time; without --rate the '
            f'run is in lockstep, as fast as the processes allow), got {args.rate!r}'
        )
        raise InputError(msg)
    check_geofence_argument(args)
    for option, value, low, low_ok in (
        ('--delay', args.delay, 0.0, True),
        ('--timeout', args.timeout, 0.0, False),
    ):
        if value is not None and not (
            math.isfinite(value) and (value >= low if low_ok else value > low)
        ):
            relation = '>=' if low_ok else '>'
            msg = f'{option}: must be a finite number {relation} {low:g}, got {value!r}'
            raise InputError(msg)
    resolve_speed(args.speed, course=load_course(args.course))
    if args.domain_id is not None and not 0 <= args.domain_id <= MAX_DOMAIN_ID:
        msg = f'--domain-id: must be in [0, {MAX_DOMAIN_ID}], got {args.domain_id}'
        raise InputError(msg)
    if args.out is not None:
        check_output_dir(args.out, '--out', result=True, force=args.force)
    start_pose_argument(args)
    for choice in law_choices_from_args(args):
        # The complete record and a law object: a bad file (.fis) exits 2 before any process.
        make_law(choice.record())
    if args.vehicle_config is not None:
        from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415 - checks the file up front

        make_vehicle(args.model, config_path=args.vehicle_config)


def closed_loop_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav closed-loop`` for each law, then print (and plot) the scores."""
    from hrbr_fuzzy_nav.closed_loop import run_closed_loop  # noqa: PLC0415 - keeps --help fast

    check_arguments(args)
    args.course_frame = course_frame_argument(args)
    if args.plot is not None:
        check_output_file(args.plot, '--plot')
    choices = {choice.law: choice for choice in law_choices_from_args(args)}
    laws: list[str] = list(choices)
    out = args.out
    if out is None:
        stamp = datetime.datetime.now(tz=datetime.timezone.utc).strftime('%Y%m%dT%H%M%S')
        out = Path('runs') / f'{Path(args.course).stem}_{"_".join(laws)}_{stamp}'
    results = []
    for law in laws:
        result = run_closed_loop(
            course=args.course,
            law=law,
            out_dir=out if len(laws) == 1 else out / law,
            model=args.model,
            lockstep=args.rate is None,
            real_time_factor=0.0 if args.rate is None else args.rate,
            domain_id=args.domain_id,
            speed_mps=args.speed,
            law_values=choices[law].values,
            law_params_file=choices[law].params_file,
            delay_s=args.delay,
            vehicle_config=args.vehicle_config,
            timeout_s=args.timeout,
            plot=args.plot is not None,
            log=None if args.json else sys.stderr,
            replace=args.force,
            course_frame=args.course_frame,
            start_pose=start_pose_argument(args),
            extra_parameters={
                'hrbr_controller': {'max_cross_track_error': float(args.max_cross_track_error)}
            },
        )
        results.append(result)
        if args.json:
            payload = {
                **result.score,
                'bag_path': str(result.bag_path),
                'exit_codes': dict(result.exit_codes),
                'wall_time_s': result.wall_time_s,
                'model': args.model,
            }
            print(json.dumps(payload, sort_keys=True, default=str))
    if args.plot is not None:
        _plot(args.course, results, args.plot, model=args.model, course_frame=args.course_frame)
    if not args.json:
        print(format_closed_loop_table(args.course, args.model, results))
        if args.plot is not None:
            print(f'plot: {args.plot}')
    return 0


def format_closed_loop_table(course: str, model: str, results: Sequence[ClosedLoopResult]) -> str:
    """Each law's paper metrics, with the paper's simulated numbers when the course is its own."""
    name = Path(course).stem
    paper = TABLE_10.get((COURSE_NUMBERS[name], 'sim')) if name in COURSE_NUMBERS else None
    lines = [
        f'course {name}, {model} model, simulator + controller + evaluator as 3 processes',
        f'{"law":14s} {"done":5s} {"RMSE m":>8s} {"max m":>8s} {"CCT s":>8s}'
        + ('   paper sim RMSE / max / CCT' if paper else ''),
    ]
    for r in results:
        s = r.score
        law = str(s.get('law'))
        done = 'abort' if s.get('aborted') else 'yes' if s.get('completed') else 'no'
        row = (
            f'{law:14s} {done:5s} '
            f'{_number(s.get("rmse_m"))} {_number(s.get("max_error_m"))} {_number(s.get("cct_s"))}'
        )
        if paper and law in paper:
            p = paper[law]
            row += f'   {p.rmse_m:.4f} / {p.max_error_m:.4f} / {p.cct_s}'
        lines.append(row)
    lines.extend(
        f'  {r.score.get("law")} aborted: {r.score.get("abort_reason") or "aborted"}'
        for r in results
        if r.score.get('aborted')
    )
    lines.extend(f'  bag {r.bag_path} ({r.wall_time_s:.1f} s wall)' for r in results)
    return '\n'.join(lines)


def _number(value: object) -> str:
    return f'{value:8.4f}' if isinstance(value, float) else f'{value!s:>8s}'


def _plot(
    course: str,
    results: Sequence[ClosedLoopResult],
    out_path: Path,
    *,
    model: str,
    course_frame: str | None,
) -> None:
    """Draw every law's run over the course placed as the evaluator scored it."""
    from hrbr_fuzzy_nav.evaluation.bag_plot import plot_run  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.evaluation.bag_score import resolve_placement  # noqa: PLC0415 - idem
    from hrbr_fuzzy_nav.geometry.placement import place_course  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.plotting import plot_runs  # noqa: PLC0415 - keeps --help fast

    bags = [read_bag(r.bag_path) for r in results]
    loaded = load_course(course)
    # Every law starts from the same pose, so their bags record the same placement.
    loaded = place_course(loaded, resolve_placement(bags[0], loaded, course_frame))
    runs = [
        plot_run(
            bag,
            label=f'{r.score.get("law")} (RMSE {_number(r.score.get("rmse_m")).strip()} m)',
        )
        for bag, r in zip(bags, results, strict=True)
    ]
    out_path.parent.mkdir(parents=True, exist_ok=True)
    laws = ', '.join(str(r.score.get('law')) for r in results)
    title = f'{loaded.name}: {laws} ({model} model, 3 processes over DDS)'
    plot_runs(loaded, runs, out_path, title=title)
