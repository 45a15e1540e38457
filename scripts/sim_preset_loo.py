"""Course-C ratios and leave-one-run-out of a preset file (the protocol of ``sim report``).

Not part of the package: for a candidate preset that is not (yet) shipped, e.g. one refitted
with the Jackal's command acceleration limits fixed (docs/sim_to_real.md, "Is a missing
physical parameter the cause?"). It prints, as JSON lines,

1. the preset's cost ½‖r‖² and predicted / real RMSE of both runs (no fit);
2. ``hrbr-nav sim report``'s leave-one-run-out from the preset: refitted on one run (no
   global stage; 20 evaluations for the kinematic model, 4 for the dynamic one; the preset's
   fixed values, such as the command acceleration limits, kept), predicting the other.

Example: ``.venv/bin/python scripts/sim_preset_loo.py --model dynamic config/jackal_real.yaml``.

The command-limit rows of docs/sim_to_real.md: a kinematic start ``start.yaml`` holding the
kinematic fit's own start (``fit_space``) plus the limits::

    kinematic: {use_wheel_saturation: false, delay_s: 0.075, speed_time_constant_s: 0.1,
                turn_time_constant_s: 0.1, speed_gain: 0.9,
                cmd_max_linear_accel_mps2: 20.0, cmd_max_angular_accel_radps2: 25.0}

then ``hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml --model kinematic
-o kin.yaml --initial start.yaml``, ``... --model dynamic --max-evaluations 10 -o dyn.yaml
--initial kin.yaml`` (or ``--initial`` config/jackal_real.yaml with the two limits added), and
this script on each output.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from loo_lines import print_leave_one_out

from hrbr_fuzzy_nav.calibration import fit
from hrbr_fuzzy_nav.calibration.runs import load_runs
from hrbr_fuzzy_nav.calibration.validate import VehicleParams, compare_run
from sim_jackal.dynamic.params import load_jackal_params
from sim_jackal.kinematic import KinematicJackal
from sim_jackal.vehicles import make_vehicle

RUNS = 'config/real_runs_course_c.yaml'
BUDGET = {'kinematic': 20, 'dynamic': 4}


def main() -> None:
    """Score a preset on course C and run its leave-one-run-out."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', choices=sorted(BUDGET), required=True)
    parser.add_argument('preset', type=Path)
    args = parser.parse_args()
    runs = load_runs(RUNS)
    if args.model == 'dynamic':
        params: VehicleParams = load_jackal_params(args.preset)
    else:
        vehicle = make_vehicle('kinematic', config_path=args.preset)
        assert isinstance(vehicle, KinematicJackal)  # noqa: S101 - make_vehicle's contract
        params = vehicle.params
    comparisons = [compare_run(run, params, label=args.model) for run in runs]
    r = fit.residual_vector(comparisons)
    print(
        json.dumps(
            {
                'preset': str(args.preset),
                'fixed': fit.fixed_values(params),
                'cost': round(0.5 * float(r @ r), 1),
                'rmse_ratio': {
                    c.run.name: round(c.simulated.score.rmse_m / c.run.score.rmse_m, 4)
                    for c in comparisons
                },
            }
        ),
        flush=True,
    )
    for result, prediction in fit.leave_one_out(
        runs,
        model=args.model,
        start=params,
        global_stage=False,
        max_evaluations=BUDGET[args.model],
    ):
        print_leave_one_out(result, prediction)


if __name__ == '__main__':
    main()
