"""Leave-one-run-out with other fit objectives (the investigation in docs/sim_to_real.md).

Not part of the package: it passes a variant of
:func:`hrbr_fuzzy_nav.calibration.fit.residual_vector` as the fit's ``residuals`` and repeats
``hrbr-nav sim report``'s leave-one-run-out protocol (from the preset, no global stage, 20
evaluations kinematic / 4 dynamic). Variants, added to the shipped residuals
unless ``--envelope-only``:

- ``--rmse-tol T``: √N · (RMSE_sim / RMSE_real − 1) / T per run (what users compare);
- ``--max-tol T``: the same for the max error;
- ``--envelope-m W``: the moving RMS of e(s) over W metres, sim − real, / RMSE_real (matches
  amplitude where the phase is uncertain);
- ``--control-rate HZ``: the closed loop at HZ instead of 50 Hz (the real poses came at about
  20.6 Hz).

Example: ``.venv/bin/python scripts/sim_objective_loo.py --model kinematic --rmse-tol 0.05``.
Prints one JSON line per run left out.
"""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Literal

from loo_lines import print_leave_one_out
import numpy as np

from hrbr_fuzzy_nav.calibration import fit
from hrbr_fuzzy_nav.calibration.runs import load_runs
from sim_jackal.dynamic.params import load_jackal_params
from sim_jackal.kinematic import KinematicJackal
from sim_jackal.vehicles import make_vehicle

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from hrbr_fuzzy_nav.calibration.validate import Comparison, VehicleParams
    from hrbr_fuzzy_nav.types import FloatArray

SHIPPED = fit.residual_vector


def _envelope(profile: FloatArray, window_m: float) -> FloatArray:
    samples = max(1, round(window_m / 0.1))
    mean_square = np.convolve(profile * profile, np.ones(samples) / samples, mode='valid')
    envelope: FloatArray = np.sqrt(mean_square)
    return envelope


def make_residual(args: argparse.Namespace) -> Callable[[Sequence[Comparison]], FloatArray]:
    """The variant residual vector of ``args`` (module docstring)."""

    def residual_vector(comparisons: Sequence[Comparison]) -> FloatArray:
        parts: list[FloatArray] = [] if args.envelope_only else [SHIPPED(comparisons)]
        for c in comparisons:
            n = math.sqrt(c.grid_m.size)
            real, sim = c.run.score, c.simulated.score
            if args.envelope_only:
                ratio = sim.path_length_m / real.path_length_m - 1.0
                parts.append(np.array([n * ratio / fit.PATH_LENGTH_TOLERANCE]))
            if args.envelope_m > 0.0:
                gap = _envelope(c.sim_profile, args.envelope_m)
                gap -= _envelope(c.real_profile, args.envelope_m)
                parts.append(gap / real.rmse_m)
            if args.rmse_tol > 0.0:
                parts.append(np.array([n * (sim.rmse_m / real.rmse_m - 1.0) / args.rmse_tol]))
            if args.max_tol > 0.0:
                ratio = sim.max_error_m / real.max_error_m - 1.0
                parts.append(np.array([n * ratio / args.max_tol]))
        return np.concatenate(parts)

    return residual_vector


def main() -> None:
    """Run the leave-one-run-out fits of one variant."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', choices=('kinematic', 'dynamic'), required=True)
    parser.add_argument('--runs', default='config/real_runs_course_c.yaml')
    parser.add_argument('--rmse-tol', type=float, default=0.0)
    parser.add_argument('--max-tol', type=float, default=0.0)
    parser.add_argument('--envelope-m', type=float, default=0.0)
    parser.add_argument('--envelope-only', action='store_true')
    parser.add_argument('--control-rate', type=float, default=50.0)
    args = parser.parse_args()
    model: Literal['kinematic', 'dynamic'] = args.model
    runs = load_runs(args.runs)
    start: VehicleParams
    if model == 'kinematic':
        vehicle = make_vehicle('kinematic', config_path='config/kinematic_real.yaml')
        assert isinstance(vehicle, KinematicJackal)  # noqa: S101
        start, budget = vehicle.params, 20
    else:
        start, budget = load_jackal_params('config/jackal_real.yaml'), 4
    for result, prediction in fit.leave_one_out(
        runs,
        model=model,
        start=start,
        global_stage=False,
        max_evaluations=budget,
        residuals=make_residual(args),
        control_rate_hz=args.control_rate,
    ):
        print_leave_one_out(result, prediction)


if __name__ == '__main__':
    main()
