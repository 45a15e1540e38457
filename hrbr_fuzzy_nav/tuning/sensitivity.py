"""Global sensitivity of the paper's metrics to the law's and the plant's parameters (SALib).

The factors are the law's parameter vector (:mod:`.space`: every membership-function coordinate
in [−1, 1] for the fuzzy law, or the law's schema parameters with a tune range) and the
kinematic plant's delay, speed factor and the two lag time constants, each over a range around
the preset. For every sample the law drives every course on its plant (one batch per course,
:mod:`.batch`); the outputs are the mean over the courses of RMSE and of max error relative to
the nominal controller on the preset (1 = as the preset). SALib gives Sobol first-order and
total indices with bootstrap confidence intervals (Saltelli sampling, N·(D + 2) runs per
course), or Morris elementary effects (μ*, σ; r·(D + 1) runs per course) for a cheap screen.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import json
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.tuning.batch import run_batch
from hrbr_fuzzy_nav.tuning.space import law_space

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.tuning.space import LawSpace
    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.kinematic import KinematicParams

__all__ = [
    'PLANT_FACTORS',
    'SensitivityResult',
    'run_sensitivity',
    'wide_intervals',
    'write_sensitivity',
]

PLANT_FACTORS: tuple[tuple[str, float, float], ...] = (
    ('plant.delay_offset_s', -0.03, 0.03),
    ('plant.speed_factor', 0.9, 1.1),
    ('plant.speed_time_constant_s', 0.05, 0.2),
    ('plant.turn_time_constant_s', 0.05, 0.2),
)
"""The plant's factors: name, lower and upper bound (the delay as an offset to the preset's)."""

OUTPUTS = ('rmse', 'max_error')
_CHUNK = 256


@dataclass(frozen=True)
class SensitivityResult:
    """Indices per output (``rmse``, ``max_error``), one entry per factor.

    Attributes:
        method: ``sobol`` or ``morris``.
        names: the factors.
        indices: output → index name (``S1``, ``S1_conf``, ``ST``, ``ST_conf``, or ``mu_star``,
            ``mu_star_conf``, ``sigma``) → values per factor.
        runs: closed-loop course runs made.
        samples: the N (Sobol) or the number of trajectories r (Morris).
    """

    method: str
    names: tuple[str, ...]
    indices: dict[str, dict[str, list[float]]]
    runs: int
    samples: int


def _plant(base: KinematicParams, row: FloatArray) -> KinematicParams:
    return replace(
        base,
        delay_s=max(0.0, base.delay_s + float(row[0])),
        speed_gain=base.speed_gain * float(row[1]),
        speed_time_constant_s=float(row[2]),
        turn_time_constant_s=float(row[3]),
    )


def _evaluate(
    courses: Sequence[Course],
    space: LawSpace,
    preset: KinematicParams,
    samples: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Return the mean relative RMSE and max error of every sample row."""
    d = space.dimension
    rmse = np.zeros(samples.shape[0])
    max_error = np.zeros(samples.shape[0])
    for course in courses:
        base = space.base.with_speed(course.speed_mps)
        reference = run_batch(course, [base], [preset], abort_error_m=3.0)
        for start in range(0, samples.shape[0], _CHUNK):
            rows = samples[start : start + _CHUNK]
            plants = [_plant(preset, row[d:]) for row in rows]
            candidates = [space.decode(row[:d]).with_speed(course.speed_mps) for row in rows]
            result = run_batch(course, candidates, plants, abort_error_m=3.0)
            rmse[start : start + len(rows)] += result.rmse_m / reference.rmse_m[0]
            max_error[start : start + len(rows)] += result.max_error_m / reference.max_error_m[0]
    return rmse / len(courses), max_error / len(courses)


