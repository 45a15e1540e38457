"""Mamdani inference: the plain N-sample reference and a compiled fast path (PAPER.md §3).

The reference, :func:`evaluate_reference`, is the textbook computation MATLAB's ``evalfis``
performs, written for clarity:

1. fuzzify: for rule r, each antecedent term k of input i gives μ_ik(x_i) (``1 − μ`` for a
   NOT); don't-care entries are skipped;
2. firing strength f_r = AND (``prod``/``min``) or OR (``probor``/``max``) of those degrees,
   times the rule weight w_r;
3. implication on the output grid x_j = linspace(lo, hi, N): ``f_r · t_k(x_j)`` (``prod``)
   or ``min(f_r, t_k(x_j))`` (``min``), t_k the consequent's output term;
4. aggregation over the rules: ``probor`` (a + b − ab), ``max`` or ``sum``;
5. centroid ``Σ x_j μ(x_j) / Σ μ(x_j)``; when ``Σ μ = 0`` (no rule fired) the result is the
   mid-point of the output range, as MATLAB's evalfis does ("Defuzzified output value set to
   its mean range value").

Inputs outside their ranges are used as they are (MATLAB warns and does not clip). Outputs are
not saturated here; the control law clips to ±ω_max.

:class:`CompiledFis` gives the same numbers without touching the grid at run time when the
system allows it (strategy ``'moments'``: ``prod`` implication with ``probor`` or ``sum``
aggregation, non-negated consequents, at most two output terms overlapping anywhere on the
grid). With ``probor`` the aggregate is ``μ(x_j) = 1 − Π_k P_k(t_k(x_j))`` with one
polynomial ``P_k(t) = Π_{r→k} (1 − f_r t) = 1 + Σ_{a≥1} c_ka t^a`` per consequent term k.
Writing ``Q_k = P_k − 1`` (zero where t_k is zero),
``μ = −Σ_k Q_k(t_k) − Σ_{k<l} Q_k(t_k) Q_l(t_l)`` exactly when no grid point lies under three
terms, so ``Σ_j μ_j`` and ``Σ_j x_j μ_j`` are linear combinations of the grid moments
``Σ_j t_k^a``, ``Σ_j x_j t_k^a``, ``Σ_j t_k^a t_l^b`` and ``Σ_j x_j t_k^a t_l^b``, computed once
at compile time. The result equals the N-sample centroid to rounding error. Every other
combination of methods uses strategy ``'sparse-grid'``: the reference operations, on the grid
points under the terms of fired rules only (elsewhere μ = 0 and nothing is added).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Literal

import numpy as np

from hrbr_fuzzy_nav.errors import FisError

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem, FuzzyVariable
    from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'CompiledFis',
    'Strategy',
    'aggregate_reference',
    'evaluate_reference',
    'firing_strengths_reference',
    'output_grid',
]

Strategy = Literal['moments', 'sparse-grid']
"""How :class:`CompiledFis` computes the centroid (module doc)."""

_AND = 1
_MAX_MOMENT_OVERLAP = 2

_TrapEntry = tuple[float, float, float, float, int, int]
"""A trapmf term of one input: corners a, b, c, d, term index, mask of the rules using it."""
_TermEntry = tuple[int, 'MembershipFunction', int]
"""Any other term of one input: term index, the term, mask of the rules using it."""


def _checked_inputs(system: FuzzySystem, x: Sequence[float] | FloatArray) -> list[float]:
    values = [float(v) for v in x]
    if len(values) != len(system.inputs):
        msg = (
            f'system {system.name!r}: needs {len(system.inputs)} inputs '
            f'({", ".join(v.name for v in system.inputs)}), got {len(values)}'
        )
        raise FisError(msg)
    for value, variable in zip(values, system.inputs, strict=True):
        if math.isnan(value):
            msg = f'system {system.name!r}: input {variable.name!r} is NaN'
            raise FisError(msg)
    return values


def _probor(a: float, b: float) -> float:
    return a + b - a * b


def output_grid(variable: FuzzyVariable, num_points: int) -> FloatArray:
    """Return the centroid's sample points ``linspace(lo, hi, num_points)`` of ``variable``."""
    lo, hi = variable.range
    grid: FloatArray = np.linspace(lo, hi, num_points)
    return grid


