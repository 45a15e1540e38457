"""The page ``docs/sim_to_real.md``: every model against the real runs, from computed inputs.

:func:`page` turns what ``hrbr-nav sim report`` computed (the comparisons of every model with
the real runs, the presets' ``calibration`` records, the leave-one-run-out predictions) into
Markdown. The sections headed "Is … the cause?" and the command-limit screen quote
investigations run with the scripts they name (``scripts/sim_*.py``, minutes to tens of minutes
each on 2 cores); their numbers are recorded here with the command that reproduces them, not
recomputed by the report.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.calibration.validate import comparison_table

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.calibration.fit import FittedValue
    from hrbr_fuzzy_nav.calibration.runs import RealRun
    from hrbr_fuzzy_nav.calibration.validate import Comparison

__all__ = ['PageSources', 'page']


@dataclass(frozen=True)
class PageSources:
    """What the page names and links: the manifest, the page, its figure and the fit budgets.

    Attributes:
        runs: the real-runs manifest the report read.
        docs: the page written.
        figure: the figure written (linked relative to the page).
        kinematic_preset: the kinematic preset compared.
        loo_evaluations: the kinematic leave-one-run-out fit's evaluation budget.
        dynamic_loo_evaluations: the dynamic one's.
    """

    runs: Path
    docs: Path
    figure: Path
    kinematic_preset: Path
    loo_evaluations: int
    dynamic_loo_evaluations: int


def _fitted_rows(label: str, record: dict[str, object]) -> list[str]:
    fitted = record.get('fitted', {})
    assert isinstance(fitted, dict)  # noqa: S101 - written by preset_text
    rows = []
    for name, item in fitted.items():
        sigma = item['sigma']
        sigma_text = '—' if sigma is None else f'{sigma:.4f}'
        low, high = item['bounds']
        rows.append(
            f'| {label} | `{name}` | {item["value"]:.4f} | {sigma_text} | [{low:g}, {high:g}] '
            f'{item["unit"]} | {item["meaning"]} |'
        )
    return rows


def _target_lines(comparisons: list[Comparison]) -> list[str]:
    lines = []
    for label, rmse_tol in (('kinematic preset', 0.10), ('dynamic preset', 0.20)):
        for c in comparisons:
            if not c.model_label.startswith(label):
                continue
            m = c.metrics()
            rmse_off = abs(float(m['rmse_ratio']) - 1.0)
            cct_off = abs(float(m['cct_ratio']) - 1.0)
            ok_rmse = 'met' if rmse_off <= rmse_tol else '**missed**'
            cct_note = ''
            if label == 'kinematic preset':
                ok_cct = 'met' if cct_off <= 0.005 else '**missed**'
                cct_note = f'; CCT off by {100 * cct_off:.2f} % (target 0.5 %: {ok_cct})'
            lines.append(
                f'- {label}, {c.run.name}: RMSE off by {100 * rmse_off:.1f} % '
                f'(target {100 * rmse_tol:.0f} %: {ok_rmse}){cct_note}'
            )
    return lines


PREVIOUS_DYNAMIC = (
    'cmd_linear_gain 0.7208 ± 0.0090; delay_s 0.0421 ± 0.0056; cmd_angular_gain_m 0.3333 ± 0.0045',
    '263.3',
    ('0.83', '0.74', '0.80', '0.86'),
)
"""The dynamic preset before ``odometry_model: wheel_imu`` (its pose the body's): fitted values,
½‖r‖², course-C RMSE ratios pp / fuzzy and leave-one-run-out fzy → pp / pp → fzy (measured with
this report's protocol on commit 07ab3d5)."""

PREVIOUS_NOTE = (
    'Measured before the odometry model above was adopted: the dynamic rows are of the previous '
    "preset, whose pose was the body's (g 0.7208, delay 42 ms, c 0.3333 m, ½‖r‖² 263.3); the "
    'kinematic rows are unaffected (the kinematic model has no sideways slip).'
)


def _odometry_section(
    dyn_record: dict[str, object],
    comparisons: list[Comparison],
    loo: list[tuple[str, Comparison, dict[str, FittedValue]]],
) -> list[str]:
    """Why the dynamic preset's pose is the Jackal EKF's estimate, with the before/after table."""
    fitted = dyn_record['fitted']
    assert isinstance(fitted, dict)  # noqa: S101 - written by preset_text
    values = '; '.join(
        f'{name} {item["value"]:.4f} ± {item["sigma"] or math.nan:.4f}'
        for name, item in fitted.items()
    )
    ratio = {
        c.run.name: float(c.metrics()['rmse_ratio'])
        for c in comparisons
        if c.model_label.startswith('dynamic preset')
    }
    loo_ratio = {
        p.run.name: float(p.metrics()['rmse_ratio'])
        for _, p, _ in loo
        if p.model_label.startswith('dynamic')
    }
    now = [ratio.get('pp_C'), ratio.get('fzy_C'), loo_ratio.get('pp_C'), loo_ratio.get('fzy_C')]
    cells = ' | '.join('—' if r is None else f'×{r:.2f}' for r in now)
    old_values, old_cost, old_ratios = PREVIOUS_DYNAMIC
    old_cells = ' | '.join(f'×{r}' for r in old_ratios)
    cost = float(str(dyn_record['cost']))
    delay = fitted['delay_s']['value']
    return [
        "## The odometry: the robot's poses are its own estimate",
        '',
        "The real runs' poses are the Jackal's `/odometry/filtered`, a robot_localization EKF "
        '(jackal/jackal `jackal_control/config/robot_localization.yaml`) that fuses the base '
        "controller's wheel odometry (vx, vy, vz and vyaw; a differential-drive odometry reports "
        "vy = 0) with the IMU's orientation and rates. Such an estimate moves along its own "
        "heading at the encoders' speed: a skid-steer robot's sideways slip in turns is not in "
        "it. The robot's controller steered by it and Table 10 is computed on it. The runs say "
        'the same. The law is a function of the pose, so the heading the controller was given '
        'can be solved for, pose by pose, from the logged ω (`scripts/sim_heading_slip.py`): '
        'replayed with the direction of travel as heading the law gives the logged ω on every '
        'straight (RMS 0.049 / 0.064 rad/s over the whole runs, all of it in the turns), and in '
        'the turns (|ω| > 0.5 rad/s) the solved heading lies within −0.002 / −0.003 rad on '
        'average of the direction the poses moved (β · sign(ω); RMS 0.029 / 0.021 rad, pose '
        "noise). The dynamic model's body, skidding, slides outwards: its heading points "
        '0.072 / 0.064 rad (4°) further into the turn than its direction of travel on the same '
        "runs (the previous preset), and the same solve applied to the model's own poses and "
        'commands recovers that to 0.0004 rad, so the '
        "method would have seen it on the robot. A model whose pose is the body's therefore "
        'steers by, and is scored on, a different pose than the robot was. The dynamic preset '
        'reports the pose as the EKF does (`odometry_model: wheel_imu`, '
        '`sim_jackal/dynamic/jackal.py`: dead reckoning in every substep along the body yaw at '
        'the mean rim speed; fixed, not fitted; the default model keeps the body pose, as the '
        "authors' simulation). Same three free parameters, same objective, same protocol:",
        '',
        '| dynamic preset | fitted ± 1σ | ½‖r‖² | pp_C | fzy_C | fzy_C → pp_C | pp_C → fzy_C |',
        '|---|---|---|---|---|---|---|',
        f"| pose = the body's (before) | {old_values} | {old_cost} | {old_cells} |",
        f'| pose = the EKF estimate (shipped) | {values} | {cost:.1f} | {cells} |',
        '',
        f'The cost falls by {100 * (1 - cost / float(old_cost)):.0f} % with no parameter '
        f'added, the delay comes out at {1000 * delay:.0f} ms, between the 68 ms the authors '
        'measured on the robot and the 75 ms of their simulation (PAPER.md §1), where the '
        'body-pose fit needed 42 ms, and the '
        'values fitted on either run alone agree within 1–2 % (leave one run out, above; '
        'before: g 0.721 / 0.771, delay 33 / 20 ms). The fuzzy RMSE is the most sensitive '
        'number of all: fitted on pure pursuit alone, with values within 1.5 % of the '
        "preset's, the model predicts it at ×0.63 (before ×0.86), while the transfer the other "
        'way improves (×0.96, before ×0.80). In the shipped '
        'preset the body still slides (0.051 / 0.054 rad), the reported pose does not (−0.0001 '
        '/ −0.0005 rad), as on the robot. It does not close the fuzzy corners: the fuzzy '
        'prediction stays at the previous ×0.74. On course 3, which neither preset saw '
        "(Table 10's experimental rows, pure pursuit / fuzzy 0.0399 / 0.0208 m, CCT 29.90 / "
        '29.19 s; `hrbr-nav run --course course3_b --law L --model dynamic --vehicle-config '
        'config/jackal_real.yaml`, started on the first waypoint as in docs/results.md), the '
        'shipped preset predicts 0.0387 / 0.0185 m (×0.97 / ×0.89, CCT 29.90 / 29.22 s) where '
        'the body-pose preset gave 0.0316 / 0.0177 m (×0.79 / ×0.85; the kinematic preset: '
        '×0.95 / ×1.09), both ranking the laws as the robot did. On the figure eight of course '
        '1 (turns tighter than any in the course-C runs) every preset is far off: 0.0527 / '
        "0.0271 m against the robot's 0.1078 / 0.1283 m (×0.49 / ×0.21; body pose ×0.37 / "
        '×0.20). Nor does a fourth free parameter on this '
        'model (as in "Is a missing physical parameter the cause?" below, from the kinematic '
        'preset, 10 evaluations, then leave one run out): friction μ 0.777 ± 0.018 (½‖r‖² '
        '205.5) gives ×0.99 / ×0.75 and ×0.99 / ×0.69, the integral gain Ki 322 ± 27 N '
        '(214.0) ×0.98 / ×0.73 and ×0.98 / ×0.72. Fixed values show the trade: μ 0.6 reaches '
        '×0.87 / ×0.95 at ½‖r‖² 264.7 and Ki 250 N ×1.00 / ×0.90 at 244.1, i.e. the fuzzy '
        'RMSE is bought by matching e(s) worse on both runs. Fitted to the fuzzy run alone '
        '(from the preset, 12 evaluations) the model reaches ×0.77 of its RMSE (pure pursuit '
        'alone: ×1.01), as the body-pose model did (×0.78): the fuzzy corner overshoots are '
        'not a shape it makes in phase with the robot. Closing the loop at the 20.3 Hz the '
        "poses came at (0.0741 m per pose at the preset's 1.506 m/s) instead of 50 Hz gives "
        '×1.00 / ×0.88 unrefitted, but refitted it puts the hold into the delay (47 ms) and '
        "ends at ×0.95 / ×0.75 (½‖r‖² 203.4). The Jackal's command acceleration "
        'limits (next sections) now lower the cost slightly (202.9, no refit) and leave the '
        'ratios (×0.97 / ×0.74). Numbers from `scripts/sim_dynamic_candidates.py` '
        '(`--free NAME`, `--screen NAME=VALUE`, `--alone`, `--free none --control-rate 20.3`) '
        'and `scripts/sim_heading_slip.py --config FILE`, not recomputed by this report.',
    ]


def _objective_investigation() -> list[str]:
    """What other fit objectives do to the leave-one-run-out predictions (measured once)."""
    rows = (
        (
            'shipped: e(s) pointwise and path length (the table above)',
            '0.93',
            '0.87',
            '0.80',
            '0.86',
        ),
        ('+ RMSE term, tolerance 5 %', '0.87', '0.76', '', ''),
        ('+ RMSE term, tolerance 20 %', '0.88', '0.78', '', ''),
        ('+ RMSE 5 % and max error 20 %', '0.86', '0.88', '0.74', '0.62'),
        ('+ max error term, tolerance 10 %', '0.77', '0.50', '', ''),
        ('+ moving RMS of e(s) over 2 m', '0.97', '0.81', '0.75', '0.86'),
        ('moving RMS over 2 m instead of the pointwise e(s)', '1.04', '0.82', '', ''),
        ('shipped, control at 20.6 Hz (the rate the poses came at)', '0.98', '0.84', '', ''),
    )
    table = [
        '| objective | kinematic fzy_C → pp_C | kinematic pp_C → fzy_C | dynamic fzy_C → pp_C '
        '| dynamic pp_C → fzy_C |',
        '|---|---|---|---|---|',
    ]
    for name, *ratios in rows:
        cells = ' | '.join(f'×{r}' if r else '—' for r in ratios)
        table.append(f'| {name} | {cells} |')
    return [
        '## Is the objective the cause?',
        '',
        PREVIOUS_NOTE,
        '',
        'Both presets under-predict the RMSE, the fuzzy run most. A pointwise match of e(s) '
        'shrinks the amplitude where the phase of a corner is uncertain, so the objective '
        'itself is a suspect. Each objective below was judged only by leave-one-run-out (same '
        'protocol as above: from the preset, no global stage, 20 / 4 evaluations; predicted '
        "RMSE ÷ the robot's, fitted on one run → predicting the other). The metric terms are "
        '√N · (metric_sim / metric_real − 1) / tolerance per run, N the grid size, as the '
        'path-length term; the moving RMS is the e(s) envelope, sim − real, over 2 m windows, '
        "divided by the run's RMSE (amplitude without phase). No new free parameters: the "
        'same three per model.',
        '',
        *table,
        '',
        'No objective improves both directions for either model, so the shipped objective and '
        'the presets stay. The RMSE terms reach ×0.97–×1.00 on the run they are fitted to '
        'and carry worse to the other law: they buy the amplitude by moving the parameters '
        '(the dynamic delay from 33 / 20 ms to 64 / 46 ms fitted on fuzzy / pure pursuit, '
        'the kinematic speed gain fitted on pure pursuit up to 0.83, which halves the fuzzy '
        'prediction), not by reproducing the corner overshoots. '
        'The envelope helps the transfer from the fuzzy run to pure pursuit and not the other '
        'way. Fitted on one law alone the kinematic speed gain is 0.751 ± 0.025 (fuzzy) or '
        '0.782 ± 0.006 (pure pursuit) with the shipped objective, and a faster model tracks '
        'the fuzzy law more tightly: with three physical parameters the two runs pull apart, '
        'and the preset is their compromise. A lower control rate is not it either: at the '
        '20.6 Hz the poses came at, the fuzzy prediction gets smaller. What is left is '
        "something the models lack in how the robot answers the fuzzy law's sharper ω, or "
        'run-to-run variation of the robot, which two runs cannot tell apart. Numbers from '
        '`scripts/sim_objective_loo.py` (e.g. `--model kinematic --rmse-tol 0.05 --max-tol '
        '0.2`), not recomputed by this report.',
    ]


def _parameter_investigation() -> list[str]:
    """What a fourth free physical parameter does to the dynamic fit (measured once)."""
    rows = (
        ('none (the preset: g, delay, c)', '—', '263.3', '0.83', '0.74', '0.80', '0.86'),
        (
            '`ground_friction_mu` [0.4, 1.2]',
            '0.924 ± 0.053',
            '258.7',
            '0.83',
            '0.74',
            '0.83',
            '0.82',
        ),
        (
            '`pid_kp_nm_per_mps` [0.5, 20] N s',
            '8.6 ± 6.2',
            '268.0',
            '0.80',
            '0.73',
            '0.77',
            '0.87',
        ),
        ('`pid_ki_nm_per_m` [50, 1000] N', '101 ± 17', '291.1', '0.80', '0.87', '0.77', '0.67'),
        (
            '`wheel_torque_limit_nm` [2, 15] N m',
            '3.64 ± 0.35',
            '265.8',
            '0.83',
            '0.69',
            '0.77',
            '0.86',
        ),
    )
    table = [
        '| 4th free parameter [bounds] | fitted ± 1σ | ½‖r‖² | pp_C | fzy_C '
        '| fzy_C → pp_C | pp_C → fzy_C |',
        '|---|---|---|---|---|---|---|',
    ]
    for name, value, cost, *ratios in rows:
        cells = ' | '.join(f'×{r}' for r in ratios)
        table.append(f'| {name} | {value} | {cost} | {cells} |')
    return [
        '## Is a missing physical parameter the cause?',
        '',
        PREVIOUS_NOTE,
        '',
        'The dynamic fit frees the command mapping and the delay; its yaw response otherwise '
        'comes from the wheel PID loop (Kp 4 N s, Ki 500 N, torque limit 7 N m), the ground '
        'friction (μ 0.85, skid) and the inertia. Each candidate the issue names was added as '
        'a fourth free parameter within physical bounds, and the preset fit repeated as '
        'shipped (from the kinematic preset, 10 evaluations, the shipped objective); then '
        'leave-one-run-out from that fit (the protocol above). Predicted RMSE ÷ the '
        "robot's on course C (both runs fitted), and fitted on one run → predicting the other:",
        '',
        *table,
        '',
        'None is shipped. μ leaves the optimum where it was (×0.83 / ×0.74); Kp and the torque '
        'limit move the fuzzy prediction the wrong way (×0.73, ×0.69), Kp barely determined '
        '(8.6 ± 6.2 N s; 1.5 fitted on the fuzzy run alone, 2.5 on pure pursuit), and none of '
        'the three transfers better both ways. Only the integral gain meets 20 % on course C, '
        "and only in a local minimum whose cost is 11 % above the preset's: it trades the delay"
        ' (8 ± 11 ms instead of 42 ms) for an integral gain five times smaller, and fitted on '
        "one law it predicts the other at ×0.77 / ×0.67, worse than the preset's ×0.80 / ×0.86 "
        'both ways: a parameter that fits course C, not the robot. Fixed values on the preset '
        '(no refit) show why: most move the two runs in opposite directions, and those that '
        'raise both (a delay of 65 ms instead of 42, Ki 250 N) raise the cost (299, 281), i.e. '
        "move the corners away from the robot's. μ 0.6 / 1.1 / 1.3 gives pure pursuit ×0.85 / "
        '×0.83 / ×0.91 and fuzzy ×0.62 / ×0.83 / ×0.68; a torque limit of 2.5 / 12 N m ×0.96 / '
        '×0.82 and ×0.54 / ×0.68; a wheel speed limit of 1.7 m/s (2.2) ×0.99 and ×0.56; Kp 1 / '
        '8 N s ×0.84 / ×0.82 and ×0.71 / ×0.77; the whole wheel loop softer or stiffer (Kp and '
        'Ki × 0.5 / × 2) ×0.84 / ×0.82 and ×0.71 / ×0.77 (cost 280 / 268); the 65 ms delay '
        '×0.87 and ×0.77, Ki 250 N ×0.84 and ×0.80. Fitted to the fuzzy run alone the three-'
        'parameter model reaches ×0.78 of its RMSE (pure pursuit alone: ×1.00): the fuzzy '
        'corner overshoots, 0.09–0.13 m, are not a shape the dynamic model makes in phase with '
        'the robot, whatever its wheel loop, friction or limits. Numbers from '
        '`scripts/sim_dynamic_candidates.py` (`--free NAME`, `--screen NAME=VALUE`), not '
        'recomputed by this report.',
        '',
        *_command_limit_investigation(),
    ]


def _command_limit_investigation() -> list[str]:
    """What the Jackal's own command acceleration limits do to both fits (measured once)."""
    rows = (
        ('kinematic preset (no limits)', '—', '269.6', '0.96', '0.91', '0.93', '0.87'),
        ('kinematic preset + limits, no refit', '—', '290.7', '0.96', '0.90', '0.95', '0.75'),
        (
            'kinematic refitted with the limits',
            'speed_gain 0.7642 ± 0.0107; delay_s 0.0308 ± 0.0157; '
            'turn_time_constant_s 0.0968 ± 0.0192',
            '289.1',
            '0.95',
            '0.90',
            '0.95',
            '0.73',
        ),
        ('dynamic preset (no limits)', '—', '263.3', '0.83', '0.74', '0.80', '0.86'),
        ('dynamic preset + ω limit only, no refit', '—', '263.2', '0.83', '0.74', '', ''),
        ('dynamic preset + v limit only, no refit', '—', '334.9', '0.82', '0.66', '', ''),
        ('dynamic preset + limits, no refit', '—', '333.9', '0.82', '0.66', '', ''),
        (
            "dynamic refitted with the limits (the preset's command, from the kinematic refit)",
            'cmd_linear_gain 0.7838 ± 0.0143; delay_s 0.0140 ± 0.0104; '
            'cmd_angular_gain_m 0.3737 ± 0.0114',
            '350.4',
            '0.78',
            '0.65',
            '0.76',
            '0.82',
        ),
        (
            'dynamic refitted with the limits, from the preset',
            'cmd_linear_gain 0.7079 ± 0.0148; delay_s 0.0459 ± 0.0077; '
            'cmd_angular_gain_m 0.3240 ± 0.0088',
            '319.8',
            '0.83',
            '0.65',
            '0.82',
            '0.81',
        ),
    )
    table = [
        '| model, command limits 20 m/s² and 25 rad/s² | fitted ± 1σ | ½‖r‖² | pp_C | fzy_C '
        '| fzy_C → pp_C | pp_C → fzy_C |',
        '|---|---|---|---|---|---|---|',
    ]
    for name, value, cost, *ratios in rows:
        cells = ' | '.join(f'×{r}' if r else '—' for r in ratios)
        table.append(f'| {name} | {value} | {cost} | {cells} |')
    return [
        "The Jackal's own command acceleration limits were tried last, as fixed, documented "
        'values, not fitted: the stock base controller (`jackal_velocity_controller`, a '
        'ros_control `diff_drive_controller`, jackal/jackal `jackal_control/config/control.yaml`)'
        ' clamps the change of the commanded v to 20 m/s² and of ω to 25 rad/s² per control '
        'update, i.e. 0.4 m/s and 0.5 rad/s per 20 ms command period. The simulator has them as '
        '`cmd_max_linear_accel_mps2` and `cmd_max_angular_accel_radps2` (off, 0, in every '
        'shipped config). Both presets with the limits added (no refit), then refitted with '
        "them fixed (kinematic: the fit's own start plus the limits; dynamic: as the preset, "
        'from that kinematic fit, and once from the preset plus the limits), and '
        'leave-one-run-out from each (the protocol above):',
        '',
        *table,
        '',
        'Not adopted: the limits move the dynamic fuzzy prediction away from the robot (×0.65–'
        '×0.66 instead of ×0.74) at a higher cost (320–350 instead of 263) with no better '
        "transfer (×0.76–×0.82 / ×0.81–×0.82 instead of ×0.80 / ×0.86), and the kinematic one's "
        'transfer from pure pursuit to the fuzzy run drops from ×0.87 to ×0.73. The ω limit '
        'never binds on the '
        'fuzzy law: on course C its command changes by at most 0.26 rad/s per period (13 '
        'rad/s², the kinematic preset; pure pursuit jumps by up to 2.4 rad/s twice, at waypoint '
        'switches), so the sharper fuzzy ω is not a rate the controller would cut, and the ω '
        'limit alone leaves the dynamic fit as it was (263.2). The v limit acts only at the '
        'launch from rest, ramping 0 → 2 m/s over 0.1 s instead of the step that kicks the '
        "dynamic model's torque-limited start (pure pursuit's e(s) at 0.5 m: 0.028 → 0.016 m): "
        'it changes e(s) up to the first corners only (the fuzzy cost of the first 21 m: '
        '60 → 123, the same from there on), and there the real runs agree better with the step. '
        'Numbers from '
        '`scripts/sim_dynamic_candidates.py --screen NAME=VALUE`, `hrbr-nav sim calibrate '
        '--from-runs` with `--initial` a config carrying the limits, and '
        '`scripts/sim_preset_loo.py --model M FILE`, not recomputed by this report.',
    ]


def page(
    sources: PageSources,
    *,
    runs: tuple[RealRun, ...],
    rows: list[dict[str, float | str | bool]],
    kin_record: dict[str, object],
    dyn_record: dict[str, object],
    loo: list[tuple[str, Comparison, dict[str, FittedValue]]],
    comparisons: list[Comparison],
) -> str:
    """Return the Markdown of ``docs/sim_to_real.md`` (module doc).

    Args:
        sources: the files the page names and the fit budgets.
        runs: the real runs.
        rows: one metrics row per (model, run), the paper's simulation included.
        kin_record: the kinematic preset's ``calibration`` record.
        dyn_record: the dynamic preset's.
        loo: the leave-one-run-out predictions: (runs fitted, prediction, fitted values).
        comparisons: every model's comparison with every run.
    """
    kin_fit = kin_record['fitted']
    assert isinstance(kin_fit, dict)  # noqa: S101
    gain = kin_fit['speed_gain']
    delay = kin_fit['delay_s']
    lag = kin_fit['turn_time_constant_s']
    kin_names = list(kin_fit)
    correlation = kin_record['correlation']
    assert isinstance(correlation, list)  # noqa: S101 - written by preset_text
    corr = float(correlation[kin_names.index('delay_s')][kin_names.index('turn_time_constant_s')])
    dyn_fit = dyn_record['fitted']
    assert isinstance(dyn_fit, dict)  # noqa: S101
    dyn_gain = dyn_fit['cmd_linear_gain']
    dyn_delay = dyn_fit['delay_s']
    dyn_c = dyn_fit['cmd_angular_gain_m']
    dyn_speed = dyn_gain['value'] * runs[0].speed_mps * 1.950 / (2.0 * 0.9782)
    speed = gain['value'] * runs[0].speed_mps
    turns = 'harder' if dyn_c['value'] > 0.275 else 'less'
    speed_sigma = (gain['sigma'] or math.nan) * runs[0].speed_mps
    figure = Path(sources.figure)
    try:
        figure_link = figure.relative_to(sources.docs.parent)
    except ValueError:
        figure_link = figure
    out = [
        '# Sim-to-real: the models against the real Jackal runs',
        '',
        f'Generated by `hrbr-nav sim report --runs {sources.runs}` (do not edit by hand). Fit: '
        '`hrbr-nav sim calibrate --from-runs` (`hrbr_fuzzy_nav/calibration/fit.py`); comparison: '
        '`hrbr-nav sim validate` (`hrbr_fuzzy_nav/calibration/validate.py`).',
        '',
        '## The runs',
        '',
        '| run | law | kind | distinct poses / samples | step between new poses |',
        '|---|---|---|---|---|',
    ]
    for run in runs:
        out.append(
            f'| {run.name} | {run.law} | {run.kind}: {run.kind_reason} | {run.x_m.size} / '
            f'{run.n_samples} | {run.pose_step_m:.4f} m (IQR {100 * run.pose_step_spread:.1f} %) |'
        )
    step = float(sum(run.pose_step_m for run in runs) / len(runs))
    out += [
        '',
        'The distance between consecutive new poses is the same everywhere on the course (IQR '
        'about 2 % of the median, in turns as on the straights) and longer gaps are whole '
        'multiples of it, while the number of log rows per pose varies from 1 to 20: the poses, '
        'not the rows, come at a fixed rate, and the robot kept a constant speed (no slow-down '
        'in turns, so no rim-speed clamp in the kinematic preset). The rate itself is not in '
        f"the data: {step:.4f} m per pose is {step * 50:.2f} m/s at the EKF's usual 50 Hz, more "
        'than a Jackal can drive, so the logger received only some of the poses. With the '
        f'fitted speed below ({speed:.3f} m/s) the poses came every {1000 * step / speed:.1f} '
        f'ms ({speed / step:.1f} Hz).',
        '',
        '## Predicted vs real',
        '',
        "Each model drives the run's law on course C from where the real run started, closed "
        'loop at 50 Hz; the real metrics are `hrbr-nav score` on the bag (Table 10). Path RMS: '
        'RMS distance between the real and the simulated driven paths.',
        '',
        comparison_table(rows, markdown=True),
        '',
        '### Targets (issue 10 §3, course C = the fitting data)',
        '',
        *_target_lines(comparisons),
        '',
        f'![paths and e(s)]({figure_link})',
        '',
        '## Fitted parameters (± 1σ)',
        '',
        '| preset | parameter | value | 1σ | bounds | meaning |',
        '|---|---|---|---|---|---|',
        *_fitted_rows('kinematic', kin_record),
        *_fitted_rows('dynamic', dyn_record),
        '',
        f'Kinematic time base: {kin_record["time_base"]}. Dynamic: {dyn_record["time_base"]}.',
        '1σ is the linearised uncertainty s²(JᵀJ)⁻¹ inflated by the autocorrelation length of '
        'the residuals along the course '
        f'(kinematic: {kin_record["autocorrelation_samples"]} grid samples of 0.1 m).',
        '',
        '## What the fit says about the robot',
        '',
        f'- **Slower than commanded** (or turning more: positions cannot tell which). With the '
        f'kinematic time base the effective speed is {speed:.3f} ± {speed_sigma:.3f} m/s for the '
        f"2.0 m/s command (speed gain {gain['value']:.3f}), close to the 1.5 m/s of the paper's "
        'text; the same paths are driven at 2.0 m/s by a robot turning '
        f'{1 / gain["value"]:.2f}× more than commanded: a path fixes only the ratio of turn to '
        'speed gain (and delay × speed). A timed recording of the robot (monotonic stamps) '
        'separates them; `sim calibrate --from-runs` then fits the turn gain as well.',
        f'- **Response time**: delay {1000 * delay["value"]:.0f} ± '
        f'{1000 * (delay["sigma"] or math.nan):.0f} ms (the simulator default is 75 ms) and a '
        f'yaw lag of {1000 * lag["value"]:.0f} ± {1000 * (lag["sigma"] or math.nan):.0f} ms. '
        f'The two trade off (correlation {corr:+.2f}); their sum, '
        f'{1000 * (delay["value"] + lag["value"]):.0f} ms or '
        f'{speed * (delay["value"] + lag["value"]):.2f} m of travel, is what the paths fix.',
        f'- The dynamic model agrees: its command factor g = {dyn_gain["value"]:.4f} ± '
        f"{dyn_gain['sigma'] or math.nan:.4f} (the authors' 0.9782) gives a steady "
        f'{dyn_speed:.3f} m/s at the 2 m/s command, and its delay is '
        f'{1000 * dyn_delay["value"]:.0f} ± {1000 * (dyn_delay["sigma"] or math.nan):.0f} ms on '
        'top of its own wheel-loop response (about 0.1 s). It also turns '
        f"{turns} than the authors' mapping: c = {dyn_c['value']:.4f} ± "
        f'{dyn_c["sigma"] or math.nan:.4f} m '
        'instead of 0.275 m (g and c are correlated, see the preset file).',
        '- **Where the models fall short**: every preset row predicts a smaller RMSE and max '
        'error than the robot had. The real fuzzy run overshoots the first two corners '
        '(s ≈ 17 and 22 m) and the last (s ≈ 101 m) by 0.09–0.13 m where the models stay at '
        '0.05–0.07 m (figure), and its straights sit closer to the line; nothing in the bounds '
        'reproduces those and the pure pursuit corners at once. The fit matches e(s), and what '
        'it cannot explain it leaves out, which lowers the predicted RMSE: the kinematic '
        'preset meets the 10 % target, the dynamic one misses 20 % on the fuzzy run. The '
        "dynamic preset's pose is the robot's own estimate, as the real runs' poses are (next "
        'sections): that fits both runs better and pure pursuit closely, not the fuzzy run. '
        'Matching the RMSE or the error envelope instead does not carry better to the other '
        'law, and neither does a fourth free parameter of the dynamic model (friction, a '
        'wheel PID gain, the torque limit): the one that meets 20 % on course C, the PID integral '
        "gain, is a worse optimum and transfers worse; nor do the Jackal controller's own "
        'command acceleration limits (20 m/s², 25 rad/s², fixed as documented): the ω limit '
        'never binds on the fuzzy law and the v limit only softens the launch, both fits get '
        'worse (next sections).',
        '',
        '## Leave one run out',
        '',
        'Each model refitted on one run only (from its preset, no global stage; '
        f'{sources.loo_evaluations} evaluations for the kinematic model, '
        f'{sources.dynamic_loo_evaluations} for the dynamic one), then predicting the other run. '
        'Both runs are on course C, so this checks the transfer between laws, not between '
        'courses:',
        '',
        '| model | fitted on | fitted values ± 1σ | predicts | RMSE m sim / real | '
        'CCT s sim / real |',
        '|---|---|---|---|---|---|',
    ]
    for names, prediction, values in loo:
        m = prediction.metrics()
        fitted_text = '; '.join(
            f'{name} {v.value:.4f} ± {v.sigma:.4f}' for name, v in values.items()
        )
        out.append(
            f'| {prediction.model_label.split()[0]} | {names} | {fitted_text} | '
            f'{prediction.run.name} | {m["rmse_sim_m"]:.4f} / {m["rmse_real_m"]:.4f} '
            f'(×{m["rmse_ratio"]:.2f}) | {m["cct_sim_s"]:.2f} / {m["cct_real_s"]:.2f} '
            f'({100 * (float(m["cct_ratio"]) - 1):+.2f} %) |'
        )
    for model in ('kinematic', 'dynamic'):
        ratios = [
            float(p.metrics()['rmse_ratio']) for _, p, _ in loo if p.model_label.startswith(model)
        ]
        if ratios:
            out.append('')
            out.append(
                f"{model.capitalize()}, fitted on one law, predicts the other law's RMSE at "
                f"×{min(ratios):.2f}–×{max(ratios):.2f} of the robot's (the preset fitted on "
                'both: see the table above).'
            )
    out += ['', *_odometry_section(dyn_record, comparisons, loo)]
    out += ['', *_objective_investigation(), '', *_parameter_investigation()]
    out += [
        '',
        '## Reproduce',
        '',
        '```bash',
        str(kin_record['command']),
        str(dyn_record['command']),
        f'hrbr-nav sim validate --runs {sources.runs} --model kinematic --vehicle-config '
        f'{sources.kinematic_preset} --plot kin.png',
        f'hrbr-nav sim report --runs {sources.runs}',
        '```',
        '',
        'Wall time here (2 cores shared with other jobs, load about 12): kinematic fit about '
        '70 s, dynamic fit about 3–10 min, this report about 2–8 min (mostly the dynamic '
        'leave-one-out fits; `--no-dynamic-loo` skips them).',
        '',
    ]
    return '\n'.join(out)
