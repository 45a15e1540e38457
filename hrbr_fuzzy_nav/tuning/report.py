"""The tuning report: before/after tables on training and hold-out courses, and its figures.

:func:`evaluate_before_after` drives the nominal and the tuned controller on each course, on
the kinematic preset (one batch of two) and on the dynamic preset (one run each, the Pinocchio
model), and :func:`write_report` writes ``report.md``, ``report.json``, ``convergence.png`` and
``membership.png`` (the membership functions before and after in one figure, in the style of
the paper's Figs. 2–3).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
import json
import math
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.registry import get_law
from hrbr_fuzzy_nav.runner import run_law
from hrbr_fuzzy_nav.tuning.batch import run_batch

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.tuning.cmaes import TuneResult
    from sim_jackal.dynamic.params import JackalParams
    from sim_jackal.kinematic import KinematicParams

__all__ = [
    'ComparisonRow',
    'evaluate_before_after',
    'format_table',
    'holdout_regressions',
    'write_report',
]


@dataclass(frozen=True)
class ComparisonRow:
    """One course on one model: the paper's metrics before and after tuning."""

    course: str
    role: str  # 'training' or 'hold-out'
    model: str
    rmse_before_m: float
    rmse_after_m: float
    max_error_before_m: float
    max_error_after_m: float
    cct_before_s: float
    cct_after_s: float
    completed_before: bool
    completed_after: bool

    @property
    def rmse_change_percent(self) -> float:
        """Relative RMSE change, after vs before [%] (negative: better)."""
        return 100.0 * (self.rmse_after_m / self.rmse_before_m - 1.0)


def evaluate_before_after(
    before: LawParams,
    after: LawParams,
    courses: Sequence[tuple[Course, str]],
    *,
    kinematic: KinematicParams,
    dynamic: JackalParams | None,
) -> list[ComparisonRow]:
    """Drive ``before`` and ``after`` on every (course, role) on both presets (module doc)."""
    from sim_jackal.dynamic.jackal import DynamicJackal  # noqa: PLC0415 - Pinocchio, dynamic only

    rows: list[ComparisonRow] = []
    for course, role in courses:
        pair = [before.with_speed(course.speed_mps), after.with_speed(course.speed_mps)]
        batch = run_batch(course, pair, [kinematic, kinematic])
        rows.append(
            ComparisonRow(
                course=course.name,
                role=role,
                model='kinematic',
                rmse_before_m=float(batch.rmse_m[0]),
                rmse_after_m=float(batch.rmse_m[1]),
                max_error_before_m=float(batch.max_error_m[0]),
                max_error_after_m=float(batch.max_error_m[1]),
                cct_before_s=float(batch.cct_s[0]),
                cct_after_s=float(batch.cct_s[1]),
                completed_before=bool(batch.completed[0]),
                completed_after=bool(batch.completed[1]),
            )
        )
    if dynamic is not None:
        for course, role in courses:
            b, a = (
                run_law(course, p.with_speed(course.speed_mps), DynamicJackal(dynamic)).score
                for p in (before, after)
            )
            rows.append(
                ComparisonRow(
                    course=course.name,
                    role=role,
                    model='dynamic',
                    rmse_before_m=b.rmse_m,
                    rmse_after_m=a.rmse_m,
                    max_error_before_m=b.max_error_m,
                    max_error_after_m=a.max_error_m,
                    cct_before_s=b.cct_s,
                    cct_after_s=a.cct_s,
                    completed_before=b.completed,
                    completed_after=a.completed,
                )
            )
    return rows


def holdout_regressions(rows: Sequence[ComparisonRow]) -> list[str]:
    """Say, one line per model, on which hold-out courses tuning made the RMSE worse.

    A tuned controller that is worse than the default away from its training courses is
    over-fitted (issue 17 §6: two straight-line courses gave +43 % kinematic, +98 % dynamic).

    Returns:
        ``tuned ... is worse than the default on hold-out courses (kinematic preset):
        course2_c RMSE +43.1 %, ...; hold-out mean +12.0 %`` per model; empty when no hold-out
        course is worse.
    """
    lines = []
    for model in ('kinematic', 'dynamic'):
        group = [r for r in rows if r.model == model and r.role == 'hold-out']
        worse = [r for r in group if r.rmse_after_m > r.rmse_before_m]
        if not worse:
            continue
        mean = float(np.mean([r.rmse_change_percent for r in group]))
        courses = ', '.join(f'{r.course} RMSE {r.rmse_change_percent:+.1f} %' for r in worse)
        lines.append(
            f'the tuned controller is worse than the default on {len(worse)} of {len(group)} '
            f'hold-out courses ({model} preset): {courses}; hold-out mean {mean:+.1f} %'
        )
    return lines


def format_table(rows: Sequence[ComparisonRow]) -> str:
    """Return the before/after table as Markdown, with a mean row per (model, role)."""
    lines = [
        '| model | set | course | RMSE before m | RMSE after m | change | ME before m | '
        'ME after m | CCT before s | CCT after s | completed before/after |',
        '|---|---|---|---|---|---|---|---|---|---|---|',
    ]
    for row in rows:
        lines.append(
            f'| {row.model} | {row.role} | {row.course} | {row.rmse_before_m:.4f} | '
            f'{row.rmse_after_m:.4f} | {row.rmse_change_percent:+.1f} % | '
            f'{row.max_error_before_m:.4f} | {row.max_error_after_m:.4f} | '
            f'{row.cct_before_s:.3f} | {row.cct_after_s:.3f} | '
            f'{row.completed_before}/{row.completed_after} |'
        )
    for model in ('kinematic', 'dynamic'):
        for role in ('training', 'hold-out'):
            group = [r for r in rows if r.model == model and r.role == role]
            if not group:
                continue
            change = float(np.mean([r.rmse_change_percent for r in group]))
            me_before = float(np.mean([r.max_error_before_m for r in group]))
            me_after = float(np.mean([r.max_error_after_m for r in group]))
            worst = max(r.rmse_change_percent for r in group)
            done = all(r.completed_after for r in group)
            lines.append(
                f'| {model} | **{role} mean** | {len(group)} courses | | | '
                f'**{change:+.1f} %** (worst {worst:+.1f} %) | {me_before:.4f} | {me_after:.4f} '
                f'| | | all completed: {done} |'
            )
    return '\n'.join(lines)


