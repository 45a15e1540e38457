"""Mamdani inference: hand-computed centroids, and the compiled fast path against the reference.

The small systems use an output range [0, 10] sampled at 11 points (x_j = 0, 1, ..., 10), so
every aggregated set and centroid below is worked out by hand in the comments.
"""

from __future__ import annotations

from dataclasses import replace
import itertools
import math
from typing import Any

import numpy as np
import pytest

from hrbr_fuzzy_nav.control.fuzzy.fis import (
    AndMethod,
    FuzzyRule,
    FuzzySystem,
    FuzzyVariable,
    OrMethod,
)
from hrbr_fuzzy_nav.control.fuzzy.hierarchy import load_shipped_controller
from hrbr_fuzzy_nav.control.fuzzy.inference import (
    CompiledFis,
    aggregate_reference,
    evaluate_reference,
    firing_strengths_reference,
)
from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction
from hrbr_fuzzy_nav.errors import FisError

TOLERANCE_RADPS = 1e-9
"""Fast path vs reference; the requirement is 1e-6 rad/s, the implementation does 1e-12."""


def _tri(name: str, a: float, b: float, c: float) -> MembershipFunction:
    return MembershipFunction(name, 'trimf', (a, b, c))


def _two_rule_system(**methods: Any) -> FuzzySystem:  # noqa: ANN401 - method keywords
    """Input 'x' in [0, 1]: term 'a' is 1 on [0, 1], term 'half' is 0.5 at x = 0.5.

    Output terms A = [2 4 6], B = [4 6 8], C = [6 8 10] on [0, 10] with 11 samples.
    Rule 1: a -> A; rule 2: half -> B.
    """
    inputs = (
        FuzzyVariable(
            'x',
            (0.0, 1.0),
            (
                MembershipFunction('a', 'trapmf', (0.0, 0.0, 1.0, 1.0)),
                MembershipFunction('half', 'trimf', (0.0, 1.0, 2.0)),
            ),
        ),
    )
    outputs = (FuzzyVariable('u', (0.0, 10.0), (_tri('A', 2, 4, 6), _tri('B', 4, 6, 8))),)
    rules = (FuzzyRule((1,), (1,)), FuzzyRule((2,), (2,)))
    return FuzzySystem(
        name='two', inputs=inputs, outputs=outputs, rules=rules, num_points=11, **methods
    )


@pytest.mark.parametrize(
    ('methods', 'expected'),
    [
        # grid 3..7, A = .5 1 .5 0 0, f_B = .5 so B·f = 0 0 .25 .5 .25
        # probor: .5 1 (.5+.25-.125) .5 .25 -> Σμ = 2.875, Σxμ = 1.5+4+3.125+3+1.75 = 13.375
        ({}, 13.375 / 2.875),
        # max: .5 1 .5 .5 .25 -> 2.75, 1.5+4+2.5+3+1.75 = 12.75
        ({'agg_method': 'max'}, 12.75 / 2.75),
        # sum: .5 1 .75 .5 .25 -> 3.0, 14.0
        ({'agg_method': 'sum'}, 14.0 / 3.0),
        # min implication: B·f -> min(.5, B) = 0 0 .5 .5 .5; probor: .5 1 .75 .5 .5
        # -> 3.25, 1.5+4+3.75+3+3.5 = 15.75
        ({'imp_method': 'min'}, 15.75 / 3.25),
    ],
)
def test_hand_computed_centroids(methods: dict[str, Any], expected: float) -> None:
    system = _two_rule_system(**methods)
    assert evaluate_reference(system, [0.5])[0] == pytest.approx(expected, abs=1e-12)
    assert CompiledFis(system).evaluate([0.5]) == pytest.approx(expected, abs=1e-12)
    assert CompiledFis(system).evaluate_batch([[0.5]])[0] == pytest.approx(expected, abs=1e-12)


