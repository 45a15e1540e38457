"""The calibrated presets across processes: ``jackal_sim``'s vehicle_config (issue 10 §1).

``hrbr-nav closed-loop --vehicle-config`` hands the preset to the ``jackal_sim`` node's
``vehicle_config`` parameter; in lockstep the three processes must score what the in-process
``hrbr-nav run --vehicle-config`` scores, and differently from the shipped config (so the
parameter is not ignored).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.resources import config_dir

if TYPE_CHECKING:
    from pathlib import Path

    from test.integration.conftest import RosGraph

pytestmark = pytest.mark.ros


def _json_line(out: str) -> dict[str, object]:
    lines = [line for line in out.splitlines() if line.startswith('{')]
    assert len(lines) == 1, out
    payload: dict[str, object] = json.loads(lines[0])
    return payload


def _in_process(
    capsys: pytest.CaptureFixture[str], course: str, law: str, model: str, config: Path | None
) -> dict[str, object]:
    extra = [] if config is None else ['--vehicle-config', str(config)]
    argv = ['run', '--course', course, '--law', law, '--model', model, '--json', *extra]
    assert main(argv) == 0
    return _json_line(capsys.readouterr().out)


@pytest.mark.parametrize(
    ('model', 'preset', 'course', 'law'),
    [
        ('kinematic', 'kinematic_real.yaml', 'course1_figure8', 'hrbr_fuzzy'),
        ('dynamic', 'jackal_real.yaml', 'step_3m', 'pure_pursuit'),
    ],
)
def test_closed_loop_with_a_preset_equals_the_in_process_run(  # noqa: PLR0917
    ros_graph: RosGraph,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    model: str,
    preset: str,
    course: str,
    law: str,
    lockstep_exact_metrics: tuple[str, ...],
) -> None:
    config = config_dir() / preset
    local = _in_process(capsys, course, law, model, config)
    shipped = _in_process(capsys, course, law, model, None)
    assert abs(float(local['rmse_m']) - float(shipped['rmse_m'])) > 1e-3  # type: ignore[arg-type]
    code = main(
        [
            'closed-loop',
            '--course',
            course,
            '--law',
            law,
            '--model',
            model,
            '--vehicle-config',
            str(config),
            '--lockstep',
            '--domain-id',
            str(ros_graph.domain_id),
            '--timeout',
            '180',
            '--out',
            str(tmp_path / 'run'),
            '--json',
        ]
    )
    assert code == 0
    remote = _json_line(capsys.readouterr().out)
    assert remote['completed'] is True
    assert remote['exit_codes'] == {'hrbr_evaluator': 0, 'hrbr_controller': 0, 'jackal_sim': 0}
    sim_log = (tmp_path / 'run' / 'jackal_sim.log').read_text(encoding='utf-8')
    assert f'{model} model, ' in sim_log, sim_log
    assert f'lockstep True, vehicle config {config}' in sim_log, sim_log
    assert 'lockstep: no command in time' not in sim_log, sim_log
    for key in lockstep_exact_metrics:
        assert remote[key] == pytest.approx(local[key], rel=0.0, abs=1e-6), key