def firing_strengths_reference(system: FuzzySystem, x: Sequence[float] | FloatArray) -> FloatArray:
    """Return every rule's weighted firing strength f_r (steps 1-2 of the module doc).

    Args:
        system: the fuzzy system.
        x: one value per input, in the inputs' order and units.

    Returns:
        Shape (number of rules,), each in [0, 1].

    Raises:
        FisError: wrong number of inputs or a NaN input.
    """
    values = _checked_inputs(system, x)
    strengths = np.zeros(len(system.rules))
    for number, rule in enumerate(system.rules):
        degrees = []
        for value, variable, index in zip(values, system.inputs, rule.antecedent, strict=True):
            if index == 0:
                continue
            term = variable.terms[abs(index) - 1]
            degree = term(value)
            degrees.append(1.0 - degree if index < 0 else degree)
        if rule.connection == _AND:
            combined = 1.0
            for position, degree in enumerate(degrees):
                if position == 0:
                    combined = degree
                elif system.and_method == 'prod':
                    combined *= degree
                else:
                    combined = min(combined, degree)
        else:
            combined = 0.0
            for degree in degrees:
                if system.or_method == 'probor':
                    combined = _probor(combined, degree)
                else:
                    combined = max(combined, degree)
        strengths[number] = combined * rule.weight
    return strengths


def aggregate_reference(
    system: FuzzySystem, x: Sequence[float] | FloatArray, *, output: int = 0
) -> tuple[FloatArray, FloatArray]:
    """Return the output grid and the aggregated output fuzzy set on it (steps 3-4).

    Args:
        system: the fuzzy system.
        x: one value per input.
        output: 0-based output index.

    Returns:
        ``(grid, mu)``, both of shape (``system.num_points``,).

    Raises:
        FisError: wrong number of inputs, a NaN input or a bad output index.
    """
    if not 0 <= output < len(system.outputs):
        msg = f'system {system.name!r}: no output {output} (has {len(system.outputs)})'
        raise FisError(msg)
    strengths = firing_strengths_reference(system, x)
    variable = system.outputs[output]
    grid = output_grid(variable, system.num_points)
    aggregated = np.zeros_like(grid)
    for rule, strength in zip(system.rules, strengths, strict=True):
        index = rule.consequent[output]
        if index == 0:
            continue
        shape = variable.terms[abs(index) - 1](grid)
        if index < 0:
            shape = 1.0 - shape
        implied = strength * shape if system.imp_method == 'prod' else np.minimum(strength, shape)
        if system.agg_method == 'probor':
            aggregated = aggregated + implied - aggregated * implied
        elif system.agg_method == 'max':
            aggregated = np.maximum(aggregated, implied)
        else:
            aggregated = aggregated + implied
    return grid, aggregated


def _centroid(grid: FloatArray, aggregated: FloatArray, midpoint: float) -> float:
    total = float(np.sum(aggregated))
    if total == 0.0:
        return midpoint
    return float(np.sum(grid * aggregated)) / total


def evaluate_reference(system: FuzzySystem, x: Sequence[float] | FloatArray) -> tuple[float, ...]:
    """Evaluate ``system`` at ``x`` the plain way (module doc): MATLAB ``evalfis``.

    Args:
        system: the fuzzy system.
        x: one value per input, in the inputs' order and units.

    Returns:
        One crisp, unsaturated value per output.

    Raises:
        FisError: wrong number of inputs or a NaN input.
    """
    results = []
    for output, variable in enumerate(system.outputs):
        grid, aggregated = aggregate_reference(system, x, output=output)
        lo, hi = variable.range
        results.append(_centroid(grid, aggregated, (lo + hi) / 2.0))
    return tuple(results)


