"""The paper's published numbers as data: Table 10, Table 11 and the tuning sweeps (PAPER.md §7).

One place for every number this project compares itself with, cited to
``reference/PAPER.md`` §7 (Dekhterman et al., J. Field Robotics 2024, Tables 10 and 11 and the
text beside Figs. 4, 6 and 7). ``hrbr-nav compare``, ``docs/results.md`` and the README read
them from here.

Table 11 is the paper's percent change from pure pursuit to the fuzzy law,
PC = 100 · (fuzzy − pure pursuit) / pure pursuit. Recomputed from Table 10
(:func:`paper_percent_change`) it agrees with the printed Table 11 to its printed digits
except in two cells, listed in :data:`TABLE_11_INCONSISTENT`: course 1 simulated max error
(Table 10 gives −6.87 %, Table 11 prints −2.4428 %) and course 1 experimental RMSE (Table 10
gives +19.0 %, Table 11 prints −88.098 %, which is what a pure pursuit RMSE of 1.078 m instead
of 0.1078 m would give).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

__all__ = [
    'COURSE_NUMBERS',
    'FAR_POINT_K_VALUES',
    'LOOKAHEAD_SWEEP_SQRT_MSE_M',
    'METRIC_NAMES',
    'TABLE_10',
    'TABLE_11',
    'TABLE_11_INCONSISTENT',
    'PaperMetrics',
    'paper_percent_change',
    'percent_change',
]

METRIC_NAMES: tuple[str, ...] = ('rmse_m', 'max_error_m', 'cct_s')
"""The paper's three metrics (PAPER.md §7), named as the fields of ``metrics.Score``."""

COURSE_NUMBERS: dict[str, int] = {'course1_figure8': 1, 'course2_c': 2, 'course3_b': 3}
"""Shipped course name → the paper's test course number (PAPER.md §6)."""


@dataclass(frozen=True, slots=True)
class PaperMetrics:
    """One cell group of Table 10 (PAPER.md §7).

    Attributes:
        rmse_m: √(mean dist_err_line²) [m].
        max_error_m: max |dist_err_line| [m].
        cct_s: driven length / commanded speed [s]; None where the paper has none.
    """

    rmse_m: float
    max_error_m: float
    cct_s: float | None

    def get(self, metric: str) -> float | None:
        """Return the metric called ``metric`` (one of :data:`METRIC_NAMES`)."""
        value: float | None = getattr(self, metric)
        return value


TABLE_10: dict[tuple[int, str], dict[str, PaperMetrics]] = {
    (1, 'sim'): {
        'pure_pursuit': PaperMetrics(0.1074, 0.2561, 9.8601),
        'hrbr_fuzzy': PaperMetrics(0.0828, 0.2385, 9.679),
    },
    (1, 'exp'): {
        'pure_pursuit': PaperMetrics(0.1078, 2.312, None),
        'hrbr_fuzzy': PaperMetrics(0.1283, 0.1969, 9.3785),
    },
    (2, 'sim'): {
        'pure_pursuit': PaperMetrics(0.0510, 0.2289, 53.2771),
        'hrbr_fuzzy': PaperMetrics(0.0306, 0.1541, 52.9149),
    },
    (2, 'exp'): {
        'pure_pursuit': PaperMetrics(0.0245, 0.1122, 52.9134),
        'hrbr_fuzzy': PaperMetrics(0.0195, 0.1269, 52.4711),
    },
    (3, 'sim'): {
        'pure_pursuit': PaperMetrics(0.0873, 0.2237, 30.5961),
        'hrbr_fuzzy': PaperMetrics(0.0497, 0.1163, 29.9559),
    },
    (3, 'exp'): {
        'pure_pursuit': PaperMetrics(0.0399, 0.0962, 29.9013),
        'hrbr_fuzzy': PaperMetrics(0.0208, 0.0942, 29.1915),
    },
}
"""Table 10: (course number, ``sim``/``exp``) → law → RMSE m / ME m / CCT s (PAPER.md §7)."""

TABLE_11: dict[tuple[int, str], dict[str, float | None]] = {
    (1, 'sim'): {'rmse_m': -22.905, 'max_error_m': -2.4428, 'cct_s': -1.8367},
    (1, 'exp'): {'rmse_m': -88.098, 'max_error_m': -91.484, 'cct_s': None},
    (2, 'sim'): {'rmse_m': -40.000, 'max_error_m': -32.678, 'cct_s': -0.6798},
    (2, 'exp'): {'rmse_m': -20.408, 'max_error_m': 13.1020, 'cct_s': -0.8359},
    (3, 'sim'): {'rmse_m': -43.070, 'max_error_m': -48.011, 'cct_s': -2.0924},
    (3, 'exp'): {'rmse_m': -47.870, 'max_error_m': -2.0790, 'cct_s': -2.3738},
}
"""Table 11 as printed: percent change pure pursuit → fuzzy [%] (paper text, Table 11)."""

TABLE_11_INCONSISTENT: frozenset[tuple[int, str, str]] = frozenset(
    {(1, 'sim', 'max_error_m'), (1, 'exp', 'rmse_m')}
)
"""Table 11 cells that do not follow from Table 10 (module doc); every other cell does."""

FAR_POINT_K_VALUES: tuple[float, ...] = (0.5, 0.7, 0.8, 0.9, 0.95, 0.99)
"""The far-point factors k of the paper's Fig. 4 (5 m line, 2 m offset); 0.95 was chosen."""

LOOKAHEAD_SWEEP_SQRT_MSE_M: dict[float, float] = {
    0.40: 0.5254,
    0.45: 0.5270,
    0.50: 0.5338,
    0.55: 0.5545,
    0.60: 0.5864,
    0.65: 0.5864,
}
"""Fig. 6 text: pure pursuit lookahead [m] → √MSE of dist_err_line [m] (5 m line, 1 m offset).

The paper prints 0.5864 m for both 0.60 and 0.65 m.
"""


def percent_change(baseline: float, value: float) -> float:
    """Return 100 · (value − baseline) / baseline, the paper's Table 11 percent change.

    Args:
        baseline: the pure pursuit metric (must be non-zero and finite).
        value: the fuzzy law's metric.

    Returns:
        The percent change [%]; NaN when either number is not finite or the baseline is 0.
    """
    if not (math.isfinite(baseline) and math.isfinite(value)) or baseline == 0.0:
        return math.nan
    return 100.0 * (value - baseline) / baseline


def paper_percent_change(course_number: int, trial: str, metric: str) -> float | None:
    """Return the percent change recomputed from Table 10 (None where a CCT is missing).

    Args:
        course_number: 1, 2 or 3.
        trial: ``sim`` or ``exp``.
        metric: one of :data:`METRIC_NAMES`.

    Returns:
        100 · (fuzzy − pure pursuit) / pure pursuit [%], or None.

    Raises:
        KeyError: an unknown course, trial or metric.
    """
    if metric not in METRIC_NAMES:
        raise KeyError(metric)
    row = TABLE_10[course_number, trial]
    baseline = row['pure_pursuit'].get(metric)
    value = row['hrbr_fuzzy'].get(metric)
    if baseline is None or value is None:
        return None
    return percent_change(baseline, value)
