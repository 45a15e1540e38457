"""Properties of the fuzzy engine and of the shipped HRBR controller (PAPER.md §3)."""

from __future__ import annotations

from dataclasses import replace
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from hrbr_fuzzy_nav.control.fuzzy.fis import (
    FuzzySystem,
    format_fis,
    parse_fis,
)
from hrbr_fuzzy_nav.control.fuzzy.hierarchy import load_shipped_controller
from hrbr_fuzzy_nav.control.fuzzy.inference import CompiledFis, evaluate_reference
from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction
from hrbr_fuzzy_nav.errors import FisError

from .strategies import fuzzy_systems, membership_functions

SHIPPED = load_shipped_controller()
COMPILED = CompiledFis(SHIPPED)
PI_SINGLE = 3.14159274101257
"""The authors' angle shoulders: pi rounded to single precision, just above math.pi."""

SIGNED_INPUTS = (0, 1, 2, 3)
"""dist_err_line and the three angles; dist_err_target (index 4) is a distance, never negated."""

MIRROR_TOLERANCE_RADPS = 1e-2

finite = st.floats(min_value=-1e300, max_value=1e300, allow_nan=False, allow_infinity=False)
distance = st.floats(min_value=-100.0, max_value=100.0, allow_nan=False)
angle = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False)
# mostly the interesting region (|dist_err_line| < 2.5 m, target within 1.5 m), sometimes anything
line = st.one_of(st.floats(min_value=-2.5, max_value=2.5), distance)
target = st.one_of(st.floats(min_value=0.0, max_value=1.5), distance)
in_range = st.tuples(line, angle, angle, angle, target).map(list)


@given(st.lists(finite, min_size=5, max_size=5))
def test_output_finite_and_inside_output_range_for_any_finite_input(x: list[float]) -> None:
    value = COMPILED.evaluate(x)
    lo, hi = SHIPPED.outputs[0].range
    assert math.isfinite(value)
    assert lo <= value <= hi  # a centroid of a non-negative set on [lo, hi]


@given(membership_functions(), st.floats(min_value=-1e4, max_value=1e4, allow_nan=False))
def test_memberships_lie_in_unit_interval(term: MembershipFunction, x: float) -> None:
    scalar = term(x)
    vector = term(np.array([x, -x]))
    assert 0.0 <= scalar <= 1.0
    assert np.all((vector >= 0.0) & (vector <= 1.0))


@given(st.integers(min_value=0, max_value=4), st.floats(min_value=0.0, max_value=1.0))
def test_shipped_input_terms_form_partitions(i: int, fraction: float) -> None:
    """Adjacent trapezoids share corners, so the memberships of each input sum to 1."""
    variable = SHIPPED.inputs[i]
    lo = variable.terms[0].params[0]
    hi = variable.terms[-1].params[-1]
    x = lo + fraction * (hi - lo)
    assert sum(term(x) for term in variable.terms) == pytest.approx(1.0, abs=1e-12)


@settings(max_examples=150)
@given(st.one_of(in_range, st.lists(st.floats(-200.0, 200.0), min_size=5, max_size=5)))
def test_fast_path_equals_reference(x: list[float]) -> None:
    reference = evaluate_reference(SHIPPED, x)[0]
    assert COMPILED.evaluate(x) == pytest.approx(reference, abs=1e-9)
    assert COMPILED.evaluate_batch([x])[0] == pytest.approx(reference, abs=1e-9)


def _mirrored(x: list[float]) -> list[float]:
    return [-v if i in SIGNED_INPUTS else v for i, v in enumerate(x)]


