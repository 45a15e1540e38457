"""Tests of the comparison's tables: the percent change, table.json and table.md."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hrbr_fuzzy_nav.comparison.plan import CompareSettings, plan_jobs
from hrbr_fuzzy_nav.comparison.tables import (
    ROBOT_PRESET_VARIANT,
    TABLE_SCHEMA,
    build_table,
    format_table_md,
    percent_changes,
)
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.metrics import Score
from hrbr_fuzzy_nav.paper import (
    TABLE_10,
    TABLE_11,
    TABLE_11_INCONSISTENT,
    paper_percent_change,
    percent_change,
)
from hrbr_fuzzy_nav.runner import TRACE_COLUMNS, RunResult


def _score(rmse_m: float, max_error_m: float, cct_s: float) -> Score:
    return Score(
        rmse_m=rmse_m,
        max_error_m=max_error_m,
        cct_s=cct_s,
        rmse_time_weighted_m=rmse_m,
        rms_nearest_m=rmse_m,
        max_nearest_m=max_error_m,
        completion_time_s=cct_s,
        completed=True,
        path_length_m=2.0 * cct_s,
        saturation_fraction=0.0,
        mean_abs_angular_accel_radps2=1.0,
        n_samples=2,
        n_scored=2,
    )


def _fake_result(course: str, law: str, score: Score) -> RunResult:
    trace = np.zeros((2, len(TRACE_COLUMNS)))
    trace[1, TRACE_COLUMNS.index('t_s')] = 0.02
    trace[:, TRACE_COLUMNS.index('omega_cmd')] = [0.5, -1.5]
    return RunResult(course, law, 'kinematic', 50.0, trace, score, 0.02, 0.001)


def test_percent_changes_by_hand() -> None:
    baseline = {'rmse_m': 0.2, 'max_error_m': 0.5, 'cct_s': 10.0}
    fuzzy = {'rmse_m': 0.15, 'max_error_m': 0.6, 'cct_s': 9.5}
    changes = percent_changes(baseline, fuzzy)
    # (0.15 - 0.2) / 0.2 = -25 %, (0.6 - 0.5) / 0.5 = +20 %, (9.5 - 10) / 10 = -5 %
    assert changes == pytest.approx({'rmse_m': -25.0, 'max_error_m': 20.0, 'cct_s': -5.0})


def test_percent_changes_missing_or_zero_baseline_is_none() -> None:
    changes = percent_changes({'rmse_m': 0.0, 'max_error_m': None}, {'rmse_m': 0.1, 'cct_s': 3.0})
    assert changes == {'rmse_m': None, 'max_error_m': None, 'cct_s': None}
    assert math.isnan(percent_change(0.0, 1.0))
    assert math.isnan(percent_change(math.nan, 1.0))


def test_paper_table_11_follows_from_table_10_except_two_cells() -> None:
    # Hand: course 2 sim RMSE (0.0306 - 0.051) / 0.051 = -40 %; course 1 sim ME
    # (0.2385 - 0.2561) / 0.2561 = -6.872 %, printed -2.4428 % (one of the two inconsistencies).
    assert paper_percent_change(2, 'sim', 'rmse_m') == pytest.approx(-40.0, abs=1e-9)
    assert paper_percent_change(1, 'sim', 'max_error_m') == pytest.approx(-6.8723, abs=1e-3)
    assert paper_percent_change(1, 'exp', 'cct_s') is None
    checked = 0
    for (number, trial), printed in TABLE_11.items():
        for metric, value in printed.items():
            recomputed = paper_percent_change(number, trial, metric)
            if value is None:
                assert recomputed is None
                continue
            assert recomputed is not None
            if (number, trial, metric) in TABLE_11_INCONSISTENT:
                assert abs(recomputed - value) > 1.0
            else:
                assert recomputed == pytest.approx(value, abs=6e-3)
                checked += 1
    assert checked == 15
    assert set(TABLE_10) == set(TABLE_11)


def test_build_table_percent_change_from_made_up_metrics() -> None:
    settings = CompareSettings(courses=('course2_c',), model='kinematic', sweeps=False)
    jobs = plan_jobs(settings)
    scores = {'hrbr_fuzzy': _score(0.03, 0.12, 52.0), 'pure_pursuit': _score(0.06, 0.10, 53.0)}
    results = [_fake_result('course2_c', j.spec.law, scores[j.spec.law]) for j in jobs]
    table = build_table(settings, jobs, results, executor_name='test', wall_time_s=1.0)
    assert table['schema'] == TABLE_SCHEMA
    comparison, runs = table['comparison'], table['runs']
    assert isinstance(comparison, list)
    assert isinstance(runs, list)
    (row,) = comparison
    # (0.03 - 0.06) / 0.06 = -50 %, (0.12 - 0.10) / 0.10 = +20 %, (52 - 53) / 53 = -1.8868 %
    assert row['percent_change'] == pytest.approx(
        {'rmse_m': -50.0, 'max_error_m': 20.0, 'cct_s': -100.0 / 53.0}
    )
    assert row['sign_agrees'] == {'rmse_m': True, 'max_error_m': False, 'cct_s': True}
    assert row['paper']['table_10_sim']['pure_pursuit']['rmse_m'] == 0.0510
    assert runs[0]['max_abs_omega_radps'] == 1.5
    text = format_table_md(table)
    assert '| course2_c | RMSE | -50.0 % | -40.0 % | -40.0 % | yes |' in text
    with pytest.raises(InputError, match='results'):
        build_table(settings, jobs, results[:1], executor_name='test', wall_time_s=1.0)


def test_robot_rows_put_paper_default_and_preset_beside_table_10(tmp_path: Path) -> None:
    settings = CompareSettings(courses=('course2_c', 'step_3m'), sweeps=False, variants=True)
    jobs = plan_jobs(settings, work_dir=tmp_path)
    preset = [j for j in jobs if j.variant == ROBOT_PRESET_VARIANT]
    assert {j.spec.model for j in preset} == {'kinematic'}
    assert {Path(str(j.spec.vehicle_config)).name for j in preset} == {'kinematic_real.yaml'}
    # Made-up metrics: the default model 0.05 m, the preset 0.02 m (fuzzy) and 0.03 m (pp).
    default = {'hrbr_fuzzy': _score(0.05, 0.2, 53.0), 'pure_pursuit': _score(0.05, 0.2, 53.0)}
    calibrated = {'hrbr_fuzzy': _score(0.02, 0.1, 52.0), 'pure_pursuit': _score(0.03, 0.1, 53.0)}
    results = [
        _fake_result(
            j.course,
            j.spec.law,
            (calibrated if j.variant == ROBOT_PRESET_VARIANT else default)[j.spec.law],
        )
        for j in jobs
    ]
    table = build_table(settings, jobs, results, executor_name='test', wall_time_s=1.0)
    robot = table['robot']
    assert isinstance(robot, list)
    # step_3m is not a paper course: no robot to compare with; course 2 × 2 laws × 3 sources.
    assert [(r['run'], r['law'], r['source']) for r in robot] == [
        (course, law, source)
        for course in ('course2_c',)
        for law in ('hrbr_fuzzy', 'pure_pursuit')
        for source in ('paper', 'default', 'preset')
    ]
    fuzzy_preset = robot[2]
    robot_fuzzy = TABLE_10[2, 'exp']['hrbr_fuzzy']
    assert fuzzy_preset['rmse_real_m'] == robot_fuzzy.rmse_m
    # 0.02 / 0.0195 = 1.0256; CCT 52.0 / 52.4711 = 0.99102
    assert fuzzy_preset['rmse_ratio'] == pytest.approx(0.02 / 0.0195)
    assert fuzzy_preset['cct_ratio'] == pytest.approx(52.0 / 52.4711)
    assert robot[0]['rmse_ratio'] == pytest.approx(0.0306 / 0.0195)
    text = format_table_md(table)
    assert "## Against the robot (paper Table 10's experiments)" in text
    assert (
        '| kinematic preset (config/kinematic_real.yaml) | course2_c (hrbr_fuzzy) '
        '| 0.0200 / 0.0195 (×1.03) | 0.1000 / 0.1269 (×0.79) | 52.00 / 52.47 (-0.90 %) |'
    ) in text
    assert (
        "| paper's simulation (Table 10) | course2_c (pure_pursuit) "
        '| 0.0510 / 0.0245 (×2.08) | 0.2289 / 0.1122 (×2.04) | 53.28 / 52.91 (+0.69 %) |'
    ) in text
    assert '| dynamic, default (this project) | course2_c (hrbr_fuzzy) | 0.0500 / 0.0195' in text


def test_robot_rows_without_variants_and_a_missing_cct() -> None:
    settings = CompareSettings(courses=('course1_figure8',), sweeps=False)
    jobs = plan_jobs(settings)
    results = [_fake_result(j.course, j.spec.law, _score(0.1, 0.3, 10.0)) for j in jobs]
    table = build_table(settings, jobs, results, executor_name='test', wall_time_s=1.0)
    robot = table['robot']
    assert isinstance(robot, list)
    assert [r['source'] for r in robot] == ['paper', 'default', 'paper', 'default']
    # Course 1 pure pursuit on the robot: stopped by hand, no CCT in Table 10.
    assert TABLE_10[1, 'exp']['pure_pursuit'].cct_s is None
    assert math.isnan(float(robot[3]['cct_ratio']))
    assert (
        '| dynamic, default (this project) | course1_figure8 (pure_pursuit) '
        '| 0.1000 / 0.1078 (×0.93) | 0.3000 / 2.3120 (×0.13) | 10.00 / — |'
    ) in format_table_md(table)