def test_strategy_chosen_from_structure() -> None:
    assert CompiledFis(_two_rule_system()).strategy == 'moments'
    assert CompiledFis(_two_rule_system(agg_method='sum')).strategy == 'moments'
    assert CompiledFis(_two_rule_system(agg_method='max')).strategy == 'sparse-grid'
    assert CompiledFis(_two_rule_system(imp_method='min')).strategy == 'sparse-grid'
    system = _two_rule_system()
    negated = replace(system, rules=(FuzzyRule((1,), (-1,)), *system.rules[1:]))
    assert CompiledFis(negated).strategy == 'sparse-grid'
    # three output terms over one grid point -> no closed form with pair moments
    wide = replace(
        system,
        outputs=(
            FuzzyVariable(
                'u', (0.0, 10.0), (_tri('A', 2, 5, 8), _tri('B', 3, 5, 7), _tri('C', 4, 5, 6))
            ),
        ),
        rules=(*system.rules, FuzzyRule((1,), (3,))),
    )
    assert CompiledFis(wide).strategy == 'sparse-grid'
    assert CompiledFis(load_shipped_controller()).strategy == 'moments'


def test_no_rule_fired_gives_mid_range() -> None:
    system = _two_rule_system()
    # x = 5 is outside both terms: no rule fires; MATLAB returns the mean of the range.
    assert evaluate_reference(system, [5.0]) == (5.0,)
    assert CompiledFis(system).evaluate([5.0]) == 5.0
    assert CompiledFis(system).fired_rules([5.0]) == ()


def test_antecedent_operators_and_weights() -> None:
    terms = (
        MembershipFunction('lo', 'trapmf', (0.0, 0.0, 0.0, 1.0)),  # 1 - x on [0, 1]
        MembershipFunction('hi', 'trapmf', (0.0, 1.0, 1.0, 1.0)),  # x on [0, 1]
    )
    inputs = (FuzzyVariable('p', (0.0, 1.0), terms), FuzzyVariable('q', (0.0, 1.0), terms))
    outputs = (FuzzyVariable('u', (0.0, 10.0), (_tri('A', 2, 4, 6),)),)
    rules = (
        FuzzyRule((1, 2), (1,), 1.0, 1),  # lo(p) AND hi(q)
        FuzzyRule((1, 2), (1,), 1.0, 2),  # lo(p) OR hi(q)
        FuzzyRule((-1, 0), (1,), 0.5, 1),  # NOT lo(p), weight 0.5
        FuzzyRule((0, 0), (1,), 1.0, 1),  # nothing: AND of nothing is 1
        FuzzyRule((0, 0), (1,), 1.0, 2),  # nothing: OR of nothing is 0
    )
    x = [0.25, 0.6]  # lo(p) = 0.75, hi(q) = 0.6
    base = FuzzySystem(name='ops', inputs=inputs, outputs=outputs, rules=rules, num_points=11)
    expected: dict[tuple[AndMethod, OrMethod], list[float]] = {
        ('prod', 'probor'): [0.45, 0.75 + 0.6 - 0.45, 0.125, 1.0, 0.0],
        ('min', 'max'): [0.6, 0.75, 0.125, 1.0, 0.0],
    }
    for (and_method, or_method), strengths in expected.items():
        system = replace(base, and_method=and_method, or_method=or_method)
        np.testing.assert_allclose(firing_strengths_reference(system, x), strengths, atol=1e-15)
        compiled = CompiledFis(system)
        np.testing.assert_allclose(compiled.firing_strengths(x), strengths, atol=1e-15)
        assert compiled.fired_rules(x) == (1, 2, 3, 4)


def test_aggregate_reference_shape() -> None:
    grid, mu = aggregate_reference(_two_rule_system(), [0.5])
    np.testing.assert_array_equal(grid, np.arange(11.0))
    np.testing.assert_allclose(mu, [0, 0, 0, 0.5, 1, 0.625, 0.5, 0.25, 0, 0, 0], atol=1e-15)


