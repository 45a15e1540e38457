"""The comparison's tables: the ``table.json`` document and its Markdown twin ``table.md``.

:func:`build_table` assembles the JSON document (schema :data:`TABLE_SCHEMA`) from the jobs
and their results; :func:`format_table_md` formats it. The percent change is the paper's
Table 11 definition, 100 · (fuzzy − pure pursuit) / pure pursuit, applied to RMSE, max error
and CCT (PAPER.md §7); the paper's own numbers come from :mod:`hrbr_fuzzy_nav.paper`. The
``robot`` rows put the paper's simulation, the default model and the calibrated kinematic preset
(variant :data:`ROBOT_PRESET_VARIANT`) beside the real Jackal's Table 10 numbers, in the table of
``hrbr-nav sim validate`` (:mod:`hrbr_fuzzy_nav.calibration.validate`).
"""

from __future__ import annotations

from dataclasses import asdict
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav import __version__
from hrbr_fuzzy_nav.comparison.plan import (
    BASELINE_LAW,
    FUZZY_LAW,
    K_SWEEP_COURSE,
    LOOKAHEAD_SWEEP_COURSE,
    STEP_COURSE,
    VARIANTS,
    CompareSettings,
    Job,
    effective_delay_s,
)
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.paper import (
    COURSE_NUMBERS,
    LOOKAHEAD_SWEEP_SQRT_MSE_M,
    METRIC_NAMES,
    TABLE_10,
    TABLE_11,
    paper_percent_change,
    percent_change,
)
from hrbr_fuzzy_nav.params import resolve_speed

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from hrbr_fuzzy_nav.metrics import Score
    from hrbr_fuzzy_nav.runner import RunResult

__all__ = [
    'METRIC_LABELS',
    'ROBOT_PRESET_VARIANT',
    'TABLE_SCHEMA',
    'as_float',
    'build_table',
    'fis_label',
    'format_percent',
    'format_table_md',
    'format_value',
    'percent_changes',
]

TABLE_SCHEMA = 'hrbr_fuzzy_nav.compare/1'
"""The ``schema`` value of ``table.json``; bumped when a key changes meaning."""

ROBOT_PRESET_VARIANT = 'kinematic_real'
"""The variant whose runs stand beside the robot in ``robot`` (the calibrated preset)."""


def percent_changes(
    baseline: Mapping[str, float | int | bool | None],
    value: Mapping[str, float | int | bool | None],
) -> dict[str, float | None]:
    """Return the paper's percent change of each metric from ``baseline`` to ``value``.

    Args:
        baseline: the pure pursuit metrics (``Score.to_dict()`` keys).
        value: the fuzzy law's metrics.

    Returns:
        :data:`~hrbr_fuzzy_nav.paper.METRIC_NAMES` → 100 · (value − baseline) / baseline [%],
        None where either number is missing or the baseline is 0.
    """
    changes: dict[str, float | None] = {}
    for metric in METRIC_NAMES:
        old, new = baseline.get(metric), value.get(metric)
        if not isinstance(old, float | int) or not isinstance(new, float | int):
            changes[metric] = None
            continue
        change = percent_change(float(old), float(new))
        changes[metric] = None if math.isnan(change) else change
    return changes


def _sign(value: float | None) -> int | None:
    if value is None:
        return None
    return int(np.sign(value))


def _rescore_run_up(result: RunResult, job: Job) -> Score:
    """Score a rolling-start run on the original course, from the first waypoint on."""
    from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory, score  # noqa: PLC0415 - keeps --help fast (compare's parser loads this package)

    course = load_course(job.course)
    past = np.flatnonzero(result.column('segment') >= 1.0)
    first = int(past[0]) if past.size else 0
    speed_mps = resolve_speed(job.spec.speed_mps, course=course)
    return score(
        Trajectory(
            t_s=result.column('t_s')[first:],
            x_m=result.column('x_m')[first:],
            y_m=result.column('y_m')[first:],
            yaw_rad=result.column('yaw_rad')[first:],
        ),
        course.waypoints,
        speed_mps=speed_mps,
        commands=CommandLog(
            t_s=result.column('t_s')[first:],
            linear_vel=result.column('v_cmd')[first:],
            angular_vel=result.column('omega_cmd')[first:],
        ),
        max_angular_velocity=float(job.spec.law_value('max_angular_velocity')),
        far_point_k=float(job.spec.law_value('far_point_k')),
    )


