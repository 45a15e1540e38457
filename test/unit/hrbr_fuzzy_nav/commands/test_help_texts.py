"""What ``--help`` says and what ``fis eval`` warns about (issue 9, defects a new user hits)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest
import yaml

from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.resources import config_dir

if TYPE_CHECKING:
    from pathlib import Path

FIS = str(config_dir() / 'fuzzy' / 'hrbr_fuzzy.fis')


def _help(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    with pytest.raises(SystemExit) as done:
        main([*argv, '--help'])
    assert done.value.code == 0
    return ' '.join(capsys.readouterr().out.split())  # argparse wraps lines


@pytest.mark.parametrize('command', ['run', 'closed-loop'])
def test_the_default_course_and_each_models_delay_are_in_the_help(
    command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    text = _help(capsys, command)
    assert 'YAML path (default course2_c)' in text
    kinematic = yaml.safe_load((config_dir() / 'kinematic.yaml').read_text())['kinematic']
    dynamic = yaml.safe_load((config_dir() / 'jackal.yaml').read_text())
    expected = f'dynamic {dynamic["delay_s"]:g} s, kinematic {kinematic["delay_s"]:g} s'
    assert expected in text  # read from the config files, not a number in the code
    assert 'kinematic 0.0772 s' in text


def test_closed_loop_help_describes_the_model(capsys: pytest.CaptureFixture[str]) -> None:
    assert 'default dynamic = the Pinocchio Jackal' in _help(capsys, 'closed-loop')


def test_fis_eval_help_names_the_input_order(capsys: pytest.CaptureFixture[str]) -> None:
    text = _help(capsys, 'fis', 'eval')
    assert '%%' not in text
    assert 'printf %.10g' in text
    assert (
        'dist_err_line [m], theta_far, theta_near, theta_lookahead [rad], dist_err_target' in text
    )


def test_fis_eval_warns_once_per_variable_out_of_range(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = tmp_path / 'in.csv'
    rows.write_text('0,0,0,0,0\n150,0,0,0,0\n0,4,0,0,0\n-120,0,0,0,0\n', encoding='utf-8')
    assert main(['fis', 'eval', FIS, str(rows)]) == 0
    captured = capsys.readouterr()
    assert len(captured.out.splitlines()) == 4
    assert captured.err.splitlines() == [
        f'warning: {rows}: input 1 (distance_line): 2 value(s) outside its range [-100, 100], '
        'first in row 2: 150',
        f'warning: {rows}: input 2 (theta_{{Far}}): 1 value(s) outside its range [-3.15, 3.15], '
        'first in row 3: 4',
    ]
    rows.write_text('0,0,0,0,0\n', encoding='utf-8')
    assert main(['fis', 'eval', FIS, str(rows)]) == 0
    assert capsys.readouterr().err == ''
