"""Tests of ``hrbr-nav compare``: planning, the percent change, the files, and the executors."""

from __future__ import annotations

from dataclasses import replace
import json
import math
from pathlib import Path
import sys

import numpy as np
import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.compare import (
    TABLE_SCHEMA,
    CompareSettings,
    Job,
    build_table,
    format_table_md,
    local_executor,
    percent_changes,
    plan_jobs,
    run_specs,
)
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.experiment import RunSpec
from hrbr_fuzzy_nav.metrics import Score
from hrbr_fuzzy_nav.paper import (
    TABLE_10,
    TABLE_11,
    TABLE_11_INCONSISTENT,
    paper_percent_change,
    percent_change,
)
from hrbr_fuzzy_nav.runner import TRACE_COLUMNS, RunResult

PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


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


def test_plan_jobs_counts_and_groups(tmp_path: Path) -> None:
    full = plan_jobs(CompareSettings())
    assert [j.group for j in full].count('main') == 6
    assert [j.group for j in full].count('k_sweep') == 6
    assert [j.group for j in full].count('lookahead_sweep') == 6
    assert [j.group for j in full].count('step') == 6
    assert all(j.spec.model == 'dynamic' for j in full)
    quick = plan_jobs(CompareSettings(courses=('course2_c',), model='kinematic', quick=True))
    assert len(quick) == 2 + 2 + 2 + 2
    variants = plan_jobs(
        CompareSettings(courses=('step_3m',), laws=('pure_pursuit',), sweeps=False, variants=True),
        work_dir=tmp_path,
    )
    names = [j.variant for j in variants if j.group == 'variant']
    assert 'rate_1khz' in names
    assert 'rolling_start' in names
    run_up = next(j for j in variants if j.variant == 'rolling_start')
    assert run_up.course == 'step_3m'
    assert Path(run_up.spec.course_name).is_file()
    with pytest.raises(InputError, match='courses'):
        plan_jobs(CompareSettings(courses=()))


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


def _check_run_record(record: dict[str, object]) -> None:
    assert isinstance(record['course'], str)
    assert isinstance(record['law'], str)
    assert isinstance(record['control_rate_hz'], float)
    assert isinstance(record['sim_time_s'], float)
    assert isinstance(record['max_abs_omega_radps'], float)
    metrics = record['metrics']
    assert isinstance(metrics, dict)
    for key in ('rmse_m', 'max_error_m', 'cct_s', 'rms_nearest_m', 'rmse_time_weighted_m'):
        assert isinstance(metrics[key], float)
        assert metrics[key] >= 0.0
    assert isinstance(metrics['completed'], bool)
    assert isinstance(metrics['n_scored'], int)


@pytest.mark.slow
def test_reduced_compare_writes_files_with_schema(tmp_path: Path) -> None:
    out = tmp_path / 'results'
    argv = ['compare', '--courses', 'course2_c', '--quick', '--delay', '0.068', '--jobs', '2']
    assert main([*argv, '--out', str(out)]) == 0
    table = json.loads((out / 'table.json').read_text(encoding='utf-8'))
    assert table['schema'] == TABLE_SCHEMA
    assert table['settings']['model'] == 'kinematic'
    assert table['settings']['delay_effective_s'] == 0.068
    assert set(table) >= {
        'package_version',
        'settings',
        'executor',
        'wall_time_s',
        'runs',
        'comparison',
        'k_sweep',
        'lookahead_sweep',
        'step_runs',
        'variants',
        'figures',
    }
    assert [(r['course'], r['law']) for r in table['runs']] == [
        ('course2_c', 'hrbr_fuzzy'),
        ('course2_c', 'pure_pursuit'),
    ]
    for record in table['runs']:
        _check_run_record(record)
        assert record['metrics']['completed'] is True
    by_law = {r['law']: r['metrics'] for r in table['runs']}
    (row,) = table['comparison']
    assert row['percent_change'] == pytest.approx(
        percent_changes(by_law['pure_pursuit'], by_law['hrbr_fuzzy'])
    )
    assert row['paper']['table_11_sim']['rmse_m'] == -40.0
    assert [r['far_point_k'] for r in table['k_sweep']['runs']] == [0.5, 0.95]
    sweep = table['lookahead_sweep']['runs']
    assert [r['paper_sqrt_mse_m'] for r in sweep] == [0.5254, 0.5338]
    assert all(r['sqrt_mse_m'] == r['metrics']['rmse_m'] for r in sweep)
    assert len(table['step_runs']['runs']) == 2
    assert table['variants'] == []
    for relative in table['figures'].values():
        assert (out / relative).read_bytes()[:8] == PNG_SIGNATURE
    assert set(table['figures']) == {'course2_c', 'k_sweep', 'lookahead_sweep', 'step_omega'}
    markdown = (out / 'table.md').read_text(encoding='utf-8')
    assert '## Fuzzy vs pure pursuit: percent change (paper Table 11)' in markdown
    assert '| 0.40 |' in markdown


def test_compare_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(['compare', '--jobs', '0', '--out', str(tmp_path)]) == 2
    assert '--jobs' in capsys.readouterr().err
    assert main(['compare', '--courses', 'no_such_course', '--out', str(tmp_path)]) == 2
    assert 'no_such_course' in capsys.readouterr().err


def test_compare_without_distributed_exits_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, 'distributed', None)  # makes the import fail
    code = main(['compare', '--quick', '--dask', 'tcp://127.0.0.1:1', '--out', str(tmp_path)])
    assert code == 2
    assert 'cluster' in capsys.readouterr().err


def _identity(result: RunResult) -> tuple[object, ...]:
    return (result.course, result.law, result.model, result.score, result.sim_time_s)


@pytest.mark.slow
def test_local_and_dask_executors_give_identical_results() -> None:
    distributed = pytest.importorskip(
        'distributed', reason='the Dask executor needs the optional "cluster" extra'
    )
    from hrbr_fuzzy_nav.compare import dask_executor

    base = RunSpec(course_name='line_offset_1m', law='pure_pursuit', model='kinematic')
    specs = [
        base,
        replace(base, law='hrbr_fuzzy', course_name='step_3m'),
        replace(base, model='dynamic', lookahead_distance=0.6),
    ]
    with local_executor(2) as executor:
        local = run_specs(specs, executor)
    with (
        distributed.LocalCluster(
            n_workers=1, processes=True, host='127.0.0.1', dashboard_address=None
        ) as cluster,
        dask_executor(cluster.scheduler_address) as executor,
    ):
        remote = run_specs(specs, executor)
    assert [_identity(r) for r in local] == [_identity(r) for r in remote]
    for a, b in zip(local, remote, strict=True):
        np.testing.assert_array_equal(a.trace, b.trace)


def test_job_course_names_the_users_course() -> None:
    job = Job('variant', RunSpec(course_name='work/x_runup.yaml', law='pure_pursuit'))
    assert job.course == 'work/x_runup.yaml'
    named = replace(job, course_name='course2_c')
    assert named.course == 'course2_c'