def _run_record(job: Job, result: RunResult) -> dict[str, object]:
    score = _rescore_run_up(result, job) if job.run_up_m > 0.0 else result.score
    return {
        'course': job.course,
        'law': job.spec.law,
        'model': job.spec.model,
        'control_rate_hz': job.spec.control_rate_hz,
        'delay_s': job.spec.delay_s,
        'max_angular_velocity': job.spec.law_value('max_angular_velocity'),
        'lookahead_distance': job.spec.law_value('lookahead_distance'),
        'far_point_k': job.spec.law_value('far_point_k'),
        'metrics': score.to_dict(),
        'max_abs_omega_radps': float(np.max(np.abs(result.column('omega_cmd')))),
        'sim_time_s': result.sim_time_s,
        'wall_time_s': result.wall_time_s,
    }


def _paper_block(course: str) -> dict[str, object] | None:
    number = COURSE_NUMBERS.get(Path(course).stem)
    if number is None:
        return None
    rows = TABLE_10[number, 'sim']
    return {
        'course_number': number,
        'table_10_sim': {law: asdict(metrics) for law, metrics in rows.items()},
        'table_11_sim': dict(TABLE_11[number, 'sim']),
        'percent_change_from_table_10': {
            metric: paper_percent_change(number, 'sim', metric) for metric in METRIC_NAMES
        },
    }


def _comparison(
    records: Sequence[Mapping[str, object]], courses: Sequence[str]
) -> list[dict[str, object]]:
    """Percent change fuzzy vs pure pursuit per course, beside the paper's."""
    rows: list[dict[str, object]] = []
    for course in courses:
        by_law = {r['law']: r['metrics'] for r in records if r['course'] == course}
        baseline, fuzzy = by_law.get(BASELINE_LAW), by_law.get(FUZZY_LAW)
        if not isinstance(baseline, dict) or not isinstance(fuzzy, dict):
            continue
        ours = percent_changes(baseline, fuzzy)
        paper = _paper_block(course)
        row: dict[str, object] = {'course': course, 'percent_change': ours, 'paper': paper}
        if paper is not None:
            table_11 = paper['table_11_sim']
            assert isinstance(table_11, dict)  # noqa: S101 - built just above
            row['sign_agrees'] = {
                metric: (
                    None
                    if ours[metric] is None or table_11[metric] is None
                    else _sign(ours[metric]) == _sign(table_11[metric])
                )
                for metric in METRIC_NAMES
            }
        rows.append(row)
    return rows