def test_bad_inputs_raise_fis_error() -> None:
    compiled = CompiledFis(load_shipped_controller())
    with pytest.raises(FisError, match='needs 5 inputs'):
        compiled.evaluate([0.0, 0.0])
    with pytest.raises(FisError, match=r"input 'theta_\{Far\}' is NaN"):
        compiled.evaluate([0.0, math.nan, 0.0, 0.0, 1.0])
    with pytest.raises(FisError, match="row 1: input 'distance_target' is NaN"):
        compiled.evaluate_batch([[0.0] * 5, [0.0, 0.0, 0.0, 0.0, math.nan]])
    with pytest.raises(FisError, match=r'shape \(M, 5\)'):
        compiled.evaluate_batch(np.zeros((3, 4)))
    with pytest.raises(FisError, match='NaN'):
        evaluate_reference(compiled.system, [math.nan] * 5)
    with pytest.raises(FisError, match='no output 1'):
        CompiledFis(compiled.system, output=1)


# ----------------------------------------------------------------------------- shipped controller


@pytest.fixture(scope='module')
def shipped() -> FuzzySystem:
    return load_shipped_controller()


@pytest.fixture(scope='module')
def compiled(shipped: FuzzySystem) -> CompiledFis:
    return CompiledFis(shipped)


def test_shipped_single_rule_outputs_are_triangle_centroids(compiled: CompiledFis) -> None:
    # target far (5 m), line far left (-50 m), theta_far far-left only (-3 rad): rule 1 fires
    # alone, output right4 = trimf [-8.07 -7.07 -6.07]: centroid -7.07 (up to the grid).
    value, fired = compiled.evaluate_with_fired([-50.0, -3.0, 0.0, 0.0, 5.0])
    assert fired == (1,)
    assert value == pytest.approx(-7.07, abs=1e-3)
    # line near left (-1.5 m: 'near_left' only), theta_near far-right only (2 rad): rule 15
    # -> left2 [3.9934 4.9934 5.9934]
    value, fired = compiled.evaluate_with_fired([-1.5, 0.0, 2.0, 0.0, 5.0])
    assert fired == (15,)
    assert value == pytest.approx(4.9934, abs=1e-3)
    # line zero, theta_near close-right only (0.7 rad, on its plateau): rule 34 -> left1
    # [2.3981 3.3981 4.3981]
    value, fired = compiled.evaluate_with_fired([0.0, 0.0, 0.7, 0.0, 5.0])
    assert fired == (34,)
    assert value == pytest.approx(3.3981, abs=1e-3)
    # target near, theta_lookahead zero: rule 38 -> zero; centroid 0
    value, fired = compiled.evaluate_with_fired([0.3, 0.5, 0.4, 0.0, 0.0])
    assert fired == (38,)
    assert value == pytest.approx(0.0, abs=1e-12)


def test_shipped_two_rules_same_strength_average_the_peaks(compiled: CompiledFis) -> None:
    # theta_lookahead halfway down the zero/close-right boundary with target near: zero and
    # close-right both 0.5 -> rules 38 (zero) and 39 (left2) at 0.5 each; the triangles do
    # not overlap and have equal areas, so the centroid is the mean of the two centroids.
    b, c = 0.00344408606179059, 0.940927147865295
    x = [0.0, 0.0, 0.0, (b + c) / 2.0, 0.0]
    value, fired = compiled.evaluate_with_fired(x)
    assert fired == (38, 39)
    np.testing.assert_allclose(compiled.firing_strengths(x)[[37, 38]], [0.5, 0.5], atol=1e-12)
    assert value == pytest.approx((0.0 + 4.9934) / 2.0, abs=1e-3)


def _corner_values(shipped: FuzzySystem, i: int) -> list[float]:
    variable = shipped.inputs[i]
    values = {v for term in variable.terms for v in term.params}
    values |= {v + d for v in list(values) for d in (-1e-9, 1e-9)}
    lo, hi = variable.range
    values |= {lo, hi, lo - 1.0, hi + 1.0, 0.0, math.pi, -math.pi, 1e6, -1e6}
    return sorted(values)


