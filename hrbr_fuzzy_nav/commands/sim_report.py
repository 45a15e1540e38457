"""``hrbr-nav sim report``: write ``docs/sim_to_real.md`` from the real runs and the presets.

This module computes (the predictions, the leave-one-run-out fits, the figure); the page itself
is :mod:`hrbr_fuzzy_nav.reports.sim_to_real`.

One command regenerates the whole page: every model (the default dynamic and kinematic models,
the two presets, the paper's simulation from :mod:`hrbr_fuzzy_nav.paper`) predicts the real runs
of the manifest (:func:`hrbr_fuzzy_nav.calibration.validate.compare_run`), the fitted values with
their uncertainties are read from the presets' ``calibration`` records, the kinematic model is
refitted leaving each run out in turn and predicts the run left out, and one figure shows the
paths and e(s).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import yaml

from hrbr_fuzzy_nav.errors import InputError

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.calibration.fit import FittedValue
    from hrbr_fuzzy_nav.calibration.runs import RealRun
    from hrbr_fuzzy_nav.calibration.validate import Comparison, VehicleParams

__all__ = ['register', 'report_command']

DEFAULT_RUNS = Path('config/real_runs_course_c.yaml')
DEFAULT_KINEMATIC = Path('config/kinematic_real.yaml')
DEFAULT_DYNAMIC = Path('config/jackal_real.yaml')


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``sim report`` to the ``hrbr-nav sim`` parser."""
    parser = commands.add_parser(
        'report',
        help='write docs/sim_to_real.md: every model against the real runs',
        description=(
            'Predict the manifest runs with the default models and the presets, read the '
            'fitted values, refit leaving each run out, and write the Markdown page and figure.'
        ),
    )
    parser.add_argument('--runs', type=Path, default=DEFAULT_RUNS, metavar='RUNS.yaml')
    parser.add_argument('--kinematic-preset', type=Path, default=DEFAULT_KINEMATIC)
    parser.add_argument('--dynamic-preset', type=Path, default=DEFAULT_DYNAMIC)
    parser.add_argument('--docs', type=Path, default=Path('docs/sim_to_real.md'))
    parser.add_argument(
        '--figure',
        type=Path,
        default=Path('docs/figures/sim_to_real.png'),
        help='the figure (linked from the page relative to it)',
    )
    parser.add_argument(
        '--loo-evaluations',
        type=int,
        default=20,
        help='evaluation budget of each leave-one-run-out kinematic fit',
    )
    parser.add_argument(
        '--no-dynamic-loo',
        action='store_true',
        help='skip the leave-one-run-out fits of the dynamic model (minutes)',
    )
    parser.add_argument(
        '--dynamic-loo-evaluations',
        type=int,
        default=4,
        help='evaluation budget of each leave-one-run-out dynamic fit (from the dynamic preset)',
    )
    parser.set_defaults(handler=report_command)


def _calibration(path: Path) -> dict[str, object]:
    try:
        data = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, yaml.YAMLError) as err:
        msg = f'{path}: calibration: cannot read the preset: {err}'
        raise InputError(msg) from None
    record = data.get('calibration') if isinstance(data, dict) else None
    if not isinstance(record, dict):
        msg = f'{path}: calibration: missing (not a preset written by sim calibrate)'
        raise InputError(msg)
    return record


def _paper_rows(runs: tuple[RealRun, ...]) -> list[dict[str, float | str | bool]]:
    from dataclasses import asdict  # noqa: PLC0415 - keeps --help fast

    from hrbr_fuzzy_nav.calibration.validate import prediction_row  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.paper import COURSE_NUMBERS, TABLE_10  # noqa: PLC0415 - keeps --help fast

    rows: list[dict[str, float | str | bool]] = []
    for run in runs:
        number = COURSE_NUMBERS.get(run.course.name)
        if number is None:
            continue
        paper = TABLE_10[number, 'sim'][run.law]
        rows.append(
            prediction_row(
                "paper's simulation (Table 10)",
                run.name,
                run.law,
                asdict(paper),
                run.score.to_dict(),
            )
        )
    return rows


