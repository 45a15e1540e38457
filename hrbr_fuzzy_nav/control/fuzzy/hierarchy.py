"""The HRBR rule hierarchy as data: FRCS regions -> rules -> a :class:`FuzzySystem`.

Hierarchical rule-base reduction (PAPER.md §3, paper §4 and Table 1) splits the operating space
into regions by a few selecting variables (the target distance, then the line distance) and,
inside each region, judges one variable only. Each region gives one rule per combination of its
selecting terms and per term of the judged variable, so the authors' controller needs 40 rules
instead of the 2·7·5·5·5 = 1750 of the full grid (97.7 % fewer).

``config/fuzzy/hrbr_hierarchy.yaml`` holds the system settings, the membership functions (the
authors' numbers at full precision) and the regions; :func:`build_system` turns it into the
system that ``config/fuzzy/hrbr_fuzzy.fis`` ships (generated with ``hrbr-nav fis build``).
Variables are referred to by their paper signal names (``dist_err_line`` ...) and keep their
MATLAB names (``distance_line`` ...) inside the system, so the generated file equals the
authors' ``fuzzyControl.fis``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

import yaml

from hrbr_fuzzy_nav.control.fuzzy.fis import (
    DEFAULT_NUM_POINTS,
    FuzzyRule,
    FuzzySystem,
    FuzzyVariable,
    read_fis,
)
from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction, mf_param_problem
from hrbr_fuzzy_nav.errors import FisError
from hrbr_fuzzy_nav.resources import config_dir

if TYPE_CHECKING:
    from collections.abc import Hashable, Mapping

__all__ = [
    'FrcsRegion',
    'Hierarchy',
    'build_system',
    'full_grid_rule_count',
    'generate_rules',
    'load_hierarchy',
    'load_shipped_controller',
    'parse_hierarchy',
    'rule_reduction_percent',
    'shipped_fis_path',
    'shipped_hierarchy_path',
]

SHIPPED_HIERARCHY = ('fuzzy', 'hrbr_hierarchy.yaml')
SHIPPED_FIS = ('fuzzy', 'hrbr_fuzzy.fis')

_SYSTEM_KEYS = {
    'name': 'name',
    'type': 'type',
    'and_method': 'and_method',
    'or_method': 'or_method',
    'imp_method': 'imp_method',
    'agg_method': 'agg_method',
    'defuzz_method': 'defuzz_method',
    'num_points': 'num_points',
}


@dataclass(frozen=True, slots=True)
class FrcsRegion:
    """One region of the fuzzy relations control strategy.

    Attributes:
        name: a readable name (``'target far, line near left'``).
        when: ``(signal, terms)`` pairs selecting the region; one rule block per combination
            of the listed terms, in the order given.
        judge: the signal judged inside the region.
        then: ``(judged term, output term)`` for every term of the judged variable.
        weight: the rules' weight.
    """

    name: str
    when: tuple[tuple[str, tuple[str, ...]], ...]
    judge: str
    then: tuple[tuple[str, str], ...]
    weight: float = 1.0


@dataclass(frozen=True, slots=True)
class Hierarchy:
    """A rule hierarchy: a system without rules, its signal names and its regions.

    Attributes:
        template: the system's settings and variables; its ``rules`` are empty.
        signals: the paper name of every input, in the system's input order.
        output_signals: the paper name of every output.
        regions: the FRCS regions, in rule order.
    """

    template: FuzzySystem
    signals: tuple[str, ...]
    output_signals: tuple[str, ...]
    regions: tuple[FrcsRegion, ...]


# ----------------------------------------------------------------------------- YAML


class _StrictLoader(yaml.SafeLoader):
    """A safe loader that rejects duplicate mapping keys (PyYAML keeps the last silently)."""


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode) -> dict[Hashable, object]:
    seen: set[Hashable] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node)
        if key in seen:
            msg = f'line {key_node.start_mark.line + 1}: duplicate key {key!r}'
            raise FisError(msg)
        seen.add(key)
    return dict(loader.construct_pairs(node))


_StrictLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
    _construct_mapping,
)


class _Fields:
    """Typed access to decoded YAML; errors name ``source`` and the field path."""

    def __init__(self, source: str) -> None:
        self.source = source

    def reject(self, path: str, problem: str) -> NoReturn:
        msg = f'{self.source}: {path}: {problem}'
        raise FisError(msg)

    def mapping(
        self, value: object, path: str, keys: set[str], required: set[str]
    ) -> dict[str, object]:
        if not isinstance(value, dict):
            self.reject(path, f'expected a mapping, got {type(value).__name__}')
        for key in value:
            if key not in keys:
                self.reject(f'{path}.{key}', f'unknown key (known: {", ".join(sorted(keys))})')
        for key in sorted(required):
            if key not in value:
                self.reject(path, f'missing key {key!r}')
        return {str(k): v for k, v in value.items()}

    def items(self, value: object, path: str) -> list[object]:
        if not isinstance(value, list) or not value:
            self.reject(path, 'expected a non-empty list')
        return value

    def text(self, value: object, path: str) -> str:
        if not isinstance(value, str) or not value:
            self.reject(path, f'expected a non-empty string, got {value!r}')
        return value

    def number(self, value: object, path: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            hint = ''
            if isinstance(value, str):
                hint = ' (YAML 1.1 reads 1e-05 as text: write 1.0e-05)'
            self.reject(path, f'expected a number, got {value!r}{hint}')
        number = float(value)
        if not math.isfinite(number):
            self.reject(path, f'expected a finite number, got {value!r}')
        return number

    def numbers(self, value: object, path: str) -> tuple[float, ...]:
        items = self.items(value, path)
        return tuple(self.number(v, f'{path}[{i}]') for i, v in enumerate(items))


def _variable(fields: _Fields, value: object, path: str) -> tuple[str, FuzzyVariable]:
    entry = fields.mapping(
        value, path, {'signal', 'name', 'range', 'terms'}, {'signal', 'name', 'range', 'terms'}
    )
    signal = fields.text(entry['signal'], f'{path}.signal')
    name = fields.text(entry['name'], f'{path}.name')
    value_range = fields.numbers(entry['range'], f'{path}.range')
    if len(value_range) != 2 or not value_range[0] < value_range[1]:
        fields.reject(f'{path}.range', f'expected [lo, hi] with lo < hi, got {list(value_range)}')
    terms = []
    names: set[str] = set()
    for index, raw in enumerate(fields.items(entry['terms'], f'{path}.terms')):
        where = f'{path}.terms[{index}]'
        term = fields.mapping(raw, where, {'name', 'kind', 'params'}, {'name', 'kind', 'params'})
        term_name = fields.text(term['name'], f'{where}.name')
        if term_name in names:
            fields.reject(f'{where}.name', f'duplicate term name {term_name!r}')
        names.add(term_name)
        kind = fields.text(term['kind'], f'{where}.kind')
        params = fields.numbers(term['params'], f'{where}.params')
        problem = mf_param_problem(kind, params)
        if problem is not None:
            fields.reject(where, problem)
        terms.append(MembershipFunction(term_name, kind, params))  # type: ignore[arg-type]
    return signal, FuzzyVariable(name, (value_range[0], value_range[1]), tuple(terms))


def _region(
    fields: _Fields,
    value: object,
    path: str,
    variables: Mapping[str, FuzzyVariable],
    outputs: FuzzyVariable,
) -> FrcsRegion:
    entry = fields.mapping(
        value, path, {'name', 'when', 'judge', 'then', 'weight'}, {'name', 'when', 'judge', 'then'}
    )
    name = fields.text(entry['name'], f'{path}.name')
    judge = fields.text(entry['judge'], f'{path}.judge')
    if judge not in variables:
        fields.reject(f'{path}.judge', f'unknown signal {judge!r} (known: {", ".join(variables)})')
    weight = fields.number(entry.get('weight', 1.0), f'{path}.weight')
    if not 0.0 <= weight <= 1.0:
        fields.reject(f'{path}.weight', f'must be in [0, 1], got {weight}')
    when = _region_when(fields, entry['when'], path, variables, judge)
    then = _region_then(
        fields, entry['then'], path, variables[judge], judge=judge, outputs=outputs
    )
    return FrcsRegion(name, tuple(when), judge, tuple(then), weight)


def _region_when(
    fields: _Fields,
    raw_when: object,
    path: str,
    variables: Mapping[str, FuzzyVariable],
    judge: str,
) -> list[tuple[str, tuple[str, ...]]]:
    if not isinstance(raw_when, dict):
        fields.reject(f'{path}.when', 'expected a mapping signal -> term(s)')
    when = []
    for signal, raw_terms in raw_when.items():
        where = f'{path}.when.{signal}'
        if signal not in variables:
            fields.reject(where, f'unknown signal {signal!r} (known: {", ".join(variables)})')
        if signal == judge:
            fields.reject(where, 'the judged signal cannot also select the region')
        listed = raw_terms if isinstance(raw_terms, list) else [raw_terms]
        known = [t.name for t in variables[signal].terms]
        terms = []
        for term in listed:
            term_name = fields.text(term, where)
            if term_name not in known:
                fields.reject(where, f'unknown term {term_name!r} (known: {", ".join(known)})')
            terms.append(term_name)
        if not terms:
            fields.reject(where, 'expected at least one term')
        when.append((str(signal), tuple(terms)))
    return when


def _region_then(
    fields: _Fields,
    raw_then: object,
    path: str,
    judged: FuzzyVariable,
    *,
    judge: str,
    outputs: FuzzyVariable,
) -> list[tuple[str, str]]:
    judged_terms = [t.name for t in judged.terms]
    output_terms = [t.name for t in outputs.terms]
    if not isinstance(raw_then, dict):
        fields.reject(f'{path}.then', 'expected a mapping judged term -> output term')
    then = []
    for term_name in judged_terms:
        if term_name not in raw_then:
            fields.reject(f'{path}.then', f'missing judged term {term_name!r} of {judge}')
        target = fields.text(raw_then[term_name], f'{path}.then.{term_name}')
        if target not in output_terms:
            fields.reject(
                f'{path}.then.{term_name}',
                f'unknown output term {target!r} (known: {", ".join(output_terms)})',
            )
        then.append((term_name, target))
    for term_name in raw_then:
        if term_name not in judged_terms:
            fields.reject(f'{path}.then.{term_name}', f'not a term of {judge}')
    return then


def parse_hierarchy(data: object, *, source: str = '<data>') -> Hierarchy:
    """Build a :class:`Hierarchy` from decoded YAML (the layout of ``hrbr_hierarchy.yaml``).

    Args:
        data: the decoded document.
        source: the name used in error messages (normally the path).

    Returns:
        The hierarchy; its rules are made by :func:`generate_rules`.

    Raises:
        FisError: a missing or unknown key, a bad value, an unknown signal or term, a region
            that misses a judged term, or two regions giving the same antecedent; the message
            names ``source`` and the field path.
    """
    fields = _Fields(source)
    top = fields.mapping(
        data,
        'document',
        {'system', 'inputs', 'outputs', 'regions'},
        {'system', 'inputs', 'outputs', 'regions'},
    )
    settings = fields.mapping(top['system'], 'system', set(_SYSTEM_KEYS), {'name'})
    options: dict[str, object] = {}
    for key, value in settings.items():
        if key == 'num_points':
            if isinstance(value, bool) or not isinstance(value, int) or value < 2:
                fields.reject('system.num_points', f'expected an integer >= 2, got {value!r}')
            options[key] = value
        else:
            options[key] = fields.text(value, f'system.{key}')
    signals: list[str] = []
    inputs: list[FuzzyVariable] = []
    for index, raw in enumerate(fields.items(top['inputs'], 'inputs')):
        signal, variable = _variable(fields, raw, f'inputs[{index}]')
        if signal in signals:
            fields.reject(f'inputs[{index}].signal', f'duplicate signal {signal!r}')
        signals.append(signal)
        inputs.append(variable)
    output_signals: list[str] = []
    outputs: list[FuzzyVariable] = []
    for index, raw in enumerate(fields.items(top['outputs'], 'outputs')):
        signal, variable = _variable(fields, raw, f'outputs[{index}]')
        output_signals.append(signal)
        outputs.append(variable)
    if len(outputs) != 1:
        fields.reject('outputs', f'a rule hierarchy has exactly one output, got {len(outputs)}')
    try:
        template = FuzzySystem(
            name=str(options.pop('name')),
            inputs=tuple(inputs),
            outputs=tuple(outputs),
            num_points=int(options.pop('num_points', DEFAULT_NUM_POINTS)),  # type: ignore[call-overload]
            **options,  # type: ignore[arg-type]
        )
    except FisError as err:
        fields.reject('system', str(err))
    by_signal = dict(zip(signals, inputs, strict=True))
    regions = tuple(
        _region(fields, raw, f'regions[{index}]', by_signal, outputs[0])
        for index, raw in enumerate(fields.items(top['regions'], 'regions'))
    )
    hierarchy = Hierarchy(template, tuple(signals), tuple(output_signals), regions)
    seen: dict[tuple[int, ...], str] = {}
    for region, rule in _region_rules(hierarchy):
        if rule.antecedent in seen:
            fields.reject(
                f'regions: {region.name!r}',
                f'gives the same antecedent {list(rule.antecedent)} as {seen[rule.antecedent]!r}',
            )
        seen[rule.antecedent] = region.name
    return hierarchy


def load_hierarchy(path: Path | str) -> Hierarchy:
    """Read a hierarchy YAML file (see ``config/fuzzy/hrbr_hierarchy.yaml``).

    Args:
        path: the file.

    Returns:
        The hierarchy.

    Raises:
        FisError: the file cannot be read, is not YAML, or has a bad field (named).
    """
    source = Path(path)
    try:
        text = source.read_text(encoding='utf-8')
    except PermissionError:
        raise
    except (OSError, UnicodeDecodeError) as err:
        msg = f'{source}: cannot read: {getattr(err, "strerror", None) or err}'
        raise FisError(msg) from err
    try:
        data = yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except FisError as err:
        msg = f'{source}: {err}'
        raise FisError(msg) from None
    except yaml.YAMLError as err:
        msg = f'{source}: not valid YAML: {err}'
        raise FisError(msg) from None
    return parse_hierarchy(data, source=str(source))


# ----------------------------------------------------------------------------- rules


def _region_rules(hierarchy: Hierarchy) -> list[tuple[FrcsRegion, FuzzyRule]]:
    template = hierarchy.template
    position = {signal: i for i, signal in enumerate(hierarchy.signals)}
    term_number = {
        signal: {t.name: k for k, t in enumerate(template.inputs[i].terms, start=1)}
        for signal, i in position.items()
    }
    output_number = {t.name: k for k, t in enumerate(template.outputs[0].terms, start=1)}
    rules = []
    for region in hierarchy.regions:
        selectors = [signal for signal, _ in region.when]
        for combination in itertools.product(*(terms for _, terms in region.when)):
            for judged_term, output_term in region.then:
                antecedent = [0] * len(hierarchy.signals)
                for signal, term in zip(selectors, combination, strict=True):
                    antecedent[position[signal]] = term_number[signal][term]
                antecedent[position[region.judge]] = term_number[region.judge][judged_term]
                rule = FuzzyRule(
                    tuple(antecedent), (output_number[output_term],), region.weight, 1
                )
                rules.append((region, rule))
    return rules


def generate_rules(hierarchy: Hierarchy) -> tuple[FuzzyRule, ...]:
    """Return the rules of ``hierarchy`` (PAPER.md §3, the FRCS table).

    Per region, per combination of selecting terms, per judged term: one AND rule
    ``selecting terms ∧ judged term → output term``, in that order.
    """
    return tuple(rule for _, rule in _region_rules(hierarchy))


def build_system(hierarchy: Hierarchy) -> FuzzySystem:
    """Return the fuzzy system of ``hierarchy``: its template with the generated rules."""
    return replace(hierarchy.template, rules=generate_rules(hierarchy))


def full_grid_rule_count(system: FuzzySystem) -> int:
    """Return the number of rules a full grid over ``system``'s inputs needs.

    That is the product of the inputs' term counts: 2·7·5·5·5 = 1750 for the HRBR controller
    (PAPER.md §3).
    """
    return math.prod(len(variable.terms) for variable in system.inputs)


def rule_reduction_percent(system: FuzzySystem) -> float:
    """Return how many fewer rules ``system`` has than the full grid, in percent (97.7 %)."""
    full = full_grid_rule_count(system)
    return 100.0 * (1.0 - len(system.rules) / full)


# ----------------------------------------------------------------------------- shipped files


def shipped_hierarchy_path() -> Path:
    """Return the path of the shipped ``config/fuzzy/hrbr_hierarchy.yaml``."""
    return config_dir().joinpath(*SHIPPED_HIERARCHY)


def shipped_fis_path() -> Path:
    """Return the path of the shipped ``config/fuzzy/hrbr_fuzzy.fis``."""
    return config_dir().joinpath(*SHIPPED_FIS)


def load_shipped_controller(*, num_points: int = DEFAULT_NUM_POINTS) -> FuzzySystem:
    """Read the shipped HRBR controller ``config/fuzzy/hrbr_fuzzy.fis`` (PAPER.md §3).

    Args:
        num_points: output samples of the centroid (3000, the authors' setting).

    Returns:
        The 40-rule system.

    Raises:
        FisError: the file is missing or invalid.
        HrbrFuzzyNavError: the package data folder cannot be found.
    """
    return read_fis(shipped_fis_path(), num_points=num_points)
