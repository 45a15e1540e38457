"""The ament_python path: ``colcon build`` installs what ``ros2 run`` and the data lookup need."""

from __future__ import annotations

import os
from pathlib import Path
import shutil
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def test_colcon_build_installs_executables_and_share_data(tmp_path: Path) -> None:
    colcon = Path(sys.executable).parent / 'colcon'
    assert colcon.is_file(), 'colcon is part of the test extra (setup.py)'
    src = tmp_path / 'ws' / 'src' / 'hrbr_fuzzy_nav'
    shutil.copytree(
        ROOT,
        src,
        ignore=shutil.ignore_patterns(
            '.venv',
            '.git',
            'build',
            'install',
            'log',
            'out',
            'runs',
            'results',
            '*.egg-info',
            '__pycache__',
            '.*_cache',
        ),
    )
    ws = tmp_path / 'ws'
    result = subprocess.run(
        [str(colcon), 'build', '--packages-select', 'hrbr_fuzzy_nav'],
        cwd=ws,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    prefix = ws / 'install' / 'hrbr_fuzzy_nav'
    lib = prefix / 'lib' / 'hrbr_fuzzy_nav'  # where `ros2 run hrbr_fuzzy_nav <exe>` looks
    for exe in ('hrbr_controller', 'hrbr_evaluator', 'jackal_sim', 'hrbr-nav'):
        assert (lib / exe).is_file(), f'{exe} not installed in {lib}'
    share = prefix / 'share' / 'hrbr_fuzzy_nav'
    for data in (
        'package.xml',
        'config/fuzzy/hrbr_fuzzy.fis',
        'config/jackal.yaml',
        'courses/course2_c.yaml',
        'launch/sim_closed_loop.launch.py',
    ):
        assert (share / data).is_file(), f'{data} not installed in {share}'
    assert (
        ws
        / 'install'
        / 'hrbr_fuzzy_nav'
        / 'share'
        / 'ament_index'
        / 'resource_index'
        / 'packages'
        / 'hrbr_fuzzy_nav'
    ).is_file()
    site = next((prefix / 'lib').glob('python3*/site-packages'))
    env = {**os.environ, 'PYTHONPATH': str(site)}
    env.pop('HRBR_FUZZY_NAV_SHARE', None)
    probe = subprocess.run(
        [
            sys.executable,
            '-c',
            'import hrbr_fuzzy_nav, hrbr_fuzzy_nav.resources as r;'
            'print(hrbr_fuzzy_nav.__file__); print(r.share_dir())',
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    module_file, share_dir = probe.stdout.split()
    assert module_file.startswith(str(site)), 'imported the installed package'
    assert Path(share_dir) == share
