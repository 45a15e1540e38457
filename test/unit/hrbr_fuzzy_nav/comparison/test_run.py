"""Tests of a whole ``hrbr-nav compare`` run: the files it writes, and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.comparison import CompareSettings, format_results_doc
from hrbr_fuzzy_nav.comparison.tables import TABLE_SCHEMA, percent_changes
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run
from hrbr_fuzzy_nav.resources import config_dir

PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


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


@pytest.mark.slow
def test_compare_fis_drives_the_fuzzy_runs_and_is_named(tmp_path: Path) -> None:
    tuned = config_dir() / 'fuzzy' / 'hrbr_tuned.fis'
    out = tmp_path / 'tuned'
    argv = ['compare', '--courses', 'step_3m', '--quick', '--no-sweeps', '--jobs', '1']
    assert main([*argv, '--fis', str(tuned), '--out', str(out)]) == 0
    table = json.loads((out / 'table.json').read_text(encoding='utf-8'))
    assert table['settings']['fis_path'] == str(tuned)
    assert table['settings']['fis_label'] == f'`{tuned}`'
    assert f'Fuzzy system: `{tuned}`.' in (out / 'table.md').read_text(encoding='utf-8')
    assert f'- fuzzy system `{tuned}`' in format_results_doc(table, command='hrbr-nav compare')
    rmse = {r['law']: r['metrics']['rmse_m'] for r in table['runs']}

    def alone(law: str, fis: Path | None) -> float:
        values = () if fis is None else (('fis_file', str(fis)),)
        spec = RunSpec('step_3m', law, law_values=values)
        return execute_run(spec).score.rmse_m

    # The fuzzy row is the tuned controller's run (which differs from the shipped one's);
    # pure pursuit is unchanged.
    assert rmse['hrbr_fuzzy'] == pytest.approx(alone('hrbr_fuzzy', tuned), rel=1e-12)
    assert alone('hrbr_fuzzy', tuned) != pytest.approx(alone('hrbr_fuzzy', None), rel=1e-3)
    assert rmse['pure_pursuit'] == pytest.approx(alone('pure_pursuit', None), rel=1e-12)


def test_compare_without_fis_names_the_shipped_controller() -> None:
    settings = CompareSettings(courses=('step_3m',))
    assert settings.base_spec('step_3m', 'hrbr_fuzzy').law_value('fis_file') == ''
    assert 'config/fuzzy/hrbr_fuzzy.fis' in settings.fis_label
    with_fis = CompareSettings(
        courses=('step_3m',), law_values=(('hrbr_fuzzy', (('fis_file', 'x.fis'),)),)
    )
    assert with_fis.fis_path == 'x.fis'
    assert with_fis.base_spec('step_3m', 'pure_pursuit').law_values == ()
    fuzzy = with_fis.base_spec('step_3m', 'hrbr_fuzzy')
    assert dict(fuzzy.law_values)['fis_file'] == str(Path('x.fis').resolve())
