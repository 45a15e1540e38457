"""``hrbr-nav sim calibrate|validate|report``: fit the vehicle models (issue 3 §1, issue 10).

``sim calibrate`` without ``--from-runs`` fits the kinematic model to the dynamic one or to a
bag (step commands). ``sim calibrate --from-runs RUNS.yaml --model M`` fits model M closed loop to
real runs (:mod:`hrbr_fuzzy_nav.calibration.fit`) and writes a preset; ``sim validate`` predicts
real runs with a vehicle config and prints predicted vs real; ``sim report`` writes
``docs/sim_to_real.md`` (:mod:`hrbr_fuzzy_nav.commands.sim_report`).

For the step fit it prints the fitted parameters and the RMS residuals before (the starting
parameters: the built-in :class:`~sim_jackal.kinematic.KinematicParams` defaults, or
``--initial``) and after, and writes a kinematic config file that
:func:`sim_jackal.vehicles.make_vehicle` loads. It never
overwrites a file without ``--force``. Bad input (a missing or unusable bag, a bad config, an
existing output file) exits 2.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import shlex
import sys
from typing import TYPE_CHECKING, Literal

import yaml

from hrbr_fuzzy_nav.commands.outputs import add_force_argument, check_output_file, make_parents
from hrbr_fuzzy_nav.errors import InputError
from sim_jackal.vehicles import check_config_model, default_config_path, make_vehicle

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.calibration.fit import ClosedLoopFit
    from hrbr_fuzzy_nav.calibration.protocol import CalibrationResult
    from hrbr_fuzzy_nav.calibration.validate import VehicleParams

__all__ = [
    'calibrate_command',
    'calibrate_runs_command',
    'format_calibration',
    'format_fit',
    'register',
    'validate_command',
]

DEFAULT_OUTPUT = Path('config/kinematic_calibrated.yaml')


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sim`` (with ``sim calibrate``) to the ``hrbr-nav`` parser."""
    parser = subparsers.add_parser(
        'sim',
        help='simulator tools: calibrate a model (to the dynamic model or to real runs), '
        'validate it against real runs, regenerate docs/sim_to_real.md',
        description='Tools for the sim_jackal vehicle models.',
    )
    commands = parser.add_subparsers(dest='sim_command', required=True, metavar='SIM_COMMAND')
    _add_calibrate_parser(commands)
    _add_validate_parser(commands)
    from hrbr_fuzzy_nav.commands import sim_report  # noqa: PLC0415 - its own module

    sim_report.register(commands)


def _add_calibrate_parser(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sim calibrate``: the step fit's options, then those of ``--from-runs``."""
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
    add_force_argument(calibrate, 'an existing -o preset')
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
        help='config to start the fit from: a kinematic config for the step fit (its limits '
        'and dt_s are kept); with --from-runs a config of --model, or for --model dynamic '
        'also a kinematic preset (default: built-in defaults / the shipped config)',
    )
    _add_runs_fit_arguments(calibrate)
    calibrate.add_argument('--json', action='store_true', help='print one JSON object')
    calibrate.set_defaults(handler=calibrate_command)


def _add_runs_fit_arguments(calibrate: argparse.ArgumentParser) -> None:
    """Add ``--from-runs`` and the options of the closed-loop fit to real runs."""
    calibrate.add_argument(
        '--from-runs',
        type=Path,
        default=None,
        metavar='RUNS.yaml',
        help='fit --model closed loop to the real runs of this manifest (docs/sim_to_real.md)',
    )
    calibrate.add_argument(
        '--model',
        choices=('kinematic', 'dynamic'),
        default=None,
        help='with --from-runs: the model to fit (default kinematic)',
    )
    calibrate.add_argument(
        '--max-evaluations',
        type=int,
        default=None,
        help='with --from-runs: evaluation budget of the local stage (default 30)',
    )
    calibrate.add_argument(
        '--no-global',
        action='store_true',
        help='with --from-runs: skip the differential-evolution stage (start from --initial)',
    )