class CompiledFis:
    """A fuzzy system prepared for fast evaluation of one output (module doc).

    Results equal :func:`evaluate_reference` to rounding error (tested to 1e-9 of the output
    unit on random, corner and out-of-range inputs).

    Args:
        system: the fuzzy system.
        output: 0-based index of the output to evaluate.

    Raises:
        FisError: ``output`` is not an output of ``system``.
    """

    def __init__(self, system: FuzzySystem, *, output: int = 0) -> None:
        if not 0 <= output < len(system.outputs):
            msg = f'system {system.name!r}: no output {output} (has {len(system.outputs)})'
            raise FisError(msg)
        self._system = system
        self._output = output
        self._n_inputs = len(system.inputs)
        self._n_rules = len(system.rules)
        variable = system.outputs[output]
        lo, hi = variable.range
        self._midpoint = (lo + hi) / 2.0
        self._compile_antecedents()
        self._compile_output(variable)

    # ------------------------------------------------------------------ compile time

    def _compile_antecedents(self) -> None:
        system = self._system
        n_rules = self._n_rules
        used: list[set[int]] = [set() for _ in system.inputs]
        fast_rule: list[bool] = []
        for rule in system.rules:
            for i, index in enumerate(rule.antecedent):
                if index != 0:
                    used[i].add(abs(index) - 1)
            fast_rule.append(rule.connection == _AND and all(v >= 0 for v in rule.antecedent))
        generic_mask = sum(1 << r for r in range(n_rules) if not fast_rule[r])
        # Per input: trapezoids sorted by their left foot a (so the scan can stop at the first
        # a > x), then every other used term.
        self._input_traps: list[list[_TrapEntry]] = []
        self._input_terms: list[list[_TermEntry]] = []
        self._free_masks: list[int] = []
        for i, variable in enumerate(system.inputs):
            traps: list[_TrapEntry] = []
            entries: list[_TermEntry] = []
            free = generic_mask
            for r, rule in enumerate(system.rules):
                if fast_rule[r] and rule.antecedent[i] == 0:
                    free |= 1 << r
            for k in sorted(used[i]):
                term = variable.terms[k]
                mask = sum(
                    1 << r
                    for r, rule in enumerate(system.rules)
                    if fast_rule[r] and rule.antecedent[i] == k + 1
                )
                if term.kind == 'trapmf':
                    a, b, c, d = term.params
                    traps.append((a, b, c, d, k, mask))
                else:
                    entries.append((k, term, mask))
            traps.sort()
            self._input_traps.append(traps)
            self._input_terms.append(entries)
            self._free_masks.append(free)
        self._term_counts = [len(v.terms) for v in system.inputs]
        self._all_rules_mask = (1 << n_rules) - 1
        self._antecedents = [
            tuple((i, abs(v) - 1, v < 0) for i, v in enumerate(rule.antecedent) if v != 0)
            for rule in system.rules
        ]
        self._fast_rule = fast_rule
        self._and_prod = system.and_method == 'prod'
        self._or_probor = system.or_method == 'probor'
        self._connections = [rule.connection for rule in system.rules]
        self._weights = [rule.weight for rule in system.rules]

    def _compile_output(self, variable: FuzzyVariable) -> None:
        system = self._system
        output = self._output
        grid = output_grid(variable, system.num_points)
        self._grid = grid
        consequents = [rule.consequent[output] for rule in system.rules]
        self._consequents = consequents
        shapes = np.array([term(grid) for term in variable.terms]).reshape(-1, grid.size)
        self._shapes = shapes
        self._supports = [np.flatnonzero(row > 0.0) for row in shapes]
        group_sizes = [0] * len(variable.terms)
        for index in consequents:
            if index > 0:
                group_sizes[index - 1] += 1
        used_terms = [k for k, size in enumerate(group_sizes) if size]
        active = shapes[used_terms] > 0.0 if used_terms else np.zeros((0, grid.size), bool)
        max_overlap = int(active.sum(axis=0).max()) if used_terms else 0
        moments_ok = (
            system.imp_method == 'prod'
            and system.agg_method in ('probor', 'sum')
            and all(index >= 0 for index in consequents)
            and (system.agg_method == 'sum' or max_overlap <= _MAX_MOMENT_OVERLAP)
        )
        self._strategy: Strategy = 'moments' if moments_ok else 'sparse-grid'
        self._sum_agg = system.agg_method == 'sum'
        # Moments, indexed [term][power] (power 0 unused), as Python floats for the scalar path.
        self._degree = [size if not self._sum_agg else min(size, 1) for size in group_sizes]
        self._m_sum: list[list[float]] = []
        self._m_x: list[list[float]] = []
        for k, degree in enumerate(self._degree):
            row = shapes[k]
            powers = [row**a for a in range(degree + 1)]
            self._m_sum.append([float(np.sum(p)) if a else 0.0 for a, p in enumerate(powers)])
            self._m_x.append([float(np.sum(grid * p)) if a else 0.0 for a, p in enumerate(powers)])
        self._overlaps: list[tuple[int, ...]] = []
        self._pair_sum: dict[tuple[int, int], list[list[float]]] = {}
        self._pair_x: dict[tuple[int, int], list[list[float]]] = {}
        for k in range(len(variable.terms)):
            partners = []
            for m in range(k + 1, len(variable.terms)):
                if self._sum_agg or not (self._degree[k] and self._degree[m]):
                    continue
                both = (shapes[k] > 0.0) & (shapes[m] > 0.0)
                if not both.any():
                    continue
                partners.append(m)
                tk, tm, xs = shapes[k][both], shapes[m][both], grid[both]
                self._pair_sum[k, m] = [
                    [float(np.sum(tk**a * tm**b)) for b in range(self._degree[m] + 1)]
                    for a in range(self._degree[k] + 1)
                ]
                self._pair_x[k, m] = [
                    [float(np.sum(xs * tk**a * tm**b)) for b in range(self._degree[m] + 1)]
                    for a in range(self._degree[k] + 1)
                ]
            self._overlaps.append(tuple(partners))
        self._m_sum_arr = [np.array(v) for v in self._m_sum]
        self._m_x_arr = [np.array(v) for v in self._m_x]
        self._groups = [
            [r for r, index in enumerate(consequents) if index == k + 1]
            for k in range(len(variable.terms))
        ]

    # ------------------------------------------------------------------ properties

    @property
    def system(self) -> FuzzySystem:
        """The compiled fuzzy system."""
        return self._system

    @property
    def output(self) -> int:
        """The 0-based index of the evaluated output."""
        return self._output

    @property
    def strategy(self) -> Strategy:
        """``'moments'`` or ``'sparse-grid'`` (module doc)."""
        return self._strategy

    # ------------------------------------------------------------------ scalar path

    def _values(self, x: Sequence[float] | FloatArray) -> list[float]:
        values = [float(v) for v in x]
        if len(values) != self._n_inputs:
            return _checked_inputs(self._system, values)  # raises with the full message
        for value in values:
            if math.isnan(value):
                return _checked_inputs(self._system, values)
        return values

    def _fire(self, values: list[float]) -> list[tuple[int, float]]:
        """Return ``(rule, strength)`` for every rule with a non-zero strength, in order."""
        memberships: list[list[float]] = []
        candidates = self._all_rules_mask
        for xi, traps, entries, free, count in zip(
            values,
            self._input_traps,
            self._input_terms,
            self._free_masks,
            self._term_counts,
            strict=True,
        ):
            mu = [0.0] * count
            mask = free
            for a, b, c, d, k, term_mask in traps:  # MATLAB trapmf, inlined (membership.py)
                if xi < a:
                    break
                if xi > d:
                    continue
                rise = (xi - a) / (b - a) if xi < b else 1.0
                fall = (d - xi) / (d - c) if xi > c else 1.0
                degree = rise if rise < fall else fall
                if degree > 0.0:
                    mu[k] = degree
                    mask |= term_mask
            for k, term, term_mask in entries:
                degree = term(xi)
                if degree > 0.0:
                    mu[k] = degree
                    mask |= term_mask
            memberships.append(mu)
            candidates &= mask
        fired = []
        antecedents = self._antecedents
        while candidates:
            low = candidates & -candidates
            r = low.bit_length() - 1
            candidates ^= low
            if self._fast_rule[r] and self._and_prod:
                strength = 1.0
                for position, (i, k, _) in enumerate(antecedents[r]):
                    strength = memberships[i][k] if position == 0 else strength * memberships[i][k]
                strength *= self._weights[r]
            else:
                strength = self._generic_strength(r, memberships)
            if strength > 0.0:
                fired.append((r, strength))
        return fired

    def _generic_strength(self, r: int, memberships: list[list[float]]) -> float:
        degrees = [
            1.0 - memberships[i][k] if negated else memberships[i][k]
            for i, k, negated in self._antecedents[r]
        ]
        if self._connections[r] == _AND:
            combined = 1.0
            for position, degree in enumerate(degrees):
                if position == 0:
                    combined = degree
                elif self._and_prod:
                    combined *= degree
                else:
                    combined = min(combined, degree)
        else:
            combined = 0.0
            for degree in degrees:
                combined = _probor(combined, degree) if self._or_probor else max(combined, degree)
        return combined * self._weights[r]

    def _defuzzify(self, fired: list[tuple[int, float]]) -> float:
        if self._strategy == 'sparse-grid':
            return self._defuzzify_sparse(fired)
        consequents = self._consequents
        groups: dict[int, list[float]] = {}
        for r, strength in fired:
            k = consequents[r] - 1
            if k >= 0:
                groups.setdefault(k, []).append(strength)
        if self._sum_agg:
            total, moment = self._moments_sum(groups)
        else:
            total, moment = self._moments_probor(groups)
        if total == 0.0:
            return self._midpoint
        return moment / total

    def _moments_sum(self, groups: dict[int, list[float]]) -> tuple[float, float]:
        """``(Σ μ, Σ x μ)`` for sum aggregation: μ = Σ_k (Σ_{r→k} f_r) t_k."""
        total = 0.0
        moment = 0.0
        for k, strengths in groups.items():
            weight = 0.0
            for strength in strengths:
                weight += strength
            total += weight * self._m_sum[k][1]
            moment += weight * self._m_x[k][1]
        return total, moment

    def _moments_probor(self, groups: dict[int, list[float]]) -> tuple[float, float]:
        """``(Σ μ, Σ x μ)`` for probor aggregation from the grid moments (module doc)."""
        total = 0.0
        moment = 0.0
        coefficients: dict[int, list[float]] = {}
        m_sum, m_x = self._m_sum, self._m_x
        for k, strengths in groups.items():
            if len(strengths) == 1:  # the common case: P_k(t) = 1 - s t
                s = strengths[0]
                coefficients[k] = [1.0, -s]
                total += s * m_sum[k][1]
                moment += s * m_x[k][1]
                continue
            poly = [1.0]
            for s in strengths:  # multiply by (1 - s t)
                poly.append(0.0)
                for a in range(len(poly) - 1, 0, -1):
                    poly[a] -= s * poly[a - 1]
            coefficients[k] = poly
            sums, xs = m_sum[k], m_x[k]
            for a in range(1, len(poly)):
                total -= poly[a] * sums[a]
                moment -= poly[a] * xs[a]
        if len(coefficients) < 2:
            return total, moment
        overlaps = self._overlaps
        for k, poly in coefficients.items():
            for m in overlaps[k]:
                other = coefficients.get(m)
                if other is None:
                    continue
                pair_sum, pair_x = self._pair_sum[k, m], self._pair_x[k, m]
                for a in range(1, len(poly)):
                    row_sum, row_x = pair_sum[a], pair_x[a]
                    for b in range(1, len(other)):
                        product = poly[a] * other[b]
                        total -= product * row_sum[b]
                        moment -= product * row_x[b]
        return total, moment

    def _defuzzify_sparse(self, fired: list[tuple[int, float]]) -> float:
        system = self._system
        consequents = self._consequents
        contributing = [(r, s) for r, s in fired if consequents[r] != 0]
        if any(consequents[r] < 0 for r, _ in contributing):  # NOT: non-zero off the support
            points = np.arange(self._grid.size)
        else:
            terms = sorted({consequents[r] - 1 for r, _ in contributing})
            if not terms:
                return self._midpoint
            points = np.unique(np.concatenate([self._supports[k] for k in terms]))
        grid = self._grid[points]
        aggregated = np.zeros_like(grid)
        for r, strength in contributing:
            index = consequents[r]
            shape = self._shapes[abs(index) - 1][points]
            if index < 0:
                shape = 1.0 - shape
            implied = (
                strength * shape if system.imp_method == 'prod' else np.minimum(strength, shape)
            )
            if system.agg_method == 'probor':
                aggregated = aggregated + implied - aggregated * implied
            elif system.agg_method == 'max':
                aggregated = np.maximum(aggregated, implied)
            else:
                aggregated = aggregated + implied
        return _centroid(grid, aggregated, self._midpoint)

    def evaluate(self, x: Sequence[float] | FloatArray) -> float:
        """Return the crisp, unsaturated output at ``x`` (one value per input).

        Raises:
            FisError: wrong number of inputs or a NaN input.
        """
        return self._defuzzify(self._fire(self._values(x)))

    def evaluate_with_fired(
        self, x: Sequence[float] | FloatArray
    ) -> tuple[float, tuple[int, ...]]:
        """Return the output at ``x`` and the 1-based numbers of the rules that fired.

        Raises:
            FisError: wrong number of inputs or a NaN input.
        """
        fired = self._fire(self._values(x))
        return self._defuzzify(fired), tuple(r + 1 for r, _ in fired)

    def firing_strengths(self, x: Sequence[float] | FloatArray) -> FloatArray:
        """Return every rule's weighted firing strength at ``x``, shape (number of rules,).

        Raises:
            FisError: wrong number of inputs or a NaN input.
        """
        strengths = np.zeros(self._n_rules)
        for r, strength in self._fire(self._values(x)):
            strengths[r] = strength
        return strengths

    def fired_rules(self, x: Sequence[float] | FloatArray) -> tuple[int, ...]:
        """Return the 1-based numbers of the rules with a non-zero strength at ``x``.

        Raises:
            FisError: wrong number of inputs or a NaN input.
        """
        return tuple(r + 1 for r, _ in self._fire(self._values(x)))

    # ------------------------------------------------------------------ batch path

    def _batch_strengths(self, inputs: FloatArray) -> FloatArray:
        system = self._system
        rows = inputs.shape[0]
        memberships: dict[tuple[int, int], FloatArray] = {}
        for i, variable in enumerate(system.inputs):
            column = np.ascontiguousarray(inputs[:, i])
            used = [entry[4] for entry in self._input_traps[i]]
            used += [entry[0] for entry in self._input_terms[i]]
            for k in used:
                memberships[i, k] = variable.terms[k](column)
        strengths = np.zeros((self._n_rules, rows))
        for r, antecedent in enumerate(self._antecedents):
            degrees = [
                1.0 - memberships[i, k] if negated else memberships[i, k]
                for i, k, negated in antecedent
            ]
            if self._connections[r] == _AND:
                combined = degrees[0] if degrees else np.ones(rows)
                for degree in degrees[1:]:
                    combined = (
                        combined * degree
                        if system.and_method == 'prod'
                        else np.minimum(combined, degree)
                    )
            else:
                combined = np.zeros(rows)
                for degree in degrees:
                    combined = (
                        combined + degree - combined * degree
                        if self._or_probor
                        else np.maximum(combined, degree)
                    )
            strengths[r] = combined * self._weights[r]
        return strengths

    def evaluate_batch(self, inputs: npt.ArrayLike) -> FloatArray:
        """Evaluate many input vectors at once.

        Args:
            inputs: shape (M, number of inputs), one vector per row.

        Returns:
            Shape (M,): the crisp, unsaturated outputs.

        Raises:
            FisError: wrong shape or a NaN input.
        """
        array = np.asarray(inputs, dtype=np.float64)
        if array.ndim != 2 or array.shape[1] != self._n_inputs:
            msg = (
                f'system {self._system.name!r}: inputs need shape (M, {self._n_inputs}), '
                f'got {array.shape}'
            )
            raise FisError(msg)
        if np.isnan(array).any():
            row, column = np.argwhere(np.isnan(array))[0]
            msg = (
                f'system {self._system.name!r}: row {row}: input '
                f'{self._system.inputs[column].name!r} is NaN'
            )
            raise FisError(msg)
        if self._strategy == 'sparse-grid':
            return np.array([self.evaluate(row) for row in array], dtype=np.float64)
        strengths = self._batch_strengths(array)
        rows = array.shape[0]
        total = np.zeros(rows)
        moment = np.zeros(rows)
        coefficients: dict[int, FloatArray] = {}
        for k, group in enumerate(self._groups):
            if not group:
                continue
            if self._sum_agg:
                weight = strengths[group].sum(axis=0)
                total += weight * self._m_sum[k][1]
                moment += weight * self._m_x[k][1]
                continue
            poly = np.zeros((len(group) + 1, rows))
            poly[0] = 1.0
            for step, r in enumerate(group, start=1):
                poly[1 : step + 1] -= strengths[r] * poly[:step]
            coefficients[k] = poly
            total -= self._m_sum_arr[k][1:] @ poly[1:]
            moment -= self._m_x_arr[k][1:] @ poly[1:]
        for k, poly in coefficients.items():
            for m in self._overlaps[k]:
                other = coefficients.get(m)
                if other is None:
                    continue
                pair_sum = np.array(self._pair_sum[k, m])[1:, 1:]
                pair_x = np.array(self._pair_x[k, m])[1:, 1:]
                total -= np.einsum('am,ab,bm->m', poly[1:], pair_sum, other[1:])
                moment -= np.einsum('am,ab,bm->m', poly[1:], pair_x, other[1:])
        result = np.full(rows, self._midpoint)
        nonzero = total != 0.0
        result[nonzero] = moment[nonzero] / total[nonzero]
        return result
