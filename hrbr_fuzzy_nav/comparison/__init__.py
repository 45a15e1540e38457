"""The paper's comparison (issue 5 §1): every course × law, the tuning sweeps, tables and figures.

One concern a module, in the order a comparison runs:

- :mod:`~hrbr_fuzzy_nav.comparison.plan`: what runs (:class:`CompareSettings` →
  :func:`plan_jobs`: course × law, the Fig. 4/6/7 sweeps, the :data:`VARIANTS`);
- :mod:`~hrbr_fuzzy_nav.comparison.execute`: where it runs (:func:`open_executor`: local
  processes or Dask; :func:`run_specs`);
- :mod:`~hrbr_fuzzy_nav.comparison.tables`: ``table.json`` (:func:`build_table`) and
  ``table.md`` (:func:`format_table_md`);
- :mod:`~hrbr_fuzzy_nav.comparison.figures`: the paper's Figs. 4 and 6–13
  (:func:`write_figures`);
- :mod:`~hrbr_fuzzy_nav.comparison.run`: all of it into one folder (:func:`run_compare`);
- :mod:`~hrbr_fuzzy_nav.comparison.findings`: the report ``docs/results.md``
  (:func:`format_results_doc`, :func:`write_results_doc`).

matplotlib and distributed are imported only when figures are drawn or a Dask executor opens.
"""

from __future__ import annotations

from hrbr_fuzzy_nav.comparison.execute import (
    dask_executor,
    local_executor,
    open_executor,
    run_specs,
)
from hrbr_fuzzy_nav.comparison.figures import write_figures, zoom_center
from hrbr_fuzzy_nav.comparison.findings import format_results_doc, write_results_doc
from hrbr_fuzzy_nav.comparison.plan import (
    DEFAULT_COURSES,
    DEFAULT_LAWS,
    K_SWEEP_COURSE,
    LOOKAHEAD_SWEEP_COURSE,
    LOOKAHEAD_SWEEP_M,
    STEP_COURSE,
    VARIANTS,
    CompareSettings,
    Job,
    Variant,
    plan_jobs,
)
from hrbr_fuzzy_nav.comparison.run import CompareOutput, run_compare
from hrbr_fuzzy_nav.comparison.tables import (
    TABLE_SCHEMA,
    build_table,
    format_table_md,
    percent_changes,
)

__all__ = [
    'DEFAULT_COURSES',
    'DEFAULT_LAWS',
    'K_SWEEP_COURSE',
    'LOOKAHEAD_SWEEP_COURSE',
    'LOOKAHEAD_SWEEP_M',
    'STEP_COURSE',
    'TABLE_SCHEMA',
    'VARIANTS',
    'CompareOutput',
    'CompareSettings',
    'Job',
    'Variant',
    'build_table',
    'dask_executor',
    'format_results_doc',
    'format_table_md',
    'local_executor',
    'open_executor',
    'percent_changes',
    'plan_jobs',
    'run_compare',
    'run_specs',
    'write_figures',
    'write_results_doc',
    'zoom_center',
]
