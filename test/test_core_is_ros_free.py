"""Meta-test: every module outside the ``ros`` subpackages imports without rclpy."""

from __future__ import annotations

from pathlib import Path
import subprocess
import sys

ROOT = Path(__file__).resolve().parents[1]


def _core_modules() -> list[str]:
    modules = []
    for package in ('hrbr_fuzzy_nav', 'sim_jackal'):
        for path in sorted((ROOT / package).rglob('*.py')):
            parts = path.relative_to(ROOT).with_suffix('').parts
            if 'ros' in parts:
                continue
            if parts[-1] == '__init__':
                parts = parts[:-1]
            modules.append('.'.join(parts))
    return modules


def test_core_modules_do_not_import_rclpy() -> None:
    modules = _core_modules()
    assert 'hrbr_fuzzy_nav.cli' in modules
    code = (
        'import importlib, sys\n'
        f'for name in {modules!r}:\n'
        '    importlib.import_module(name)\n'
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in "
        "('rclpy', 'nav_msgs', 'geometry_msgs', 'std_msgs', 'rosgraph_msgs'))\n"
        'print(bad)\n'
        'sys.exit(1 if bad else 0)\n'
    )
    result = subprocess.run(
        [sys.executable, '-c', code], cwd=ROOT, capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stdout + result.stderr
