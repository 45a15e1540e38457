""".fis reading and writing: the authors' file, a hand-written file and every kind of bad file."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from hrbr_fuzzy_nav.control.fuzzy.fis import (
    FuzzyRule,
    FuzzySystem,
    FuzzyVariable,
    format_fis,
    parse_fis,
    read_fis,
    write_fis,
)
from hrbr_fuzzy_nav.control.fuzzy.membership import MembershipFunction
from hrbr_fuzzy_nav.errors import FisError, InputError

REFERENCE = Path(__file__).resolve().parents[6] / 'shared' / 'reference' / 'fuzzyControl.fis'

SMALL = """\
[System]
Name='small'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='error'
Range=[-1 1]
NumMFs=2
MF1='neg':'trapmf',[-1 -1 -0.5 0]
MF2='pos':'trimf',[0 0.5 1]

[Input2]
Name='rate'
Range=[-2 2]
NumMFs=1
MF1='any':'gaussmf',[0.5 0]

[Output1]
Name='u'
Range=[0 10]
NumMFs=2
MF1='low':'trimf',[0 2.5 5]
MF2='high':'gbellmf',[1 2 7.5]

[Rules]
1 0, 1 (1) : 1
2 -1, 2 (0.5) : 2
-1 1, -2 (1) : 1
"""


def test_small_file_fields() -> None:
    system = parse_fis(SMALL, source='small.fis')
    assert system.name == 'small'
    assert (system.and_method, system.or_method) == ('min', 'max')
    assert (system.imp_method, system.agg_method) == ('min', 'max')
    assert system.num_points == 3000
    assert [v.name for v in system.inputs] == ['error', 'rate']
    assert system.inputs[0].range == (-1.0, 1.0)
    assert system.inputs[0].terms[0] == MembershipFunction('neg', 'trapmf', (-1, -1, -0.5, 0))
    assert system.outputs[0].terms[1] == MembershipFunction('high', 'gbellmf', (1, 2, 7.5))
    assert system.rules == (
        FuzzyRule((1, 0), (1,), 1.0, 1),
        FuzzyRule((2, -1), (2,), 0.5, 2),
        FuzzyRule((-1, 1), (-2,), 1.0, 1),
    )


def test_small_file_round_trips_byte_for_byte(tmp_path: Path) -> None:
    system = parse_fis(SMALL)
    assert format_fis(system) == SMALL
    path = tmp_path / 'small.fis'
    write_fis(system, path)
    assert read_fis(path) == system
    assert read_fis(path, num_points=101).num_points == 101


@pytest.mark.skipif(not REFERENCE.is_file(), reason='authors reference file not available')
def test_reference_file_reads_and_round_trips_byte_for_byte() -> None:
    system = read_fis(REFERENCE)
    assert len(system.inputs) == 5
    assert len(system.rules) == 40
    assert system.outputs[0].range == (-8.0704, 8.0704)
    # full precision of the single-precision values kept (PAPER.md rounds them)
    assert system.inputs[0].terms[0].params[3] == -1.60000002384186
    assert format_fis(system) == REFERENCE.read_text(encoding='utf-8')


def test_write_refuses_to_overwrite(tmp_path: Path) -> None:
    system = parse_fis(SMALL)
    path = tmp_path / 'x.fis'
    path.write_text('keep', encoding='utf-8')
    with pytest.raises(FisError, match='file exists'):
        write_fis(system, path)
    assert path.read_text(encoding='utf-8') == 'keep'
    write_fis(system, path, overwrite=True)
    assert read_fis(path) == system


def test_write_rejects_names_that_cannot_be_read_back() -> None:
    system = parse_fis(SMALL)
    bad = replace(system, name="it's")
    with pytest.raises(FisError, match='quotes'):
        format_fis(bad)


def _edit(old: str, new: str) -> str:
    assert old in SMALL
    return SMALL.replace(old, new, 1)


@pytest.mark.parametrize(
    ('text', 'pattern'),
    [
        ('', r'bad\.fis: file: empty file'),
        ('\n\n   \n', 'empty file'),
        (_edit("Name='small'\n", ''), r'bad\.fis:1: \[System\]: missing key .Name.'),
        (
            _edit('Range=[-1 1]', 'Range=[-1 abc]'),
            r"bad\.fis:16: \[Input1\] Range: bad number 'abc'",
        ),
        (
            _edit('Range=[-1 1]', 'Range=[-1 NaN]'),
            r"bad\.fis:16: \[Input1\] Range: bad number 'NaN'",
        ),
        (_edit('Range=[-1 1]', 'Range=[1 -1]'), r'bad\.fis:16: \[Input1\] Range: needs lo < hi'),
        (_edit('Range=[-1 1]', 'Range=[-1 1e999]'), r'\[Input1\] Range: number out of range'),
        (_edit('[-1 -1 -0.5 0]', '[-1 -1 -0.5 nan]'), r'bad\.fis:18: \[Input1\] MF1: bad number'),
        (_edit('[-1 -1 -0.5 0]', '[-1 -0.5 0]'), r'bad\.fis:18: \[Input1\] MF1: trapmf takes 4'),
        (
            _edit("'trapmf',[-1 -1", "'sigmf',[-1 -1"),
            r"MF1: unsupported membership function type 'sigmf'",
        ),
        (
            _edit("Type='mamdani'", "Type='sugeno'"),
            r"bad\.fis:3: \[System\] Type: unsupported 'sugeno'",
        ),
        (
            _edit("AndMethod='min'", "AndMethod='myand'"),
            r"bad\.fis:8: \[System\] AndMethod: unsupported 'myand'",
        ),
        (
            _edit("DefuzzMethod='centroid'", "DefuzzMethod='mom'"),
            r"DefuzzMethod: unsupported 'mom'",
        ),
        (_edit("AggMethod='max'", 'AggMethod=max'), r'AggMethod: expected a quoted string'),
        (
            _edit('Version=2.0', 'Version=3.0'),
            r'bad\.fis:4: \[System\] Version: unsupported version',
        ),
        (
            _edit('NumRules=3', 'NumRules=4'),
            r'bad\.fis:7: \[System\] NumRules: says 4, but \[Rules\] holds 3',
        ),
        (
            _edit("NumMFs=2\nMF1='neg'", "NumMFs=3\nMF1='neg'"),
            r"bad\.fis:14: \[Input1\]: missing key 'MF3'",
        ),
        (_edit('NumMFs=1', 'NumMFs=0'), r'\[Input2\] MF1: unexpected key \(NumMFs is 0\)'),
        (_edit('NumInputs=2', 'NumInputs=3'), r'\[Input3\]: missing section'),
        (_edit('NumInputs=2', 'NumInputs=1'), r'bad\.fis:21: \[Input2\]: unexpected section'),
        (_edit('NumOutputs=1', 'NumOutputs=x'), r"NumOutputs: expected an integer, got 'x'"),
        (_edit('[Rules]', '[Rulez]'), r'bad\.fis:34: \[Rulez\]: unsupported or malformed section'),
        (_edit('[Input2]', '[Input1]'), r'bad\.fis:21: \[Input1\]: section appears twice'),
        (
            _edit("Name='error'", "Name='error'\nName='again'"),
            r'bad\.fis:16: \[Input1\] Name: key appears twice',
        ),
        (_edit("Name='error'", 'junk line'), r'bad\.fis:15: \[Input1\]: expected Key=Value'),
        (
            _edit("Name='error'", "Name='error'\nColor='red'"),
            r'bad\.fis:16: \[Input1\] Color: unexpected key',
        ),
        (
            _edit("Name='small'", "Name='small'\nExtra=1"),
            r'bad\.fis:3: \[System\] Extra: unsupported key',
        ),
        ('hello\n' + SMALL, r'bad\.fis:1: file: text before the \[System\] section'),
        (
            _edit('1 0, 1 (1) : 1', '3 0, 1 (1) : 1'),
            r'bad\.fis:35: \[Rules\]: antecedent entry 1: term index 3 out of range',
        ),
        (
            _edit('1 0, 1 (1) : 1', '1 0, 9 (1) : 1'),
            r'bad\.fis:35: \[Rules\]: consequent entry 1: term index 9',
        ),
        (
            _edit('1 0, 1 (1) : 1', '1, 1 (1) : 1'),
            r'bad\.fis:35: \[Rules\]: antecedent needs 2 entries, got 1',
        ),
        (
            _edit('1 0, 1 (1) : 1', '1 0, 1 (2) : 1'),
            r'bad\.fis:35: \[Rules\]: weight must be in \[0, 1\]',
        ),
        (
            _edit('1 0, 1 (1) : 1', '1 0, 1 (nan) : 1'),
            r"bad\.fis:35: \[Rules\] weight: bad number 'nan'",
        ),
        (
            _edit('1 0, 1 (1) : 1', '1 0, 1 (1) : 3'),
            r'bad\.fis:35: \[Rules\]: connection must be 1',
        ),
        (_edit('1 0, 1 (1) : 1', '1.2 0, 1 (1) : 1'), r'hedges such as 1\.2 are not supported'),
        (
            _edit('1 0, 1 (1) : 1', '1 0 1 1 1'),
            r"bad\.fis:35: \[Rules\]: expected 'antecedent, consequent",
        ),
        (_edit("Name='error'", "Name='err\tor'"), r'control characters'),
    ],
)
def test_malformed_files_name_file_line_and_field(tmp_path: Path, text: str, pattern: str) -> None:
    path = tmp_path / 'bad.fis'
    path.write_text(text, encoding='utf-8')
    with pytest.raises(FisError, match=pattern) as info:
        read_fis(path)
    assert isinstance(info.value, InputError)
    assert str(path) in str(info.value)


def test_random_bytes_and_binary_files(tmp_path: Path) -> None:
    path = tmp_path / 'noise.fis'
    path.write_bytes(bytes(range(256)) * 3)  # the first invalid byte 0x80 is on line 2
    with pytest.raises(FisError, match=r'noise\.fis:2: file: not UTF-8 text'):
        read_fis(path)
    path.write_bytes(b'[System]\nName=\x00\n')
    with pytest.raises(FisError, match=r'noise\.fis:2: file: binary data'):
        read_fis(path)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FisError, match=r'nope\.fis: cannot read'):
        read_fis(tmp_path / 'nope.fis')


def test_records_validate_when_built_in_code() -> None:
    term = MembershipFunction('t', 'trimf', (0.0, 0.5, 1.0))
    variable = FuzzyVariable('v', (0.0, 1.0), (term,))
    with pytest.raises(FisError, match='range needs lo < hi'):
        FuzzyVariable('v', (1.0, 1.0), (term,))
    with pytest.raises(FisError, match='rule 1: antecedent entry 1: term index 2'):
        FuzzySystem(
            name='s', inputs=(variable,), outputs=(variable,), rules=(FuzzyRule((2,), (1,)),)
        )
    with pytest.raises(FisError, match="imp_method: unsupported 'lukasiewicz'"):
        FuzzySystem(name='s', outputs=(variable,), imp_method='lukasiewicz')  # type: ignore[arg-type]
    with pytest.raises(FisError, match='at least one output'):
        FuzzySystem(name='s', inputs=(variable,))
    with pytest.raises(FisError, match='num_points must be >= 2'):
        FuzzySystem(name='s', outputs=(variable,), num_points=1)
