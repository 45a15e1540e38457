"""Fuzzy inference systems as frozen records, and MATLAB ``.fis`` (v2.0 text) read/write.

The records mirror MATLAB's ``mamfis`` (PAPER.md §3): a :class:`FuzzySystem` holds its
methods, its input and output :class:`FuzzyVariable` s and its :class:`FuzzyRule` s. A rule's
antecedent holds one 1-based term index per input (0 = "don't care", negative = NOT that
term), its consequent one per output, then a weight and the connection (1 = AND, 2 = OR) —
exactly the ``[Rules]`` line ``1 1 0 0 2, 1 (1) : 1``.

The ``.fis`` format, as MATLAB's ``writeFIS`` produces it::

    [System]
    Name='fuzzyControl'
    Type='mamdani'
    Version=2.0
    NumInputs=5
    NumOutputs=1
    NumRules=40
    AndMethod='prod'
    OrMethod='probor'
    ImpMethod='prod'
    AggMethod='probor'
    DefuzzMethod='centroid'

    [Input1]
    Name='distance_line'
    Range=[-100 100]
    NumMFs=7
    MF1='far left':'trapmf',[-100 -100 -2 -1.6]
    ...
    [Output1]
    ...
    [Rules]
    1 1 0 0 2, 1 (1) : 1

Supported: Mamdani systems; AND ``prod``/``min``; OR ``probor``/``max``; implication
``prod``/``min``; aggregation ``probor``/``max``/``sum``; ``centroid`` defuzzification; the
membership types of :mod:`.membership`. Anything else, and every malformed file, raises
:class:`~hrbr_fuzzy_nav.errors.FisError` naming the file, the line, the section and the field;
nothing is ever replaced by a default. The centroid sample count is not part of the file
(it is a setting of MATLAB's evaluator and of the Simulink block): it is
:attr:`FuzzySystem.num_points`, 3000 as the authors' Simulink block uses (PAPER.md §3).

Numbers are written in the shortest form that reads back to the same double (``repr``;
integral values without a decimal point), so ``read_fis(write_fis(s))`` equals ``s`` and the
authors' file is reproduced byte for byte.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from pathlib import Path
import re
from typing import TYPE_CHECKING, Literal, get_args

from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction, mf_param_problem
from hrbr_fuzzy_nav.errors import FisError

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = [
    'AGG_METHODS',
    'AND_METHODS',
    'DEFAULT_NUM_POINTS',
    'DEFUZZ_METHODS',
    'FIS_TYPES',
    'IMP_METHODS',
    'OR_METHODS',
    'AggMethod',
    'AndMethod',
    'DefuzzMethod',
    'FisType',
    'FuzzyRule',
    'FuzzySystem',
    'FuzzyVariable',
    'ImpMethod',
    'OrMethod',
    'format_fis',
    'inputs_out_of_range',
    'parse_fis',
    'read_fis',
    'write_fis',
]

FisType = Literal['mamdani']
AndMethod = Literal['prod', 'min']
OrMethod = Literal['probor', 'max']
ImpMethod = Literal['prod', 'min']
AggMethod = Literal['probor', 'max', 'sum']
DefuzzMethod = Literal['centroid']

FIS_TYPES: tuple[FisType, ...] = get_args(FisType)
AND_METHODS: tuple[AndMethod, ...] = get_args(AndMethod)
OR_METHODS: tuple[OrMethod, ...] = get_args(OrMethod)
IMP_METHODS: tuple[ImpMethod, ...] = get_args(ImpMethod)
AGG_METHODS: tuple[AggMethod, ...] = get_args(AggMethod)
DEFUZZ_METHODS: tuple[DefuzzMethod, ...] = get_args(DefuzzMethod)

DEFAULT_NUM_POINTS = 3000
"""Output samples of the centroid: the authors' Simulink Fuzzy Logic Controller setting."""

FIS_VERSION = '2.0'
"""The ``.fis`` format version this module writes."""

