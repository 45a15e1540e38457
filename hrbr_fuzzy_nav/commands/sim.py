"""``hrbr-nav sim calibrate``: fit the kinematic model to the dynamic one or to a bag (issue 3 §1).

Prints the fitted parameters and the RMS residuals before (the starting parameters: the
built-in :class:`~sim_jackal.kinematic.KinematicParams` defaults, or ``--initial``) and after,
and writes a kinematic config file that :func:`sim_jackal.vehicles.make_vehicle` loads. It never
overwrites a file without ``--force``. Bad input (a missing or unusable bag, a bad config, an
existing output file) exits 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import InputError

if TYPE_CHECKING:
    from sim_jackal.calibrate import CalibrationResult

__all__ = ['calibrate_command', 'format_calibration', 'register']

DEFAULT_OUTPUT = Path('config/kinematic_calibrated.yaml')


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sim`` (with ``sim calibrate``) to the ``hrbr-nav`` parser."""
    parser = subparsers.add_parser(
        'sim',
        help='simulator tools (calibrate the kinematic model)',
        description='Tools for the sim_jackal vehicle models.',
    )
    commands = parser.add_subparsers(dest='sim_command', required=True, metavar='SIM_COMMAND')
    calibrate = commands.add_parser(
        'calibrate',
        help='fit the kinematic model to the dynamic model or to a bag',
        description=(
            'Drive the dynamic model through (v, ω) steps (or read a bag of a real robot) and '
            'fit the kinematic model: delay, speed and turn gains and time constants. Prints '
            'the residuals before and after and writes a kinematic config file.'
        ),
    )
    calibrate.add_argument(
        '--from-bag',
        type=Path,
        default=None,
        metavar='BAG',
        help='fit to the odometry and commands of this bag instead of the dynamic model',
    )
    calibrate.add_argument('--odom-topic', default=None, help='odometry topic of the bag')
    calibrate.add_argument('--cmd-topic', default=None, help='command topic of the bag')
    calibrate.add_argument(
        '-o',
        '--output',
        type=Path,
        default=DEFAULT_OUTPUT,
        help=f'kinematic config file to write (default {DEFAULT_OUTPUT})',
    )
    calibrate.add_argument('--force', action='store_true', help='overwrite the output file')
    calibrate.add_argument(
        '--quick',
        action='store_true',
        help='the 5.2 s test protocol instead of the full 43 s one (dynamic model only)',
    )
    calibrate.add_argument(
        '--vehicle-config',
        type=Path,
        default=None,
        help='dynamic model config (default: the shipped config/jackal.yaml)',
    )
    calibrate.add_argument(
        '--initial',
        type=Path,
        default=None,
        help='kinematic config to start from; its limits and dt_s are kept (default: built-in '
        'defaults)',
    )
    calibrate.add_argument('--json', action='store_true', help='print one JSON object')
    calibrate.set_defaults(handler=calibrate_command)


def format_calibration(result: CalibrationResult) -> str:
    """Format the fitted parameters and the residuals before/after as aligned text lines."""
    from sim_jackal.calibrate import FIT_FIELDS  # noqa: PLC0415 - lazy import

    lines = [f'calibrated against the {result.source}, {result.n_samples} samples']
    lines.append(f'  {"parameter":24s} {"initial":>10s} {"fitted":>10s}')
    for name in FIT_FIELDS:
        before = getattr(result.initial_params, name)
        after = getattr(result.params, name)
        lines.append(f'  {name:24s} {before:10.4f} {after:10.4f}')
    lines.append(
        f'  {"RMS residual v [m/s]":24s} {result.initial_rms_v_mps:10.4f} {result.rms_v_mps:10.4f}'
    )
    lines.append(
        f'  {"RMS residual ω [rad/s]":24s} {result.initial_rms_omega_radps:10.4f} '
        f'{result.rms_omega_radps:10.4f}'
    )
    return '\n'.join(lines)


def calibrate_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav sim calibrate``."""
    from sim_jackal import calibrate  # noqa: PLC0415 - lazy import
    from sim_jackal.kinematic import KinematicParams  # noqa: PLC0415

    output: Path = args.output
    if output.exists() and not args.force:
        msg = f'{output}: exists already; give --force to overwrite it'
        raise InputError(msg)
    if not output.parent.is_dir():
        msg = f'{output}: directory {output.parent} does not exist (choose another -o)'
        raise InputError(msg)
    initial = KinematicParams()
    if args.initial is not None:
        from sim_jackal.kinematic import KinematicJackal  # noqa: PLC0415
        from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415

        vehicle = make_vehicle('kinematic', config_path=args.initial)
        if isinstance(vehicle, KinematicJackal):
            initial = vehicle.params
    if args.from_bag is not None:
        if args.quick or args.vehicle_config is not None:
            option = '--quick' if args.quick else '--vehicle-config'
            msg = f'{option}: applies to the dynamic model, not to --from-bag'
            raise InputError(msg)
        result = calibrate.calibrate_from_bag(
            args.from_bag, odom_topic=args.odom_topic, cmd_topic=args.cmd_topic, initial=initial
        )
    else:
        from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415

        name = 'quick' if args.quick else 'full'
        result = calibrate.calibrate_dynamic(
            make_vehicle('dynamic', config_path=args.vehicle_config),
            protocol=calibrate.PROTOCOLS[name],
            protocol_name=name,
            initial=initial,
        )
    text = calibrate.kinematic_config_text(result)
    try:
        with output.open('w' if args.force else 'x', encoding='utf-8') as stream:
            stream.write(text)
    except FileExistsError:
        msg = f'{output}: exists already; give --force to overwrite it'
        raise InputError(msg) from None
    except OSError as err:
        msg = f'{output}: cannot write: {err}'
        raise InputError(msg) from None
    if args.json:
        print(json.dumps({**result.to_dict(), 'output': str(output)}, sort_keys=True))
    else:
        print(format_calibration(result))
        print(f'wrote {output}')
    return 0
