"""The HRBR hierarchy: the YAML generates the authors' 40 rules, and bad hierarchies are named."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from hrbr_fuzzy_nav.control.fuzzy.fis import format_fis, read_fis
from hrbr_fuzzy_nav.control.fuzzy.hierarchy import (
    build_system,
    full_grid_rule_count,
    generate_rules,
    load_hierarchy,
    load_shipped_controller,
    parse_hierarchy,
    rule_reduction_percent,
    shipped_fis_path,
    shipped_hierarchy_path,
)
from hrbr_fuzzy_nav.errors import FisError

REFERENCE = Path(__file__).resolve().parents[6] / 'shared' / 'reference' / 'fuzzyControl.fis'

# PAPER.md §3 table, typed in independently: region -> (line term, judged input index, the
# outputs for the judged terms far-left, close-left, zero, close-right, far-right).
OUTPUT_NUMBER = (
    {f'R{k}': 5 - k for k in range(1, 5)} | {'Z': 5} | {f'L{k}': 5 + k for k in range(1, 5)}
)
PAPER_TABLE = [
    # (line term number or None for target near, judged input (1-based), outputs)
    (1, 2, 'R4 R1 Z L1 L4'),  # far left, theta_far
    (7, 2, 'R4 R1 Z L1 L4'),  # far right, theta_far
    (2, 3, 'R4 R3 R2 R1 L2'),  # near left
    (6, 3, 'R2 L1 L2 L3 L4'),  # near right
    (3, 3, 'R4 R3 R1 Z L3'),  # close left
    (5, 3, 'R3 Z L1 L3 L4'),  # close right
    (4, 3, 'R3 R1 Z L1 L3'),  # zero
    (None, 4, 'R4 R2 Z L2 L4'),  # target near, theta_lookahead
]


def _paper_rules() -> list[tuple[tuple[int, ...], int]]:
    rules = []
    for line_term, judged, outputs in PAPER_TABLE:
        for term, name in enumerate(outputs.split(), start=1):
            antecedent = [0, 0, 0, 0, 2 if line_term else 1]
            if line_term:
                antecedent[0] = line_term
            antecedent[judged - 1] = term
            rules.append((tuple(antecedent), OUTPUT_NUMBER[name]))
    return rules


def test_generated_rules_follow_the_paper_table() -> None:
    rules = generate_rules(load_hierarchy(shipped_hierarchy_path()))
    assert [(r.antecedent, r.consequent[0]) for r in rules] == _paper_rules()
    assert {(r.weight, r.connection) for r in rules} == {(1.0, 1)}


@pytest.mark.skipif(not REFERENCE.is_file(), reason='authors reference file not available')
def test_generated_system_equals_authors_file_rule_for_rule() -> None:
    generated = build_system(load_hierarchy(shipped_hierarchy_path()))
    reference = read_fis(REFERENCE)
    assert len(generated.rules) == len(reference.rules) == 40
    for number, (ours, theirs) in enumerate(zip(generated.rules, reference.rules, strict=True), 1):
        assert ours == theirs, f'rule {number}'
    for mine, authors in zip(
        generated.inputs + generated.outputs, reference.inputs + reference.outputs, strict=True
    ):
        assert mine.range == authors.range
        assert [t.params for t in mine.terms] == [t.params for t in authors.terms]
        assert [t.kind for t in mine.terms] == [t.kind for t in authors.terms]
    assert generated == reference
    assert format_fis(generated) == REFERENCE.read_text(encoding='utf-8')


def test_committed_fis_equals_a_fresh_generation() -> None:
    generated = build_system(load_hierarchy(shipped_hierarchy_path()))
    assert shipped_fis_path().read_text(encoding='utf-8') == format_fis(generated)
    assert load_shipped_controller() == generated


def test_rule_counts() -> None:
    system = load_shipped_controller()
    assert len(system.rules) == 40
    assert full_grid_rule_count(system) == 2 * 7 * 5 * 5 * 5 == 1750
    assert rule_reduction_percent(system) == pytest.approx(100.0 * (1750 - 40) / 1750)
    assert round(rule_reduction_percent(system), 1) == 97.7


def _document() -> dict[str, object]:
    data = yaml.safe_load(shipped_hierarchy_path().read_text(encoding='utf-8'))
    assert isinstance(data, dict)
    return data


def _regions(data: dict[str, object]) -> list[dict[str, object]]:
    regions = data['regions']
    assert isinstance(regions, list)
    return regions


def test_parse_hierarchy_round_numbers_are_kept() -> None:
    hierarchy = parse_hierarchy(_document(), source='h.yaml')
    assert hierarchy.signals == (
        'dist_err_line',
        'theta_far',
        'theta_near',
        'theta_lookahead',
        'dist_err_target',
    )
    assert hierarchy.template.inputs[2].terms[1].params[3] == -2.44711864070268e-05
    assert hierarchy.template.rules == ()


def _broken(edit: str) -> dict[str, object]:
    data = _document()
    regions = _regions(data)
    if edit == 'unknown signal':
        regions[0]['judge'] = 'theta_nowhere'
    elif edit == 'missing judged term':
        then = regions[1]['then']
        assert isinstance(then, dict)
        del then['zero']
    elif edit == 'unknown output term':
        then = regions[1]['then']
        assert isinstance(then, dict)
        then['zero'] = 'left9'
    elif edit == 'overlap':
        regions.append(dict(regions[-1]))
    elif edit == 'unknown term':
        regions[0]['when'] = {'dist_err_target': 'medium'}
    elif edit == 'judge selects':
        regions[0]['when'] = {'theta_far': 'zero'}
    elif edit == 'unknown key':
        regions[0]['colour'] = 'red'
    elif edit == 'string number':
        inputs = data['inputs']
        assert isinstance(inputs, list)
        inputs[0]['terms'][0]['params'][3] = '1e-05'
    elif edit == 'bad method':
        system = data['system']
        assert isinstance(system, dict)
        system['imp_method'] = 'lukasiewicz'
    return data


@pytest.mark.parametrize(
    ('edit', 'pattern'),
    [
        ('unknown signal', r"h\.yaml: regions\[0\]\.judge: unknown signal 'theta_nowhere'"),
        ('missing judged term', r"h\.yaml: regions\[1\]\.then: missing judged term 'zero'"),
        ('unknown output term', r"regions\[1\]\.then\.zero: unknown output term 'left9'"),
        ('overlap', r"regions: 'target near': gives the same antecedent \[0, 0, 0, 1, 1\]"),
        ('unknown term', r"regions\[0\]\.when\.dist_err_target: unknown term 'medium'"),
        ('judge selects', r'regions\[0\]\.when\.theta_far: the judged signal cannot'),
        ('unknown key', r'regions\[0\]\.colour: unknown key'),
        ('string number', r'inputs\[0\]\.terms\[0\]\.params\[3\]: expected a number.*1\.0e-05'),
        ('bad method', r"h\.yaml: system: .*imp_method: unsupported 'lukasiewicz'"),
    ],
)
def test_bad_hierarchies_name_the_field(edit: str, pattern: str) -> None:
    with pytest.raises(FisError, match=pattern):
        parse_hierarchy(_broken(edit), source='h.yaml')


def test_yaml_duplicate_keys_and_syntax_errors(tmp_path: Path) -> None:
    path = tmp_path / 'dup.yaml'
    path.write_text('system: {name: a}\nsystem: {name: b}\n', encoding='utf-8')
    with pytest.raises(FisError, match=r"dup\.yaml: line 2: duplicate key 'system'"):
        load_hierarchy(path)
    path.write_text('system: [unclosed\n', encoding='utf-8')
    with pytest.raises(FisError, match=r'dup\.yaml: not valid YAML'):
        load_hierarchy(path)
    with pytest.raises(FisError, match=r'missing\.yaml: cannot read'):
        load_hierarchy(tmp_path / 'missing.yaml')
    path.write_text('- 1\n', encoding='utf-8')
    with pytest.raises(FisError, match=r'dup\.yaml: document: expected a mapping'):
        load_hierarchy(path)
