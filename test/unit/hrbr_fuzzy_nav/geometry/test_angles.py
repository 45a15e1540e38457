"""Tests of wrap_to_pi: range (−π, π], exact values, arrays, non-finite inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi


@pytest.mark.parametrize(
    ('angle', 'expected'),
    [
        (0.0, 0.0),
        (1.0, 1.0),
        (-1.0, -1.0),
        (math.pi, math.pi),
        (-math.pi, math.pi),  # −π is outside the half-open range and maps to +π
        (3.0 * math.pi, math.pi),
        (-3.0 * math.pi, math.pi),
        (2.0 * math.pi, 0.0),
        (1.5 * math.pi, -0.5 * math.pi),
        (-1.5 * math.pi, 0.5 * math.pi),
        (7.0, 7.0 - 2.0 * math.pi),
        (-7.0, -7.0 + 2.0 * math.pi),
        (100.0, 100.0 - 32.0 * math.pi),
    ],
)
def test_wrap_to_pi_scalar_values(angle: float, expected: float) -> None:
    assert wrap_to_pi(angle) == pytest.approx(expected, abs=1e-12)


def test_wrap_to_pi_leaves_in_range_values_bit_identical() -> None:
    for value in (0.1, -3.14159, math.pi, math.nextafter(-math.pi, 0.0)):
        assert wrap_to_pi(value) == value


def test_wrap_to_pi_array_matches_scalar_and_keeps_shape() -> None:
    angles = np.array([[-math.pi, 0.0, 4.0], [-4.0, 2.0 * math.pi, 9.5]])
    wrapped = wrap_to_pi(angles)
    assert isinstance(wrapped, np.ndarray)
    assert wrapped.shape == angles.shape
    expected = [[wrap_to_pi(float(v)) for v in row] for row in angles]
    np.testing.assert_allclose(wrapped, expected, atol=1e-12)
    assert wrapped[0, 0] == math.pi


def test_wrap_to_pi_returns_a_float_for_a_float() -> None:
    assert isinstance(wrap_to_pi(5.0), float)


@pytest.mark.parametrize('angle', [math.nan, math.inf, -math.inf])
def test_wrap_to_pi_non_finite_gives_nan(angle: float) -> None:
    assert math.isnan(wrap_to_pi(angle))
    assert np.isnan(wrap_to_pi(np.array([angle]))).all()


def test_wrap_to_pi_tiny_negative_multiple_stays_in_range() -> None:
    # (π − a) mod 2π rounds to 2π for a just below −π: the result must still be in range.
    a = -math.pi - 1e-17
    assert -math.pi < wrap_to_pi(a) <= math.pi
    a_arr = wrap_to_pi(np.array([-3.0 * math.pi - 1e-15]))
    assert ((a_arr > -math.pi) & (a_arr <= math.pi)).all()


def test_a_float_and_an_array_element_wrap_to_the_same_bits() -> None:
    # 3.6 rad wrapped with fmod-then-subtract gave -2.683185307179586 for a float and
    # -2.6831853071795866 for an array (the counterexample hypothesis found).
    angles = [3.6, -3.6, 7.0, -7.0, 100.0, -100.0, 3 * math.pi, -3 * math.pi, 1e6]
    assert wrap_to_pi(np.array(angles)).tolist() == [wrap_to_pi(a) for a in angles]
