"""Closed-loop course runs per second: one by one vs the lock-step batch (issue 11 §2).

In the same run, on the same course, with the fuzzy law (per-candidate membership functions)
and pure pursuit (per-candidate lookahead):

* one by one: ``runner.run_course`` on the kinematic model, the baseline;
* batched: ``tuning.batch.run_batch`` with N = 1, 16, 64 candidates on the kinematic model;
* the dynamic (Pinocchio) model one by one, in this process and in a process pool of
  ``--workers`` processes.

Target: batched (N = 64) ≥ 10× the one-by-one throughput on the kinematic model, fuzzy law.

Throughput is measured in runs per CPU second of this process (``time.process_time``; all of
it single-threaded), which a loaded machine does not distort the way it distorts wall time;
the one-by-one and batched measurements are interleaved over ``--repeats`` rounds and the best
round of each is kept. Wall-clock rates are reported beside them.

Usage: ``.venv/bin/python bench/batch_runs.py [--course course3_b] [--repeats 2] [--json]``
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
import json
import multiprocessing
import os
import time
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.control.base import LawParams

TARGET_RATIO = 10.0
BATCH_SIZES = (1, 16, 64)


def _candidates(law: str, count: int, speed_mps: float = 2.0) -> list[LawParams]:
    """``count`` records of ``law``: perturbed fuzzy systems, or lookaheads 0.4 m + 0.05 m·k."""
    from hrbr_fuzzy_nav.control.registry import law_params  # noqa: PLC0415
    from hrbr_fuzzy_nav.tuning.space import law_space  # noqa: PLC0415

    if law != 'hrbr_fuzzy':
        return [
            law_params(law, {'lookahead_distance': 0.4 + 0.05 * k}, speed_mps=speed_mps)
            for k in range(count)
        ]
    space = law_space(law_params(law, speed_mps=speed_mps))
    rng = np.random.default_rng(0)
    return [space.decode(rng.uniform(-0.2, 0.2, space.dimension)) for _ in range(count)]


def _one_by_one(course_name: str, law: str, runs: int, model: str) -> tuple[float, float]:
    """Return (runs per CPU s, runs per wall s) of ``runs`` sequential ``run_course`` calls."""
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415
    from hrbr_fuzzy_nav.runner import run_law  # noqa: PLC0415
    from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415

    course = load_course(course_name)
    candidates = _candidates(law, runs, course.speed_mps)
    start = time.perf_counter()
    cpu = time.process_time()
    for params in candidates:
        run_law(course, params, make_vehicle(model))
    return runs / (time.process_time() - cpu), runs / (time.perf_counter() - start)


def _batched(course_name: str, law: str, size: int) -> tuple[float, float]:
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415
    from hrbr_fuzzy_nav.tuning.batch import run_batch  # noqa: PLC0415
    from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415

    course = load_course(course_name)
    plant = make_vehicle('kinematic').params  # type: ignore[attr-defined]
    candidates = _candidates(law, size, course.speed_mps)
    start = time.perf_counter()
    cpu = time.process_time()
    run_batch(course, candidates, [plant] * size)
    return size / (time.process_time() - cpu), size / (time.perf_counter() - start)


def measure_batch_runs(
    *,
    course: str = 'course3_b',
    one_by_one_runs: int = 4,
    dynamic_runs: int = 2,
    workers: int = 2,
    sizes: Sequence[int] = BATCH_SIZES,
    repeats: int = 1,
) -> dict[str, object]:
    """Measure every throughput in this process (the pool for the dynamic model); return them."""
    laws: dict[str, object] = {}
    for law in ('hrbr_fuzzy', 'pure_pursuit'):
        base_cpu = base_wall = 0.0
        cpu_rates = {str(n): 0.0 for n in sizes}
        wall_rates = {str(n): 0.0 for n in sizes}
        for _ in range(repeats):  # interleaved rounds; the best of each kept
            c, w = _one_by_one(course, law, one_by_one_runs, 'kinematic')
            base_cpu, base_wall = max(base_cpu, c), max(base_wall, w)
            for n in sizes:
                c, w = _batched(course, law, n)
                cpu_rates[str(n)] = max(cpu_rates[str(n)], c)
                wall_rates[str(n)] = max(wall_rates[str(n)], w)
        laws[law] = {
            'one_by_one_runs_per_s': base_cpu,
            'batched_runs_per_s': cpu_rates,
            'ratio_to_one_by_one': {n: rate / base_cpu for n, rate in cpu_rates.items()},
            'wall': {
                'one_by_one_runs_per_s': base_wall,
                'batched_runs_per_s': wall_rates,
                'ratio_to_one_by_one': {n: rate / base_wall for n, rate in wall_rates.items()},
            },
        }
    dynamic_serial, dynamic_serial_wall = _one_by_one(
        course, 'hrbr_fuzzy', dynamic_runs, 'dynamic'
    )
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415
    from hrbr_fuzzy_nav.tuning.objective import EvalTask, evaluate_task  # noqa: PLC0415
    from sim_jackal.dynamic.params import JackalParams  # noqa: PLC0415

    tasks = [
        EvalTask('dynamic', load_course(course), (params,), (JackalParams(),))
        for params in _candidates('hrbr_fuzzy', dynamic_runs)
    ]
    context = multiprocessing.get_context('spawn')
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        list(pool.map(evaluate_task, tasks))
    dynamic_pool = dynamic_runs / (time.perf_counter() - start)
    fuzzy = laws['hrbr_fuzzy']
    assert isinstance(fuzzy, dict)  # noqa: S101
    largest = str(max(sizes))
    ratio = float(fuzzy['ratio_to_one_by_one'][largest])
    return {
        'benchmark': 'batch_runs',
        'course': course,
        'load_average': os.getloadavg(),
        'laws': laws,
        'dynamic': {
            'one_by_one_runs_per_s': dynamic_serial,
            'one_by_one_wall_runs_per_s': dynamic_serial_wall,
            'pool_wall_runs_per_s': dynamic_pool,
            'workers': workers,
        },
        'target': {
            'batched_ratio_at_least': TARGET_RATIO,
            'batch_size': int(largest),
            'measured': ratio,
            'met': ratio >= TARGET_RATIO,
        },
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print the throughputs (``--json``: one JSON line); return 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--course', default='course3_b')
    parser.add_argument('--runs', type=int, default=4, help='one-by-one kinematic runs')
    parser.add_argument('--dynamic-runs', type=int, default=2)
    parser.add_argument('--workers', type=int, default=2)
    parser.add_argument('--sizes', type=int, nargs='+', default=list(BATCH_SIZES))
    parser.add_argument('--repeats', type=int, default=1)
    parser.add_argument('--json', action='store_true', help='print one JSON line only')
    args = parser.parse_args(argv)
    result = measure_batch_runs(
        course=args.course,
        one_by_one_runs=args.runs,
        dynamic_runs=args.dynamic_runs,
        workers=args.workers,
        sizes=args.sizes,
        repeats=args.repeats,
    )
    if args.json:
        print(json.dumps(result))
        return 0
    laws = result['laws']
    assert isinstance(laws, dict)  # noqa: S101
    for law, entry in laws.items():
        print(f'{law}: one by one {entry["one_by_one_runs_per_s"]:.2f} runs/s')
        for n, rate in entry['batched_runs_per_s'].items():
            ratio = entry['ratio_to_one_by_one'][n]
            print(f'  batched N={n:>3}: {rate:8.2f} runs/s  (×{ratio:.1f})')
    print(f'dynamic: {result["dynamic"]}')
    print(f'target: {result["target"]}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
