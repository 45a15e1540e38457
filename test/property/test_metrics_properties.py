"""The one RMS helper: never above the largest magnitude, whatever the scale (issue 9 §1)."""

from __future__ import annotations

from hypothesis import example, given
from hypothesis import strategies as st
import numpy as np

from hrbr_fuzzy_nav.metrics import root_mean_square, trapezoid_weights

# Every finite double, subnormals and values whose square overflows included.
finite = st.floats(allow_nan=False, allow_infinity=False)
samples = st.lists(finite, min_size=1, max_size=50)


@given(samples)
@example([9.56477496e-158])
@example([1e-320, 3e-321])
@example([1.5e308, -1.7e308])
def test_rms_is_finite_and_at_most_the_largest_magnitude(values: list[float]) -> None:
    rms = root_mean_square(values)
    peak = float(np.max(np.abs(values)))
    assert 0.0 <= rms <= peak
    if all(abs(v) == peak for v in values):
        assert rms == peak


@given(
    st.lists(st.tuples(finite, st.floats(min_value=0.0, max_value=1.0)), min_size=2, max_size=50)
)
def test_time_weighted_rms_is_at_most_the_largest_magnitude(
    rows: list[tuple[float, float]],
) -> None:
    values = [v for v, _ in rows]
    weights = trapezoid_weights(np.cumsum([dt for _, dt in rows]))
    if np.sum(weights) > 0.0:
        assert 0.0 <= root_mean_square(values, weights) <= float(np.max(np.abs(values)))


ordinary = st.just(0.0) | st.floats(1e-6, 1e3) | st.floats(-1e3, -1e-6)


@given(st.lists(ordinary, min_size=1, max_size=50))
def test_rms_equals_the_textbook_formula_at_ordinary_scales(values: list[float]) -> None:
    expected = float(np.sqrt(np.mean(np.square(values))))
    assert np.isclose(root_mean_square(values), expected, rtol=1e-12, atol=0.0)
