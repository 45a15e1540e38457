"""One rule for the output paths of every command (issue 17 §6, defect 6; README "Output files").

Missing parent folders are created; an existing output file (plot, trace, CSV, report page) is
replaced; an existing result (a tuned .fis/YAML, a preset, a built .fis, a non-empty run,
comparison, sensitivity or report folder) is refused with exit 2 unless ``--force``
(``--overwrite`` in ``tune``, its old name). Before, a missing folder was created by four
commands and refused by four others, and an existing output needed ``--force`` in one,
``--overwrite`` in another, was overwritten silently by ``sensitivity`` and refused by
``closed-loop --out``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.closed_loop import _prepare_out_dir, run_closed_loop
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.resources import config_dir

if TYPE_CHECKING:
    from collections.abc import Iterator

HIERARCHY = str(config_dir() / 'fuzzy' / 'hrbr_hierarchy.yaml')
RUNS = str(config_dir() / 'real_runs_course_c.yaml')
REAL_BAG = Path('/work/shared/data/real_runs/pp_C')
TUNE = 'tune --courses step_3m --law pure_pursuit --budget 10 --holdout'
SENSITIVITY = 'sensitivity --law pure_pursuit --courses step_3m --samples 2'
COMPARE = 'compare --quick --no-sweeps --courses step_3m --laws pure_pursuit'


@pytest.fixture
def workdir(tmp_path: Path) -> Iterator[Path]:
    """Run in an empty folder (relative output paths land there)."""
    before = Path.cwd()
    os.chdir(tmp_path)
    try:
        yield tmp_path
    finally:
        os.chdir(before)


def _main(command: str, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(command.replace('{hier}', HIERARCHY).replace('{runs}', RUNS).split())
    return code, capsys.readouterr().err


FILES_AND_FOLDERS = [
    pytest.param('run --course step_3m --plot {out}', 'a/b/p.png', id='run --plot'),
    pytest.param('run --course step_3m --trace {out}', 'a/b/t.csv', id='run --trace'),
    pytest.param('course show step_3m --plot {out}', 'a/b/c.png', id='course show --plot'),
    pytest.param('fis build {hier} -o {out}', 'a/b/x.fis', id='fis build -o'),
    pytest.param('sim calibrate --quick -o {out}', 'a/b/k.yaml', id='sim calibrate -o'),
    pytest.param('sim validate --runs {runs} --plot {out}', 'a/b/v.png', id='sim validate --plot'),
    pytest.param(f'{TUNE} -o {{out}}', 'a/b/t.yaml', id='tune -o'),
    pytest.param(f'{TUNE} -o t.yaml --report {{out}}', 'a/b/report', id='tune --report'),
    pytest.param(f'{SENSITIVITY} -o {{out}}', 'a/b/s', id='sensitivity -o'),
    pytest.param(f'{COMPARE} --out {{out}}', 'a/b/cmp', id='compare --out'),
    pytest.param('bench --only fuzzy_eval --quick -o {out}', 'a/b/perf.md', id='bench -o'),
    pytest.param(
        f'score {REAL_BAG} --course course2_c --plot {{out}}',
        'a/b/s.png',
        id='score --plot',
        marks=pytest.mark.skipif(not REAL_BAG.is_dir(), reason='no real_runs data'),
    ),
]


@pytest.mark.parametrize(('command', 'out'), FILES_AND_FOLDERS)
def test_missing_parent_folders_are_created(
    command: str, out: str, workdir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, err = _main(command.replace('{out}', out), capsys)
    assert code == 0, err
    assert (workdir / out).exists()


REPLACED = [
    pytest.param('run --course step_3m --plot {out}', 'p.png', id='run --plot'),
    pytest.param('run --course step_3m --trace {out}', 't.csv', id='run --trace'),
    pytest.param('course show step_3m --plot {out}', 'c.png', id='course show --plot'),
    pytest.param('sim validate --runs {runs} --plot {out}', 'v.png', id='sim validate --plot'),
    pytest.param('bench --only fuzzy_eval --quick -o {out}', 'perf.md', id='bench -o'),
]


@pytest.mark.parametrize(('command', 'out'), REPLACED)
def test_an_existing_output_file_is_replaced(
    command: str, out: str, workdir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (workdir / out).write_text('old\n', encoding='utf-8')
    code, err = _main(command.replace('{out}', out), capsys)
    assert code == 0, err
    assert (workdir / out).read_bytes() != b'old\n'


RESULTS = [
    pytest.param(f'{TUNE} -o {{out}}', 'old.yaml', '-o', id='tune -o'),
    pytest.param(f'{TUNE} -o t.yaml --report {{out}}', 'old/', '--report', id='tune --report'),
    pytest.param('sim calibrate --quick -o {out}', 'old.yaml', '-o', id='sim calibrate -o'),
    pytest.param('fis build {hier} -o {out}', 'old.fis', '-o', id='fis build -o'),
    pytest.param(f'{SENSITIVITY} -o {{out}}', 'old/', '-o', id='sensitivity -o'),
    pytest.param(f'{COMPARE} --out {{out}}', 'old/', '--out', id='compare --out'),
    pytest.param('closed-loop --course step_3m --out {out}', 'old/', '--out', id='closed-loop'),
]


def _make_result(workdir: Path, out: str) -> Path:
    if out.endswith('/'):
        (workdir / out / 'keep.txt').parent.mkdir()
        (workdir / out / 'keep.txt').write_text('keep\n', encoding='utf-8')
        return workdir / out / 'keep.txt'
    (workdir / out).write_text('keep\n', encoding='utf-8')
    return workdir / out


@pytest.mark.parametrize(('command', 'out', 'option'), RESULTS)
def test_an_existing_result_is_refused_without_force(
    command: str, out: str, option: str, workdir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    kept = _make_result(workdir, out)
    path = out.rstrip('/')
    code, err = _main(command.replace('{out}', path), capsys)
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f'error: {path}: {option}: '), lines[0]
    assert '(give --force to ' in lines[0]
    assert kept.read_text(encoding='utf-8') == 'keep\n'


FORCED = [
    pytest.param(f'{TUNE} -o {{out}} --force', 'old.yaml', id='tune --force'),
    pytest.param(f'{TUNE} -o {{out}} --overwrite', 'old.yaml', id='tune --overwrite (old name)'),
    pytest.param(f'{TUNE} -o t.yaml --report {{out}} --force', 'old/', id='tune --report'),
    pytest.param('sim calibrate --quick -o {out} --force', 'old.yaml', id='sim calibrate'),
    pytest.param('fis build {hier} -o {out} --force', 'old.fis', id='fis build'),
    pytest.param(f'{SENSITIVITY} -o {{out}} --force', 'old/', id='sensitivity'),
    pytest.param(f'{COMPARE} --out {{out}} --force', 'old/', id='compare'),
]


@pytest.mark.parametrize(('command', 'out'), FORCED)
def test_force_replaces_a_result(
    command: str, out: str, workdir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _make_result(workdir, out)
    code, err = _main(command.replace('{out}', out.rstrip('/')), capsys)
    assert code == 0, err
    if not out.endswith('/'):
        assert (workdir / out).read_text(encoding='utf-8') != 'keep\n'


def test_closed_loop_force_replaces_the_previous_bag(tmp_path: Path) -> None:
    """With replace (--force), a folder holding a previous run is reused; without, refused."""
    out = tmp_path / 'run'
    (out / 'bag').mkdir(parents=True)
    (out / 'bag' / 'old.mcap').write_bytes(b'old')
    with pytest.raises(InputError, match='give --force to write into it'):
        run_closed_loop(course='step_3m', law='pure_pursuit', out_dir=out, domain_id=0)
    assert _prepare_out_dir(out, replace=True) == out / 'bag'
    assert not (out / 'bag').exists(), 'the recorder creates the bag folder itself'
