"""The HRBR fuzzy law against scikit-fuzzy and against the full 1750-rule grid (issue 5 §3).

Measured in one run, per call (one input vector) and per input in a batch:

* this project's engine (:class:`CompiledFis`, and the plain :func:`evaluate_reference`) on the
  shipped 40-rule controller (PAPER.md §3) — the baseline of every ratio;
* the same engine on the **full grid**: every combination of the five inputs' terms
  (2·7·5·5·5 = 1750 rules, the same membership functions), each rule's consequent chosen by
  the hierarchy's region for that combination and the judged variable's term — what the
  rule-base reduction buys;
* scikit-fuzzy (optional ``bench`` extra) running the same 40 rules, twice: its
  ``skfuzzy.control`` engine (AND = product, per-term accumulation = probabilistic OR; its
  implication is always min-clipping and its aggregation over terms is always max, and its
  centroid is the exact centroid of the piecewise-linear aggregate, so its output differs from
  MATLAB's — the difference is measured), and the MATLAB semantics composed from scikit-fuzzy's
  primitives (``trapmf``/``trimf``/``interp_membership``/``defuzz``) with product implication
  and probabilistic-OR aggregation.

Equivalence of the full grid with the 40 rules: with ``sum`` aggregation the two systems are
equal wherever the input partitions sum to one (each 40-rule splits into full-grid rules whose
strengths add up to its own); with the paper's ``probor`` aggregation they are equal only where
every input lies in the core of one term, and differ elsewhere (1 − Π(1 − f_i t) ≠ Σ f_i t).
Both are checked and the differences reported.

Usage: ``.venv/bin/python bench/fuzzy_compare.py [--batch 2000] [--check 300] [--json]``
"""

from __future__ import annotations

import argparse
from dataclasses import replace
import importlib.util
import itertools
import json
import time
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.fuzzy import (
    CompiledFis,
    FuzzyRule,
    FuzzySystem,
    evaluate_reference,
    load_hierarchy,
    load_shipped_controller,
    output_grid,
    shipped_hierarchy_path,
)
from hrbr_fuzzy_nav.metrics import root_mean_square

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from hrbr_fuzzy_nav.control.fuzzy import Hierarchy
    from hrbr_fuzzy_nav.types import FloatArray

EQUAL_TOL_RADPS = 1e-9


# ----------------------------------------------------------------------------- full grid


def full_grid_system(hierarchy: Hierarchy) -> FuzzySystem:
    """Return the full-grid system of ``hierarchy``: one rule per combination of input terms.

    The consequent of combination c is the output term the hierarchy's region containing c
    gives to c's term of that region's judged variable (PAPER.md §3, the FRCS table).

    Raises:
        ValueError: a combination lies in no region or in more than one.
    """
    template = hierarchy.template
    position = {signal: i for i, signal in enumerate(hierarchy.signals)}
    names = [[t.name for t in variable.terms] for variable in template.inputs]
    output_number = {t.name: k for k, t in enumerate(template.outputs[0].terms, start=1)}
    rules = []
    for combination in itertools.product(*(range(len(n)) for n in names)):
        matches = [
            region
            for region in hierarchy.regions
            if all(
                names[position[s]][combination[position[s]]] in terms for s, terms in region.when
            )
        ]
        if len(matches) != 1:
            msg = f'combination {combination} lies in {len(matches)} regions, expected 1'
            raise ValueError(msg)
        region = matches[0]
        judged = position[region.judge]
        then = dict(region.then)
        output_term = then[names[judged][combination[judged]]]
        rules.append(
            FuzzyRule(
                tuple(k + 1 for k in combination), (output_number[output_term],), region.weight, 1
            )
        )
    return replace(template, name=f'{template.name}_full_grid', rules=tuple(rules))


# ----------------------------------------------------------------------------- inputs


INPUT_WINDOWS = ((-2.5, 2.5), (-np.pi, np.pi), (-np.pi, np.pi), (-np.pi, np.pi), (0.0, 1.5))
"""Where the five inputs lie in a run: dist_err_line, three angles, dist_err_target."""


