"""CMA-ES tuning: seeded and reproducible bit for bit, the same on a Dask cluster, the CLI."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.control.fuzzy import format_fis, read_fis
from hrbr_fuzzy_nav.control.registry import law_params
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.tuning.cmaes import TuneProblem, tune
from hrbr_fuzzy_nav.tuning.objective import plant_variants
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.kinematic import KinematicParams

PROVISIONAL = Path(__file__).parents[3] / 'data' / 'tuning' / 'kinematic_provisional.yaml'
PRESET = KinematicParams(use_wheel_saturation=False, speed_gain=0.76, delay_s=0.079)


def _problem(law: str, seed: int, budget: int = 60) -> TuneProblem:
    return TuneProblem(
        base=law_params(law),
        courses=(load_course('step_3m'), load_course('line_offset_1m')),
        kinematic=PRESET,
        variants=plant_variants(2),
        budget=budget,
        seed=seed,
        popsize=6,
    )


def test_the_same_seed_gives_the_same_result_bit_for_bit() -> None:
    first = tune(_problem('hrbr_fuzzy', seed=4))
    second = tune(_problem('hrbr_fuzzy', seed=4))
    other = tune(_problem('hrbr_fuzzy', seed=5))
    assert first.x_best.tobytes() == second.x_best.tobytes()
    assert [g.best_cost for g in first.history] == [g.best_cost for g in second.history]
    assert first.system is not None
    assert second.system is not None
    assert format_fis(first.system) == format_fis(second.system)
    assert other.x_best.tobytes() != first.x_best.tobytes()
    # The budget counts runs: 4 reference runs + 6 × 2 courses × 2 variants per generation.
    assert first.runs == 4 + 2 * 24
    assert first.cost_best <= first.cost_nominal


def test_pure_pursuit_tunes_its_lookahead() -> None:
    result = tune(_problem('pure_pursuit', seed=1, budget=100))
    assert result.system is None
    assert 0.125 <= result.params.number('lookahead_distance') <= 2.0
    assert result.cost_best <= result.cost_nominal


def test_a_dask_cluster_gives_the_local_result() -> None:
    distributed = pytest.importorskip('distributed')
    local = tune(_problem('hrbr_fuzzy', seed=2))
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = tune(_problem('hrbr_fuzzy', seed=2), executor=client.get_executor(pure=False))
    assert remote.x_best.tobytes() == local.x_best.tobytes()
    assert remote.cost_best == local.cost_best


def test_the_tune_command_writes_a_fis_that_fis_eval_loads(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / 'tuned.fis'
    report = tmp_path / 'report'
    code = main(
        [
            'tune',
            '--courses', 'step_3m',
            '--law', 'hrbr_fuzzy',
            '--vehicle-config', str(PROVISIONAL),
            '--budget', '30',
            '--popsize', '4',
            '--seed', '3',
            '-o', str(out),
            '--report', str(report),
            '--holdout', 'random:1',
            '--no-dynamic-report',
        ]
    )  # fmt: skip
    assert code == 0
    system = read_fis(out)
    assert len(system.rules) == 40
    for name in ('report.md', 'report.json', 'convergence.png', 'membership.png'):
        assert (report / name).is_file(), name
    text = (report / 'report.md').read_text(encoding='utf-8')
    assert '| kinematic | hold-out | random_1 |' in text
    rows = tmp_path / 'in.csv'
    rows.write_text('0.1,0.2,0.3,0.1,2\n', encoding='utf-8')
    capsys.readouterr()
    assert main(['fis', 'eval', str(out), str(rows)]) == 0
    assert np.isfinite(float(capsys.readouterr().out.split()[-1]))


@pytest.mark.parametrize('law', ['hrbr_fuzzy', 'pure_pursuit'])
def test_tune_writes_a_law_parameter_file_that_run_reads(
    law: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Issue 17 §1: the files tune writes are law-parameter files (--law-params).
    out = tmp_path / f'{law}.yaml'
    argv = ['tune', '--courses', 'step_3m', '--law', law, '--budget', '30', '--popsize', '4']
    assert main([*argv, '--seed', '1', '-o', str(out), '--tune-far-point']) == 0
    text = out.read_text(encoding='utf-8')
    assert text.startswith('# hrbr-nav tune: ')
    assert f'\nlaw: {law}\n' in text
    if law == 'hrbr_fuzzy':
        assert '\nfis_file: hrbr_fuzzy.fis\n' in text  # beside the YAML, named relative to it
        assert len(read_fis(tmp_path / 'hrbr_fuzzy.fis').rules) == 40
    else:
        assert '\nlookahead_distance: ' in text
    capsys.readouterr()
    assert main(['run', '--course', 'step_3m', '--law-params', str(out), '--json']) == 0
    assert f'"law": "{law}"' in capsys.readouterr().out


@pytest.mark.parametrize(
    ('argv', 'needle'),
    [
        (['--law', 'hrbr_fuzzy', '-o', 'x.json'], '-o: hrbr_fuzzy writes a .fis or .yaml file'),
        (['--law', 'pure_pursuit', '--fis', 'x.fis', '-o', 'x.yaml'], '--fis: is a parameter of'),
        (['--law', 'pure_pursuit', '-o', 'x.fis'], '-o: pure_pursuit writes a .yaml file'),
        (['-o', 'x.fis', '--budget', '0'], '--budget: must be >= 28 closed-loop runs'),
        (['-o', 'x.fis', '--budget', '5'], '--budget: must be >= 28 closed-loop runs'),
        (['-o', 'x.fis', '--seed', '-1'], '--seed: must be >= 0'),
    ],
)
def test_bad_tune_input_exits_2_with_one_line(
    argv: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = [a if not a.startswith('x.') else str(tmp_path / a) for a in argv]
    code = main(['tune', '--courses', 'step_3m', *argv])
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err
    assert err.startswith('error: ')
    assert len(err.strip().splitlines()) == 1


def test_closed_loop_refuses_an_unreadable_fis_before_starting(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / 'bad.fis'
    bad.write_text('[System]\nName=broken\n', encoding='utf-8')
    code = main(['closed-loop', '--course', 'step_3m', '--law', 'hrbr_fuzzy', '--fis', str(bad)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith(f'error: {bad}')


@pytest.mark.slow
def test_tuning_on_the_dynamic_model_runs_one_by_one() -> None:
    problem = TuneProblem(
        base=law_params('pure_pursuit'),
        courses=(load_course('step_3m'),),
        model='dynamic',
        dynamic=JackalParams(),
        variants=plant_variants(1),
        budget=3,
        seed=0,
        popsize=2,
    )
    result = tune(problem)
    assert result.runs == 3
    assert len(result.history) == 1
    assert result.cost_best <= result.cost_nominal