_AND = 1
_OR = 2


@dataclass(frozen=True, slots=True)
class FuzzyVariable:
    """An input or output variable: a name, its range and its terms.

    Attributes:
        name: the variable's name in the ``.fis`` file.
        range: ``(lo, hi)`` with ``lo < hi``, in the variable's unit. For an output this is the
            universe the centroid samples; inputs outside it are evaluated as they are (MATLAB
            warns and does not clip).
        terms: the linguistic terms (membership functions), 1-based in rules.
    """

    name: str
    range: tuple[float, float]
    terms: tuple[MembershipFunction, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, 'range', tuple(float(v) for v in self.range))
        object.__setattr__(self, 'terms', tuple(self.terms))
        problem = _range_problem(self.range)
        if problem is not None:
            msg = f'variable {self.name!r}: range {problem}'
            raise FisError(msg)


@dataclass(frozen=True, slots=True)
class FuzzyRule:
    """One rule, as a ``[Rules]`` line of a ``.fis`` file.

    Attributes:
        antecedent: per input, the 1-based term index; 0 = don't care; negative = NOT.
        consequent: per output, the 1-based term index; 0 = no effect; negative = NOT.
        weight: rule weight in [0, 1]; it scales the firing strength.
        connection: 1 = the antecedent terms are combined with AND, 2 = with OR.
    """

    antecedent: tuple[int, ...]
    consequent: tuple[int, ...]
    weight: float = 1.0
    connection: int = _AND

    def __post_init__(self) -> None:
        object.__setattr__(self, 'antecedent', tuple(int(v) for v in self.antecedent))
        object.__setattr__(self, 'consequent', tuple(int(v) for v in self.consequent))
        object.__setattr__(self, 'weight', float(self.weight))


@dataclass(frozen=True, slots=True, kw_only=True)
class FuzzySystem:
    """A Mamdani fuzzy inference system (MATLAB ``mamfis``).

    Attributes:
        name: the system's name.
        type: ``'mamdani'`` (the only type supported).
        and_method: AND of antecedent terms: ``'prod'`` or ``'min'``.
        or_method: OR of antecedent terms: ``'probor'`` (a + b − ab) or ``'max'``.
        imp_method: implication, firing strength with consequent term: ``'prod'``/``'min'``.
        agg_method: aggregation over rules: ``'probor'``, ``'max'`` or ``'sum'``.
        defuzz_method: ``'centroid'``.
        inputs: the input variables, in evaluation order.
        outputs: the output variables.
        rules: the rule base.
        num_points: output samples of the centroid (not stored in ``.fis`` files).

    Raises:
        FisError: an unsupported method or an inconsistent rule (index out of range, wrong
            number of entries, bad weight or connection); the message names the field.
    """

    name: str
    type: FisType = 'mamdani'
    and_method: AndMethod = 'prod'
    or_method: OrMethod = 'probor'
    imp_method: ImpMethod = 'prod'
    agg_method: AggMethod = 'probor'
    defuzz_method: DefuzzMethod = 'centroid'
    inputs: tuple[FuzzyVariable, ...] = field(default=())
    outputs: tuple[FuzzyVariable, ...] = field(default=())
    rules: tuple[FuzzyRule, ...] = field(default=())
    num_points: int = DEFAULT_NUM_POINTS

    def __post_init__(self) -> None:
        object.__setattr__(self, 'inputs', tuple(self.inputs))
        object.__setattr__(self, 'outputs', tuple(self.outputs))
        object.__setattr__(self, 'rules', tuple(self.rules))
        for key, value, allowed in (
            ('type', self.type, FIS_TYPES),
            ('and_method', self.and_method, AND_METHODS),
            ('or_method', self.or_method, OR_METHODS),
            ('imp_method', self.imp_method, IMP_METHODS),
            ('agg_method', self.agg_method, AGG_METHODS),
            ('defuzz_method', self.defuzz_method, DEFUZZ_METHODS),
        ):
            if value not in allowed:
                msg = f'system {self.name!r}: {key}: {_unsupported(value, allowed)}'
                raise FisError(msg)
        if not self.outputs:
            msg = f'system {self.name!r}: outputs: at least one output is needed'
            raise FisError(msg)
        if self.num_points < 2:
            msg = f'system {self.name!r}: num_points must be >= 2, got {self.num_points}'
            raise FisError(msg)
        in_terms = tuple(len(v.terms) for v in self.inputs)
        out_terms = tuple(len(v.terms) for v in self.outputs)
        for number, rule in enumerate(self.rules, start=1):
            problem = _rule_problem(rule, in_terms, out_terms)
            if problem is not None:
                msg = f'system {self.name!r}: rule {number}: {problem}'
                raise FisError(msg)


