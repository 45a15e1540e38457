"""Membership functions: MATLAB's piecewise definitions, checked with hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hrbr_fuzzy_nav.control.fuzzy.membership import (
    MembershipFunction,
    MfKind,
    evaluate_mf,
    gaussmf,
    gbellmf,
    mf_param_problem,
    trapmf,
    trimf,
)
from hrbr_fuzzy_nav.errors import FisError


@pytest.mark.parametrize(
    ('x', 'expected'),
    [
        (-1.0, 0.0),
        (0.0, 0.0),  # a: the rise starts at 0
        (0.5, 0.25),  # (0.5 - 0) / (2 - 0)
        (2.0, 1.0),
        (3.0, 1.0),
        (4.0, 1.0),
        (4.5, 0.75),  # (6 - 4.5) / (6 - 4)
        (6.0, 0.0),
        (7.0, 0.0),
    ],
)
def test_trapmf_hand_values(x: float, expected: float) -> None:
    params = (0.0, 2.0, 4.0, 6.0)
    assert trapmf(x, params) == pytest.approx(expected, abs=1e-15)
    assert trapmf(np.array([x]), params)[0] == pytest.approx(expected, abs=1e-15)


def test_trapmf_shoulders_as_matlab() -> None:
    # a == b: a left shoulder, 1 from a on and 0 below a (MATLAB: x < a -> 0).
    left = (-100.0, -100.0, -2.0, -1.6)
    assert trapmf(-100.0, left) == 1.0
    assert trapmf(-150.0, left) == 0.0
    assert trapmf(-1.8, left) == pytest.approx(0.5)
    # c == d: a right shoulder, 1 up to d and 0 beyond it.
    right = (1.6, 2.0, 100.0, 100.0)
    assert trapmf(100.0, right) == 1.0
    assert trapmf(100.5, right) == 0.0
    # a crisp step (a == b == c == d) is 1 only at the point
    assert trapmf(1.0, (1.0, 1.0, 1.0, 1.0)) == 1.0
    assert trapmf(1.0 + 1e-12, (1.0, 1.0, 1.0, 1.0)) == 0.0


@pytest.mark.parametrize(
    ('x', 'expected'),
    [(0.0, 0.0), (1.0, 0.5), (2.0, 1.0), (2.5, 0.75), (4.0, 0.0), (5.0, 0.0)],
)
def test_trimf_hand_values(x: float, expected: float) -> None:
    params = (0.0, 2.0, 4.0)
    assert trimf(x, params) == pytest.approx(expected, abs=1e-15)
    assert trimf(np.array([x]), params)[0] == pytest.approx(expected, abs=1e-15)


def test_trimf_degenerate_sides_peak_is_one() -> None:
    assert trimf(0.0, (0.0, 0.0, 1.0)) == 1.0
    assert trimf(0.5, (0.0, 0.0, 1.0)) == 0.5
    assert trimf(-0.1, (0.0, 0.0, 1.0)) == 0.0
    assert trimf(1.0, (0.0, 1.0, 1.0)) == 1.0


def test_gaussmf_and_gbellmf_hand_values() -> None:
    assert gaussmf(1.0, (1.0, 1.0)) == 1.0
    assert gaussmf(2.0, (1.0, 1.0)) == pytest.approx(math.exp(-0.5))
    assert gbellmf(3.0, (2.0, 1.0, 3.0)) == 1.0
    assert gbellmf(5.0, (2.0, 1.0, 3.0)) == pytest.approx(0.5)  # |2/2|^2 = 1
    assert gbellmf(7.0, (2.0, 2.0, 3.0)) == pytest.approx(1.0 / 17.0)  # |4/2|^4 = 16
    assert gbellmf(1e300, (1e-300, 5.0, 0.0)) == 0.0  # overflow -> 0


@pytest.mark.parametrize(
    ('kind', 'params'),
    [
        ('trapmf', (-1.0, -0.5, 0.5, 1.0)),
        ('trapmf', (-1.0, -1.0, 0.5, 0.5)),
        ('trimf', (-1.0, 0.0, 1.0)),
        ('trimf', (-1.0, -1.0, 1.0)),
        ('gaussmf', (0.3, 0.2)),
        ('gbellmf', (0.5, 2.0, -0.1)),
    ],
)
def test_vector_equals_scalar(kind: MfKind, params: tuple[float, ...]) -> None:
    xs = np.concatenate([np.linspace(-2.0, 2.0, 401), np.array(params)])
    vector = evaluate_mf(kind, params, xs)
    scalar = np.array([evaluate_mf(kind, params, float(x)) for x in xs])
    # piecewise-linear kinds are bit-identical; exp/pow may differ in the last ulp (libm)
    np.testing.assert_allclose(vector, scalar, rtol=1e-15, atol=0.0)
    assert vector.shape == xs.shape
    assert np.all((vector >= 0.0) & (vector <= 1.0))


def test_nan_propagates() -> None:
    assert math.isnan(trapmf(math.nan, (0.0, 1.0, 2.0, 3.0)))
    assert math.isnan(trimf(math.nan, (0.0, 1.0, 2.0)))
    assert np.isnan(trapmf(np.array([math.nan, 1.5]), (0.0, 1.0, 2.0, 3.0))[0])


def test_membership_function_record_validates() -> None:
    term = MembershipFunction('zero', 'trimf', (-1, 0, 1))
    assert term.params == (-1.0, 0.0, 1.0)
    assert term(0.5) == 0.5
    with pytest.raises(FisError, match=r"'bad'.*non-decreasing"):
        MembershipFunction('bad', 'trapmf', (0.0, 2.0, 1.0, 3.0))
    with pytest.raises(FisError, match='takes 3 parameters'):
        MembershipFunction('short', 'trimf', (0.0, 1.0))
    with pytest.raises(FisError, match='finite'):
        MembershipFunction('nan', 'trimf', (0.0, math.nan, 1.0))
    with pytest.raises(FisError, match='unsupported membership function type'):
        MembershipFunction('s', 'sigmf', (1.0, 0.0))  # type: ignore[arg-type]
    with pytest.raises(FisError, match='width must be non-zero'):
        MembershipFunction('g', 'gaussmf', (0.0, 1.0))


def test_mf_param_problem_accepts_valid() -> None:
    assert mf_param_problem('trapmf', (0.0, 0.0, 1.0, 1.0)) is None
    assert mf_param_problem('gbellmf', (1.0, 2.0, 0.0)) is None