def run_sensitivity(
    *,
    base: LawParams,
    courses: Sequence[Course],
    preset: KinematicParams,
    samples: int,
    seed: int = 0,
    method: str = 'sobol',
) -> SensitivityResult:
    """Run the analysis of the module doc.

    Args:
        base: the law record the factors move around (:func:`.space.law_space`).
        courses: the courses driven.
        preset: the kinematic plant the plant factors move around.
        samples: Sobol base samples N, or Morris trajectories.
        seed: the samplers' seed.
        method: ``sobol`` or ``morris``.

    Raises:
        ParamError: a law without tunable parameters, a bad method or sample count.
    """
    if samples < 2:
        msg = f'--samples: must be >= 2, got {samples}'
        raise ParamError(msg)
    space = law_space(base)
    names = [*space.names, *(name for name, _, _ in PLANT_FACTORS)]
    bounds = [[-1.0, 1.0]] * space.dimension + [[lo, hi] for _, lo, hi in PLANT_FACTORS]
    problem = {'num_vars': len(names), 'names': names, 'bounds': bounds}
    indices: dict[str, dict[str, list[float]]] = {}
    if method == 'sobol':
        from SALib.analyze import sobol  # noqa: PLC0415 - SALib: heavy
        from SALib.sample import sobol as sobol_sample  # noqa: PLC0415 - SALib: heavy

        x = sobol_sample.sample(problem, samples, calc_second_order=False, seed=seed)
        outputs = _evaluate(courses, space, preset, x)
        for key, y in zip(OUTPUTS, outputs, strict=True):
            s = sobol.analyze(problem, y, calc_second_order=False, seed=seed)
            indices[key] = {
                k: [float(v) for v in s[k]] for k in ('S1', 'S1_conf', 'ST', 'ST_conf')
            }
    elif method == 'morris':
        from SALib.analyze import morris  # noqa: PLC0415 - SALib: heavy
        from SALib.sample import morris as morris_sample  # noqa: PLC0415 - SALib: heavy

        x = morris_sample.sample(problem, samples, num_levels=4, seed=seed)
        outputs = _evaluate(courses, space, preset, x)
        for key, y in zip(OUTPUTS, outputs, strict=True):
            s = morris.analyze(problem, x, y, num_levels=4, seed=seed)
            indices[key] = {
                k: [float(v) for v in s[k]] for k in ('mu_star', 'mu_star_conf', 'sigma')
            }
    else:
        msg = f'--method: must be sobol or morris, got {method!r}'
        raise ParamError(msg)
    return SensitivityResult(
        method=method,
        names=tuple(names),
        indices=indices,
        runs=int(x.shape[0]) * len(courses) + len(courses),
        samples=samples,
    )


def _ranking(result: SensitivityResult, output: str) -> tuple[str, str, list[int]]:
    key, conf = ('ST', 'ST_conf') if result.method == 'sobol' else ('mu_star', 'mu_star_conf')
    values = result.indices[output][key]
    order = sorted(range(len(values)), key=lambda i: -values[i])
    return key, conf, order


def wide_intervals(result: SensitivityResult, *, top: int = 12) -> list[str]:
    """Say, one line per output, which of the ``top`` factors have a CI wider than the index.

    Such an index is not resolved from zero: with too few samples (issue 17 §6: ``--samples
    8``) the ranking printed is noise.

    Returns:
        ``rmse: 8 of the 8 factors shown have a 95 % CI wider than the index (e.g.
        distance_line.gap2 ST 0.194 ± 0.278)`` per output; empty when none has.
    """
    lines = []
    for output in OUTPUTS:
        key, conf, order = _ranking(result, output)
        data = result.indices[output]
        pairs = [(key, conf), ('S1', 'S1_conf')] if result.method == 'sobol' else [(key, conf)]
        shown = order[:top]
        wide = [(i, k, c) for i in shown for k, c in pairs if data[c][i] > abs(data[k][i])]
        factors = list(dict.fromkeys(i for i, _, _ in wide))
        if not factors:
            continue
        i, k, c = wide[0]
        lines.append(
            f'{output}: {len(factors)} of the {len(shown)} factors shown have a 95 % CI wider '
            f'than the index (e.g. {result.names[i]} {k} {data[k][i]:.3f} ± {data[c][i]:.3f})'
        )
    return lines


def format_sensitivity(result: SensitivityResult, *, top: int = 12) -> str:
    """Return the top factors per output as Markdown tables."""
    lines: list[str] = []
    for output in OUTPUTS:
        key, conf, order = _ranking(result, output)
        data = result.indices[output]
        if result.method == 'sobol':
            lines += [
                f'**{output}** (relative to the preset controller), Sobol indices ± 95 % CI:',
                '',
                '| factor | total ST | first-order S1 |',
                '|---|---|---|',
            ]
            lines += [
                f'| {result.names[i]} | {data["ST"][i]:.3f} ± {data["ST_conf"][i]:.3f} | '
                f'{data["S1"][i]:.3f} ± {data["S1_conf"][i]:.3f} |'
                for i in order[:top]
            ]
        else:
            lines += [
                f'**{output}**, Morris elementary effects:',
                '',
                '| factor | μ* | σ |',
                '|---|---|---|',
            ]
            lines += [
                f'| {result.names[i]} | {data[key][i]:.4f} ± {data[conf][i]:.4f} | '
                f'{data["sigma"][i]:.4f} |'
                for i in order[:top]
            ]
        lines.append('')
    return '\n'.join(lines)