def _robot_rows(
    settings: CompareSettings,
    main: Sequence[Mapping[str, object]],
    variant_records: Sequence[Mapping[str, object]],
) -> list[dict[str, float | str | bool]]:
    """The paper's simulation, this project's runs and the calibrated preset beside the robot.

    One row per prediction of a paper course × law that the robot drove (Table 10's
    experimental rows, PAPER.md §7), in the form of ``hrbr-nav sim validate``'s table
    (:func:`hrbr_fuzzy_nav.calibration.validate.prediction_row`): the paper's simulation, the
    default model, and the :data:`ROBOT_PRESET_VARIANT` runs when the variants were run;
    ``source`` says which (``paper``, ``default``, ``preset``) and ``run`` is the course.
    """
    from hrbr_fuzzy_nav.calibration.validate import prediction_row  # noqa: PLC0415 - keeps --help fast (compare's parser loads this package)

    preset = next(v for v in VARIANTS if v.name == ROBOT_PRESET_VARIANT)
    sources = (
        ('default', f'{settings.model}, default (this project)', main),
        (
            'preset',
            f'kinematic preset (config/{preset.vehicle_preset})',
            [r for r in variant_records if r['variant'] == preset.name],
        ),
    )
    rows: list[dict[str, float | str | bool]] = []
    for course in settings.courses:
        number = COURSE_NUMBERS.get(Path(course).stem)
        if number is None:
            continue
        for law in settings.laws:
            robot = TABLE_10[number, 'exp'].get(law)
            if robot is None:
                continue
            real = asdict(robot)
            paper = asdict(TABLE_10[number, 'sim'][law])
            label = "paper's simulation (Table 10)"
            rows.append({**prediction_row(label, course, law, paper, real), 'source': 'paper'})
            for source, label, records in sources:
                for record in records:
                    metrics = record['metrics']
                    if record['course'] == course and record['law'] == law:
                        assert isinstance(metrics, dict)  # noqa: S101 - built by _run_record
                        row = prediction_row(label, course, law, metrics, real)
                        rows.append({**row, 'source': source})
    return rows


def build_table(
    settings: CompareSettings,
    jobs: Sequence[Job],
    results: Sequence[RunResult],
    *,
    executor_name: str,
    wall_time_s: float,
) -> dict[str, object]:
    """Assemble the ``table.json`` document (schema :data:`TABLE_SCHEMA`).

    Args:
        settings: what was run.
        jobs: the jobs, as planned by :func:`plan_jobs`.
        results: their results, in the same order.
        executor_name: how the runs were executed (for the record).
        wall_time_s: wall time of all runs [s].

    Returns:
        A JSON-ready mapping: ``schema``, ``package_version``, ``settings``, ``executor``,
        ``wall_time_s``, ``runs``, ``comparison``, ``k_sweep``, ``lookahead_sweep``,
        ``step_runs``, ``variants`` (empty lists where not run), ``robot`` (the predictions
        beside the robot's Table 10 numbers, :func:`_robot_rows`).

    Raises:
        InputError: ``jobs`` and ``results`` differ in length.
    """
    if len(jobs) != len(results):
        msg = f'results: expected {len(jobs)} results, got {len(results)}'
        raise InputError(msg)
    records = [_run_record(job, result) for job, result in zip(jobs, results, strict=True)]
    groups: dict[str, list[dict[str, object]]] = {}
    for job, record in zip(jobs, records, strict=True):
        groups.setdefault(job.group, []).append({**record, 'variant': job.variant})
    main = groups.get('main', [])
    lookahead = [
        {
            **record,
            'sqrt_mse_m': _metric(record, 'rmse_m'),
            'paper_sqrt_mse_m': LOOKAHEAD_SWEEP_SQRT_MSE_M.get(
                as_float(record['lookahead_distance'])
            ),
        }
        for record in groups.get('lookahead_sweep', [])
    ]
    variants: list[dict[str, object]] = []
    for variant in VARIANTS:
        variant_records = [r for r in groups.get('variant', []) if r['variant'] == variant.name]
        if variant_records:
            variants.append(
                {
                    **asdict(variant),
                    'runs': variant_records,
                    'comparison': _comparison(variant_records, settings.courses),
                }
            )
    return {
        'schema': TABLE_SCHEMA,
        'package_version': __version__,
        'settings': {
            **asdict(settings),
            'courses': list(settings.courses),
            'laws': list(settings.laws),
            'delay_effective_s': effective_delay_s(settings),
            'fis_path': settings.fis_path,
            'fis_label': settings.fis_label,
        },
        'executor': executor_name,
        'wall_time_s': wall_time_s,
        'runs': main,
        'comparison': _comparison(main, settings.courses),
        'k_sweep': {'course': K_SWEEP_COURSE, 'runs': groups.get('k_sweep', [])},
        'lookahead_sweep': {'course': LOOKAHEAD_SWEEP_COURSE, 'runs': lookahead},
        'step_runs': {'course': STEP_COURSE, 'runs': groups.get('step', [])},
        'variants': variants,
        'robot': _robot_rows(settings, main, groups.get('variant', [])),
    }


