"""One JSON line per leave-one-run-out prediction, for the calibration investigation scripts.

Not part of the package: shared by ``sim_preset_loo.py``, ``sim_objective_loo.py`` and
``sim_dynamic_candidates.py`` (run as ``python scripts/NAME.py``, so this directory is on the
import path).
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.calibration.fit import ClosedLoopFit
    from hrbr_fuzzy_nav.calibration.validate import Comparison


def print_leave_one_out(result: ClosedLoopFit, prediction: Comparison) -> None:
    """Print the runs fitted, the run predicted, its metric ratios and the values ± 1σ."""
    predicted = prediction.metrics()
    record = {
        'fitted_on': list(result.run_names),
        'predicts': prediction.run.name,
        'rmse_ratio': round(float(predicted['rmse_ratio']), 4),
        'max_error_ratio': round(float(predicted['max_error_ratio']), 4),
        'cct_ratio': round(float(predicted['cct_ratio']), 5),
        'fitted': {
            v.parameter.name: [round(v.value, 5), round(v.sigma, 5)] for v in result.values
        },
    }
    print(json.dumps(record), flush=True)
