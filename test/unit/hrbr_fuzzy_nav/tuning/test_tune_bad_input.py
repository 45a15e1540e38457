"""Bad numbers to ``tune`` and ``sensitivity`` name their option (issue 17 §6, defect 5)."""

from __future__ import annotations

from typing import TYPE_CHECKING
import warnings

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.tuning.sensitivity import SensitivityResult, wide_intervals

if TYPE_CHECKING:
    from pathlib import Path

BUDGET = (
    'error: --budget: must be >= 28 closed-loop runs for these options (the default '
    "controller's reference runs and one CMA-ES generation of 13 candidates, each driven on "
    '1 course(s) x 2 plant variant(s)), got '
)


@pytest.mark.parametrize(
    ('argv', 'line'),
    [
        *(
            (
                ['--popsize', n],
                'error: --popsize: must be an integer in [2, 10000] (CMA-ES needs at least 2 '
                f'candidates per generation; default 4 + 3 ln(d)), got {n}',
            )
            for n in ('0', '1', '-3')
        ),
        (
            ['--delay-spread', '-1'],
            'error: --delay-spread: must be a finite number in [0, 1) s, got -1.0',
        ),
        (['--delay-spread', 'nan'], 'error: --delay-spread: must be a finite number in [0, 1) s'),
        (
            ['--speed-spread', '1'],
            'error: --speed-spread: must be a finite number in [0, 1), got 1.0',
        ),
        (['--speed-spread', '-0.1'], 'error: --speed-spread: must be a finite number in [0, 1)'),
        # One message, with the real lower bound, for a budget of 0 and of 1 alike.
        (['--budget', '0'], f'{BUDGET}0'),
        (['--budget', '1'], f'{BUDGET}1'),
        (['--budget', '27'], f'{BUDGET}27'),
    ],
)
def test_bad_tune_numbers_exit_2_naming_the_option(
    argv: list[str], line: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / 'x.fis'
    code = main(['tune', '--courses', 'step_3m', '-o', str(out), *argv])
    err = capsys.readouterr().err.splitlines()
    assert code == 2
    assert len(err) == 1, err
    assert err[0].startswith(line), err[0]
    assert not out.exists()


@pytest.mark.parametrize('samples', ['5', '0', '-4', '100'])
def test_sobol_samples_must_be_a_power_of_two(
    samples: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter('error')  # SALib's UserWarning must not be reached
        argv = ['sensitivity', '--courses', 'step_3m', '--samples', samples]
        code = main([*argv, '-o', str(tmp_path / 'never')])
    assert code == 2
    assert capsys.readouterr().err.splitlines() == [
        'error: --samples: must be a power of two >= 2 with --method sobol (the base samples '
        f"of the Sobol' sequence, e.g. 32, 64, 128), got {samples}"
    ]
    assert not (tmp_path / 'never').exists()


def _result(st: float, st_conf: float) -> SensitivityResult:
    data = {'S1': [0.1, 0.0], 'S1_conf': [0.05, 0.0], 'ST': [st, 0.0], 'ST_conf': [st_conf, 0.0]}
    return SensitivityResult(
        method='sobol',
        names=('a', 'b'),
        indices={'rmse': data, 'max_error': data},
        runs=1,
        samples=8,
    )


def test_a_ci_wider_than_its_index_is_named() -> None:
    assert wide_intervals(_result(0.5, 0.1), top=1) == []
    assert wide_intervals(_result(0.2, 0.3), top=1) == [
        'rmse: 1 of the 1 factors shown have a 95 % CI wider than the index (e.g. a ST 0.200 '
        '± 0.300)',
        'max_error: 1 of the 1 factors shown have a 95 % CI wider than the index (e.g. a ST '
        '0.200 ± 0.300)',
    ]


def test_sensitivity_with_too_few_samples_warns(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ['sensitivity', '--law', 'pure_pursuit', '--courses', 'step_3m', '--samples', '2']
    assert main([*argv, '-o', str(tmp_path / 's')]) == 0
    err = [line for line in capsys.readouterr().err.splitlines() if line.startswith('warning')]
    assert err, 'a CI wider than its index is not reported'
    assert err[0].startswith('warning: --samples 2: rmse: ')
    assert 'have a 95 % CI wider than the index' in err[0]
