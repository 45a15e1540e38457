r"""Render the reliability observations of a test run into ``docs/reliability.md``.

The tests append one JSON line per observation to the file named by ``HRBR_RELIABILITY_REPORT``
(with :func:`record`, or the same format written directly); this script renders those lines::

    rm -f /tmp/rows.jsonl
    cat /proc/loadavg > /tmp/load.txt
    HRBR_RELIABILITY_REPORT=/tmp/rows.jsonl .venv/bin/pytest -p no:cacheprovider -ra \\
        test/unit/test_cli_bad_input.py test/integration/test_bad_parameters.py \\
        test/integration/test_faults.py test/integration/test_soak.py \\
        test/integration/test_back_to_back.py | tee /tmp/pytest.txt
    .venv/bin/python tools/reliability_report.py /tmp/rows.jsonl -o docs/reliability.md \\
        --load "$(cut -d' ' -f1-3 /tmp/load.txt) / $(cut -d' ' -f1-3 /proc/loadavg)" \\
        --pytest-output /tmp/pytest.txt [--note "what the logs of a failure showed"]

Every line has a ``group``:

* ``cli``, ``node-start``, ``node-runtime`` (section *Bad input*): ``command``, ``what``,
  ``argv``, ``exit_code``, ``stderr`` and ``known_failure``;
* ``fault`` (section *Faults across processes*): ``fault`` (what was done) and the measured
  fields, named with unit suffixes (``time_to_rest_s``, ``commands_in_bag``, ...);
* ``long-run`` (section *Long runs*): ``test`` (``soak``, ``back-to-back``) and its numbers.

Temporary paths are shortened to their file names.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
import json
import math
import os
from pathlib import Path
import re
import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

GROUPS = {
    'cli': (
        'Command line (`hrbr-nav`)',
        'Each row ran `hrbr_fuzzy_nav.cli.main(argv)` from a folder of prepared bad files '
        '(`test/unit/test_cli_bad_input.py`). Required: exit 2, exactly one `error:` line on '
        'stderr naming the thing (argparse usage errors: exit 2, the usage and a last '
        '`hrbr-nav ...: error:` line), nothing on stdout, no traceback, and every file of the '
        'folder unchanged (pre-created outputs keep their bytes; nothing new appears).',
    ),
    'node-start': (
        'Node parameters at start-up',
        'Each node started with one bad `-p name:=value` '
        '(`test/integration/test_bad_parameters.py`, one batch of processes). Required: '
        'exit 2, one `error:` line naming the parameter or value, no traceback.',
    ),
    'node-runtime': (
        'Node parameters at run time (SetParameters)',
        'Each value sent to a running node through `rcl_interfaces/srv/SetParameters`. '
        'Required: refused, with a reason naming the parameter; the node keeps running.',
    ),
}
REPORT_ENV = 'HRBR_RELIABILITY_REPORT'
"""The environment variable naming the JSON lines file the tests append to."""
_TMP = re.compile(r'/tmp/[^\s:\'"]*/')  # noqa: S108 - shortens paths, creates nothing


def _clean(text: str) -> str:
    return _TMP.sub('', text).replace('|', '\\|').replace('\n', ' ')


def _verdict(row: dict[str, object]) -> str:
    if row.get('known_failure'):
        return f'**fails**: {row["known_failure"]}'
    return 'ok'


def record(group: str, **fields: object) -> None:
    """Append one observation ``{'group': group, **fields}`` to the ``REPORT_ENV`` file.

    Nothing is written when the variable is unset (a plain test run). Values that JSON cannot
    hold (paths, NaN) are written as text / ``null``.

    Args:
        group: the report section's group (module docstring).
        **fields: the observation.
    """
    target = os.environ.get(REPORT_ENV)
    if not target:
        return
    row = {'group': group, **fields}
    line = json.dumps(_json_ready(row), sort_keys=True, default=str)
    with Path(target).open('a', encoding='utf-8') as stream:
        stream.write(line + '\n')


def _json_ready(value: object) -> object:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    return value


_UNITS = (
    ('_kib', 'KiB'),
    ('_mib', 'MiB'),
    ('_ms', 'ms'),
    ('_hz', 'Hz'),
    ('_s', 's'),
    ('_m', 'm'),
)


def _float(value: float) -> str:
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return f'{value:.6g}' if abs(value) < 1e-3 or abs(value) >= 1e4 else f'{value:.3f}'


def _number(value: object) -> str:
    if isinstance(value, bool):
        return 'yes' if value else 'no'
    if isinstance(value, float):
        return _float(value)
    if value is None:
        return 'n/a'
    if isinstance(value, dict):
        return ', '.join(f'{k} {_number(v)}' for k, v in value.items())
    if isinstance(value, list):
        return ', '.join(_number(v) for v in value)
    return _clean(str(value))


def _field(key: str, value: object) -> str:
    """``time_to_rest_s`` = 0.61 → ``time to rest 0.610 s``."""
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return f'{key[: -len(suffix)].replace("_", " ")} {_number(value)} {unit}'
    return f'{key.replace("_", " ")} {_number(value)}'


def _bad_input(by_group: dict[str, list[dict[str, object]]]) -> list[str]:
    rows = [row for group in GROUPS for row in by_group.get(group, [])]
    failing = sum(1 for row in rows if row.get('known_failure'))
    lines = [
        '## Bad input',
        '',
        f'{len(rows)} inputs tried; {len(rows) - failing} behave as required, {failing} do not '
        '(marked **fails**, with the reason; they are xfail rows in the tests).',
        '',
    ]
    for group, (title, text) in GROUPS.items():
        group_rows = by_group.get(group, [])
        if not group_rows:
            continue
        lines += [f'### {title}', '', text, '']
        header = 'exit' if group != 'node-runtime' else 'result'
        lines += [
            f'| command | input | {header} | message (last stderr line / reason) | verdict |',
            '|---|---|---|---|---|',
        ]
        for row in sorted(group_rows, key=lambda r: str(r['command'])):
            lines.append(
                f'| {row["command"]} | {_clean(str(row["what"]))}: `{_clean(str(row["argv"]))}` '
                f'| {row["exit_code"]} | {_clean(str(row["stderr"]))} | {_verdict(row)} |'
            )
        lines.append('')
    return lines


def _faults(rows: list[dict[str, object]]) -> list[str]:
    lines = [
        '## Faults across processes',
        '',
        'Each row is one test of `test/integration/test_faults.py`: real `jackal_sim`, '
        '`hrbr_controller` and `hrbr_evaluator` processes over DDS, the fault injected by the '
        'test (a signal, a restart, a hand-made odometry stream), and what the test measured. '
        "A row is written after the test's assertions passed, so a fault that failed its test "
        'has no row here (the test run lists it).',
        '',
    ]
    if not rows:
        return [*lines, 'No fault observations in this run.', '']
    lines += ['| fault | observed |', '|---|---|']
    for row in rows:
        observed = '; '.join(
            _field(key, value) for key, value in row.items() if key not in ('group', 'fault')
        )
        lines.append(f'| {_clean(str(row["fault"]))} | {observed} |')
    return [*lines, '']


def _soak(row: dict[str, object]) -> list[str]:
    verdict = 'passed' if row.get('passed') else 'FAILED'
    lines = [
        f'### Soak: {_number(row.get("rate_hz"))} Hz odometry into the controller',
        '',
        f'`test/integration/test_soak.py`: {_number(row.get("duration_s"))} s of odometry at '
        f'{_number(row.get("rate_hz"))} Hz from the test process into one `hrbr_controller` in '
        f'per-message mode. The test **{verdict}**.',
        '',
        '| measure | observed | required |',
        '|---|---|---|',
        f'| odometry messages answered | {row.get("answered")} of {row.get("count")} | all |',
        f'| median latency, first {_number(row.get("window_s"))} s | '
        f'{_number(row.get("p50_first_ms"))} ms | |',
        f'| median latency, last {_number(row.get("window_s"))} s | '
        f'{_number(row.get("p50_last_ms"))} ms | ≤ {_number(row.get("max_p50_growth"))} x '
        f'the first + {_number(row.get("p50_growth_slack_ms"))} ms |',
        f'| p99 latency, first / last {_number(row.get("window_s"))} s | '
        f'{_number(row.get("p99_first_ms"))} / {_number(row.get("p99_last_ms"))} ms | |',
        f'| controller VmRSS after 5 s → at the end | {_number(row.get("rss_after_5s_kib"))} → '
        f'{_number(row.get("rss_end_kib"))} KiB (growth {_number(row.get("rss_growth_kib"))} '
        f'KiB) | growth < {_number(row.get("max_rss_growth_kib"))} KiB |',
        f'| publisher rate achieved | {_number(row.get("achieved_hz"))} Hz | |',
        f'| publisher lag behind schedule | p99 {_number(row.get("publish_lag_p99_ms"))} ms, '
        f'max {_number(row.get("publish_lag_max_ms"))} ms | |',
        f'| machine load (`/proc/loadavg`) at start / end | {row.get("loadavg_start")} / '
        f'{row.get("loadavg_end")} | |',
        '',
    ]
    failures = row.get('failures') or []
    if isinstance(failures, list) and failures:
        lines += ['Failed checks:', '', *[f'- {_clean(str(f))}' for f in failures], '']
    return lines


def _back_to_back(row: dict[str, object]) -> list[str]:
    runs = row.get('runs')
    runs = runs if isinstance(runs, list) else []
    local = row.get('in_process')
    local = local if isinstance(local, dict) else {}
    keys = ('rmse_m', 'max_error_m', 'cct_s', 'n_scored')
    attempts = row.get('pause_attempts')
    attempts = attempts if isinstance(attempts, list) else []
    identical = 'identical' if row.get('identical') else '**not identical**'
    first = runs[0] if runs and isinstance(runs[0], dict) else {}
    gaps = [
        abs(float(a) - float(b))
        for a, b in ((first.get(k), local.get(k)) for k in keys)
        if isinstance(a, (int, float)) and isinstance(b, (int, float))
    ]
    gap = f'{max(gaps):.3g}' if len(gaps) == len(keys) else 'n/a'
    lines = [
        '### Back-to-back runs in one simulator',
        '',
        f'`test/integration/test_back_to_back.py`: {len(runs)} lockstep runs of '
        f'`{row.get("course")}` ({row.get("law")}, {row.get("model")} model) in one '
        '`jackal_sim` and one `hrbr_controller`, both reset through their `~/reset` services '
        "between runs (the order that starts every run at t = 0 is in the test's docstring), "
        'with a fresh `hrbr_evaluator` (bag and `score.json`) per run. Required: the scores '
        'of all runs identical (exact equality) and equal to the in-process run within 1e-6. '
        f'Observed: {identical}; largest difference from the in-process run {gap}. '
        'Values are printed with all their digits; the wall time of '
        "runs 2 onwards includes the resets and the evaluator's start; *pause attempts* counts "
        'the tries needed to pause the loop before the run (a stale odometry message reaching '
        'the reset controller costs one).',
        '',
        '| run | ' + ' | '.join(keys) + ' | completed | wall time | pause attempts |',
        '|---|' + '---|' * (len(keys) + 3),
    ]
    for number, run in enumerate(runs, start=1):
        if not isinstance(run, dict):
            continue
        cells = ' | '.join(repr(run.get(key)) for key in keys)
        tries = attempts[number - 1] if number <= len(attempts) else ''
        lines.append(
            f'| {number} | {cells} | {_number(run.get("completed"))} | '
            f'{_number(run.get("wall_s"))} s | {tries} |'
        )
    lines.append(
        '| in process (`execute_run`) | '
        + ' | '.join(repr(local.get(k)) for k in keys)
        + ' | | | |'
    )
    return [*lines, '']


def _run_summary(load: str, failed: Sequence[str], notes: Sequence[str]) -> list[str]:
    lines = []
    if load:
        lines += [
            f'Machine load (`/proc/loadavg`: 1, 5, 15 min) before / after the test run: {load} '
            '(a shared machine with 2 cores).',
            '',
        ]
    if failed:
        lines += [
            'Tests that failed in this run (from the pytest summary; a failed fault test '
            'recorded no row below):',
            '',
            *[f'- `{_clean(line)}`' for line in failed],
            '',
        ]
    else:
        lines += ['Every test of the run passed (expected failures aside).', '']
    if notes:
        lines += ['Notes on this run:', '', *[f'- {note}' for note in notes], '']
    return lines


def pytest_failures(text: str) -> list[str]:
    """Return the ``FAILED``/``ERROR`` lines of a pytest short test summary (``-ra``)."""
    return [
        line.strip()
        for line in text.splitlines()
        if line.startswith(('FAILED ', 'ERROR ')) and '::' in line
    ]


def _long_runs(rows: list[dict[str, object]]) -> list[str]:
    lines = ['## Long runs', '']
    if not rows:
        return [*lines, 'No long-run observations in this run.', '']
    for row in rows:
        if row.get('test') == 'soak':
            lines += _soak(row)
        elif row.get('test') == 'back-to-back':
            lines += _back_to_back(row)
    return lines


def render(
    rows: list[dict[str, object]],
    *,
    load: str = '',
    failed: Sequence[str] = (),
    notes: Sequence[str] = (),
) -> str:
    """Return ``docs/reliability.md``: faults across processes, bad input, long runs.

    Args:
        rows: the observations (module docstring).
        load: the machine load to state (empty: not stated).
        failed: the ``FAILED``/``ERROR`` lines of the run's pytest summary.
        notes: what the person who ran the tests found out about the failures.
    """
    by_group: dict[str, list[dict[str, object]]] = defaultdict(list)
    for row in rows:
        by_group[str(row['group'])].append(row)
    lines = [
        '# Reliability',
        '',
        'What the package does with faults, bad input and long runs (issue 6), as observed by '
        'the tests. Generated by `tools/reliability_report.py` from a test run (see its '
        'docstring); do not edit the tables by hand.',
        '',
        *_run_summary(load, failed, notes),
        *_faults(by_group.get('fault', [])),
        *_bad_input(by_group),
        *_long_runs(by_group.get('long-run', [])),
    ]
    return '\n'.join(lines).rstrip() + '\n'


def main(argv: list[str] | None = None) -> int:
    """Read the JSON lines files and write the report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('rows', type=Path, nargs='+', help='JSON lines files from the tests')
    parser.add_argument('-o', '--out', type=Path, default=Path('docs/reliability.md'))
    parser.add_argument('--load', default='', help='machine load to state (/proc/loadavg)')
    parser.add_argument(
        '--pytest-output', type=Path, help="the run's pytest output, for its failed tests"
    )
    parser.add_argument(
        '--note', action='append', default=[], help='a finding about the run (repeatable)'
    )
    args = parser.parse_args(argv)
    failed: list[str] = []
    if args.pytest_output is not None:
        try:
            failed = pytest_failures(args.pytest_output.read_text(encoding='utf-8'))
        except OSError as err:
            print(
                f'error: {args.pytest_output}: cannot read: {err.strerror or err}', file=sys.stderr
            )
            return 2
    rows: list[dict[str, object]] = []
    for path in args.rows:
        try:
            text = path.read_text(encoding='utf-8')
        except OSError as err:
            print(f'error: {path}: cannot read: {err.strerror or err}', file=sys.stderr)
            return 2
        for number, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError as err:
                print(f'error: {path}:{number}: not JSON: {err.msg}', file=sys.stderr)
                return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    text = render(rows, load=args.load, failed=failed, notes=args.note)
    args.out.write_text(text, encoding='utf-8')
    print(f'wrote {args.out} ({len(rows)} rows)', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
