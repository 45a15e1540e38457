"""Bad input to every ``hrbr-nav`` command: exit 2, one ``error:`` line, no traceback (issue 6 §2).

Each row of :data:`CASES` runs ``cli.main(argv)`` in process, from a folder of prepared bad files
(missing, a folder, empty, random bytes, wrong types, out-of-range numbers, unknown names). Every
row must exit 2 with exactly one stderr line that starts ``error:`` and names the thing (argparse
usage errors: exit 2 and a last line ``hrbr-nav ...: error: ...``), print nothing on stdout, and
leave every file of the folder as it was (the pre-created output files keep their bytes, and no
file appears). With ``HRBR_RELIABILITY_REPORT=path`` each observed row is appended to that JSON
lines file; ``tools/reliability_report.py`` renders them into ``docs/reliability.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
import json
import os
from pathlib import Path
import random
import re
import subprocess
import sys
from typing import TYPE_CHECKING

import pytest
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from hrbr_fuzzy_nav.resources import config_dir

if TYPE_CHECKING:
    from collections.abc import Iterator

REPORT_ENV = 'HRBR_RELIABILITY_REPORT'
RANDOM_BYTES = random.Random(6).randbytes(512)  # noqa: S311 - test data, not crypto
SENTINELS = ('existing.fis', 'existing.png', 'existing.csv', 'existing.yaml', 'existing.md')
FIS = str(config_dir() / 'fuzzy' / 'hrbr_fuzzy.fis')
HIERARCHY = str(config_dir() / 'fuzzy' / 'hrbr_hierarchy.yaml')
SPEED = 'must be a speed in (0, 2] m/s'
"""How every speed out of range is refused (``--speed``, a course's ``speed``)."""
OK_COURSE = 'name: ok\nspeed: 1.0\nwaypoints: [[0, 0], [2, 0]]\n'
ONE_INPUT_FIS = (
    "[System]\nName='one_input'\nType='mamdani'\nVersion=2.0\nNumInputs=1\nNumOutputs=1\n"
    "NumRules=1\nAndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\nAggMethod='probor'\n"
    "DefuzzMethod='centroid'\n\n[Input1]\nName='x'\nRange=[-1 1]\nNumMFs=1\n"
    "MF1='any':'trimf',[-1 0 1]\n\n[Output1]\nName='y'\nRange=[-1 1]\nNumMFs=1\n"
    "MF1='zero':'trimf',[-1 0 1]\n\n[Rules]\n1, 1 (1) : 1\n"
)
"""A valid .fis that the HRBR law cannot use (one input instead of five)."""

FILES: dict[str, str | bytes] = {
    'empty.yaml': '',
    'empty.fis': '',
    'empty.csv': '',
    'empty.mcap': b'',
    **{f'random.{ext}': RANDOM_BYTES for ext in ('yaml', 'fis', 'csv', 'mcap', 'db3')},
    'text.fis': 'hello, I am not a fuzzy system\n',
    'one_input.fis': ONE_INPUT_FIS,
    'list.yaml': '- 1\n- 2\n',
    'ok.yaml': OK_COURSE,
    'pp_params.yaml': 'law: pure_pursuit\nlookahead_distance: 0.35\n',
    'bad_params.yaml': 'law: pure_pursuit\nlookahead: 0.35\n',
    'nan_params.yaml': 'law: pure_pursuit\nlookahead_distance: .nan\n',
    'list_params.yaml': '- 1\n',
    'speed_text.yaml': 'name: x\nspeed: fast\nwaypoints: [[0, 0], [1, 0]]\n',
    'speed_nan.yaml': 'name: x\nspeed: .nan\nwaypoints: [[0, 0], [1, 0]]\n',
    'speed_neg.yaml': 'name: x\nspeed: -1\nwaypoints: [[0, 0], [1, 0]]\n',
    'speed_fast.yaml': 'name: x\nspeed: 5.0\nwaypoints: [[0, 0], [1, 0]]\n',
    'one_point.yaml': 'name: x\nwaypoints: [[0, 0]]\n',
    'dup_points.yaml': 'name: x\nwaypoints: [[0, 0], [0, 0], [1, 0]]\n',
    'wp_null.yaml': 'name: x\nwaypoints: [[0, 0], [null, 1]]\n',
    'wp_inf.yaml': 'name: x\nwaypoints: [[0, 0], [.inf, 1]]\n',
    'unknown_field.yaml': 'name: x\nwaypoints: [[0, 0], [1, 0]]\ncolour: red\n',
    'no_name.yaml': 'waypoints: [[0, 0], [1, 0]]\n',
    'bad_yaml.yaml': 'name: [unclosed\n',
    'csv_width.csv': '1,2,3\n',
    'csv_nan.csv': '0,0,0,0,nan\n',
    'csv_inf.csv': '0,0,0,0,1e999\n',
    'csv_text.csv': 'a,b,c,d,e\n0,zero,0,0,0\n',
    'kin_text.yaml': 'delay_s: abc\n',
    'kin_neg.yaml': 'delay_s: -1\n',
    'kin_nan.yaml': 'delay_s: .nan\n',
    'kin_unknown.yaml': 'bogus: 1\n',
    'kin_accel_neg.yaml': 'cmd_max_angular_accel_radps2: -25\n',
    'kin_accel_inf.yaml': 'cmd_max_linear_accel_mps2: .inf\n',
    'hier_bad.yaml': 'inputs: 3\n',
    'afile': 'a plain file\n',
    'notempty/keep.txt': 'keep\n',
    **{name: f'sentinel {name}\n' for name in SENTINELS},
}


@dataclass(frozen=True)
class Case:
    """One bad command line: what it tries and what the error line must name."""

    what: str
    argv: tuple[str, ...]
    names: str
    usage: bool = False
    known_failure: str = ''


def case(
    what: str, command: str, names: str, *, usage: bool = False, known_failure: str = ''
) -> Case:
    argv = tuple(command.replace('{fis}', FIS).replace('{hier}', HIERARCHY).split())
    return Case(what, argv, names, usage, known_failure)


CASES: tuple[Case, ...] = (
    # ------------------------------------------------------------------ courses / course show
    case('unknown option', 'courses --bogus', '--bogus', usage=True),
    case('missing action', 'course', 'ACTION', usage=True),
    case('missing file', 'course show missing.yaml', 'missing.yaml: no such course file'),
    case('directory', 'course show adir', 'adir: is a directory'),
    case('empty file', 'course show empty.yaml', 'empty.yaml: (top level)'),
    case('random bytes', 'course show random.yaml', 'random.yaml: cannot read'),
    case('YAML syntax error', 'course show bad_yaml.yaml', 'bad_yaml.yaml: line'),
    case('a list, not a mapping', 'course show list.yaml', 'list.yaml: (top level)'),
    case('speed: text', 'course show speed_text.yaml', 'speed_text.yaml: speed:'),
    case('speed: NaN', 'course show speed_nan.yaml', 'speed_nan.yaml: speed:'),
    case('speed: -1', 'course show speed_neg.yaml', 'speed_neg.yaml: speed:'),
    case('one waypoint', 'course show one_point.yaml', 'one_point.yaml: waypoints'),
    case('duplicate points', 'course show dup_points.yaml', 'dup_points.yaml: waypoints[1]'),
    case('waypoint null', 'course show wp_null.yaml', 'wp_null.yaml: waypoints[1][0]'),
    case('waypoint inf', 'course show wp_inf.yaml', 'wp_inf.yaml: waypoints[1][0]'),
    case('unknown field', 'course show unknown_field.yaml', 'unknown_field.yaml: colour'),
    case('no name', 'course show no_name.yaml', 'no_name.yaml: name'),
    case('unknown course name', 'course show nosuch', 'nosuch: unknown course'),
    case('--plot is a folder', 'course show ok.yaml --plot adir', 'adir: --plot'),
    case('--plot under a file', 'course show ok.yaml --plot afile/x.png', 'afile/x.png: --plot'),
    # ------------------------------------------------------------------ fis build / eval
    case('missing -o', f'fis build {HIERARCHY}', '--output', usage=True),
    case('missing hierarchy', 'fis build missing.yaml -o new.fis', 'missing.yaml'),
    case('hierarchy is a folder', 'fis build adir -o new.fis', 'adir'),
    case('empty hierarchy', 'fis build empty.yaml -o new.fis', 'empty.yaml'),
    case('random-bytes hierarchy', 'fis build random.yaml -o new.fis', 'random.yaml'),
    case('hierarchy a list', 'fis build list.yaml -o new.fis', 'list.yaml'),
    case('hierarchy wrong types', 'fis build hier_bad.yaml -o new.fis', 'hier_bad.yaml'),
    case('output exists', 'fis build {hier} -o existing.fis', 'existing.fis: -o: exists already'),
    case('--force, bad input', 'fis build random.yaml -o existing.fis --force', 'random.yaml'),
    case('output is a folder', 'fis build {hier} -o adir --force', 'adir'),
    case('missing .fis', 'fis eval missing.fis csv_width.csv', 'missing.fis: cannot read'),
    case('.fis is a folder', 'fis eval adir csv_width.csv', 'adir: cannot read'),
    case('empty .fis', 'fis eval empty.fis csv_width.csv', 'empty.fis: file: empty'),
    case('random-bytes .fis', 'fis eval random.fis csv_width.csv', 'random.fis:1: file'),
    case('text .fis', 'fis eval text.fis csv_width.csv', 'text.fis:1'),
    case('YAML as .fis', 'fis eval {hier} csv_width.csv', 'hrbr_hierarchy.yaml:1'),
    case('missing CSV', 'fis eval {fis} missing.csv', 'missing.csv: cannot read'),
    case('CSV is a folder', 'fis eval {fis} adir', 'adir: cannot read'),
    case('empty CSV', 'fis eval {fis} empty.csv', 'empty.csv: no input rows'),
    case('random-bytes CSV', 'fis eval {fis} random.csv', 'random.csv: cannot read'),
    case('CSV 3 columns for 5 inputs', 'fis eval {fis} csv_width.csv', 'csv_width.csv:1'),
    case('CSV NaN', 'fis eval {fis} csv_nan.csv', 'csv_nan.csv:1: column 5'),
    case('CSV 1e999 (inf)', 'fis eval {fis} csv_inf.csv', 'csv_inf.csv:1: column 5'),
    case('CSV text cell', 'fis eval {fis} csv_text.csv', 'csv_text.csv:2: column 2'),
    # ------------------------------------------------------------------ run
    case('missing course file', 'run --course missing.yaml', 'missing.yaml'),
    case('unknown course', 'run --course nosuch', 'nosuch: unknown course'),
    case('course is a folder', 'run --course adir', 'adir'),
    case('random-bytes course', 'run --course random.yaml', 'random.yaml'),
    case('unknown law', 'run --law bogus', '--law', usage=True),
    case('unknown model', 'run --model bogus', '--model', usage=True),
    case('--speed text', 'run --speed abc', '--speed', usage=True),
    case('--speed NaN', 'run --course ok.yaml --speed nan', f'error: --speed: {SPEED}, got nan'),
    case('--speed inf', 'run --course ok.yaml --speed inf', f'error: --speed: {SPEED}, got inf'),
    case('--speed -1', 'run --course ok.yaml --speed -1', f'error: --speed: {SPEED}, got -1.0'),
    case('--speed 0', 'run --course ok.yaml --speed 0', f'error: --speed: {SPEED}, got 0.0'),
    case('--speed 5', 'run --course ok.yaml --speed 5', f'error: --speed: {SPEED}, got 5.0'),
    case(
        'course speed: 5',
        'run --course speed_fast.yaml',
        f'error: speed_fast.yaml: speed: {SPEED}',
    ),
    case(
        '--max-angular-velocity 0',
        'run --course ok.yaml --max-angular-velocity 0',
        'error: --max-angular-velocity: must be a finite number in [0.01, 10] rad/s, got 0.0',
    ),
    case(
        '--lookahead-distance NaN',
        'run --course ok.yaml --law pure_pursuit --lookahead-distance nan',
        'error: --lookahead-distance: must be a finite number in [0.01, 10] m, got nan',
    ),
    case(
        '--far-point-k 5',
        'run --course ok.yaml --far-point-k 5',
        'error: --far-point-k: must be a finite number in [0, 1], got 5.0',
    ),
    case('--far-point-k NaN', 'run --course ok.yaml --far-point-k nan', 'error: --far-point-k: '),
    case('missing --fis', 'run --course ok.yaml --fis missing.fis', 'missing.fis'),
    case('random-bytes --fis', 'run --course ok.yaml --fis random.fis', 'random.fis'),
    case('--fis is a folder', 'run --course ok.yaml --fis adir', 'adir'),
    case('empty --fis', 'run --course ok.yaml --fis empty.fis', 'empty.fis'),
    # A law's option given to another law is refused (issue 17: it was silently ignored).
    case(
        '--fis with pure pursuit',
        'run --course ok.yaml --law pure_pursuit --fis one_input.fis',
        'error: --fis: is a parameter of law hrbr_fuzzy, not of pure_pursuit',
    ),
    case(
        '--lookahead-distance with the fuzzy law',
        'run --course ok.yaml --law hrbr_fuzzy --lookahead-distance 0.3',
        'error: --lookahead-distance: is a parameter of law pure_pursuit, not of hrbr_fuzzy',
    ),
    case(
        '--law-params of another law',
        'run --course ok.yaml --law hrbr_fuzzy --law-params pp_params.yaml',
        'pp_params.yaml: law: the file is for law pure_pursuit, not hrbr_fuzzy',
    ),
    case(
        '--law-params unknown key',
        'run --course ok.yaml --law-params bad_params.yaml',
        "bad_params.yaml: 'lookahead' is not a parameter of law pure_pursuit",
    ),
    case(
        '--law-params NaN value',
        'run --course ok.yaml --law-params nan_params.yaml',
        'nan_params.yaml: law pure_pursuit: lookahead_distance must be in [0.01, 10.0] m',
    ),
    case(
        '--law-params not a mapping',
        'run --course ok.yaml --law pure_pursuit --law-params list_params.yaml',
        'list_params.yaml: must be a mapping of parameter names to values',
    ),
    case('--law-params missing', 'run --course ok.yaml --law-params nosuch.yaml', 'nosuch.yaml'),
    case(
        'compare --fis without the fuzzy law',
        'compare --laws pure_pursuit --fis one_input.fis --out cmp --quick',
        'error: --fis: is a parameter of law hrbr_fuzzy, not of pure_pursuit',
    ),
    case(
        '--rate 0', 'run --course ok.yaml --rate 0', 'error: --rate: must be a finite number > 0'
    ),
    case('--rate -5', 'run --course ok.yaml --rate -5', 'error: --rate: '),
    case('--rate NaN', 'run --course ok.yaml --rate nan', 'error: --rate: '),
    case('--rate inf', 'run --course ok.yaml --rate inf', 'error: --rate: '),
    case(
        '--delay -1',
        'run --course ok.yaml --delay -1',
        'error: --delay: must be a finite number >= 0',
    ),
    case('--delay NaN', 'run --course ok.yaml --delay nan', 'error: --delay: '),
    case('--max-time 0', 'run --course ok.yaml --max-time 0', 'error: --max-time: '),
    case('--max-time NaN', 'run --course ok.yaml --max-time nan', 'error: --max-time: '),
    case('missing vehicle config', 'run --course ok.yaml --vehicle-config missing.yaml', 'missi'),
    case('vehicle config folder', 'run --course ok.yaml --vehicle-config adir', 'adir'),
    case('empty vehicle config', 'run --course ok.yaml --vehicle-config empty.yaml', 'empty.y'),
    case('random vehicle config', 'run --course ok.yaml --vehicle-config random.yaml', 'random'),
    case('vehicle config a list', 'run --course ok.yaml --vehicle-config list.yaml', 'list.yaml'),
    case('delay_s: text', 'run --course ok.yaml --vehicle-config kin_text.yaml', 'delay_s'),
    case('delay_s: -1', 'run --course ok.yaml --vehicle-config kin_neg.yaml', 'delay_s'),
    case('delay_s: NaN', 'run --course ok.yaml --vehicle-config kin_nan.yaml', 'delay_s'),
    case('unknown key', 'run --course ok.yaml --vehicle-config kin_unknown.yaml', 'bogus'),
    case(
        'command acceleration limit < 0',
        'run --course ok.yaml --vehicle-config kin_accel_neg.yaml',
        'cmd_max_angular_accel_radps2',
    ),
    case(
        'command acceleration limit inf',
        'run --course ok.yaml --vehicle-config kin_accel_inf.yaml',
        'cmd_max_linear_accel_mps2',
    ),
    case(
        'dynamic: random config',
        'run --course ok.yaml --model dynamic --vehicle-config random.yaml',
        'random.yaml',
    ),
    case(
        'dynamic: empty config',
        'run --course ok.yaml --model dynamic --vehicle-config empty.yaml',
        'empty.yaml',
    ),
    case(
        'dynamic: field missing',
        'run --course ok.yaml --model dynamic --vehicle-config kin_text.yaml',
        'kin_text.yaml: missing field',
    ),
    case('--trace is a folder', 'run --course ok.yaml --trace adir', 'adir: --trace'),
    case('--trace under a file', 'run --course ok.yaml --trace afile/t.csv', 'afile/t.csv'),
    case('--plot is a folder', 'run --course ok.yaml --plot adir', 'adir: --plot'),
    case(
        'bad input, outputs given',
        'run --course random.yaml --plot existing.png --trace existing.csv',
        'random.yaml',
    ),
    # ------------------------------------------------------------------ closed-loop
    case('unknown course', 'closed-loop --course nosuch --out cl', 'nosuch: unknown course'),
    case('random-bytes course', 'closed-loop --course random.yaml --out cl', 'random.yaml'),
    case('unknown law', 'closed-loop --law bogus', '--law', usage=True),
    case('unknown model', 'closed-loop --model bogus', '--model', usage=True),
    case('--rate -1', 'closed-loop --rate -1 --out cl', '--rate'),
    case('--rate NaN', 'closed-loop --rate nan --out cl', '--rate'),
    case('--speed NaN', 'closed-loop --speed nan --out cl', f'error: --speed: {SPEED}, got nan'),
    case('--speed -1', 'closed-loop --speed -1 --out cl', f'error: --speed: {SPEED}, got -1.0'),
    case('--speed 50', 'closed-loop --speed 50 --out cl', f'error: --speed: {SPEED}, got 50.0'),
    case(
        'course speed: 5',
        'closed-loop --course speed_fast.yaml --out cl',
        f'error: speed_fast.yaml: speed: {SPEED}, got 5.0',
    ),
    case('--delay -1', 'closed-loop --delay -1 --out cl', '--delay'),
    case('--timeout 0', 'closed-loop --timeout 0 --out cl', '--timeout'),
    case('--domain-id -3', 'closed-loop --domain-id -3 --out cl', '--domain-id'),
    case('--domain-id 999', 'closed-loop --domain-id 999 --out cl', '--domain-id'),
    case('--domain-id text', 'closed-loop --domain-id x', '--domain-id', usage=True),
    case('--out not empty', 'closed-loop --out notempty', 'notempty: --out: output folder exists'),
    case('--out is a file', 'closed-loop --out existing.yaml', 'existing.yaml: --out'),
    # ------------------------------------------------------------------ score
    case('missing course option', 'score adir', '--course', usage=True),
    case('missing bag', 'score missing.mcap --course ok.yaml', 'missing.mcap'),
    case('folder, not a bag', 'score adir --course ok.yaml', 'adir: not a bag'),
    case('empty file', 'score empty.mcap --course ok.yaml', 'empty.mcap: not a bag'),
    case('random-bytes .mcap', 'score random.mcap --course ok.yaml', 'random.mcap: not a bag'),
    case('random-bytes .db3', 'score random.db3 --course ok.yaml', 'random.db3: not a bag'),
    case('YAML as a bag', 'score ok.yaml --course ok.yaml', 'ok.yaml: not a bag'),
    case('bag without odometry', 'score cmd_only --course ok.yaml', 'cmd_only'),
    case('--odom-topic absent', 'score cmd_only --course ok.yaml --odom-topic /x', 'cmd_only'),
    case('truncated bag', 'score truncated.mcap --course ok.yaml', 'truncated.mcap'),
    case('unknown course', 'score cmd_only --course nosuch', 'nosuch: unknown course'),
    case('random-bytes course', 'score cmd_only --course random.yaml', 'random.yaml'),
    case('--speed NaN', 'score cmd_only --course ok.yaml --speed nan', f'error: --speed: {SPEED}'),
    case('--speed 0', 'score cmd_only --course ok.yaml --speed 0', f'error: --speed: {SPEED}'),
    case(
        'course speed: 5',
        'score cmd_only --course speed_fast.yaml',
        f'error: speed_fast.yaml: speed: {SPEED}, got 5.0',
    ),
    case(
        '--max-angular-velocity -1', 'score cmd_only --course ok.yaml --max-angular-velo -1', '-'
    ),
    case('--far-point-k NaN', 'score cmd_only --course ok.yaml --far-point-k nan', '--far-poi'),
    case('--far-point-k 7', 'score cmd_only --course ok.yaml --far-point-k 7', '--far-point-k'),
    case('--plot is a folder', 'score cmd_only --course ok.yaml --plot adir', 'adir: --plot'),
    # ------------------------------------------------------------------ sim calibrate
    case('unknown sim command', 'sim bogus', 'SIM_COMMAND', usage=True),
    case('output exists', 'sim calibrate -o existing.yaml', 'existing.yaml: -o: exists already'),
    case('output is a folder', 'sim calibrate -o adir --force', 'adir'),
    case('missing bag', 'sim calibrate -o k.yaml --from-bag missing.mcap', 'missing.mcap'),
    case('random-bytes bag', 'sim calibrate -o k.yaml --from-bag random.mcap', 'random.mcap'),
    case('folder, not a bag', 'sim calibrate -o k.yaml --from-bag adir', 'adir: not a bag'),
    case('bag without odometry', 'sim calibrate -o k.yaml --from-bag cmd_only', 'cmd_only'),
    case('--quick with a bag', 'sim calibrate -o k.yaml --from-bag adir --quick', '--quick'),
    case(
        'missing vehicle config',
        'sim calibrate -o k.yaml --quick --vehicle-config missing.yaml',
        'missing.yaml',
    ),
    case(
        'random vehicle config',
        'sim calibrate -o k.yaml --quick --vehicle-config random.yaml',
        'random.yaml',
    ),
    case('missing --initial', 'sim calibrate -o k.yaml --quick --initial missing.yaml', 'missi'),
    case('random --initial', 'sim calibrate -o k.yaml --quick --initial random.yaml', 'random'),
    case('--initial delay -1', 'sim calibrate -o k.yaml --quick --initial kin_neg.yaml', 'delay'),
    case(
        '--force, bad input',
        'sim calibrate -o existing.yaml --force --quick --initial random.yaml',
        'random.yaml',
    ),
    # ------------------------------------------------------------------ bench
    case('unknown script', 'bench --only bogus -o existing.md', '--only'),
    case('--bench-dir a file', 'bench --bench-dir afile -o existing.md', 'afile'),
    case('--bench-dir missing', 'bench --bench-dir missing -o existing.md', 'missing'),
    case('--out is a folder', 'bench --only fuzzy_eval -o adir', 'adir: --out'),
    # ------------------------------------------------------------------ compare (issue 5)
    case('unknown course', 'compare --courses nosuch --out cmp --quick', 'nosuch'),
    case('random-bytes course', 'compare --courses random.yaml --out cmp --quick', 'random'),
    case('unknown law', 'compare --laws bogus', '--laws', usage=True),
    case('unknown model', 'compare --model bogus', '--model', usage=True),
    case('--jobs 0', 'compare --jobs 0 --out cmp --quick', '--jobs'),
    case('--rate 0', 'compare --rate 0 --out cmp --quick', '--rate'),
    case('--rate NaN', 'compare --rate nan --out cmp --quick', '--rate'),
    case('--delay -1', 'compare --delay -1 --out cmp --quick', '--delay'),
    case('--delay NaN', 'compare --delay nan --out cmp --quick', '--delay'),
    case('missing --fis', 'compare --fis missing.fis --out cmp --quick', 'missing.fis'),
    case('random-bytes --fis', 'compare --fis random.fis --out cmp --quick', 'random.fis'),
    case('--fis is a folder', 'compare --fis adir --out cmp --quick', 'adir'),
    case(
        '--fis with one input',
        'compare --fis one_input.fis --out cmp --quick',
        'one_input.fis: NumInputs',
    ),
    case(
        '--out is a file',
        'compare --out existing.yaml --quick --no-sweeps --courses ok.yaml',
        'existing.yaml',
    ),
    case(
        '--rate inf',
        'compare --rate inf --out cmp --quick --no-sweeps --courses ok.yaml',
        '--rate',
    ),
)


def _write_files(folder: Path) -> None:
    (folder / 'adir').mkdir()
    for name, content in FILES.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding='utf-8')
    _write_bags(folder)


