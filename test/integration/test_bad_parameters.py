"""Bad parameters to every node, at start-up and at run time (issue 6 §2).

At start-up a bad value (wrong type, out of range, NaN, unknown choice, missing or unreadable
file) must make the node exit 2 with one ``error:`` line naming the parameter and no traceback;
the failing nodes are started as one batch and waited for together. At run time
(rcl_interfaces SetParameters) a bad value must be refused with a reason naming the parameter,
and a good value accepted. With ``HRBR_RELIABILITY_REPORT=path`` each observation is appended to
that JSON lines file for ``tools/reliability_report.py``.

"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
import json
import math
import os
from pathlib import Path
import random
import subprocess
import time
from typing import TYPE_CHECKING

import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters

from hrbr_fuzzy_nav.closed_loop import NodeProcess, ros_environment, stop_process
from hrbr_fuzzy_nav.ros_domain import reserve_domain_id

if TYPE_CHECKING:
    from collections.abc import Iterator

    from test.integration.conftest import RosGraph

pytestmark = pytest.mark.ros

REPORT_ENV = 'HRBR_RELIABILITY_REPORT'
RANDOM_BYTES = random.Random(6).randbytes(512)  # noqa: S311 - test data, not crypto


@dataclass(frozen=True)
class StartCase:
    """One node started with one bad parameter (``raw`` is passed as ``-p name:=raw``)."""

    node: str
    name: str
    raw: str
    what: str
    known_failure: str = ''


START_CASES: tuple[StartCase, ...] = (
    StartCase('hrbr_controller', 'law', 'bogus', 'unknown law'),
    StartCase('hrbr_controller', 'course', 'nosuch', 'unknown course'),
    StartCase('hrbr_controller', 'course', '{random}', 'course of random bytes'),
    StartCase('hrbr_controller', 'fis_file', '{missing}', 'missing .fis'),
    StartCase('hrbr_controller', 'fis_file', '{random}', '.fis of random bytes'),
    StartCase('hrbr_controller', 'linear_velocity', '50.0', 'out of range'),
    StartCase('hrbr_controller', 'linear_velocity', '.nan', 'NaN'),
    StartCase('hrbr_controller', 'linear_velocity', 'fast', 'text for a number'),
    StartCase('hrbr_controller', 'odom_timeout', '0.0', 'zero where > 0'),
    StartCase('jackal_sim', 'model', 'bogus', 'unknown model'),
    StartCase('jackal_sim', 'course', 'nosuch', 'unknown course'),
    StartCase('jackal_sim', 'vehicle_config', '{missing}', 'missing vehicle config'),
    StartCase('jackal_sim', 'vehicle_config', '{random}', 'vehicle config of random bytes'),
    StartCase('jackal_sim', 'odom_rate', '0.0', 'zero rate'),
    StartCase('jackal_sim', 'real_time_factor', 'fast', 'text for a number'),
    StartCase('jackal_sim', 'delay', '.inf', 'infinite delay'),
    StartCase('hrbr_evaluator', 'course', 'nosuch', 'unknown course'),
    StartCase('hrbr_evaluator', 'course', '{random}', 'course of random bytes'),
    StartCase('hrbr_evaluator', 'far_point_k', '2.0', 'out of range'),
    StartCase('hrbr_evaluator', 'linear_velocity', '-1.0', 'negative speed'),
)


@pytest.fixture(scope='module')
def report_rows() -> Iterator[list[dict[str, object]]]:
    rows: list[dict[str, object]] = []
    yield rows
    target = os.environ.get(REPORT_ENV)
    if target and rows:
        with Path(target).open('a', encoding='utf-8') as stream:
            for row in rows:
                stream.write(json.dumps(row, sort_keys=True) + '\n')


@dataclass
class Observed:
    code: int
    error_lines: list[str]
    last_line: str
    traceback: bool


def _observe(log: str, code: int) -> Observed:
    lines = [line for line in log.splitlines() if line.strip()]
    return Observed(
        code=code,
        error_lines=[line for line in lines if line.startswith('error:')],
        last_line=lines[-1] if lines else '',
        traceback='Traceback' in log,
    )


@pytest.fixture(scope='module')
def start_results(
    tmp_path_factory: pytest.TempPathFactory,
) -> dict[int, tuple[Observed, str]]:
    """Start every failing node at once (one private domain) and wait for all to exit.

    Module-scoped, so it cannot use the function-scoped ``ros_graph``; it builds the same
    environment (:func:`ros_environment`, localhost discovery) in a domain of its own.
    """
    folder = tmp_path_factory.mktemp('bad_start')
    (folder / 'random.bin').write_bytes(RANDOM_BYTES)
    domain = reserve_domain_id()
    env = ros_environment(domain.domain_id)
    paths = {'{random}': str(folder / 'random.bin'), '{missing}': str(folder / 'missing.yaml')}
    processes: dict[int, NodeProcess] = {}
    raws: dict[int, str] = {}
    try:
        for index, start in enumerate(START_CASES):
            log_dir = folder / str(index)
            log_dir.mkdir()
            raw = raws[index] = paths.get(start.raw, start.raw)
            extra = {'bag_path': str(log_dir / 'bag')} if start.node == 'hrbr_evaluator' else {}
            processes[index] = NodeProcess.start(
                start.node,
                extra,
                env=env,
                log_dir=log_dir,
                ros_args=('-p', f'{start.name}:={raw}'),
            )
        # Twenty Python processes start at once: on a loaded machine that takes a while; the
        # deadline only bounds a hang, each wait returns when its process exits.
        deadline = time.monotonic() + 180.0
        for p in processes.values():
            with contextlib.suppress(subprocess.TimeoutExpired):
                p.process.wait(timeout=max(0.0, deadline - time.monotonic()))
    finally:
        codes = {index: stop_process(p.process, timeout_s=5.0) for index, p in processes.items()}
        domain.release()
    return {
        index: (
            _observe(p.log_path.read_text(encoding='utf-8', errors='replace'), codes[index]),
            raws[index],
        )
        for index, p in processes.items()
    }


def _start_params() -> list[object]:
    return [
        pytest.param(
            index,
            id=f'{c.node}-{c.name}-{c.what}',
            marks=[pytest.mark.xfail(strict=False, reason=c.known_failure)]
            if c.known_failure
            else [],
        )
        for index, c in enumerate(START_CASES)
    ]


@pytest.mark.parametrize('index', _start_params())
def test_bad_parameter_at_start_up_exits_2_with_one_error_line(
    index: int,
    start_results: dict[int, tuple[Observed, str]],
    report_rows: list[dict[str, object]],
) -> None:
    start = START_CASES[index]
    seen, raw = start_results[index]
    report_rows.append(
        {
            'group': 'node-start',
            'command': start.node,
            'what': start.what,
            'argv': f'{start.node} --ros-args -p {start.name}:={start.raw}',
            'exit_code': seen.code,
            'stderr': seen.error_lines[0] if seen.error_lines else seen.last_line,
            'traceback': seen.traceback,
            'known_failure': start.known_failure,
        }
    )
    assert not seen.traceback, seen.last_line
    assert seen.code == 2, seen.last_line
    assert len(seen.error_lines) == 1, seen.error_lines
    assert start.name in seen.error_lines[0] or raw in seen.error_lines[0]


# ----------------------------------------------------------------------------- run time


def _value(value: object) -> ParameterValue:
    if isinstance(value, bool):
        return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
    if isinstance(value, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
    if isinstance(value, int):
        return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=value)
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=str(value))


RUNTIME_CASES: dict[str, tuple[tuple[str, object, str], ...]] = {
    'hrbr_controller': (
        ('law', 'bogus', 'unknown law'),
        ('course', 'nosuch', 'unknown course'),
        ('course', '{random}', 'course of random bytes'),
        ('fis_file', '{missing}', 'missing .fis'),
        ('linear_velocity', 50.0, 'out of range'),
        ('linear_velocity', math.nan, 'NaN'),
        ('linear_velocity', 'fast', 'text for a number'),
        ('max_angular_velocity', -1.0, 'negative'),
        ('odom_timeout', 0.0, 'zero where > 0'),
        ('control_rate', math.inf, 'infinite rate'),
        ('use_textbook_pure_pursuit', 'yes', 'text for a flag'),
        ('cmd_topic', 'other', 'read-only'),
    ),
    'jackal_sim': (
        ('course', 'nosuch', 'unknown course'),
        ('course', '{random}', 'course of random bytes'),
        ('model', 'kinematic', 'read-only'),
        ('real_time_factor', -1.0, 'negative'),
        ('real_time_factor', math.nan, 'NaN'),
        ('cmd_timeout', 'long', 'text for a number'),
        ('initial_yaw', 7.0, 'out of range'),
    ),
    'hrbr_evaluator': (
        ('course', 'nosuch', 'read-only'),
        ('linear_velocity', -1.0, 'read-only, out of range'),
        ('plot', 'yes', 'read-only, text for a flag'),
    ),
}
GOOD_VALUES = {
    'hrbr_controller': ('linear_velocity', 1.5),
    'jackal_sim': ('real_time_factor', 2.0),
}
READY = {
    'hrbr_controller': 'law ',
    'jackal_sim': 'model, odometry at',
    'hrbr_evaluator': 'recording to',
}


def _set_parameters(
    graph: RosGraph, node: str, values: list[tuple[str, object]]
) -> list[tuple[bool, str]]:
    request = SetParameters.Request(
        parameters=[Parameter(name=name, value=_value(value)) for name, value in values]
    )
    response = graph.call_idempotent(SetParameters, f'/{node}/set_parameters', request)
    return [(r.successful, r.reason) for r in response.results]


def test_bad_parameters_at_run_time_are_refused_naming_the_parameter(
    ros_graph: RosGraph, tmp_path: Path, report_rows: list[dict[str, object]]
) -> None:
    random_file = tmp_path / 'random.bin'
    random_file.write_bytes(RANDOM_BYTES)
    paths = {'{random}': str(random_file), '{missing}': str(tmp_path / 'missing.fis')}
    parameters: dict[str, dict[str, object]] = {
        'hrbr_controller': {'course': 'line_offset_1m'},
        'jackal_sim': {'model': 'kinematic', 'real_time_factor': 1.0},
        # The loop drives the 5 m course in about 2 s; the evaluator must outlive it.
        'hrbr_evaluator': {
            'bag_path': str(tmp_path / 'bag'),
            'course': 'line_offset_1m',
            'stop_on_complete': False,
        },
    }
    for node, values in parameters.items():
        ros_graph.start(node, values)
    for node in parameters:
        ros_graph.nodes[node].wait_for(READY[node], timeout_s=30.0)
    failures = []
    for node, cases in RUNTIME_CASES.items():
        requested = [(name, paths.get(str(v), v)) for name, v, _ in cases]
        results = _set_parameters(ros_graph, node, requested)
        for (name, raw, what), (ok, reason) in zip(cases, results, strict=True):
            report_rows.append(
                {
                    'group': 'node-runtime',
                    'command': node,
                    'what': what,
                    'argv': f'set {name} = {raw!r}',
                    'exit_code': 'accepted' if ok else 'refused',
                    'stderr': reason,
                    'known_failure': '',
                }
            )
            if ok or name not in reason:
                failures.append(f'{node} {name}={raw!r}: successful={ok}, reason={reason!r}')
        if node in GOOD_VALUES:
            name, good = GOOD_VALUES[node]
            [(ok, reason)] = _set_parameters(ros_graph, node, [(name, good)])
            assert ok, f'{node} refused a good value {name}={good}: {reason}'
    for node in parameters:
        assert ros_graph.nodes[node].process.poll() is None, f'{node} died on a bad parameter'
    assert not failures, '\n'.join(failures)
