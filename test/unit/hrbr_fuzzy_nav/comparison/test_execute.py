"""Tests of the comparison's executors: local processes and Dask give identical results."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
import sys

import numpy as np
import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.comparison.execute import dask_executor, local_executor, run_specs
from hrbr_fuzzy_nav.experiment import RunSpec
from hrbr_fuzzy_nav.runner import RunResult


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
    base = RunSpec(course_name='line_offset_1m', law='pure_pursuit', model='kinematic')
    specs = [
        base,
        replace(base, law='hrbr_fuzzy', course_name='step_3m'),
        replace(base, model='dynamic').with_law_values(lookahead_distance=0.6),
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