def _test_inputs(shipped: FuzzySystem) -> np.ndarray:
    rng = np.random.default_rng(20240515)
    rows = [
        np.column_stack(
            [
                rng.uniform(-2.5, 2.5, 600),
                rng.uniform(-3.2, 3.2, (600, 3)),
                rng.uniform(-0.2, 1.5, 600),
            ]
        ),
        np.column_stack(  # far outside every range
            [rng.uniform(-300, 300, 50), rng.uniform(-10, 10, (50, 3)), rng.uniform(-300, 300, 50)]
        ),
    ]
    corners = [_corner_values(shipped, i) for i in range(5)]
    for i in range(5):  # every corner of every input term, the other inputs random
        block = rows[0][: len(corners[i])].copy()
        block[:, i] = corners[i]
        rows.append(block)
    # a few full corner combinations
    picks = [rng.choice(c, 4) for c in corners]
    rows.append(np.array(list(itertools.product(*picks)))[:300])
    return np.vstack(rows)


def test_fast_path_equals_reference_on_shipped_controller(
    shipped: FuzzySystem, compiled: CompiledFis
) -> None:
    inputs = _test_inputs(shipped)
    reference = np.array([evaluate_reference(shipped, x)[0] for x in inputs])
    single = np.array([compiled.evaluate(x) for x in inputs])
    batch = compiled.evaluate_batch(inputs)
    np.testing.assert_allclose(single, reference, rtol=0.0, atol=TOLERANCE_RADPS)
    np.testing.assert_allclose(batch, reference, rtol=0.0, atol=TOLERANCE_RADPS)
    assert np.all(np.isfinite(reference))
    for x in inputs[::7]:
        strengths = firing_strengths_reference(shipped, x)
        np.testing.assert_array_equal(compiled.firing_strengths(x), strengths)
        assert compiled.fired_rules(x) == tuple(int(r) + 1 for r in np.flatnonzero(strengths > 0))


@pytest.mark.parametrize(
    'methods',
    [
        {'agg_method': 'max'},
        {'agg_method': 'sum'},
        {'imp_method': 'min'},
        {'and_method': 'min', 'or_method': 'max', 'imp_method': 'min', 'agg_method': 'max'},
    ],
)
def test_fast_path_equals_reference_for_other_methods(
    shipped: FuzzySystem, methods: dict[str, Any]
) -> None:
    system = replace(shipped, **methods)
    compiled = CompiledFis(system)
    inputs = _test_inputs(shipped)[::10]
    reference = np.array([evaluate_reference(system, x)[0] for x in inputs])
    np.testing.assert_allclose(
        [compiled.evaluate(x) for x in inputs], reference, rtol=0.0, atol=TOLERANCE_RADPS
    )
    np.testing.assert_allclose(
        compiled.evaluate_batch(inputs), reference, rtol=0.0, atol=TOLERANCE_RADPS
    )


def test_fast_path_with_negated_terms_and_weights(shipped: FuzzySystem) -> None:
    rules = list(shipped.rules)
    rules[0] = FuzzyRule((-1, 1, 0, 0, 2), (1,), 0.7, 1)
    rules[5] = FuzzyRule((7, 2, 0, 3, 0), (-4,), 0.3, 2)
    system = replace(shipped, rules=tuple(rules))
    compiled = CompiledFis(system)
    assert compiled.strategy == 'sparse-grid'
    inputs = _test_inputs(shipped)[::10]
    reference = np.array([evaluate_reference(system, x)[0] for x in inputs])
    np.testing.assert_allclose(
        compiled.evaluate_batch(inputs), reference, rtol=0.0, atol=TOLERANCE_RADPS
    )
    weighted = replace(shipped, rules=tuple(replace(r, weight=0.5) for r in shipped.rules))
    reference = np.array([evaluate_reference(weighted, x)[0] for x in inputs])
    np.testing.assert_allclose(
        CompiledFis(weighted).evaluate_batch(inputs), reference, rtol=0.0, atol=TOLERANCE_RADPS
    )