def fis_label(settings: Mapping[str, object]) -> str:
    """Return which ``.fis`` the fuzzy runs used, from ``table.json``'s settings."""
    label = settings.get('fis_label')
    return label if isinstance(label, str) else 'the shipped controller'


def as_float(value: object) -> float:
    """Return ``value`` as a float, NaN if it is not a number (a JSON cell)."""
    return float(value) if isinstance(value, float | int) else math.nan


def _metric(record: Mapping[str, object], name: str) -> float:
    metrics = record['metrics']
    if not isinstance(metrics, dict):
        return math.nan
    return as_float(metrics.get(name))


# ---------------------------------------------------------------------------- Markdown


def format_value(value: object, digits: int = 4) -> str:
    """Format a table cell: ``—`` for missing or NaN, yes/no, floats to ``digits``."""
    if value is None:
        return '—'
    if isinstance(value, bool):
        return 'yes' if value else 'no'
    if isinstance(value, float):
        return '—' if math.isnan(value) else f'{value:.{digits}f}'
    return str(value)


def format_percent(value: object) -> str:
    """Format a percent change with its sign (``+1.0 %``), ``—`` if it is not a number."""
    if not isinstance(value, float | int) or isinstance(value, bool):
        return '—'
    return f'{float(value):+.1f} %'


def _markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(row) + ' |' for row in rows]
    return lines


def _runs_table(records: Sequence[Mapping[str, object]]) -> list[str]:
    rows = []
    for record in records:
        metrics = record['metrics']
        assert isinstance(metrics, dict)  # noqa: S101 - built by _run_record
        paper = _paper_block(str(record['course']))
        law = str(record['law'])
        cell = None
        if paper is not None:
            table = paper['table_10_sim']
            assert isinstance(table, dict)  # noqa: S101
            cell = table.get(law)
        rows.append(
            [
                str(record['course']),
                law,
                f'{format_value(metrics["rmse_m"])} '
                f'({format_value(cell["rmse_m"] if cell else None)})',
                f'{format_value(metrics["max_error_m"])} '
                f'({format_value(cell["max_error_m"] if cell else None)})',
                f'{format_value(metrics["cct_s"], 2)} '
                f'({format_value(cell["cct_s"] if cell else None, 2)})',
                format_value(metrics['completion_time_s'], 2),
                format_value(metrics['rmse_time_weighted_m']),
                format_value(metrics['rms_nearest_m']),
                format_value(metrics['max_nearest_m']),
                format_value(metrics['saturation_fraction'], 3),
                format_value(metrics['mean_abs_angular_accel_radps2'], 2),
                format_value(metrics['completed']),
            ]
        )
    return _markdown_table(
        [
            'course',
            'law',
            'RMSE m (paper)',
            'max error m (paper)',
            'CCT s (paper)',
            'completion s',
            'RMSE time-weighted m',
            'RMS nearest m',
            'max nearest m',
            'saturated',
            'mean abs dω/dt rad/s²',
            'completed',
        ],
        rows,
    )


METRIC_LABELS = {'rmse_m': 'RMSE', 'max_error_m': 'max error', 'cct_s': 'CCT'}