def _write_bags(folder: Path) -> None:
    """A bag holding only Twist commands, and a valid .mcap cut in half."""
    store = get_typestore(Stores.ROS2_JAZZY)
    twist, vector = (
        store.types['geometry_msgs/msg/Twist'],
        store.types['geometry_msgs/msg/Vector3'],
    )
    data = store.serialize_cdr(
        twist(linear=vector(x=1.0, y=0.0, z=0.0), angular=vector(x=0.0, y=0.0, z=0.0)),
        'geometry_msgs/msg/Twist',
    )
    with BagRecorder(folder / 'cmd_only', topics={'/cmd_vel': 'geometry_msgs/msg/Twist'}) as bag:
        for k in range(20):
            bag.write('/cmd_vel', 1_000_000_000 + k * 20_000_000, data)
    mcap = next((folder / 'cmd_only').glob('*.mcap')).read_bytes()
    (folder / 'truncated.mcap').write_bytes(mcap[: len(mcap) // 2])


def _snapshot(folder: Path) -> dict[str, bytes | None]:
    return {
        str(p.relative_to(folder)): None if p.is_dir() else p.read_bytes()
        for p in sorted(folder.rglob('*'))
    }


@pytest.fixture(scope='module')
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp('bad_input')
    _write_files(folder)
    return folder


@pytest.fixture(scope='module')
def report_rows() -> Iterator[list[dict[str, object]]]:
    rows: list[dict[str, object]] = []
    yield rows
    target = os.environ.get(REPORT_ENV)
    if target and rows:
        with Path(target).open('a', encoding='utf-8') as stream:
            for row in rows:
                stream.write(json.dumps(row, sort_keys=True) + '\n')


def _display(argv: tuple[str, ...]) -> str:
    text = ' '.join(argv)
    return 'hrbr-nav ' + text.replace(str(config_dir()), 'config')


def _run(argv: tuple[str, ...], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    escaped = ''
    try:
        code = main(list(argv))
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else 1
    except Exception as err:  # what the console script would show as a traceback
        code = 1
        escaped = f'Traceback (escaped cli.main): {type(err).__name__}: {err}\n'
    captured = capsys.readouterr()
    return code, captured.out, captured.err + escaped


def _params() -> list[object]:
    # Known failures live in files other helpers are changing: non-strict (XPASS once fixed).
    return [
        pytest.param(
            c,
            id=' '.join(c.argv[:2]) + ': ' + c.what,
            marks=[pytest.mark.xfail(strict=False, reason=c.known_failure)]
            if c.known_failure
            else [],
        )
        for c in CASES
    ]


@pytest.mark.parametrize('bad', _params())
def test_bad_input_exits_2_with_one_error_line_and_touches_nothing(
    bad: Case,
    workspace: Path,
    report_rows: list[dict[str, object]],
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(workspace)
    before = _snapshot(workspace)
    code, out, err = _run(bad.argv, capsys)
    lines = err.splitlines()
    report_rows.append(
        {
            'group': 'cli',
            'command': ' '.join(
                bad.argv[:2] if bad.argv[0] in {'course', 'fis', 'sim'} else bad.argv[:1]
            ),
            'known_failure': bad.known_failure,
            'what': bad.what,
            'argv': _display(bad.argv),
            'exit_code': code,
            'stderr': lines[-1] if lines else '',
        }
    )
    assert 'Traceback' not in err, err
    assert code == 2, err
    assert out == ''
    if bad.usage:
        assert lines, err
        assert lines[-1].startswith('hrbr-nav'), err
        assert ': error: ' in lines[-1], err
    else:
        assert len(lines) == 1, err
        assert lines[0].startswith('error: '), err
        # The README's form: error: <file or option>: [<field>: ]<problem>, with the user's
        # names (the option as typed, the file as given), never an internal parameter name.
        assert re.match(r'^error: (--[a-z-]+|[^\s:]+(:\d+)?): \S', lines[0]), err
        assert not re.match(r'^error: [a-z_]+_(?:mps|hz|s|m)\b', lines[0]), err
    assert bad.names in lines[-1], err
    assert _snapshot(workspace) == before


def _console_script() -> Path:
    script = Path(sys.executable).parent / 'hrbr-nav'
    if not script.is_file():
        pytest.skip(f'no hrbr-nav console script beside {sys.executable}')
    return script


@pytest.mark.parametrize(
    ('argv', 'names'),
    [
        (('run', '--course', 'ok.yaml', '--speed', 'nan'), 'error: --speed: must be a speed'),
        (('course', 'show', 'random.yaml'), 'random.yaml'),
        (('fis', 'eval', 'random.fis', 'csv_nan.csv'), 'random.fis'),
        (('run', '--law', 'bogus'), '--law'),
    ],
    ids=['run-speed-nan', 'course-random-bytes', 'fis-random-bytes', 'usage-unknown-law'],
)
def test_console_script_prints_no_traceback(
    argv: tuple[str, ...], names: str, workspace: Path
) -> None:
    """The real entry point, in its own process: exit 2, no traceback reaches the terminal."""
    done = subprocess.run(
        [str(_console_script()), *argv],
        cwd=workspace,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 2, done.stderr
    assert 'Traceback' not in done.stderr
    assert done.stdout == ''
    lines = done.stderr.splitlines()
    assert names in lines[-1]
    if argv[1] != '--law':
        assert len(lines) == 1, done.stderr
