"""A ``.fis`` as a bounded parameter vector, and back: every vector in the box is a valid system.

What is tuned (issue 11, PAPER.md §3): the corners of the input membership functions and the
peaks of the output terms. What is kept: the rules, each term's kind, the order of a variable's
terms, the outermost corners of each input (the plateaus out to the range ends), the output's
range and each output term's shape around its peak, and — when the ``.fis`` is mirror
symmetric, as the paper's is — the symmetry (mirroring the inputs negates the output).

Derivation from the ``.fis`` (nothing is listed by hand). For each variable:

1. its *breakpoints* are the distinct corner values of its terms (inputs: trapmf a b c d,
   trimf a b c; output: the peaks, trimf b or the trapmf plateau centre); neighbouring
   trapezoids share corners, so moving a breakpoint moves every corner at that value;
2. inputs: the smallest and largest breakpoints are fixed; the output: the range ends anchor
   the chain; with symmetry only the positive breakpoints are free (0 stays, the negative ones
   mirror them);
3. the free breakpoints b_1 < … < b_m lie between anchors L and H. An anchor far beyond the
   free points (the ±100 m range ends of the distance inputs) is replaced by an effective one,
   the extent of the free points beyond the outermost free point, so the scale stays local;
4. the m + 1 gaps between L, b_1 … b_m and H each get a minimum (0 for inputs; for the output's
   inner gaps the largest half-width of its terms, so that no three output terms overlap,
   which the compiled inference needs) and an excess above it. Coordinate i of the vector, in
   [−1, 1], sets the excess weight of gap i: e_i = max(e⁰_i + s x_i, floor), with e⁰ the
   nominal excess, s the mean gap and a small positive floor; the last gap's weight stays
   e⁰_m. The gaps are then min_i + X e_i / Σ e, X the total excess, so the breakpoints are
   strictly ordered and stay between the anchors for every x in the box, and x = 0 gives the
   nominal system (to rounding).

Optionally the far-point factor k (PAPER.md §2) is one more coordinate, mapped piecewise
linearly from [−1, 0, 1] to [0.7, k⁰, 1.0]. Other laws are tuned over their schema parameters
(:mod:`.space`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import itertools
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem, FuzzyVariable
from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction
from hrbr_fuzzy_nav.errors import FisError, ParamError
from hrbr_fuzzy_nav.geometry.tracking import DEFAULT_FAR_POINT_K

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['FisVector', 'ParameterInfo']

_MERGE_TOL = 1e-9
"""Corner values closer than this (relative to the variable's scale) are one breakpoint."""

K_LOW = 0.7
K_HIGH = 1.0


@dataclass(frozen=True)
class ParameterInfo:
    """One coordinate of a parameter vector.

    Attributes:
        name: a short unique name (``theta_near.gap2``, ``far_point_k``, ...).
        variable: the variable it belongs to (or ``far_point_k`` / ``lookahead_distance``).
        description: what it moves, in words.
    """

    name: str
    variable: str
    description: str


@dataclass(frozen=True)
class _Chain:
    """The free breakpoints of one variable and how they are parameterised (module doc)."""

    variable: str
    is_output: bool
    index: int
    breakpoints: tuple[float, ...]  # all distinct nominal breakpoints, sorted
    free: tuple[int, ...]  # indices into breakpoints of the free ones, increasing
    symmetric: bool
    lower: float
    upper: float
    minimum: tuple[float, ...]  # per gap
    nominal_excess: tuple[float, ...]  # per gap
    step: float
    floor: float

    @property
    def size(self) -> int:
        return len(self.free)

    def positions(self, x: FloatArray) -> FloatArray:
        """Return the free breakpoints for the coordinates ``x`` (shape (m,))."""
        excess = np.maximum(np.asarray(self.nominal_excess[:-1]) + self.step * x, self.floor)
        weights = np.append(excess, self.nominal_excess[-1])
        minimum = np.asarray(self.minimum)
        total_excess = (self.upper - self.lower) - float(np.sum(minimum))
        gaps = minimum + total_excess * weights / float(np.sum(weights))
        result: FloatArray = self.lower + np.cumsum(gaps)[:-1]
        return result

    def mapping(self, x: FloatArray) -> dict[float, float]:
        """Return nominal breakpoint → new value for every breakpoint of the variable."""
        values = dict(zip(self.breakpoints, self.breakpoints, strict=True))
        new = self.positions(x)
        last = len(self.breakpoints) - 1
        for position, b_index in zip(new, self.free, strict=True):
            values[self.breakpoints[b_index]] = float(position)
            if self.symmetric:  # sorted and mirrored: index i mirrors index last - i
                values[self.breakpoints[last - b_index]] = -float(position)
        return values


def _find(values: Sequence[float], target: float) -> float:
    scale = max(1.0, *(abs(v) for v in values))
    for value in values:
        if abs(value - target) <= _MERGE_TOL * scale:
            return value
    msg = f'breakpoint {target!r} not found'
    raise FisError(msg)


def _distinct(values: Sequence[float]) -> tuple[float, ...]:
    ordered = sorted(values)
    scale = max(1.0, *(abs(v) for v in ordered))
    kept: list[float] = []
    for value in ordered:
        if not kept or value - kept[-1] > _MERGE_TOL * scale:
            kept.append(value)
    return tuple(kept)


def _peak(term: MembershipFunction) -> float:
    if term.kind == 'trimf':
        return term.params[1]
    if term.kind == 'trapmf':
        return 0.5 * (term.params[1] + term.params[2])
    msg = f'output term {term.name!r}: tuning moves trimf/trapmf peaks, got {term.kind}'
    raise FisError(msg)


_SYMMETRY_TOL = 1e-3
"""A variable counts as mirror symmetric when its corners match their mirror images to this
fraction of its scale (the shipped output's peaks differ by 4e-4 rad/s: 7.07 vs 7.0704)."""


def _mirrored(terms: Sequence[MembershipFunction], scale: float) -> bool:
    tol = _SYMMETRY_TOL * scale
    for term, other in zip(terms, reversed(terms), strict=True):
        if term.kind != other.kind:
            return False
        flipped = [-p for p in reversed(other.params)]
        if any(abs(p - q) > tol for p, q in zip(term.params, flipped, strict=True)):
            return False
    return True


def _chain(
    variable: FuzzyVariable,
    index: int,
    *,
    is_output: bool,
    breakpoints: tuple[float, ...],
    use_symmetry: bool,
    inner_minimum: float,
) -> _Chain:
    scale = max(1.0, *(abs(b) for b in breakpoints))
    symmetric = (
        use_symmetry
        and _mirrored(variable.terms, scale)
        and len(breakpoints) == len(_distinct([-b for b in breakpoints]))
    )
    lo_range, hi_range = variable.range
    if is_output:
        low_anchor, high_anchor = lo_range, hi_range
        candidates = list(range(len(breakpoints)))
    else:
        low_anchor, high_anchor = breakpoints[0], breakpoints[-1]
        candidates = list(range(1, len(breakpoints) - 1))
    if symmetric:
        low_anchor = 0.0
        candidates = [i for i in candidates if breakpoints[i] > _MERGE_TOL * scale]
    free = tuple(candidates)
    last = len(breakpoints) - 1
    # With symmetry the nominal free points are the mean of each breakpoint and its mirror.
    nominal_points = [
        0.5 * (breakpoints[i] - breakpoints[last - i]) if symmetric else breakpoints[i]
        for i in free
    ]
    if not free:
        return _Chain(
            variable.name, is_output, index, breakpoints, (), symmetric, 0, 1, (0, 0), (1, 1), 1, 1
        )
    values = nominal_points
    extent = values[-1] - (low_anchor if symmetric else values[0])
    extent = extent if extent > 0.0 else max(abs(values[-1]), 1.0)
    upper = (
        min(high_anchor, values[-1] + extent) if high_anchor - values[-1] > extent else high_anchor
    )
    lower = low_anchor
    if not symmetric and values[0] - low_anchor > extent:
        lower = values[0] - extent
    if upper <= values[-1]:
        upper = values[-1] + extent
    gaps = np.diff([lower, *values, upper])
    minimum = np.zeros_like(gaps)
    if is_output:
        minimum[1:-1] = inner_minimum
        if symmetric:
            minimum[0] = inner_minimum  # the zero term sits at 0, the first peak beside it
    if np.any(gaps < minimum - 1e-12):
        msg = (
            f"variable {variable.name!r}: nominal output peaks are closer than the terms' "
            f'half-width {inner_minimum:g}; three terms would overlap'
        )
        raise FisError(msg)
    excess = np.maximum(gaps - minimum, 0.0)
    step = float(np.mean(gaps))
    positive = excess[excess > 0.0]
    floor = min(1e-3 * step, float(np.min(positive)) / 2.0) if positive.size else 1e-3 * step
    excess = np.maximum(excess, floor)
    return _Chain(
        variable=variable.name,
        is_output=is_output,
        index=index,
        breakpoints=breakpoints,
        free=free,
        symmetric=symmetric,
        lower=float(lower),
        upper=float(upper),
        minimum=tuple(float(v) for v in minimum),
        nominal_excess=tuple(float(v) for v in excess),
        step=step,
        floor=floor,
    )


class FisVector:
    """The tunable parameters of a fuzzy system as a vector in [−1, 1]^d (module doc).

    Args:
        system: the nominal system (the ``.fis``); its rules and kinds are kept.
        far_point_k: the nominal far-point factor k.
        tune_far_point: add k as the last coordinate.
        use_symmetry: keep a mirror-symmetric system symmetric (tie the mirrored breakpoints).

    Raises:
        FisError: an input term that is not trapmf/trimf, an output term that is not
            trimf/trapmf, or output peaks already closer than their half-width.
    """

    def __init__(
        self,
        system: FuzzySystem,
        *,
        far_point_k: float = DEFAULT_FAR_POINT_K,
        tune_far_point: bool = False,
        use_symmetry: bool = True,
    ) -> None:
        if not 0.0 <= far_point_k <= 1.0:
            msg = f'far_point_k must be in [0, 1], got {far_point_k!r}'
            raise ParamError(msg)
        self.system = system
        self.far_point_k = float(far_point_k)
        self.tune_far_point = tune_far_point
        chains: list[_Chain] = []
        for i, variable in enumerate(system.inputs):
            corners: list[float] = []
            for term in variable.terms:
                if term.kind not in ('trapmf', 'trimf'):
                    msg = (
                        f'input {variable.name!r}: term {term.name!r}: tuning moves trapmf/'
                        f'trimf corners, got {term.kind}'
                    )
                    raise FisError(msg)
                corners.extend(term.params)
            chains.append(
                _chain(
                    variable,
                    i,
                    is_output=False,
                    breakpoints=_distinct(corners),
                    use_symmetry=use_symmetry,
                    inner_minimum=0.0,
                )
            )
        output = system.outputs[0]
        peaks = [_peak(term) for term in output.terms]
        if any(b <= a for a, b in itertools.pairwise(peaks)):
            msg = f'output {output.name!r}: the term peaks must increase from left to right'
            raise FisError(msg)
        half_width = max(
            max(_peak(t) - t.params[0], t.params[-1] - _peak(t)) for t in output.terms
        )
        chains.append(
            _chain(
                output,
                0,
                is_output=True,
                breakpoints=tuple(peaks),
                use_symmetry=use_symmetry,
                inner_minimum=half_width,
            )
        )
        self._chains = [c for c in chains if c.size]
        infos: list[ParameterInfo] = []
        for chain in self._chains:
            points = [chain.lower] + [chain.breakpoints[i] for i in chain.free] + [chain.upper]
            for g in range(chain.size):
                infos.append(
                    ParameterInfo(
                        name=f'{chain.variable}.gap{g + 1}',
                        variable=chain.variable,
                        description=(
                            f'{"peak" if chain.is_output else "breakpoint"} gap '
                            f'{points[g]:.4g} → {points[g + 1]:.4g}'
                        ),
                    )
                )
        if tune_far_point:
            infos.append(
                ParameterInfo('far_point_k', 'far_point_k', f'k, nominal {far_point_k:g}')
            )
        self.parameters: tuple[ParameterInfo, ...] = tuple(infos)

    @property
    def dimension(self) -> int:
        """Number of coordinates."""
        return len(self.parameters)

    @property
    def names(self) -> list[str]:
        """The coordinates' names."""
        return [p.name for p in self.parameters]

    def nominal(self) -> FloatArray:
        """Return the vector of the nominal system (zeros)."""
        return np.zeros(self.dimension)

    def far_point(self, x: npt.ArrayLike) -> float:
        """Return k for the vector ``x`` (the nominal k without ``tune_far_point``)."""
        if not self.tune_far_point:
            return self.far_point_k
        value = float(np.clip(np.asarray(x, dtype=np.float64)[-1], -1.0, 1.0))
        k0 = self.far_point_k
        return k0 + value * ((k0 - K_LOW) if value < 0.0 else (K_HIGH - k0))

    def decode(self, x: npt.ArrayLike) -> FuzzySystem:
        """Return the fuzzy system of the vector ``x`` (clipped to the box).

        Raises:
            ParamError: ``x`` has the wrong length or is not finite.
        """
        vector = np.asarray(x, dtype=np.float64)
        if vector.shape != (self.dimension,) or not np.all(np.isfinite(vector)):
            msg = f'parameter vector: needs {self.dimension} finite values, got {vector.shape}'
            raise ParamError(msg)
        vector = np.clip(vector, -1.0, 1.0)
        inputs = list(self.system.inputs)
        outputs = list(self.system.outputs)
        offset = 0
        for chain in self._chains:
            part = vector[offset : offset + chain.size]
            offset += chain.size
            values = chain.mapping(part)
            if chain.is_output:
                outputs[0] = _move_peaks(outputs[0], values, symmetric=chain.symmetric)
            else:
                variable = inputs[chain.index]
                terms = tuple(
                    replace(t, params=tuple(values[_find(chain.breakpoints, p)] for p in t.params))
                    for t in variable.terms
                )
                inputs[chain.index] = replace(variable, terms=terms)
        return replace(self.system, inputs=tuple(inputs), outputs=tuple(outputs))


def _move_peaks(
    variable: FuzzyVariable, values: dict[float, float], *, symmetric: bool
) -> FuzzyVariable:
    """Move each output term to its new peak, keeping its shape around the peak.

    With symmetry the shapes are symmetrised too (term k mirrors term n − 1 − k).
    """
    old = variable.terms
    offsets = [[p - _peak(t) for t in (term,) for p in t.params] for term in old]
    if symmetric:
        offsets = [
            [0.5 * (a - b) for a, b in zip(own, reversed(mirror), strict=True)]
            for own, mirror in zip(offsets, reversed(offsets), strict=True)
        ]
    terms = []
    for term, offset in zip(old, offsets, strict=True):
        new_peak = values[_find(list(values), _peak(term))]
        terms.append(replace(term, params=tuple(new_peak + d for d in offset)))
    return replace(variable, terms=tuple(terms))