def inputs_out_of_range(system: FuzzySystem, rows: Sequence[Sequence[float]]) -> list[str]:
    """Report the inputs outside their variable's range, one line per variable (as evalfis).

    Outside its range no membership function of a variable is meant to cover a value, so
    the rules it appears in may not fire and the output falls back to the default; MATLAB's
    ``evalfis`` warns. This check is for tools (``hrbr-nav fis eval``), not for the compiled
    controller's hot path, which never calls it.

    Args:
        system: the fuzzy system.
        rows: input vectors, each in the system's input order.

    Returns:
        For each variable with a value out of range: its name and range, how many rows, and
        the first such row (1-based) and value.
    """
    lines = []
    for column, variable in enumerate(system.inputs):
        lo, hi = variable.range
        outside = [(k, row[column]) for k, row in enumerate(rows) if not lo <= row[column] <= hi]
        if outside:
            first, value = outside[0]
            lines.append(
                f'input {column + 1} ({variable.name}): {len(outside)} value(s) outside its range '
                f'[{lo:g}, {hi:g}], first in row {first + 1}: {value:g}'
            )
    return lines


def _unsupported(value: object, allowed: Sequence[str]) -> str:
    return f'unsupported {value!r} (supported: {", ".join(allowed)})'


def _range_problem(value_range: Sequence[float]) -> str | None:
    if len(value_range) != 2:
        return f'needs [lo hi], got {len(value_range)} numbers'
    lo, hi = value_range
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return f'must be finite, got [{lo} {hi}]'
    if not lo < hi:
        return f'needs lo < hi, got [{lo} {hi}]'
    return None


def _rule_problem(
    rule: FuzzyRule, in_terms: Sequence[int], out_terms: Sequence[int]
) -> str | None:
    """Say what is wrong with ``rule`` for variables with these term counts, or ``None``."""
    for part, indices, counts in (
        ('antecedent', rule.antecedent, in_terms),
        ('consequent', rule.consequent, out_terms),
    ):
        if len(indices) != len(counts):
            return f'{part} needs {len(counts)} entries, got {len(indices)}'
        for position, (index, count) in enumerate(zip(indices, counts, strict=True), start=1):
            if abs(index) > count:
                return (
                    f'{part} entry {position}: term index {index} out of range '
                    f'(variable has {count} terms)'
                )
    if not (math.isfinite(rule.weight) and 0.0 <= rule.weight <= 1.0):
        return f'weight must be in [0, 1], got {rule.weight}'
    if rule.connection not in (_AND, _OR):
        return f'connection must be 1 (AND) or 2 (OR), got {rule.connection}'
    return None


# ----------------------------------------------------------------------------- writing


def _format_number(value: float) -> str:
    """Shortest text that reads back to the same double; integral values without '.0'."""
    if value.is_integer() and abs(value) < 1e16:
        return str(int(value))
    return repr(value)


def _format_numbers(values: Sequence[float]) -> str:
    return '[' + ' '.join(_format_number(v) for v in values) + ']'


def _quoted(text: str, what: str) -> str:
    if "'" in text or any(not ch.isprintable() for ch in text):
        msg = f'{what} {text!r}: a name may not contain quotes or control characters'
        raise FisError(msg)
    return f"'{text}'"


