"""``hrbr-nav fis build`` and ``hrbr-nav fis eval`` through :func:`hrbr_fuzzy_nav.cli.main`."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

import pytest

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.control.fuzzy.fis import read_fis
from hrbr_fuzzy_nav.control.fuzzy.hierarchy import (
    load_shipped_controller,
    shipped_fis_path,
    shipped_hierarchy_path,
)
from hrbr_fuzzy_nav.control.fuzzy.inference import evaluate_reference

if TYPE_CHECKING:
    from pathlib import Path


def test_build_writes_the_shipped_system(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / 'hrbr.fis'
    assert main(['fis', 'build', str(shipped_hierarchy_path()), '-o', str(out)]) == 0
    printed = capsys.readouterr().out
    assert '40 rules' in printed
    assert '1750' in printed
    assert '97.7 %' in printed
    assert out.read_text(encoding='utf-8') == shipped_fis_path().read_text(encoding='utf-8')


def test_build_refuses_to_overwrite_without_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / 'hrbr.fis'
    out.write_text('precious', encoding='utf-8')
    assert main(['fis', 'build', str(shipped_hierarchy_path()), '-o', str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith('error: ')
    assert 'exists' in err
    assert '--force' in err
    assert err.count('\n') == 1
    assert out.read_text(encoding='utf-8') == 'precious'
    assert main(['fis', 'build', str(shipped_hierarchy_path()), '-o', str(out), '--force']) == 0
    assert read_fis(out) == load_shipped_controller()


def test_build_bad_hierarchy_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / 'bad.yaml'
    bad.write_text('system: {name: x}\n', encoding='utf-8')
    assert main(['fis', 'build', str(bad), '-o', str(tmp_path / 'o.fis')]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f'error: {bad}: document: missing key')
    assert not (tmp_path / 'o.fis').exists()


def test_eval_prints_one_output_per_row(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = [
        [-50.0, -3.0, 0.0, 0.0, 5.0],
        [0.2, 0.1, -0.3, 0.4, 3.0],
        [0.0, 0.0, 0.0, 0.0, 0.0],
    ]
    csv_path = tmp_path / 'in.csv'
    csv_path.write_text(
        'dist_err_line,theta_far,theta_near,theta_lookahead,dist_err_target\n'
        + '\n'.join(','.join(str(v) for v in row) for row in rows)
        + '\n\n',
        encoding='utf-8',
    )
    for extra in ([], ['--reference']):
        assert main(['fis', 'eval', str(shipped_fis_path()), str(csv_path), *extra]) == 0
        lines = capsys.readouterr().out.splitlines()
        assert len(lines) == 3
        system = load_shipped_controller()
        for line, row in zip(lines, rows, strict=True):
            assert float(line) == pytest.approx(evaluate_reference(system, row)[0], abs=1e-9)
        assert float(lines[0]) == pytest.approx(-7.07, abs=1e-3)  # right4 alone
    # %.10g formatting, like MATLAB evalfis output at long precision
    assert main(['fis', 'eval', str(shipped_fis_path()), str(csv_path)]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first == f'{float(first):.10g}'


@pytest.mark.parametrize(
    ('text', 'pattern'),
    [
        ('1,2,3\n', r'in\.csv:1: expected 5 inputs, got 3 fields'),
        ('1,2,3,4,5\n1,2,x,4,5\n', r"in\.csv:2: column 3: expected a finite number, got 'x'"),
        ('1,2,3,4,nan\n', r"in\.csv:1: column 5: expected a finite number, got 'nan'"),
        ('a,b,c,d,e\n', r'in\.csv: no input rows'),
        ('', r'in\.csv: no input rows'),
    ],
)
def test_eval_bad_csv_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, pattern: str
) -> None:
    csv_path = tmp_path / 'in.csv'
    csv_path.write_text(text, encoding='utf-8')
    assert main(['fis', 'eval', str(shipped_fis_path()), str(csv_path)]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1
    assert err.startswith('error: ')
    assert re.search(pattern, err), err


def test_eval_bad_fis_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fis = tmp_path / 'bad.fis'
    fis.write_bytes(b'\xff\xfe garbage')
    csv_path = tmp_path / 'in.csv'
    csv_path.write_text('1,2,3,4,5\n', encoding='utf-8')
    assert main(['fis', 'eval', str(fis), str(csv_path)]) == 2
    err = capsys.readouterr().err
    assert err == f'error: {fis}:1: file: not UTF-8 text (byte 0)\n'
    assert main(['fis', 'eval', str(tmp_path / 'none.fis'), str(csv_path)]) == 2
    assert 'cannot read' in capsys.readouterr().err


def test_fis_needs_an_action(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(['fis'])
    assert info.value.code == 2
    assert 'ACTION' in capsys.readouterr().err