def write_sensitivity(result: SensitivityResult, directory: Path, *, command: str) -> None:
    """Write ``sensitivity.json``, ``sensitivity.md`` and the bar chart ``sensitivity.png``."""
    directory.mkdir(parents=True, exist_ok=True)
    _plot_sensitivity(result, directory / 'sensitivity.png')
    _write_sensitivity_text(result, directory, command=command)


def _plot_sensitivity(result: SensitivityResult, path: Path) -> None:
    """Draw the bar chart of the most influential factors, one panel per output.

    Args:
        result: the indices to draw.
        path: the PNG to write.
    """
    import matplotlib as mpl  # noqa: PLC0415 - matplotlib: heavy

    mpl.use('Agg')
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib: heavy

    fig, axes = plt.subplots(1, len(OUTPUTS), figsize=(11.0, 5.5))
    sobol = result.method == 'sobol'
    for ax, output in zip(axes, OUTPUTS, strict=True):
        key, conf, order = _ranking(result, output)
        shown = order[:15][::-1]
        data = result.indices[output]
        rows = np.arange(len(shown), dtype=np.float64)
        # Side by side, each with its own 95 % CI: ST (or μ*) above, S1 below.
        height = 0.38 if sobol else 0.7
        ax.barh(
            rows + (height / 2 if sobol else 0.0),
            [data[key][i] for i in shown],
            height=height,
            xerr=[data[conf][i] for i in shown],
            color='C0',
            ecolor='0.3',
            capsize=2,
            label='total ST' if sobol else 'μ*',
        )
        if sobol:
            ax.barh(
                rows - height / 2,
                [data['S1'][i] for i in shown],
                height=height,
                xerr=[data['S1_conf'][i] for i in shown],
                color='C1',
                ecolor='0.3',
                capsize=2,
                label='first-order S1',
            )
        ax.set_yticks(rows, [result.names[i] for i in shown])
        ax.axvline(0.0, color='0.5', linewidth=0.8)
        ax.set_xlabel('Sobol index, ± 95 % CI' if sobol else 'μ* (Morris), ± 95 % CI')
        ax.set_title(f'{output}: the {len(shown)} most influential factors', fontsize=10)
        ax.tick_params(axis='y', labelsize=7)
        ax.legend(fontsize=8, loc='lower right')
    fig.text(
        0.5,
        0.01,
        f'{result.runs} closed-loop runs, {result.samples} '
        + ('base samples' if sobol else 'trajectories')
        + '. <variable>.gapK: the '
        'K-th gap between breakpoints of that variable (tuning/vector.py); plant.*: the plant.'
        + (' S1 < 0 is sampling noise (within its CI).' if sobol else ''),
        ha='center',
        fontsize=7,
    )
    fig.tight_layout(rect=(0.0, 0.04, 1.0, 1.0))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _write_sensitivity_text(result: SensitivityResult, directory: Path, *, command: str) -> None:
    """Write ``sensitivity.md`` (the ranked tables, the figure) and ``sensitivity.json``.

    Args:
        result: the indices to write.
        directory: where the two files go.
        command: the command line that produced ``result``, quoted in both files.
    """
    text = [
        f'# Sensitivity ({result.method})',
        '',
        f'Command: `{command}`; {result.runs} closed-loop course runs.',
        '',
        format_sensitivity(result),
        '![sensitivity](sensitivity.png)',
        '',
    ]
    (directory / 'sensitivity.md').write_text('\n'.join(text), encoding='utf-8')
    payload = {
        'method': result.method,
        'command': command,
        'names': list(result.names),
        'indices': result.indices,
        'runs': result.runs,
        'samples': result.samples,
    }
    (directory / 'sensitivity.json').write_text(
        json.dumps(payload, indent=2, sort_keys=True), encoding='utf-8'
    )