def _format_variable(kind: str, number: int, variable: FuzzyVariable) -> list[str]:
    lines = [
        f'[{kind}{number}]',
        f'Name={_quoted(variable.name, f"{kind}{number} name")}',
        f'Range={_format_numbers(variable.range)}',
        f'NumMFs={len(variable.terms)}',
    ]
    for index, term in enumerate(variable.terms, start=1):
        name = _quoted(term.name, f'{kind}{number} MF{index} name')
        lines.append(f"MF{index}={name}:'{term.kind}',{_format_numbers(term.params)}")
    lines.append('')
    return lines


def format_fis(system: FuzzySystem) -> str:
    """Return ``system`` as the text of a MATLAB ``.fis`` file (v2.0).

    Args:
        system: the fuzzy system.

    Returns:
        The file's text, ending with a newline.

    Raises:
        FisError: a name contains a quote or a control character (it could not be read back).
    """
    lines = [
        '[System]',
        f'Name={_quoted(system.name, "system name")}',
        f"Type='{system.type}'",
        f'Version={FIS_VERSION}',
        f'NumInputs={len(system.inputs)}',
        f'NumOutputs={len(system.outputs)}',
        f'NumRules={len(system.rules)}',
        f"AndMethod='{system.and_method}'",
        f"OrMethod='{system.or_method}'",
        f"ImpMethod='{system.imp_method}'",
        f"AggMethod='{system.agg_method}'",
        f"DefuzzMethod='{system.defuzz_method}'",
        '',
    ]
    for number, variable in enumerate(system.inputs, start=1):
        lines.extend(_format_variable('Input', number, variable))
    for number, variable in enumerate(system.outputs, start=1):
        lines.extend(_format_variable('Output', number, variable))
    lines.append('[Rules]')
    for rule in system.rules:
        antecedent = ' '.join(str(v) for v in rule.antecedent)
        consequent = ' '.join(str(v) for v in rule.consequent)
        lines.append(
            f'{antecedent}, {consequent} ({_format_number(rule.weight)}) : {rule.connection}'
        )
    return '\n'.join(lines) + '\n'


def write_fis(system: FuzzySystem, path: Path | str, *, overwrite: bool = False) -> None:
    """Write ``system`` to ``path`` as a MATLAB ``.fis`` file (UTF-8).

    Args:
        system: the fuzzy system.
        path: the file to write.
        overwrite: replace an existing file; without it an existing file is an error.

    Raises:
        FisError: ``path`` exists and ``overwrite`` is false, it cannot be written, or a name
            cannot be represented (see :func:`format_fis`).
    """
    target = Path(path)
    text = format_fis(system)
    if target.exists() and not overwrite:
        msg = f'{target}: file exists (pass overwrite / --force to replace it)'
        raise FisError(msg)
    try:
        target.write_text(text, encoding='utf-8')
    except PermissionError:
        raise
    except OSError as err:
        msg = f'{target}: cannot write: {err.strerror or err}'
        raise FisError(msg) from err


# ----------------------------------------------------------------------------- reading

_NUMBER = re.compile(r'[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?')
_INTEGER = re.compile(r'[+-]?\d{1,9}')
_SECTION = re.compile(r'\[(System|Rules|Input[1-9]\d{0,8}|Output[1-9]\d{0,8})\]')
_MF_KEY = re.compile(r'MF([1-9]\d{0,8})')
_NUMBERED = re.compile(r'(Input|Output)(\d+)')
_MF = re.compile(r"'(?P<name>[^']*)'\s*:\s*'(?P<kind>[^']*)'\s*,\s*\[(?P<params>[^\]]*)\]")
_RULE = re.compile(
    r'(?P<ante>[^,:()]*),(?P<cons>[^,:()]*)\((?P<weight>[^()]*)\)\s*:\s*(?P<conn>[^\s]+)'
)