def _add_validate_parser(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sim validate``: predict the real runs of a manifest with a vehicle model."""
    validate = commands.add_parser(
        'validate',
        help='predict real runs with a vehicle model and compare',
        description=(
            'For each run of the manifest, drive the same law on the same course with the '
            'model (closed loop, starting where the real run started) and print predicted vs '
            'real RMSE, max error and CCT with ratios, and the RMS distance between the paths.'
        ),
    )
    validate.add_argument('--runs', type=Path, required=True, metavar='RUNS.yaml')
    validate.add_argument(
        '--model',
        choices=('kinematic', 'dynamic'),
        default='kinematic',
        help='vehicle model (default kinematic)',
    )
    validate.add_argument(
        '--vehicle-config',
        type=Path,
        default=None,
        help='vehicle config or preset (default: the shipped one for the model)',
    )
    validate.add_argument('--json', action='store_true', help='print one JSON object per run')
    validate.add_argument(
        '--plot',
        type=Path,
        default=None,
        help='PNG: real and simulated paths over the course, and e against distance',
    )
    validate.set_defaults(handler=validate_command)


def format_calibration(result: CalibrationResult) -> str:
    """Format the fitted parameters and the residuals before/after as aligned text lines."""
    from hrbr_fuzzy_nav.calibration.protocol import FIT_FIELDS  # noqa: PLC0415 - scipy: heavy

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
    from hrbr_fuzzy_nav.calibration import protocol as calibrate  # noqa: PLC0415 - scipy: heavy
    from sim_jackal.kinematic import KinematicParams  # noqa: PLC0415 - keeps --help fast

    if args.from_runs is not None:
        return calibrate_runs_command(args)
    if args.model is not None or args.max_evaluations is not None or args.no_global:
        msg = '--model: --model, --max-evaluations and --no-global apply to --from-runs'
        raise InputError(msg)
    output: Path = args.output
    _check_output(output, force=args.force)
    initial = KinematicParams()
    if args.initial is not None:
        from sim_jackal.kinematic import KinematicJackal  # noqa: PLC0415 - keeps --help fast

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
        name = 'quick' if args.quick else 'full'
        result = calibrate.calibrate_dynamic(
            make_vehicle('dynamic', config_path=args.vehicle_config),
            protocol=calibrate.PROTOCOLS[name],
            protocol_name=name,
            initial=initial,
        )
    _write(output, calibrate.kinematic_config_text(result), force=args.force)
    if args.json:
        print(json.dumps({**result.to_dict(), 'output': str(output)}, sort_keys=True))
    else:
        print(format_calibration(result))
        print(f'wrote {output}')
    return 0


def _check_output(output: Path, *, force: bool) -> None:
    """A preset is a result: kept unless --force (:mod:`hrbr_fuzzy_nav.commands.outputs`)."""
    check_output_file(output, '-o', result=True, force=force)


def _write(output: Path, text: str, *, force: bool) -> None:
    try:
        with make_parents(output).open('w' if force else 'x', encoding='utf-8') as stream:
            stream.write(text)
    except FileExistsError:
        msg = f'{output}: -o: exists already (give --force to replace it)'
        raise InputError(msg) from None
    except OSError as err:
        msg = f'{output}: cannot write: {err}'
        raise InputError(msg) from None


def format_fit(fit: ClosedLoopFit) -> str:
    """The fitted values ± 1σ, bounds and residuals of a closed-loop fit, as text lines."""
    lines = [
        f'{fit.model} model fitted closed loop to {", ".join(fit.run_names)} '
        f'({fit.evaluations} closed-loop evaluations, {fit.wall_time_s:.0f} s)',
        f'  time base: {fit.time_base}',
        f'  {"parameter":22s} {"value":>9s} {"± 1σ":>8s}  bounds',
    ]
    for item in fit.values:
        p = item.parameter
        lines.append(
            f'  {p.name:22s} {item.value:9.4f} {item.sigma:8.4f}  '
            f'[{p.lower:g}, {p.upper:g}] {p.unit}'
        )
    for name, res in fit.residuals().items():
        lines.append(
            f'  residual {name}: e(s) RMS {res["profile_rms_m"]:.4f} m, path length '
            f'{100.0 * res["path_length_error"]:+.3f} %'
        )
    return '\n'.join(lines)


def calibrate_runs_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav sim calibrate --from-runs RUNS.yaml --model M -o OUT.yaml``."""
    from hrbr_fuzzy_nav.calibration.fit import fit_runs  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.calibration.presets import preset_text  # noqa: PLC0415 - scipy: heavy
    from hrbr_fuzzy_nav.calibration.runs import load_runs  # noqa: PLC0415 - keeps --help fast

    if args.quick or args.from_bag is not None:
        msg = '--from-runs: --quick and --from-bag apply to the step fit, not to --from-runs'
        raise InputError(msg)
    if args.max_evaluations is not None and args.max_evaluations < 1:
        msg = f'--max-evaluations: must be >= 1, got {args.max_evaluations}'
        raise InputError(msg)
    model: Literal['kinematic', 'dynamic'] = 'dynamic' if args.model == 'dynamic' else 'kinematic'
    output: Path = args.output
    if output == DEFAULT_OUTPUT:
        msg = '-o: give the preset file to write (e.g. -o config/kinematic_real.yaml)'
        raise InputError(msg)
    _check_output(output, force=args.force)
    runs = load_runs(args.from_runs)
    start = None
    if args.initial is not None:
        start = _load_initial(model, args.initial)
    elif args.vehicle_config is not None:
        start = _load_params(model, args.vehicle_config)
    for run in runs:
        print(run.describe(), file=sys.stderr)
    fit = fit_runs(
        runs,
        model=model,
        start=start,
        global_stage=False if args.no_global else None,
        max_evaluations=args.max_evaluations or 30,
    )
    command = 'hrbr-nav ' + shlex.join(['sim', 'calibrate', *_argv_tail(args)])
    bags = [os.path.normpath(run.entry.bag) for run in runs]
    text = preset_text(fit, command=command, runs=bags)
    _write(output, text, force=args.force)
    if args.json:
        print(json.dumps({**fit.to_dict(), 'output': str(output)}, sort_keys=True))
    else:
        print(format_fit(fit))
        print(f'wrote {output}')
    return 0


def _argv_tail(args: argparse.Namespace) -> list[str]:
    tail = ['--from-runs', str(args.from_runs), '--model', args.model or 'kinematic']
    tail += ['-o', str(args.output)]
    if args.max_evaluations is not None:
        tail += ['--max-evaluations', str(args.max_evaluations)]
    if args.no_global:
        tail.append('--no-global')
    if args.initial is not None:
        tail += ['--initial', str(args.initial)]
    return tail


def _load_initial(model: str, path: Path) -> VehicleParams:
    """The start of a fit: a config of the model, or for the dynamic model a kinematic preset."""
    if model == 'dynamic':
        try:
            data = yaml.safe_load(path.read_text(encoding='utf-8'))
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as err:
            msg = f'{path}: --initial: cannot read: {err}'
            raise InputError(msg) from None
        if isinstance(data, dict) and 'kinematic' in data:
            return _load_params('kinematic', path)
    return _load_params(model, path)


def _load_params(model: str, path: Path) -> VehicleParams:
    from sim_jackal.dynamic.params import load_jackal_params  # noqa: PLC0415 - keeps --help fast
    from sim_jackal.kinematic import KinematicJackal  # noqa: PLC0415 - keeps --help fast

    if model == 'dynamic':
        check_config_model(path, 'dynamic')
        return load_jackal_params(path)
    vehicle = make_vehicle('kinematic', config_path=path)
    assert isinstance(vehicle, KinematicJackal)  # noqa: S101 - make_vehicle's contract
    return vehicle.params


def validate_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav sim validate``."""
    from hrbr_fuzzy_nav.calibration.runs import load_runs  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.calibration.validate import (  # noqa: PLC0415 - keeps --help fast
        compare_run,
        comparison_table,
    )

    if args.plot is not None:
        check_output_file(args.plot, '--plot')
    config = args.vehicle_config or default_config_path(args.model)
    params = _load_params(args.model, config)
    runs = load_runs(args.runs)
    label = f'{args.model} ({Path(config).name})'
    comparisons = [compare_run(run, params, label=label) for run in runs]
    rows = [c.metrics() for c in comparisons]
    if args.json:
        for run, row in zip(runs, rows, strict=True):
            print(json.dumps({**row, 'kind_reason': run.kind_reason}, sort_keys=True))
    else:
        for run in runs:
            print(run.describe())
        print(comparison_table(rows, markdown=False))
    if args.plot is not None:
        from hrbr_fuzzy_nav.calibration.figures import (  # noqa: PLC0415 - keeps --help fast
            plot_comparisons,
        )

        plot_comparisons(comparisons, make_parents(args.plot), title=f'{label} vs the real runs')
        if not args.json:
            print(f'wrote {args.plot}')
    return 0
