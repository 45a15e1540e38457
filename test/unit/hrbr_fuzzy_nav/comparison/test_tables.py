"""Tests of the comparison's tables: the percent change, table.json and table.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.comparison.plan import CompareSettings, plan_jobs
from hrbr_fuzzy_nav.comparison.tables import (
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