_SYSTEM_KEYS = (
    'Name',
    'Type',
    'NumInputs',
    'NumOutputs',
    'NumRules',
    'AndMethod',
    'OrMethod',
    'ImpMethod',
    'AggMethod',
    'DefuzzMethod',
)
_OPTIONAL_SYSTEM_KEYS = ('Version',)
_SUPPORTED_VERSIONS = ('1.0', '2.0')


@dataclass(slots=True)
class _Section:
    title: str
    line: int
    entries: dict[str, tuple[str, int]] = field(default_factory=dict)
    body: list[tuple[int, str]] = field(default_factory=list)


class _Parser:
    """Parses one file; every error names ``source``, the line, section and field."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, line: int | None, where: str, problem: str) -> FisError:
        location = f'{self.source}:{line}' if line is not None else self.source
        return FisError(f'{location}: {where}: {problem}')

    # -- lexical layer

    def split_sections(self, text: str) -> dict[str, _Section]:
        sections: dict[str, _Section] = {}
        current: _Section | None = None
        for number, raw in enumerate(text.split('\n'), start=1):
            line = raw.strip()
            if not line or line.startswith('%'):
                continue
            if line.startswith('['):
                match = _SECTION.fullmatch(line)
                if match is None:
                    raise self.fail(number, line, 'unsupported or malformed section header')
                title = line[1:-1]
                if title in sections:
                    raise self.fail(number, line, 'section appears twice')
                current = _Section(title, number)
                sections[title] = current
                continue
            if current is None:
                raise self.fail(number, 'file', 'text before the [System] section')
            if current.title == 'Rules':
                current.body.append((number, line))
                continue
            key, sep, value = line.partition('=')
            key = key.strip()
            if not sep or not key:
                raise self.fail(number, f'[{current.title}]', f'expected Key=Value, got {line!r}')
            if key in current.entries:
                raise self.fail(number, f'[{current.title}] {key}', 'key appears twice')
            current.entries[key] = (value.strip(), number)
        if not sections:
            raise self.fail(None, 'file', 'empty file (no [System] section)')
        return sections

    def entry(self, section: _Section, key: str) -> tuple[str, int]:
        if key not in section.entries:
            raise self.fail(section.line, f'[{section.title}]', f'missing key {key!r}')
        return section.entries[key]

    def string(self, section: _Section, key: str) -> str:
        value, line = self.entry(section, key)
        if len(value) < 2 or value[0] != "'" or value[-1] != "'" or "'" in value[1:-1]:
            raise self.fail(
                line, f'[{section.title}] {key}', f'expected a quoted string, got {value!r}'
            )
        return self.name(value[1:-1], line, f'[{section.title}] {key}')

    def name(self, text: str, line: int, where: str) -> str:
        if not text.isprintable():
            raise self.fail(line, where, f'name {text!r} holds control characters')
        return text

    def number(self, text: str, line: int, where: str) -> float:
        token = text.strip()
        if _NUMBER.fullmatch(token) is None:
            raise self.fail(line, where, f'bad number {token!r}')
        value = float(token)
        if not math.isfinite(value):
            raise self.fail(line, where, f'number out of range {token!r}')
        return value

    def integer(self, text: str, line: int, where: str) -> int:
        token = text.strip()
        if _INTEGER.fullmatch(token) is None:
            raise self.fail(line, where, f'expected an integer, got {token!r}')
        return int(token)

    def count(self, section: _Section, key: str) -> int:
        value, line = self.entry(section, key)
        count = self.integer(value, line, f'[{section.title}] {key}')
        if count < 0:
            raise self.fail(line, f'[{section.title}] {key}', f'must be >= 0, got {count}')
        return count

    def numbers(self, text: str, line: int, where: str) -> tuple[float, ...]:
        body = text.strip()
        if body.startswith('[') and body.endswith(']'):
            body = body[1:-1]
        else:
            raise self.fail(line, where, f'expected [numbers], got {text.strip()!r}')
        tokens = [t for t in re.split(r'[\s,]+', body.strip()) if t]
        return tuple(self.number(t, line, where) for t in tokens)

    # -- structure

    def method(self, section: _Section, key: str, allowed: Sequence[str]) -> str:
        value = self.string(section, key)
        if value not in allowed:
            line = section.entries[key][1]
            raise self.fail(line, f'[System] {key}', _unsupported(value, allowed))
        return value

    def variable(self, section: _Section) -> FuzzyVariable:
        title = section.title
        name = self.string(section, 'Name')
        value, line = self.entry(section, 'Range')
        value_range = self.numbers(value, line, f'[{title}] Range')
        problem = _range_problem(value_range)
        if problem is not None:
            raise self.fail(line, f'[{title}] Range', problem)
        count = self.count(section, 'NumMFs')
        for key, (_, key_line) in section.entries.items():
            if key in ('Name', 'Range', 'NumMFs'):
                continue
            match = _MF_KEY.fullmatch(key)
            if match is None or int(match[1]) > count:
                raise self.fail(
                    key_line, f'[{title}] {key}', f'unexpected key (NumMFs is {count})'
                )
        terms = []
        for index in range(1, count + 1):
            key = f'MF{index}'
            value, line = self.entry(section, key)
            where = f'[{title}] {key}'
            match = _MF.fullmatch(value)
            if match is None:
                raise self.fail(line, where, f"expected 'name':'type',[params], got {value!r}")
            kind = match['kind']
            params = self.numbers(f'[{match["params"]}]', line, where)
            problem = mf_param_problem(kind, params)
            if problem is not None:
                raise self.fail(line, where, problem)
            term_name = self.name(match['name'], line, where)
            terms.append(MembershipFunction(term_name, kind, params))  # type: ignore[arg-type]
        return FuzzyVariable(name, (value_range[0], value_range[1]), tuple(terms))

    def rule(
        self, line: int, text: str, in_terms: Sequence[int], out_terms: Sequence[int]
    ) -> FuzzyRule:
        where = '[Rules]'
        match = _RULE.fullmatch(text)
        if match is None:
            raise self.fail(
                line,
                where,
                f"expected 'antecedent, consequent (weight) : connection', got {text!r}",
            )
        parts = []
        for group in ('ante', 'cons'):
            tokens = match[group].split()
            for token in tokens:
                if _INTEGER.fullmatch(token) is None:
                    problem = f'term index {token!r} is not an integer'
                    if _NUMBER.fullmatch(token):
                        problem += ' (hedges such as 1.2 are not supported)'
                    raise self.fail(line, where, problem)
            parts.append(tuple(int(t) for t in tokens))
        weight = self.number(match['weight'], line, f'{where} weight')
        connection = self.integer(match['conn'], line, f'{where} connection')
        rule = FuzzyRule(parts[0], parts[1], weight, connection)
        rule_problem = _rule_problem(rule, in_terms, out_terms)
        if rule_problem is not None:
            raise self.fail(line, where, rule_problem)
        return rule

    def system(self, text: str, num_points: int) -> FuzzySystem:
        sections = self.split_sections(text)
        if 'System' not in sections:
            raise self.fail(None, 'file', 'missing [System] section')
        head = sections['System']
        for key, (_, line) in head.entries.items():
            if key not in _SYSTEM_KEYS + _OPTIONAL_SYSTEM_KEYS:
                raise self.fail(line, f'[System] {key}', 'unsupported key')
        if 'Version' in head.entries:
            version, line = head.entries['Version']
            if version not in _SUPPORTED_VERSIONS:
                raise self.fail(line, '[System] Version', f'unsupported version {version!r}')
        name = self.string(head, 'Name')
        fis_type = self.method(head, 'Type', FIS_TYPES)
        num_inputs = self.count(head, 'NumInputs')
        num_outputs = self.count(head, 'NumOutputs')
        num_rules = self.count(head, 'NumRules')
        methods = {
            'and_method': self.method(head, 'AndMethod', AND_METHODS),
            'or_method': self.method(head, 'OrMethod', OR_METHODS),
            'imp_method': self.method(head, 'ImpMethod', IMP_METHODS),
            'agg_method': self.method(head, 'AggMethod', AGG_METHODS),
            'defuzz_method': self.method(head, 'DefuzzMethod', DEFUZZ_METHODS),
        }
        limits = {'Input': num_inputs, 'Output': num_outputs}
        for title, section in sections.items():
            match = _NUMBERED.fullmatch(title)
            if match is not None and int(match[2]) > limits[match[1]]:
                raise self.fail(
                    section.line,
                    f'[{title}]',
                    f'unexpected section (NumInputs={num_inputs}, NumOutputs={num_outputs})',
                )
        wanted = [f'Input{i}' for i in range(1, num_inputs + 1)]
        wanted += [f'Output{i}' for i in range(1, num_outputs + 1)]
        missing = [title for title in [*wanted, 'Rules'] if title not in sections]
        if missing:
            raise self.fail(None, f'[{missing[0]}]', 'missing section')
        inputs = tuple(self.variable(sections[f'Input{i}']) for i in range(1, num_inputs + 1))
        outputs = tuple(self.variable(sections[f'Output{i}']) for i in range(1, num_outputs + 1))
        if not outputs:
            raise self.fail(head.entries['NumOutputs'][1], '[System] NumOutputs', 'must be >= 1')
        in_terms = [len(v.terms) for v in inputs]
        out_terms = [len(v.terms) for v in outputs]
        rules_section = sections['Rules']
        rules = tuple(
            self.rule(line, body, in_terms, out_terms) for line, body in rules_section.body
        )
        if len(rules) != num_rules:
            raise self.fail(
                head.entries['NumRules'][1],
                '[System] NumRules',
                f'says {num_rules}, but [Rules] holds {len(rules)}',
            )
        try:
            return FuzzySystem(
                name=name,
                type=fis_type,  # type: ignore[arg-type]
                inputs=inputs,
                outputs=outputs,
                rules=rules,
                num_points=num_points,
                **methods,  # type: ignore[arg-type]
            )
        except FisError as err:  # pragma: no cover - every field was checked above
            raise self.fail(None, 'file', str(err)) from None


def parse_fis(
    text: str, *, source: str = '<string>', num_points: int = DEFAULT_NUM_POINTS
) -> FuzzySystem:
    """Parse the text of a MATLAB ``.fis`` file.

    Args:
        text: the file's contents.
        source: the name used in error messages (normally the path).
        num_points: output samples of the centroid, for the returned system.

    Returns:
        The fuzzy system.

    Raises:
        FisError: malformed text or an unsupported feature; the message names ``source``, the
            line, the section and the field.
    """
    return _Parser(source).system(text, num_points)


def read_fis(path: Path | str, *, num_points: int = DEFAULT_NUM_POINTS) -> FuzzySystem:
    """Read a MATLAB ``.fis`` file.

    Args:
        path: the file.
        num_points: output samples of the centroid, for the returned system.

    Returns:
        The fuzzy system.

    Raises:
        FisError: the file cannot be read, is not UTF-8 text, is malformed or uses an
            unsupported feature; the message names the file and line.
    """
    source = Path(path)
    try:
        data = source.read_bytes()
    except PermissionError:
        raise
    except OSError as err:
        msg = f'{source}: cannot read: {err.strerror or err}'
        raise FisError(msg) from err
    try:
        text = data.decode('utf-8')
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b'\n') + 1
        msg = f'{source}:{line}: file: not UTF-8 text (byte {err.start})'
        raise FisError(msg) from None
    if '\x00' in text:
        line = text[: text.index('\x00')].count('\n') + 1
        msg = f'{source}:{line}: file: binary data (NUL byte), not a .fis text file'
        raise FisError(msg)
    return parse_fis(text, source=str(source), num_points=num_points)
