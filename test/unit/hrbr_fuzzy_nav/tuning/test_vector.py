"""The .fis parameter vector: derived from the file, valid by construction, nominal at 0."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from hrbr_fuzzy_nav.control.fuzzy import CompiledFis, load_shipped_controller, read_fis, write_fis
from hrbr_fuzzy_nav.control.registry import law_params
from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.tuning.batch_laws import BatchFis
from hrbr_fuzzy_nav.tuning.space import law_space
from hrbr_fuzzy_nav.tuning.vector import K_HIGH, K_LOW, FisVector

SHIPPED = load_shipped_controller()


def test_the_vector_is_derived_from_the_fis() -> None:
    space = FisVector(SHIPPED)
    # Symmetric variables: the positive free breakpoints only (inputs: 6, 4, 4, 4), the
    # asymmetric distance_target both of its free ones, the output 4 peaks (zero stays at 0).
    by_variable = {p.variable: 0 for p in space.parameters}
    for p in space.parameters:
        by_variable[p.variable] += 1
    assert by_variable == {
        'distance_line': 6,
        'theta_{Far}': 4,
        'theta_{Near}': 4,
        'theta_{Lookahead}': 4,
        'distance_target': 2,
        'Angular': 4,
    }
    assert len(space.names) == len(set(space.names)) == space.dimension == 24
    assert FisVector(SHIPPED, tune_far_point=True).dimension == 25
    assert FisVector(SHIPPED, use_symmetry=False).dimension == 6 * 2 + 8 * 3 + 2 + 9


def test_the_nominal_vector_gives_the_nominal_system() -> None:
    decoded = FisVector(SHIPPED).decode(np.zeros(24))
    for old, new in zip(SHIPPED.inputs, decoded.inputs, strict=True):
        for t_old, t_new in zip(old.terms, new.terms, strict=True):
            np.testing.assert_allclose(t_new.params, t_old.params, atol=1e-12)
    # The output is symmetrised: the shipped peaks differ from their mirror images by up to
    # 4e-4 (7.07 vs 7.0704) and right2's foot by 3.4e-3 (-3.99 vs 3.9934).
    for t_old, t_new in zip(SHIPPED.outputs[0].terms, decoded.outputs[0].terms, strict=True):
        np.testing.assert_allclose(t_new.params, t_old.params, atol=1.8e-3)
    assert decoded.rules == SHIPPED.rules
    assert [len(v.terms) for v in decoded.inputs] == [len(v.terms) for v in SHIPPED.inputs]


@pytest.mark.parametrize('seed', range(5))
def test_every_vector_in_the_box_is_a_valid_ordered_symmetric_system(seed: int) -> None:
    space = FisVector(SHIPPED)
    rng = np.random.default_rng(seed)
    for _ in range(20):
        x = rng.uniform(-1.0, 1.0, space.dimension)
        if seed == 0:
            x = np.sign(x)  # the corners of the box
        system = space.decode(x)
        for variable in system.inputs:
            feet = [t.params[0] for t in variable.terms]
            assert feet == sorted(feet), variable.name  # the terms keep their order
            for term in variable.terms:
                assert list(term.params) == sorted(term.params)
        peaks = [t.params[1] for t in system.outputs[0].terms]
        assert all(b - a >= 1.0 for a, b in itertools.pairwise(peaks))
        assert CompiledFis(system).strategy == 'moments'  # no three output terms overlap
        compiled = CompiledFis(system)
        inputs = rng.uniform([-2, -3, -3, -3, 0], [2, 3, 3, 3, 3], size=(30, 5))
        mirrored = inputs * np.array([-1, -1, -1, -1, 1])
        np.testing.assert_allclose(
            compiled.evaluate_batch(mirrored), -compiled.evaluate_batch(inputs), atol=1e-9
        )
        np.testing.assert_allclose(
            BatchFis([system] * 30).evaluate(inputs), compiled.evaluate_batch(inputs), atol=1e-9
        )


def test_the_far_point_and_lookahead_coordinates_are_bounded() -> None:
    space = FisVector(SHIPPED, tune_far_point=True)
    end = np.zeros(space.dimension)
    assert space.far_point(end) == 0.95
    end[-1] = -1.0
    assert space.far_point(end) == pytest.approx(K_LOW)
    end[-1] = 5.0  # clipped to the box
    assert space.far_point(end) == pytest.approx(K_HIGH)
    pursuit = law_space(law_params('pure_pursuit'))
    assert pursuit.names == ['lookahead_distance']
    assert pursuit.decode([0.0]).number('lookahead_distance') == 0.5
    assert pursuit.decode([-1.0]).number('lookahead_distance') == 0.125
    assert pursuit.decode([1.0]).number('lookahead_distance') == 2.0
    # L_d = L⁰ · 4^x bit for bit, as pure pursuit was tuned before the law registry.
    for x in (-0.73, 0.1, 0.42):
        assert pursuit.decode([x]).number('lookahead_distance') == 0.5 * 4.0**x
    assert pursuit.decode([9.0]).number('lookahead_distance') == 2.0  # clipped to the box


def test_the_fuzzy_space_attaches_the_decoded_system_and_k() -> None:
    space = law_space(law_params('hrbr_fuzzy'), tune_far_point=True)
    x = np.random.default_rng(5).uniform(-0.5, 0.5, space.dimension)
    record = space.decode(x)
    reference = FisVector(SHIPPED, tune_far_point=True)
    assert record.far_point_k == reference.far_point(x)
    assert record.attachments['fis_file'] == reference.decode(x)


def test_a_law_without_tunable_parameters_is_refused() -> None:
    from hrbr_fuzzy_nav.tuning.space import SchemaSpace

    with pytest.raises(ParamError, match='declares no tunable parameter'):
        SchemaSpace(law_params('hrbr_fuzzy'))


def test_a_decoded_system_round_trips_through_a_fis_file(tmp_path: Path) -> None:
    space = FisVector(SHIPPED)
    system = space.decode(np.random.default_rng(3).uniform(-1, 1, space.dimension))
    path = tmp_path / 'tuned.fis'
    write_fis(system, path)
    again = read_fis(path)
    assert again.rules == system.rules
    inputs = np.random.default_rng(4).uniform(-1, 1, size=(50, 5))
    np.testing.assert_allclose(
        CompiledFis(again).evaluate_batch(inputs),
        CompiledFis(system).evaluate_batch(inputs),
        atol=1e-9,
    )
