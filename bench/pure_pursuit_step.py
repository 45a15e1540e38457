"""Step time of pure pursuit and of both laws' full PathTracker step (issue 5 §3).

Measured in one run, on one core, over the same poses along a course (the poses of
``bench/loop_latency.py``: the course with a ±0.3 m lateral wiggle):

* ``PurePursuit.compute`` (MATLAB ``controllerPurePursuit``, PAPER.md §4);
* the full law step ``make_law(law_params(name)).step(pose, t)`` of ``pure_pursuit`` and
  ``hrbr_fuzzy`` (segment tracker, errors, law, saturation, diagnostics);
* baselines: a trivial Python function call taking and returning three floats, and one
  ``CompiledFis.evaluate`` of the shipped 40-rule controller on the same poses' errors.

Every figure is µs per step (best of ``--repeats``) and its ratio to both baselines.

Usage: ``.venv/bin/python bench/pure_pursuit_step.py [--steps 5000] [--repeats 5] [--json]``
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
from pathlib import Path
import time
from typing import TYPE_CHECKING, cast

import numpy as np

from hrbr_fuzzy_nav.control.fuzzy import CompiledFis, load_shipped_controller
from hrbr_fuzzy_nav.control.pure_pursuit import PurePursuit
from hrbr_fuzzy_nav.control.registry import law_params, make_law
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.tracking import SegmentTracker
from hrbr_fuzzy_nav.types import Pose2D

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from hrbr_fuzzy_nav.types import FloatArray


def _course_poses() -> Callable[..., FloatArray]:
    """Return ``course_poses`` of ``bench/loop_latency.py`` (one definition of the poses)."""
    spec = importlib.util.spec_from_file_location(
        'loop_latency', Path(__file__).with_name('loop_latency.py')
    )
    assert spec is not None  # noqa: S101
    assert spec.loader is not None  # noqa: S101
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return cast('Callable[..., FloatArray]', module.course_poses)


def _trivial(x_m: float, y_m: float, yaw_rad: float) -> tuple[float, float]:
    """The baseline: a plain Python call with the same arguments as ``compute``."""
    return x_m + y_m, yaw_rad


def _best_us(run: Callable[[], int], repeats: int) -> float:
    """Best µs per item of ``run()`` (which returns how many items it did)."""
    best = float('inf')
    for _ in range(repeats):
        start = time.perf_counter()
        items = run()
        best = min(best, (time.perf_counter() - start) / items * 1e6)
    return best


def measure_step_times(
    *, steps: int = 5000, repeats: int = 5, course: str = 'course2_c'
) -> dict[str, object]:
    """Time every step kind; return ``{'times_us': ..., 'ratios': ..., ...}``.

    Args:
        steps: poses per repeat (they advance along the course, 2 cm apart at most).
        repeats: timing repeats, best kept.
        course: the course followed.
    """
    waypoints = load_course(course).waypoints
    length_m = float(np.sum(np.hypot(*np.diff(waypoints, axis=0).T)))
    poses_array = _course_poses()(
        waypoints, steps, start_m=0.0, step_m=min(0.02, 0.9 * length_m / steps)
    )
    rows = [(float(x), float(y), float(yaw)) for x, y, yaw in poses_array]
    poses = [Pose2D(x, y, yaw) for x, y, yaw in rows]

    tracker = SegmentTracker(waypoints, far_point_k=0.95)
    fis_inputs = [tracker.update(pose).errors.as_fis_inputs() for pose in poses]
    compiled = CompiledFis(load_shipped_controller())

    def trivial() -> int:
        for x, y, yaw in rows:
            _trivial(x, y, yaw)
        return len(rows)

    def fis() -> int:
        for x in fis_inputs:
            compiled.evaluate(x)
        return len(fis_inputs)

    pursuit = PurePursuit()

    def pure_pursuit() -> int:
        pursuit.reset(waypoints)
        for x, y, yaw in rows:
            pursuit.compute(x, y, yaw)
        return len(rows)

    def law_step(name: str) -> Callable[[], int]:
        law = make_law(law_params(name))

        def run() -> int:
            law.reset(waypoints)
            for k, pose in enumerate(poses):
                law.step(pose, k * 0.02)
            return len(poses)

        return run

    times = {
        'trivial_call': _best_us(trivial, repeats),
        'compiled_fis_evaluate': _best_us(fis, repeats),
        'pure_pursuit_compute': _best_us(pure_pursuit, repeats),
        'law_step_pure_pursuit': _best_us(law_step('pure_pursuit'), repeats),
        'law_step_hrbr_fuzzy': _best_us(law_step('hrbr_fuzzy'), repeats),
    }
    ratios = {
        name: {
            'vs_trivial_call': value / times['trivial_call'],
            'vs_compiled_fis_evaluate': value / times['compiled_fis_evaluate'],
        }
        for name, value in times.items()
    }
    return {
        'benchmark': 'pure_pursuit_step',
        'course': course,
        'steps': steps,
        'baselines': ['trivial_call', 'compiled_fis_evaluate'],
        'times_us': times,
        'ratios': ratios,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print (``--json``: one JSON line); return 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--steps', type=int, default=5000)
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--course', default='course2_c')
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args(argv)
    if hasattr(os, 'sched_setaffinity'):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    result = measure_step_times(steps=args.steps, repeats=args.repeats, course=args.course)
    if args.json:
        print(json.dumps(result))
        return 0
    times = result['times_us']
    ratios = result['ratios']
    assert isinstance(times, dict)  # noqa: S101
    assert isinstance(ratios, dict)  # noqa: S101
    for name, value in times.items():
        r = ratios[name]
        print(
            f'{name:24s} {value:9.3f} us/step   x{r["vs_trivial_call"]:8.1f} trivial call   '
            f'x{r["vs_compiled_fis_evaluate"]:6.2f} CompiledFis.evaluate'
        )
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
