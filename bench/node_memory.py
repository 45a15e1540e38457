"""Peak memory of each node process during a short closed loop (issue 5 §3).

Runs :func:`hrbr_fuzzy_nav.closed_loop.run_closed_loop` (simulator, controller and evaluator
as three OS processes, lockstep) once with the dynamic and once with the kinematic simulator,
and samples every node's ``VmHWM`` (peak resident set, from ``/proc/<pid>/status``) while it
runs; the last sample before a process exits is its peak. Baseline, same run: a bare rclpy node
(``python -c 'import rclpy; ...'``, one node, spun for a second) reporting its own VmHWM. Each
node's peak is reported in MiB and as a ratio to the bare node.

Usage: ``.venv/bin/python bench/node_memory.py [--course step_3m] [--time-limit 5] [--json]``
"""

from __future__ import annotations

import argparse
import io
import json
from pathlib import Path
import re
import subprocess
import sys
import tempfile
import threading
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

BARE_NODE = """
import time, rclpy
rclpy.init()
node = rclpy.create_node('bare_memory_baseline')
deadline = time.monotonic() + 1.0
while time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.05)
node.destroy_node()
rclpy.try_shutdown()
print(next(l for l in open('/proc/self/status') if l.startswith('VmHWM')).split()[1])
"""
STARTED = re.compile(r'started (\S+) \(pid (\d+)')


def vm_hwm_kib(pid: int) -> int | None:
    """Return ``VmHWM`` of process ``pid`` in KiB, or None if it is gone."""
    try:
        text = Path(f'/proc/{pid}/status').read_text(encoding='ascii')
    except OSError:
        return None
    for line in text.splitlines():
        if line.startswith('VmHWM:'):
            return int(line.split()[1])
    return None


class _PidLog(io.StringIO):
    """Collects the ``started NAME (pid N, ...)`` lines of :func:`run_closed_loop`."""

    def __init__(self) -> None:
        super().__init__()
        self.pids: dict[str, int] = {}
        self.lock = threading.Lock()

    def write(self, text: str) -> int:
        for name, pid in STARTED.findall(text):
            with self.lock:
                self.pids[name] = int(pid)
        return super().write(text)


def bare_node_kib(env: dict[str, str]) -> int:
    """Start the bare rclpy node and return its own VmHWM [KiB]."""
    done = subprocess.run(
        [sys.executable, '-c', BARE_NODE],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    return int(done.stdout.strip().splitlines()[-1])


def closed_loop_peaks(
    *, model: str, course: str, time_limit_s: float, out_dir: Path
) -> dict[str, int]:
    """Run one closed loop and return each node's peak VmHWM [KiB]."""
    from hrbr_fuzzy_nav.closed_loop import run_closed_loop  # noqa: PLC0415

    log = _PidLog()
    peaks: dict[str, int] = {}
    stop = threading.Event()

    def sample() -> None:
        while not stop.is_set():
            with log.lock:
                pids = dict(log.pids)
            for name, pid in pids.items():
                value = vm_hwm_kib(pid)
                if value is not None:
                    peaks[name] = max(peaks.get(name, 0), value)
            stop.wait(0.02)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    try:
        run_closed_loop(
            course=course,
            law='hrbr_fuzzy',
            out_dir=out_dir,
            model=model,
            lockstep=True,
            time_limit_s=time_limit_s,
            timeout_s=300.0,
            log=log,
        )
    finally:
        stop.set()
        sampler.join()
    return peaks


def measure_node_memory(
    *,
    course: str = 'step_3m',
    time_limit_s: float = 5.0,
    models: Sequence[str] = ('dynamic', 'kinematic'),
) -> dict[str, object]:
    """Measure every node's peak memory and the bare node's; return the result dict.

    Args:
        course: the course of the closed loops.
        time_limit_s: the evaluator stops after this much odometry time [s].
        models: simulator models to run.
    """
    import os  # noqa: PLC0415

    from hrbr_fuzzy_nav.closed_loop import ros_environment  # noqa: PLC0415

    env = ros_environment(150 + os.getpid() % 50)
    bare = bare_node_kib(env)
    nodes: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory(prefix='node_memory_') as temp:
        for model in models:
            peaks = closed_loop_peaks(
                model=model, course=course, time_limit_s=time_limit_s, out_dir=Path(temp) / model
            )
            for name, kib in peaks.items():
                key = f'jackal_sim_{model}' if name == 'jackal_sim' else name
                if key in nodes and key != f'jackal_sim_{model}':
                    kib = max(kib, int(nodes[key]['vm_hwm_kib']))  # noqa: PLW2901
                nodes[key] = {
                    'vm_hwm_kib': kib,
                    'vm_hwm_mib': kib / 1024.0,
                    'ratio_to_bare_node': kib / bare,
                }
    return {
        'benchmark': 'node_memory',
        'course': course,
        'time_limit_s': time_limit_s,
        'baseline': {'name': 'bare rclpy node', 'vm_hwm_kib': bare, 'vm_hwm_mib': bare / 1024.0},
        'nodes': nodes,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print (``--json``: one JSON line); return 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--course', default='step_3m')
    parser.add_argument('--time-limit', type=float, default=5.0, help='odometry time [s]')
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args(argv)
    result = measure_node_memory(course=args.course, time_limit_s=args.time_limit)
    if args.json:
        print(json.dumps(result))
        return 0
    baseline = result['baseline']
    nodes = result['nodes']
    assert isinstance(baseline, dict)  # noqa: S101
    assert isinstance(nodes, dict)  # noqa: S101
    print(f'bare rclpy node        {baseline["vm_hwm_mib"]:7.1f} MiB')
    for name, entry in nodes.items():
        print(f'{name:22s} {entry["vm_hwm_mib"]:7.1f} MiB   x{entry["ratio_to_bare_node"]:.2f}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