def random_inputs(count: int, seed: int) -> FloatArray:
    """Uniform random inputs over :data:`INPUT_WINDOWS`."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(lo, hi, count) for lo, hi in INPUT_WINDOWS])


def core_inputs(system: FuzzySystem, count: int, seed: int) -> FloatArray:
    """Inputs with every component in the core (membership 1) of one term, within the windows."""
    rng = np.random.default_rng(seed)
    columns = []
    for variable, (w_lo, w_hi) in zip(system.inputs, INPUT_WINDOWS, strict=True):
        cores = []
        for term in variable.terms:
            lo, hi = max(term.params[1], w_lo), min(term.params[2], w_hi)
            if lo <= hi:
                cores.append((lo, hi))
        picks = rng.integers(0, len(cores), count)
        columns.append([rng.uniform(*cores[p]) for p in picks])
    return np.column_stack(columns)


# ----------------------------------------------------------------------------- scikit-fuzzy


def skfuzzy_status() -> str:
    """Return '' if scikit-fuzzy imports, else why not (the ``bench`` extra is optional)."""
    if importlib.util.find_spec('skfuzzy') is None:
        return 'scikit-fuzzy is not installed (scripts/bootstrap.sh bench)'
    try:
        importlib.import_module('skfuzzy.control')
    except ImportError as err:  # e.g. scipy or networkx missing: 0.5.0 declares no dependencies
        return f'scikit-fuzzy does not import: {err}'
    return ''


def _universe(variable_range: tuple[float, float], corners: Sequence[float]) -> FloatArray:
    lo, hi = variable_range
    return np.unique(np.concatenate([np.linspace(lo, hi, 2001), np.clip(corners, lo, hi)]))


def skfuzzy_control_simulation(system: FuzzySystem) -> Callable[[FloatArray], FloatArray]:
    """Build ``system`` in ``skfuzzy.control``; return ``f(inputs (N, 5)) -> ω (N,)``.

    AND = ``np.multiply``, per-term accumulation = probabilistic OR; the universe of each input
    holds every term corner, so interpolated memberships are exact. Implication (min) and the
    aggregation over terms (max) are scikit-fuzzy's own and cannot be changed.
    """
    import skfuzzy as fuzz  # noqa: PLC0415
    from skfuzzy import control as ctrl  # noqa: PLC0415

    antecedents = []
    for i, variable in enumerate(system.inputs):
        corners = [p for term in variable.terms for p in term.params]
        antecedent = ctrl.Antecedent(_universe(variable.range, corners), f'in{i}')
        for k, term in enumerate(variable.terms):
            antecedent[f't{k + 1}'] = fuzz.trapmf(antecedent.universe, list(term.params))
        antecedents.append(antecedent)
    out_var = system.outputs[0]
    consequent = ctrl.Consequent(output_grid(out_var, system.num_points), 'omega')
    for k, term in enumerate(out_var.terms):
        consequent[f't{k + 1}'] = fuzz.trimf(consequent.universe, list(term.params))
    consequent.accumulation_method = lambda a, b: a + b - a * b
    rules = []
    for rule in system.rules:
        terms = [antecedents[i][f't{k}'] for i, k in enumerate(rule.antecedent) if k > 0]
        condition = terms[0]
        for term in terms[1:]:
            condition = condition & term
        rules.append(
            ctrl.Rule(condition, consequent[f't{rule.consequent[0]}'], and_func=np.multiply)
        )
    simulation = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)

    def evaluate(inputs: FloatArray) -> FloatArray:
        batch = np.atleast_2d(inputs)
        simulation.inputs({f'in{i}': batch[:, i] for i in range(batch.shape[1])})
        simulation.compute()
        return np.atleast_1d(np.asarray(simulation.output['omega'], dtype=np.float64))

    return evaluate


def skfuzzy_matlab_semantics(system: FuzzySystem) -> Callable[[FloatArray], FloatArray]:
    """MATLAB's Mamdani (prod/prod/probor, PAPER.md §3) from scikit-fuzzy's primitives.

    Memberships with ``skfuzzy.interp_membership`` on universes holding every corner, rule
    strengths by product, product implication and probabilistic-OR aggregation on the
    3000-point output grid, centroid with ``skfuzzy.defuzz``.
    """
    import skfuzzy as fuzz  # noqa: PLC0415

    universes = []
    shapes = []
    for variable in system.inputs:
        corners = [p for term in variable.terms for p in term.params]
        universe = _universe(variable.range, corners)
        universes.append(universe)
        shapes.append([fuzz.trapmf(universe, list(term.params)) for term in variable.terms])
    out_var = system.outputs[0]
    grid = output_grid(out_var, system.num_points)
    out_shapes = np.array([fuzz.trimf(grid, list(term.params)) for term in out_var.terms])
    antecedents = [rule.antecedent for rule in system.rules]
    consequents = np.array([rule.consequent[0] - 1 for rule in system.rules])

    def evaluate_one(x: FloatArray) -> float:
        mu = [
            [fuzz.interp_membership(universes[i], shape, x[i]) for shape in shapes[i]]
            for i in range(len(shapes))
        ]
        strengths = np.array(
            [np.prod([mu[i][k - 1] for i, k in enumerate(a) if k > 0]) for a in antecedents]
        )
        implied = strengths[:, None] * out_shapes[consequents]
        aggregated = 1.0 - np.prod(1.0 - implied, axis=0)
        return float(fuzz.defuzz(grid, aggregated, 'centroid'))

    def evaluate(inputs: FloatArray) -> FloatArray:
        return np.array([evaluate_one(x) for x in np.atleast_2d(inputs)])

    return evaluate


# ----------------------------------------------------------------------------- timing


def best_s(function: Callable[[], object], repeats: int) -> float:
    """Best wall time of ``function()`` over ``repeats`` runs [s]."""
    best = float('inf')
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def _diff(a: FloatArray, b: FloatArray) -> dict[str, float]:
    d = np.abs(np.asarray(a) - np.asarray(b))
    return {'max': float(np.max(d)), 'rms': root_mean_square(d)}


def measure_fuzzy_compare(
    *, batch: int = 2000, check: int = 300, repeats: int = 3, sk_batch: int = 50
) -> dict[str, object]:
    """Run every comparison; return the result dict (times in µs per input vector).

    Args:
        batch: vectors per batch for this project's engine.
        check: vectors for the output differences (the reference is slow on 1750 rules).
        repeats: timing repeats, best kept.
        sk_batch: vectors for the scikit-fuzzy timings (it is slow).
    """
    hierarchy = load_hierarchy(shipped_hierarchy_path())
    reduced = load_shipped_controller()
    start = time.perf_counter()
    full = full_grid_system(hierarchy)
    build_full_ms = (time.perf_counter() - start) * 1e3
    compiled = CompiledFis(reduced)
    start = time.perf_counter()
    compiled_full = CompiledFis(full)
    compile_full_ms = (time.perf_counter() - start) * 1e3

    x_batch = random_inputs(batch, seed=3)
    rows = [list(map(float, x)) for x in x_batch[: min(batch, 500)]]
    few = rows[: max(1, min(len(rows), check // 10))]
    engines: dict[str, dict[str, float | str]] = {}

    def timing(
        name: str,
        single: Callable[[], object],
        n_single: int,
        batch_fn: Callable[[], object] | None = None,
        batch_size: int = 0,
    ) -> None:
        entry: dict[str, float | str] = {'single_us': best_s(single, repeats) / n_single * 1e6}
        if batch_fn is not None:
            entry['batch_us'] = best_s(batch_fn, repeats) / batch_size * 1e6
        engines[name] = entry

    timing(
        'compiled_40',
        lambda: [compiled.evaluate(x) for x in rows],
        len(rows),
        lambda: compiled.evaluate_batch(x_batch),
        batch,
    )
    timing(
        'compiled_1750',
        lambda: [compiled_full.evaluate(x) for x in rows],
        len(rows),
        lambda: compiled_full.evaluate_batch(x_batch),
        batch,
    )
    timing('reference_40', lambda: [evaluate_reference(reduced, x) for x in few], len(few))
    timing('reference_1750', lambda: [evaluate_reference(full, x) for x in few], len(few))
    engines['compiled_40']['strategy'] = compiled.strategy
    engines['compiled_1750']['strategy'] = compiled_full.strategy

    # Outputs: 40 rules vs full grid, probor (the paper) and sum aggregation.
    x_check = random_inputs(check, seed=4)
    x_core = core_inputs(reduced, check, seed=5)
    ref40 = np.array([evaluate_reference(reduced, x)[0] for x in x_check])
    ref1750 = np.array([evaluate_reference(full, x)[0] for x in x_check])
    core40 = compiled.evaluate_batch(x_core)
    core1750 = np.array([evaluate_reference(full, x)[0] for x in x_core])
    sum40 = CompiledFis(replace(reduced, agg_method='sum')).evaluate_batch(x_check)
    sum1750 = CompiledFis(replace(full, agg_method='sum')).evaluate_batch(x_check)
    equivalence = {
        'probor_random': _diff(ref40, ref1750),
        'probor_core': _diff(core40, core1750),
        'sum_random': _diff(sum40, sum1750),
        'compiled_1750_vs_reference_1750': _diff(compiled_full.evaluate_batch(x_check), ref1750),
        'compiled_40_vs_reference_40': _diff(compiled.evaluate_batch(x_check), ref40),
    }

    skfuzzy: dict[str, object] = {'status': skfuzzy_status() or 'ok'}
    if skfuzzy['status'] == 'ok':
        import skfuzzy as fuzz  # noqa: PLC0415

        skfuzzy['version'] = str(fuzz.__version__)
        control = skfuzzy_control_simulation(reduced)
        matlab = skfuzzy_matlab_semantics(reduced)
        x_sk = x_batch[:sk_batch]
        n_single = min(20, sk_batch)
        timing(
            'skfuzzy_control_40',
            lambda: [control(x_sk[i]) for i in range(n_single)],
            n_single,
            lambda: control(x_sk),
            len(x_sk),
        )
        timing(
            'skfuzzy_matlab_40',
            lambda: [matlab(x_sk[i]) for i in range(n_single)],
            n_single,
            lambda: matlab(x_sk),
            len(x_sk),
        )
        ref_sk = ref40[: min(check, sk_batch)]
        skfuzzy['control_vs_reference'] = _diff(control(x_check[: len(ref_sk)]), ref_sk)
        skfuzzy['matlab_vs_reference'] = _diff(matlab(x_check[: len(ref_sk)]), ref_sk)

    base = engines['compiled_40']
    ratios: dict[str, dict[str, float]] = {}
    for name, entry in engines.items():
        ratios[name] = {
            key: float(entry[key]) / float(base[key])
            for key in ('single_us', 'batch_us')
            if key in entry and key in base
        }
    return {
        'benchmark': 'fuzzy_compare',
        'baseline': 'compiled_40 (CompiledFis, shipped 40-rule controller)',
        'rules': {'reduced': len(reduced.rules), 'full_grid': len(full.rules)},
        'build_full_grid_ms': build_full_ms,
        'compile_full_grid_ms': compile_full_ms,
        'batch': batch,
        'engines': engines,
        'ratios_to_baseline': ratios,
        'equivalence': equivalence,
        'skfuzzy': skfuzzy,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print (``--json``: one JSON line); return 0."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--batch', type=int, default=2000)
    parser.add_argument('--check', type=int, default=300)
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--sk-batch', type=int, default=50)
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args(argv)
    result = measure_fuzzy_compare(
        batch=args.batch, check=args.check, repeats=args.repeats, sk_batch=args.sk_batch
    )
    if args.json:
        print(json.dumps(result))
        return 0
    print(json.dumps(result, indent=2))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