@given(in_range)
def test_mirror_symmetry_of_shipped_controller(x: list[float]) -> None:
    """Negating the signed inputs negates the output, to 1e-2 rad/s with the authors' numbers.

    PAPER.md calls the rule base symmetric ("mirroring every input negates the output"); that
    means the signed inputs only: ``dist_err_target`` is a distance and keeps its value. The
    input terms and the rules are exact mirrors, but the authors' output triangles are not:
    right1 peaks at −3.398 against left1's 3.3981, right4 at −7.07 against left4's 7.0704, and
    right2's right foot is −3.99 against the mirror of left2's −3.9934. A scan of 200 000
    random in-range vectors plus a local search found at most |f(e) + f(−e)| = 7.34e-3 rad/s
    (near ω = 0, where right2 and a left term share the weight and right2's extra 0.17 % of
    area tips the balance), so the tolerance is 1e-2 rad/s, 0.25 % of ω_max = 4 rad/s. The
    next test shows that with exactly mirrored output terms the symmetry is exact.
    """
    total = COMPILED.evaluate(x) + COMPILED.evaluate(_mirrored(x))
    assert abs(total) <= MIRROR_TOLERANCE_RADPS


def _exactly_mirrored_controller() -> FuzzySystem:
    output = SHIPPED.outputs[0]
    terms = list(output.terms)
    count = len(terms)
    for k in range(count // 2):  # right_k := mirror image of its left partner
        partner = terms[count - 1 - k]
        terms[k] = replace(
            partner, name=terms[k].name, params=tuple(-p for p in partner.params[::-1])
        )
    return replace(SHIPPED, outputs=(replace(output, terms=tuple(terms)),))


SYMMETRIC = CompiledFis(_exactly_mirrored_controller())


@given(in_range)
def test_exactly_mirrored_output_terms_give_exact_antisymmetry(x: list[float]) -> None:
    assert abs(SYMMETRIC.evaluate(x) + SYMMETRIC.evaluate(_mirrored(x))) <= 1e-9


@given(in_range)
def test_every_in_range_vector_fires_a_rule(x: list[float]) -> None:
    """In range: distances in [−100, 100] m, angles wrapped to [−π, π] (PAPER.md §2)."""
    assert COMPILED.fired_rules(x)


def test_angles_beyond_the_single_precision_pi_fire_nothing() -> None:
    """The FIS range ±3.15 rad reaches past the last angle shoulder at ±3.14159274 rad.

    A wrapped angle never gets there, but an input in that sliver fires no rule and MATLAB's
    fallback (the mid-range value 0) applies; this is why the property above uses [−π, π].
    """
    x = [0.0, 0.0, 0.0, 3.145, 0.0]  # target near: only theta_lookahead is judged
    assert PI_SINGLE < 3.145
    assert COMPILED.fired_rules(x) == ()
    assert COMPILED.evaluate(x) == 0.0
    assert evaluate_reference(SHIPPED, x) == (0.0,)


# ----------------------------------------------------------------------------- .fis round trip


@settings(max_examples=100)
@given(fuzzy_systems())
def test_write_read_round_trips_exactly(system: FuzzySystem) -> None:
    text = format_fis(system)
    again = parse_fis(text, source='roundtrip.fis')
    assert again == system
    assert format_fis(again) == text


SHIPPED_LINES = format_fis(SHIPPED).split('\n')


@given(
    st.lists(st.integers(min_value=0, max_value=len(SHIPPED_LINES) - 1), max_size=3),
    st.lists(st.text(max_size=20), min_size=3, max_size=3),
    st.binary(max_size=40),
)
def test_corrupted_files_raise_fis_error_or_parse(
    lines: list[int], replacements: list[str], noise: bytes
) -> None:
    """Any damage to a valid file gives a FisError (or a valid system), never another error."""
    damaged = list(SHIPPED_LINES)
    for line, replacement in zip(lines, replacements, strict=False):
        damaged[line] = replacement
    texts = ['\n'.join(damaged), noise.decode('latin-1'), '\n'.join(damaged) + replacements[0]]
    for text in texts:
        message = ''
        try:
            system = parse_fis(text, source='damaged.fis')
        except FisError as err:
            message = str(err)
        else:
            assert isinstance(system, FuzzySystem)
        assert not message or message.startswith('damaged.fis')
