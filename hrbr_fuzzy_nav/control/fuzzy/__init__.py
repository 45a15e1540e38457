"""Mamdani fuzzy inference with MATLAB semantics, and the paper's HRBR controller as data.

* :mod:`.membership`: ``trapmf``/``trimf``/``gaussmf``/``gbellmf`` and :class:`MembershipFunction`;
* :mod:`.fis`: the frozen records (:class:`FuzzySystem` ...) and MATLAB ``.fis`` read/write;
* :mod:`.inference`: :func:`evaluate_reference` (plain N-sample centroid) and
  :class:`CompiledFis` (the fast path, equal to it to rounding error);
* :mod:`.hierarchy`: FRCS regions -> the 40 HRBR rules (PAPER.md §3), and
  :func:`load_shipped_controller` for ``config/fuzzy/hrbr_fuzzy.fis``.
"""

from __future__ import annotations

from hrbr_fuzzy_nav.control.fuzzy.fis import (
    DEFAULT_NUM_POINTS,
    FuzzyRule,
    FuzzySystem,
    FuzzyVariable,
    format_fis,
    parse_fis,
    read_fis,
    write_fis,
)
from hrbr_fuzzy_nav.control.fuzzy.hierarchy import (
    FrcsRegion,
    Hierarchy,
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
from hrbr_fuzzy_nav.control.fuzzy.inference import (
    CompiledFis,
    aggregate_reference,
    evaluate_reference,
    firing_strengths_reference,
    output_grid,
)
from hrbr_fuzzy_nav.control.fuzzy.membership import (
    MembershipFunction,
    gaussmf,
    gbellmf,
    trapmf,
    trimf,
)

__all__ = [
    'DEFAULT_NUM_POINTS',
    'CompiledFis',
    'FrcsRegion',
    'FuzzyRule',
    'FuzzySystem',
    'FuzzyVariable',
    'Hierarchy',
    'MembershipFunction',
    'aggregate_reference',
    'build_system',
    'evaluate_reference',
    'firing_strengths_reference',
    'format_fis',
    'full_grid_rule_count',
    'gaussmf',
    'gbellmf',
    'generate_rules',
    'load_hierarchy',
    'load_shipped_controller',
    'output_grid',
    'parse_fis',
    'parse_hierarchy',
    'read_fis',
    'rule_reduction_percent',
    'shipped_fis_path',
    'shipped_hierarchy_path',
    'trapmf',
    'trimf',
    'write_fis',
]
