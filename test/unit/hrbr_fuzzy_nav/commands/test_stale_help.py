"""Help and README texts that had gone stale (issue 17 §6, defect 8)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hrbr_fuzzy_nav.cli import build_parser, main

README = Path(__file__).resolve().parents[4] / 'README.md'


def _help(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    with pytest.raises(SystemExit) as done:
        main([*argv, '--help'])
    assert done.value.code == 0
    return ' '.join(capsys.readouterr().out.split())


def test_sim_help_names_every_model_and_tool(capsys: pytest.CaptureFixture[str]) -> None:
    text = _help(capsys)
    assert 'calibrate the kinematic model' not in text
    assert 'calibrate a model (to the dynamic model or to real runs)' in text
    initial = _help(capsys, 'sim', 'calibrate')
    assert 'with --from-runs a config of --model' in initial


@pytest.mark.parametrize(
    ('argv', 'needles'),
    [
        (('tune',), ('(default 2000)', '(>= 0, default 0)', 'tuning model (default kinematic)')),
        (('closed-loop',), ('wall-clock limit [s] (default 1800)', 'default: a free id in 1-101')),
        (('compare',), ('output folder (default results)',)),
        (('bench',), ('default performance.md in the current folder',)),
        (('sim', 'validate'), ('vehicle model (default kinematic)',)),
    ],
)
def test_the_defaults_are_in_the_help(
    argv: tuple[str, ...], needles: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    text = _help(capsys, *argv)
    for needle in needles:
        assert needle in text, needle


def test_bench_without_o_does_not_write_the_shipped_report() -> None:
    args = build_parser().parse_args(['bench'])
    assert args.out == Path('performance.md')


def test_the_readme_run_row_and_figures_agree_with_the_docs() -> None:
    text = README.read_text(encoding='utf-8')
    row = next(line for line in text.splitlines() if line.startswith('| `hrbr-nav run '))
    for option in ('--fis', '--vehicle-config', '--max-time', '--max-cross-track-error'):
        assert option in row, option
    assert '2–3×' not in text, 'one figure for the default models vs the robot (2–4×)'
    assert '~25×' not in text
    assert '16–25× faster than real time' in text
    simulator = (README.parent / 'docs' / 'simulator.md').read_text(encoding='utf-8')
    assert '**dynamic 16–25 × real time**' in simulator
