"""Real-time factor of the vehicle models: simulated seconds per wall-clock second, one core.

Both models drive the same command sequence (2 m/s with a slowly varying yaw-rate command,
given at 50 Hz as the tracker does) in the same run; the script prints each model's real-time
factor and their ratio. Target (issue 3 §3): the dynamic model at its default step at least 10x
faster than real time.

Usage: ``.venv/bin/python bench/sim_rtf.py [--sim-seconds 10] [--repeats 3] [--json]``
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

    from sim_jackal.base import VehicleModel

CONTROL_PERIOD_S = 0.02


def _commands(sim_seconds: float) -> list[tuple[float, float]]:
    """Return the (v, ω) command of every control period: 2 m/s, ω = 2 sin(0.8 t) rad/s."""
    count = round(sim_seconds / CONTROL_PERIOD_S)
    return [(2.0, 2.0 * math.sin(0.8 * k * CONTROL_PERIOD_S)) for k in range(count)]


def _real_time_factor(model: VehicleModel, commands: list[tuple[float, float]]) -> float:
    """Drive ``model`` through ``commands`` and return simulated s per wall s."""
    model.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    start = time.perf_counter()
    for linear_vel, angular_vel in commands:
        model.step(linear_vel, angular_vel, CONTROL_PERIOD_S)
    wall_s = time.perf_counter() - start
    return len(commands) * CONTROL_PERIOD_S / wall_s


def _best_of(model: VehicleModel, commands: list[tuple[float, float]], repeats: int) -> float:
    return max(_real_time_factor(model, commands) for _ in range(repeats))


def measure_real_time_factors(*, sim_seconds: float = 10.0, repeats: int = 3) -> dict[str, object]:
    """Measure both models' real-time factors in this process; return the result dict.

    Returns:
        ``{'benchmark': 'sim_rtf', 'dynamic': {...}, 'kinematic': {...} | None, ...}``; the
        kinematic entry is None when that model is not available.
    """
    from sim_jackal.dynamic.jackal import DynamicJackal  # noqa: PLC0415

    commands = _commands(sim_seconds)
    dynamic = DynamicJackal()
    rtf_dynamic = _best_of(dynamic, commands, repeats)
    result: dict[str, object] = {
        'benchmark': 'sim_rtf',
        'sim_seconds': sim_seconds,
        'dynamic': {
            'real_time_factor': rtf_dynamic,
            'dt_s': dynamic.params.dt_s,
            'rim_points': dynamic.params.rim_points,
        },
        'kinematic': None,
        'ratio_kinematic_to_dynamic': None,
        'target': {'dynamic_rtf_at_least': 10.0, 'met': rtf_dynamic >= 10.0},
    }
    try:
        kinematic_module = importlib.import_module('sim_jackal.kinematic')
    except ImportError:
        return result
    kinematic: VehicleModel = kinematic_module.KinematicJackal()
    rtf_kinematic = _best_of(kinematic, commands, repeats)
    result['kinematic'] = {'real_time_factor': rtf_kinematic}
    result['ratio_kinematic_to_dynamic'] = rtf_kinematic / rtf_dynamic
    return result


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print the real-time factors (``--json``: one JSON line); return 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--sim-seconds', type=float, default=10.0)
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--json', action='store_true', help='print one JSON line only')
    args = parser.parse_args(argv)
    if hasattr(os, 'sched_setaffinity'):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    result = measure_real_time_factors(sim_seconds=args.sim_seconds, repeats=args.repeats)
    if args.json:
        print(json.dumps(result))
        return 0
    dynamic = result['dynamic']
    assert isinstance(dynamic, dict)  # noqa: S101
    print(
        f'dynamic   (dt {dynamic["dt_s"] * 1e3:.2f} ms, {dynamic["rim_points"]} rim '
        f'points): real-time factor {dynamic["real_time_factor"]:8.1f}  (target >= 10)'
    )
    kinematic = result['kinematic']
    if not isinstance(kinematic, dict):
        print('kinematic: sim_jackal.kinematic is not available; no ratio')
        return 0
    print(f'kinematic: real-time factor {kinematic["real_time_factor"]:8.1f}')
    print(f'ratio kinematic / dynamic: {result["ratio_kinematic_to_dynamic"]:.1f}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
