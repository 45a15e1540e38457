"""``hrbr-nav closed-loop``: simulator, controller and evaluator as three OS processes."""

from __future__ import annotations

import argparse
import datetime
import json
import math
from pathlib import Path
import sys

from hrbr_fuzzy_nav.commands.outputs import check_output_dir
from hrbr_fuzzy_nav.errors import InputError, ParamError
from hrbr_fuzzy_nav.params import LAW_NAMES

__all__ = ['check_arguments', 'register']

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
    parser.add_argument('--course', default='course2_c', help='shipped course name or path')
    parser.add_argument('--law', choices=LAW_NAMES, default='hrbr_fuzzy')
    parser.add_argument('--model', choices=('dynamic', 'kinematic'), default='dynamic')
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
        help='free-running at real-time factor R instead of lockstep',
    )
    parser.add_argument('--speed', type=float, default=2.0, help='linear velocity [m/s]')
    parser.add_argument(
        '--delay',
        type=float,
        default=None,
        help='command delay [s] (default: the vehicle config, 0.075)',
    )
    parser.add_argument(
        '--out',
        type=Path,
        default=None,
        help='new folder for the bag and logs (default runs/<course>_<law>_<t>)',
    )
    parser.add_argument('--domain-id', type=int, default=None, help='ROS_DOMAIN_ID to use')
    parser.add_argument('--plot', action='store_true', help='evaluator writes score.png')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--timeout', type=float, default=1800.0, help='wall-clock limit [s]')
    parser.set_defaults(handler=closed_loop_command)


def check_arguments(args: argparse.Namespace) -> None:
    """Check the options before any process starts, so bad input exits 2 at once.

    Raises:
        InputError: a number out of range, an unloadable course, or an ``--out`` that is not
            a folder; the message names the option.
    """
    from hrbr_fuzzy_nav.control.settings import ControllerSettings  # noqa: PLC0415
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415

    for option, value, low, low_ok in (
        ('--speed', args.speed, 0.0, False),
        ('--rate', args.rate, 0.0, True),
        ('--delay', args.delay, 0.0, True),
        ('--timeout', args.timeout, 0.0, False),
    ):
        if value is not None and not (
            math.isfinite(value) and (value >= low if low_ok else value > low)
        ):
            relation = '>=' if low_ok else '>'
            msg = f'{option}: must be a finite number {relation} {low:g}, got {value!r}'
            raise InputError(msg)
    try:
        ControllerSettings().with_values({'linear_velocity': args.speed})
    except ParamError as err:
        msg = f'--speed: {err}'
        raise ParamError(msg) from None
    if args.domain_id is not None and not 0 <= args.domain_id <= MAX_DOMAIN_ID:
        msg = f'--domain-id: must be in [0, {MAX_DOMAIN_ID}], got {args.domain_id}'
        raise InputError(msg)
    if args.out is not None:
        check_output_dir(args.out, '--out')
    load_course(args.course)


def closed_loop_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav closed-loop``."""
    from hrbr_fuzzy_nav.closed_loop import run_closed_loop  # noqa: PLC0415

    check_arguments(args)
    out = args.out
    if out is None:
        stamp = datetime.datetime.now(tz=datetime.timezone.utc).strftime('%Y%m%dT%H%M%S')
        out = Path('runs') / f'{Path(args.course).stem}_{args.law}_{stamp}'
    result = run_closed_loop(
        course=args.course,
        law=args.law,
        out_dir=out,
        model=args.model,
        lockstep=args.rate is None,
        real_time_factor=0.0 if args.rate is None else args.rate,
        domain_id=args.domain_id,
        speed_mps=args.speed,
        delay_s=args.delay,
        timeout_s=args.timeout,
        plot=args.plot,
        log=None if args.json else sys.stderr,
    )
    payload = {
        **result.score,
        'bag_path': str(result.bag_path),
        'exit_codes': dict(result.exit_codes),
        'wall_time_s': result.wall_time_s,
        'model': args.model,
    }
    if args.json:
        print(json.dumps(payload, sort_keys=True, default=str))
        return 0
    s = result.score
    print(f'course {s.get("course")}  law {s.get("law")}  model {args.model}  (3 processes)')
    for key in ('completed', 'rmse_m', 'max_error_m', 'cct_s', 'completion_time_s'):
        print(f'  {key:20s} {s.get(key)}')
    print(f'  bag                  {result.bag_path}')
    print(f'  wall time            {result.wall_time_s:.1f} s')
    return 0