def report_command(args: argparse.Namespace) -> int:
    """Run ``hrbr-nav sim report``."""
    from hrbr_fuzzy_nav.calibration.figures import plot_comparisons  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.calibration.fit import leave_one_out  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.calibration.runs import load_runs  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.calibration.validate import compare_run, comparison_table  # noqa: PLC0415 - keeps --help fast
    from hrbr_fuzzy_nav.commands.outputs import (  # noqa: PLC0415 - keeps --help fast
        check_output_file,
        make_parents,
    )
    from hrbr_fuzzy_nav.reports.sim_to_real import PageSources, page  # noqa: PLC0415 - keeps --help fast
    from sim_jackal.dynamic.params import JackalParams, load_jackal_params  # noqa: PLC0415 - keeps --help fast
    from sim_jackal.kinematic import KinematicJackal  # noqa: PLC0415 - keeps --help fast
    from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415 - keeps --help fast

    check_output_file(args.docs, '--docs')
    check_output_file(args.figure, '--figure')
    kin_record = _calibration(args.kinematic_preset)
    dyn_record = _calibration(args.dynamic_preset)
    runs = load_runs(args.runs)
    kin_default = make_vehicle('kinematic')
    kin_preset = make_vehicle('kinematic', config_path=args.kinematic_preset)
    assert isinstance(kin_default, KinematicJackal)  # noqa: S101
    assert isinstance(kin_preset, KinematicJackal)  # noqa: S101
    models = (
        ('dynamic, default (config/jackal.yaml)', JackalParams()),
        ('kinematic, default (config/kinematic.yaml)', kin_default.params),
        ('dynamic preset (config/jackal_real.yaml)', load_jackal_params(args.dynamic_preset)),
        ('kinematic preset (config/kinematic_real.yaml)', kin_preset.params),
    )
    comparisons: list[Comparison] = []
    for label, params in models:
        comparisons.extend(compare_run(run, params, label=label) for run in runs)
    rows = [c.metrics() for c in comparisons] + _paper_rows(runs)
    loo: list[tuple[str, Comparison, dict[str, FittedValue]]] = []
    dyn_preset = load_jackal_params(args.dynamic_preset)
    plans: list[tuple[Literal['kinematic', 'dynamic'], VehicleParams, int]] = [
        ('kinematic', kin_preset.params, args.loo_evaluations)
    ]
    if not args.no_dynamic_loo:
        plans.append(('dynamic', dyn_preset, args.dynamic_loo_evaluations))
    for model, start, budget in plans if len(runs) > 1 else []:
        for fit, prediction in leave_one_out(
            runs, model=model, start=start, global_stage=False, max_evaluations=budget
        ):
            names = ', '.join(fit.run_names)
            loo.append((names, prediction, {v.parameter.name: v for v in fit.values}))
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    shown = [
        c for c in comparisons if 'preset' in c.model_label or 'dynamic, default' in c.model_label
    ]
    plot_comparisons(shown, args.figure, title='Course C: real Jackal runs and the models')
    sources = PageSources(
        runs=args.runs,
        docs=args.docs,
        figure=args.figure,
        kinematic_preset=args.kinematic_preset,
        loo_evaluations=args.loo_evaluations,
        dynamic_loo_evaluations=args.dynamic_loo_evaluations,
    )
    text = page(
        sources,
        runs=runs,
        rows=rows,
        kin_record=kin_record,
        dyn_record=dyn_record,
        loo=loo,
        comparisons=comparisons,
    )
    make_parents(args.docs).write_text(text, encoding='utf-8')
    print(comparison_table(rows, markdown=False))
    print(f'wrote {args.docs} and {args.figure}')
    return 0
