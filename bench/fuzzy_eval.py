"""Speed and exactness of the compiled HRBR fuzzy controller against the N-sample reference.

Measured in one run, on one core, for the shipped 40-rule controller (PAPER.md §3, 3000-sample
centroid): the plain reference ``evaluate_reference``, ``CompiledFis.evaluate`` (one vector)
and ``CompiledFis.evaluate_batch`` (10 000 vectors). Prints µs per evaluation, the speed-up over
the reference and the largest |fast − reference| over random and corner inputs.
Targets (issue 2 §4): single ≤ 20 µs, batch ≤ 2 µs per vector, difference ≤ 1e-6 rad/s.

Usage: ``.venv/bin/python bench/fuzzy_eval.py [--vectors 10000] [--check 2000] [--repeats 5]``
``[--json]``
"""

from __future__ import annotations

import argparse
import json
import time
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.fuzzy.hierarchy import load_shipped_controller
from hrbr_fuzzy_nav.control.fuzzy.inference import CompiledFis, evaluate_reference

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem
    from hrbr_fuzzy_nav.types import FloatArray

SINGLE_TARGET_US = 20.0
BATCH_TARGET_US = 2.0
EXACT_TARGET_RADPS = 1e-6


def _inputs(system: FuzzySystem, count: int, seed: int) -> FloatArray:
    """Random tracking errors like a run produces, plus every term corner of every input."""
    rng = np.random.default_rng(seed)
    random = np.column_stack(
        [
            rng.uniform(-2.5, 2.5, count),
            rng.uniform(-np.pi, np.pi, (count, 3)),
            rng.uniform(0.0, 1.5, count),
        ]
    )
    blocks = [random]
    for i, variable in enumerate(system.inputs):
        corners = np.array(sorted({p for term in variable.terms for p in term.params}))
        block = random[: corners.size].copy()
        block[:, i] = corners
        blocks.append(block)
    return np.vstack(blocks)


def _best_us(function: Callable[[], object], repeats: int, per: int) -> float:
    """Best wall time of ``function()`` over ``repeats`` runs, in µs per item."""
    best = float('inf')
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best / per * 1e6


def measure_fuzzy_eval(
    *, vectors: int = 10_000, check: int = 2000, repeats: int = 5
) -> dict[str, object]:
    """Measure the reference and the compiled paths; return the result dict (µs per vector)."""
    system = load_shipped_controller()
    start = time.perf_counter()
    compiled = CompiledFis(system)
    compile_ms = (time.perf_counter() - start) * 1e3

    check_inputs = _inputs(system, check, seed=1)
    reference = np.array([evaluate_reference(system, x)[0] for x in check_inputs])
    single = np.array([compiled.evaluate(x) for x in check_inputs])
    batch_check = compiled.evaluate_batch(check_inputs)
    diff_single = float(np.max(np.abs(single - reference)))
    diff_batch = float(np.max(np.abs(batch_check - reference)))

    rows = [[float(v) for v in x] for x in check_inputs[:1000]]
    n_ref = min(100, len(rows))
    reference_us = _best_us(
        lambda: [evaluate_reference(system, x) for x in rows[:n_ref]], repeats, n_ref
    )
    single_us = _best_us(lambda: [compiled.evaluate(x) for x in rows], repeats, len(rows))
    batch = _inputs(system, vectors, seed=2)[:vectors]
    batch_us = _best_us(lambda: compiled.evaluate_batch(batch), repeats, len(batch))
    met = (
        single_us <= SINGLE_TARGET_US
        and batch_us <= BATCH_TARGET_US
        and max(diff_single, diff_batch) <= EXACT_TARGET_RADPS
    )
    return {
        'benchmark': 'fuzzy_eval',
        'system': system.name,
        'rules': len(system.rules),
        'num_points': system.num_points,
        'strategy': compiled.strategy,
        'compile_ms': compile_ms,
        'reference_us': reference_us,
        'single_us': single_us,
        'batch_us': batch_us,
        'batch_vectors': len(batch),
        'speedup_single': reference_us / single_us,
        'speedup_batch': reference_us / batch_us,
        'max_diff_single_radps': diff_single,
        'max_diff_batch_radps': diff_batch,
        'checked_vectors': len(check_inputs),
        'targets': {
            'single_us': {'target': SINGLE_TARGET_US, 'met': single_us <= SINGLE_TARGET_US},
            'batch_us': {'target': BATCH_TARGET_US, 'met': batch_us <= BATCH_TARGET_US},
            'max_diff_radps': {
                'target': EXACT_TARGET_RADPS,
                'met': max(diff_single, diff_batch) <= EXACT_TARGET_RADPS,
            },
        },
        'met': met,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print (``--json``: one JSON line); return 0 if every target is met, else 1."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--vectors', type=int, default=10_000, help='batch size')
    parser.add_argument('--check', type=int, default=2000, help='vectors checked vs reference')
    parser.add_argument('--repeats', type=int, default=5, help='timing repeats (best kept)')
    parser.add_argument('--json', action='store_true', help='print one JSON line only')
    args = parser.parse_args(argv)
    r = measure_fuzzy_eval(vectors=args.vectors, check=args.check, repeats=args.repeats)
    if args.json:
        print(json.dumps(r))
        return 0 if r['met'] else 1
    print(f'system            {r["system"]}: {r["rules"]} rules, {r["num_points"]} samples')
    print(f'strategy          {r["strategy"]} (compiled in {r["compile_ms"]:.1f} ms)')
    print(f'reference         {r["reference_us"]:10.2f} us / evaluation')
    print(
        f'compiled single   {r["single_us"]:10.2f} us / evaluation   '
        f'x{r["speedup_single"]:7.0f} vs reference   target <= {SINGLE_TARGET_US} us'
    )
    print(
        f'compiled batch    {r["batch_us"]:10.3f} us / vector ({r["batch_vectors"]} vectors)   '
        f'x{r["speedup_batch"]:7.0f} vs reference   target <= {BATCH_TARGET_US} us'
    )
    print(
        f'max |fast - ref|  single {r["max_diff_single_radps"]:.2e}, batch '
        f'{r["max_diff_batch_radps"]:.2e} rad/s over {r["checked_vectors"]} vectors   '
        f'target <= {EXACT_TARGET_RADPS:g}'
    )
    print('all targets met' if r['met'] else 'TARGET MISSED')
    return 0 if r['met'] else 1


if __name__ == '__main__':
    raise SystemExit(main())
