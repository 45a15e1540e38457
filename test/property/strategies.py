"""Hypothesis strategies shared by the property tests: fuzzy systems for the ``.fis`` tests.

One generator of :class:`~hrbr_fuzzy_nav.control.fuzzy.fis.FuzzySystem` for the
``format_fis``/``parse_fis`` round trip (``test_fuzzy_properties``) and for the
``write_fis``/``read_fis`` file tests (``test_loaders_properties``): every name and number the
writer can represent, so a round trip that drops or reformats anything fails.
"""

from __future__ import annotations

from hypothesis import strategies as st

from hrbr_fuzzy_nav.control.fuzzy.fis import (
    AGG_METHODS,
    AND_METHODS,
    IMP_METHODS,
    OR_METHODS,
    FuzzyRule,
    FuzzySystem,
    FuzzyVariable,
)
from hrbr_fuzzy_nav.control.fuzzy.membership import MF_KINDS, MembershipFunction

__all__ = [
    'FIS_NAMES',
    'FIS_NUMBERS',
    'MEMBERSHIP_NUMBERS',
    'PLAIN_NAME',
    'fuzzy_systems',
    'fuzzy_variables',
    'membership_functions',
]

FIS_NAMES = st.text(
    alphabet=st.characters(
        blacklist_categories=('Cc', 'Cf', 'Cs', 'Co', 'Cn', 'Zl', 'Zp', 'Zs'),
        blacklist_characters="'",
    )
    | st.just(' '),
    max_size=12,
)
"""Names ``format_fis`` can quote: printable, no ``'``, spaces anywhere (even at the ends)."""

PLAIN_NAME = st.just('t')
"""One fixed name, where only a membership function's shape matters."""

MEMBERSHIP_NUMBERS = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)
"""Membership function parameters of a modest size (evaluating them stays finite)."""

FIS_NUMBERS = st.one_of(
    MEMBERSHIP_NUMBERS,
    st.floats(min_value=-1e300, max_value=1e300, allow_nan=False),
    st.integers(-(10**6), 10**6).map(float),
)
"""Wide magnitudes and integers, so the writer's shortest-repr numbers go through a file."""


@st.composite
def membership_functions(
    draw: st.DrawFn,
    names: st.SearchStrategy[str] = PLAIN_NAME,
    numbers: st.SearchStrategy[float] = MEMBERSHIP_NUMBERS,
) -> MembershipFunction:
    """A membership function of any kind with valid parameters (sorted corners, width ≠ 0)."""
    kind = draw(st.sampled_from(MF_KINDS))
    if kind in ('trapmf', 'trimf'):
        size = 4 if kind == 'trapmf' else 3
        params = tuple(sorted(draw(st.lists(numbers, min_size=size, max_size=size))))
    elif kind == 'gaussmf':
        params = (draw(numbers.filter(lambda v: abs(v) > 1e-6)), draw(numbers))
    else:
        width = draw(numbers.filter(lambda v: abs(v) > 1e-6))
        slope = draw(st.floats(min_value=0.1, max_value=10.0))
        params = (width, slope, draw(numbers))
    return MembershipFunction(draw(names), kind, params)


@st.composite
def fuzzy_variables(draw: st.DrawFn) -> FuzzyVariable:
    """A variable with a range of two distinct numbers and one to four named terms."""
    low, high = sorted(draw(st.lists(FIS_NUMBERS, min_size=2, max_size=2, unique=True)))
    terms = draw(st.lists(membership_functions(FIS_NAMES, FIS_NUMBERS), min_size=1, max_size=4))
    return FuzzyVariable(draw(FIS_NAMES), (low, high), tuple(terms))


@st.composite
def fuzzy_systems(draw: st.DrawFn) -> FuzzySystem:
    """A system of 0–3 inputs, 1–2 outputs and 0–6 rules (negated and unused terms included)."""
    inputs = tuple(draw(st.lists(fuzzy_variables(), min_size=0, max_size=3)))
    outputs = tuple(draw(st.lists(fuzzy_variables(), min_size=1, max_size=2)))
    rules = [
        FuzzyRule(
            tuple(draw(st.integers(-len(v.terms), len(v.terms))) for v in inputs),
            tuple(draw(st.integers(-len(v.terms), len(v.terms))) for v in outputs),
            draw(st.floats(min_value=0.0, max_value=1.0)),
            draw(st.sampled_from((1, 2))),
        )
        for _ in range(draw(st.integers(0, 6)))
    ]
    return FuzzySystem(
        name=draw(FIS_NAMES),
        and_method=draw(st.sampled_from(AND_METHODS)),
        or_method=draw(st.sampled_from(OR_METHODS)),
        imp_method=draw(st.sampled_from(IMP_METHODS)),
        agg_method=draw(st.sampled_from(AGG_METHODS)),
        inputs=inputs,
        outputs=outputs,
        rules=tuple(rules),
    )