def _comparison_table(comparison: Sequence[Mapping[str, object]]) -> list[str]:
    rows = []
    for row in comparison:
        ours = row['percent_change']
        paper = row['paper']
        agrees = row.get('sign_agrees', {})
        assert isinstance(ours, dict)  # noqa: S101
        assert isinstance(agrees, dict)  # noqa: S101
        for metric in METRIC_NAMES:
            table_11 = recomputed = None
            if isinstance(paper, dict):
                t11, t10 = paper['table_11_sim'], paper['percent_change_from_table_10']
                assert isinstance(t11, dict)  # noqa: S101
                assert isinstance(t10, dict)  # noqa: S101
                table_11, recomputed = t11[metric], t10[metric]
            ratio = (
                format_value(ours[metric] / table_11, 2)
                if isinstance(ours[metric], float) and isinstance(table_11, float) and table_11
                else '—'
            )
            rows.append(
                [
                    str(row['course']),
                    METRIC_LABELS[metric],
                    format_percent(ours[metric]),
                    format_percent(table_11),
                    format_percent(recomputed),
                    format_value(agrees.get(metric)),
                    ratio,
                ]
            )
    return _markdown_table(
        [
            'course',
            'metric',
            'this project',
            'paper Table 11',
            'paper, from Table 10',
            'same sign',
            'size ratio (ours / paper)',
        ],
        rows,
    )


def format_table_md(table: Mapping[str, object]) -> str:
    """Format the ``table.json`` document as Markdown (``table.md``)."""
    settings = table['settings']
    assert isinstance(settings, dict)  # noqa: S101
    runs = table['runs']
    assert isinstance(runs, list)  # noqa: S101
    lines = [
        '## Course × law (paper Table 10, simulated rows in brackets)',
        '',
        f'Model `{settings["model"]}`, control rate {settings["control_rate_hz"]:g} Hz, '
        f'command delay {settings["delay_effective_s"]:g} s, package {table["package_version"]}.',
        f'Fuzzy system: {fis_label(settings)}.',
        '',
        *_runs_table(runs),
        '',
        '## Fuzzy vs pure pursuit: percent change (paper Table 11)',
        '',
        'PC = 100 · (fuzzy − pure pursuit) / pure pursuit; negative = the fuzzy law is better.',
        '',
    ]
    comparison = table['comparison']
    assert isinstance(comparison, list)  # noqa: S101
    lines += [*_comparison_table(comparison), ''] if comparison else ['(needs both laws)', '']
    lines += _sweep_sections(table)
    variants = table['variants']
    assert isinstance(variants, list)  # noqa: S101
    if variants:
        lines += ['## Variants (percent change fuzzy vs pure pursuit, and each law)', '']
        lines += _variants_table(table)
        lines.append('')
    lines += _robot_section(table)
    return '\n'.join(lines)


def _robot_section(table: Mapping[str, object]) -> list[str]:
    """The ``robot`` rows as ``hrbr-nav sim validate``'s table (empty if there are none)."""
    from hrbr_fuzzy_nav.calibration.validate import comparison_table  # noqa: PLC0415 - keeps --help fast (compare's parser loads this package)

    robot = table.get('robot', [])
    assert isinstance(robot, list)  # noqa: S101
    if not robot:
        return []
    return [
        "## Against the robot (paper Table 10's experiments)",
        '',
        'Each simulation of a course × law beside the real Jackal on it (Table 10, '
        'experimental rows, PAPER.md §7): sim / robot (ratio). The kinematic preset '
        '(variant `kinematic_real`) was calibrated to the two real course-2 runs only '
        '(docs/sim_to_real.md); on courses 1 and 3 it predicts runs it has never seen. Every '
        "simulation here starts at rest on the course's first waypoint (docs/sim_to_real.md "
        'starts from where the real course-2 runs started, so its numbers differ slightly). '
        'On course 1 the robot with pure pursuit was stopped by hand: no CCT, and its max '
        'error of 2.312 m is where it left the course.',
        '',
        comparison_table(robot, markdown=True, run_header='course', path_rms=False),
        '',
    ]


def _group_runs(table: Mapping[str, object], key: str) -> list[Mapping[str, object]]:
    block = table[key]
    assert isinstance(block, dict)  # noqa: S101
    runs = block['runs']
    assert isinstance(runs, list)  # noqa: S101
    return runs