def _plot_convergence(result: TuneResult, path: Path) -> None:
    import matplotlib as mpl  # noqa: PLC0415 - matplotlib: heavy

    mpl.use('Agg')
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib: heavy

    runs = [g.runs for g in result.history]
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.plot(runs, [g.best_cost for g in result.history], label='best so far')
    ax.plot(runs, [g.median_cost for g in result.history], label='generation median', alpha=0.6)
    ax.axhline(result.cost_nominal, color='k', linestyle=':', label='nominal controller')
    ax.set_xlabel('closed-loop course runs')
    ax.set_ylabel('cost (relative to nominal)')
    ax.set_ylim(top=max(2.0 * result.cost_nominal, result.cost_best * 1.1))
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_membership(before: FuzzySystem, after: FuzzySystem, path: Path) -> None:
    """Draw every variable's terms before (dashed) and after (solid) tuning in one figure."""
    import matplotlib as mpl  # noqa: PLC0415 - matplotlib: heavy

    mpl.use('Agg')
    import matplotlib.pyplot as plt  # noqa: PLC0415 - matplotlib: heavy

    variables = list(
        zip(before.inputs + before.outputs, after.inputs + after.outputs, strict=True)
    )
    fig, axes = plt.subplots(len(variables), 1, figsize=(7.0, 2.0 * len(variables)))
    for ax, (old, new) in zip(np.atleast_1d(axes), variables, strict=True):
        points = [p for t in old.terms + new.terms for p in t.params if math.isfinite(p)]
        inner = [p for p in points if abs(p) < 0.9 * max(abs(v) for v in old.range)]
        span = max((abs(p) for p in inner), default=1.0) * 1.3
        lo = max(old.range[0], -span)
        hi = min(old.range[1], span)
        grid = np.linspace(lo, hi, 1200)
        for k, (t_old, t_new) in enumerate(zip(old.terms, new.terms, strict=True)):
            color = f'C{k % 10}'
            ax.plot(grid, t_old(grid), linestyle='--', color=color, alpha=0.6)
            ax.plot(grid, t_new(grid), color=color, label=t_new.name)
        ax.set_title(f'{new.name} (dashed: before, solid: after)', fontsize=9)
        ax.set_ylim(-0.05, 1.1)
        ax.legend(fontsize=6, ncol=5, loc='upper center')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def tuned_text(result: TuneResult) -> str:
    """Say the tuned values of the law's schema parameters (the far-point k for a ``.fis``)."""
    params = result.params
    schema = {spec.name: spec for spec in get_law(params.law).full_schema}
    names = [name for name in result.names if name in schema] or ['far_point_k']
    parts = []
    for name in names:
        unit = schema[name].unit
        label = 'far-point k' if name == 'far_point_k' else name.replace('_', ' ')
        parts.append(
            f'{label} {params.number(name):.4f}' + ('' if unit in ('', '1') else f' {unit}')
        )
    return ', '.join(parts)


def write_report(
    directory: Path,
    *,
    law: str,
    result: TuneResult,
    rows: Sequence[ComparisonRow],
    before: FuzzySystem | None,
    command: str,
    settings: dict[str, object],
) -> None:
    """Write ``report.md``, ``report.json`` and the figures into ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    _plot_convergence(result, directory / 'convergence.png')
    figures = ['convergence.png']
    warnings = holdout_regressions(rows)
    if before is not None and result.system is not None:
        plot_membership(before, result.system, directory / 'membership.png')
        figures.append('membership.png')
    tuned = tuned_text(result)
    text = [
        f'# Tuning report: {law}',
        '',
        f'Command: `{command}`',
        '',
        f'- runs used: {result.runs} closed-loop course runs, '
        f'wall time {result.wall_time_s:.1f} s',
        f'- cost: nominal {result.cost_nominal:.4f} → tuned {result.cost_best:.4f} '
        f'({len(result.history)} CMA-ES generations); {tuned}',
        *(f'- {key}: {value}' for key, value in settings.items()),
        '',
        *(f'**Warning**: {line}.\n' for line in warnings),
        format_table(rows),
        '',
        *(f'![{name}]({name})' for name in figures),
        '',
    ]
    (directory / 'report.md').write_text('\n'.join(text), encoding='utf-8')
    payload = {
        'law': law,
        'command': command,
        'settings': settings,
        'runs': result.runs,
        'wall_time_s': result.wall_time_s,
        'cost_nominal': result.cost_nominal,
        'cost_best': result.cost_best,
        'x_best': dict(zip(result.names, result.x_best.tolist(), strict=True)),
        'values': dict(result.params.values),
        'history': [asdict(g) for g in result.history],
        'rows': [asdict(r) | {'rmse_change_percent': r.rmse_change_percent} for r in rows],
        'warnings': warnings,
    }
    (directory / 'report.json').write_text(
        json.dumps(payload, indent=2, sort_keys=True), encoding='utf-8'
    )