def _sweep_sections(table: Mapping[str, object]) -> list[str]:
    lines: list[str] = []
    lookahead = _group_runs(table, 'lookahead_sweep')
    if lookahead:
        lines += [
            f'## Pure pursuit lookahead sweep on `{LOOKAHEAD_SWEEP_COURSE}` (paper Fig. 6)',
            '',
        ]
        rows = [
            [
                format_value(r['lookahead_distance'], 2),
                format_value(r['sqrt_mse_m']),
                format_value(r['paper_sqrt_mse_m']),
                format_value(_metric(r, 'max_error_m'), 3),
                format_value(_metric(r, 'completion_time_s'), 2),
            ]
            for r in lookahead
        ]
        lines += _markdown_table(
            ['lookahead m', '√MSE m', 'paper √MSE m', 'max error m', 'completion s'], rows
        )
        lines.append('')
    k_runs = _group_runs(table, 'k_sweep')
    if k_runs:
        lines += [f'## Far-point factor k on `{K_SWEEP_COURSE}`, fuzzy law (paper Fig. 4)', '']
        rows = [
            [
                format_value(r['far_point_k'], 2),
                format_value(_metric(r, 'rmse_m')),
                format_value(_metric(r, 'rms_nearest_m')),
                format_value(_metric(r, 'completion_time_s'), 2),
                format_value(_metric(r, 'saturation_fraction'), 3),
            ]
            for r in k_runs
        ]
        lines += _markdown_table(
            ['k', 'RMSE m', 'RMS nearest m', 'completion s', 'saturated'], rows
        )
        lines.append('')
    step = _group_runs(table, 'step_runs')
    if step:
        lines += [f'## Pure pursuit on `{STEP_COURSE}` (paper Fig. 7)', '']
        rows = [
            [
                format_value(r['lookahead_distance'], 2),
                format_value(r['max_abs_omega_radps'], 2),
                format_value(_metric(r, 'mean_abs_angular_accel_radps2'), 2),
                format_value(_metric(r, 'max_error_m'), 3),
                format_value(_metric(r, 'rmse_m')),
            ]
            for r in step
        ]
        lines += _markdown_table(
            ['lookahead m', 'max abs ω rad/s', 'mean abs dω/dt rad/s²', 'max error m', 'RMSE m'],
            rows,
        )
        lines.append('')
    return lines


def _variants_table(table: Mapping[str, object]) -> list[str]:
    variants = table['variants']
    assert isinstance(variants, list)  # noqa: S101
    baseline = table['comparison']
    assert isinstance(baseline, list)  # noqa: S101
    entries: list[tuple[str, Sequence[Mapping[str, object]], Sequence[Mapping[str, object]]]] = [
        ('default', baseline, _as_records(table['runs']))
    ]
    for variant in variants:
        entries.append((str(variant['name']), variant['comparison'], variant['runs']))
    rows = []
    for name, comparison, runs in entries:
        for row in comparison:
            course = str(row['course'])
            ours = row['percent_change']
            assert isinstance(ours, dict)  # noqa: S101
            by_law = {str(r['law']): r for r in runs if r['course'] == course}
            rows.append(
                [
                    name,
                    course,
                    *(format_percent(ours[m]) for m in METRIC_NAMES),
                    *(
                        f'{format_value(_metric(by_law[law], "rmse_m"))} / '
                        f'{format_value(_metric(by_law[law], "max_error_m"), 3)}'
                        for law in (BASELINE_LAW, FUZZY_LAW)
                    ),
                ]
            )
    return _markdown_table(
        [
            'variant',
            'course',
            'PC RMSE',
            'PC max error',
            'PC CCT',
            'pure pursuit RMSE / ME m',
            'fuzzy RMSE / ME m',
        ],
        rows,
    )


def _as_records(value: object) -> list[Mapping[str, object]]:
    assert isinstance(value, list)  # noqa: S101
    return value
