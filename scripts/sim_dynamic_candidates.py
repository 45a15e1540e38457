"""A fourth free parameter for the dynamic fit (the investigation in docs/sim_to_real.md).

Not part of the package: it fits one physical parameter of the dynamic model besides
:data:`hrbr_fuzzy_nav.calibration.fit.DYNAMIC_PARAMETERS` (the fit's ``free``) and repeats, with
the shipped objective,

1. the preset's fit (``hrbr-nav sim calibrate --from-runs config/real_runs_course_c.yaml
   --model dynamic --max-evaluations 10 --initial config/kinematic_real.yaml``), printing
   its values ± 1σ, its cost ½‖r‖² and the predicted / real RMSE of both runs;
2. ``hrbr-nav sim report``'s leave-one-run-out protocol from that fit (no global stage,
   4 evaluations), printing the predicted / real RMSE of the run left out.

``--screen NAME=VALUE[,NAME=VALUE] …`` instead drives both runs once with the shipped preset
and those parameters changed (no fit), for a quick look at the direction a parameter pulls.
``--alone`` fits the three shipped parameters to each run alone (from the preset, 12
evaluations) and prints the fitted run's own predicted / real RMSE. ``--free none`` repeats
the preset's fit with its three parameters only. ``--control-rate HZ``
closes every loop (fit, screen, alone; ``--screen`` with no pair drives the preset as it is)
at HZ instead of 50 Hz, e.g. 20.3, the rate the real poses came at.

Example: ``.venv/bin/python scripts/sim_dynamic_candidates.py --free ground_friction_mu``.
Prints one JSON line per result.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
import json
from typing import TYPE_CHECKING

from loo_lines import print_leave_one_out

from hrbr_fuzzy_nav.calibration import fit
from hrbr_fuzzy_nav.calibration.runs import load_runs
from hrbr_fuzzy_nav.calibration.validate import compare_run
from sim_jackal.dynamic.params import load_jackal_params
from sim_jackal.kinematic import KinematicJackal
from sim_jackal.vehicles import make_vehicle

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.calibration.validate import Comparison

CANDIDATES = {
    p.name: p
    for p in (
        fit.FitParameter(
            'ground_friction_mu',
            0.4,
            1.2,
            '1',
            'tyre-ground Coulomb friction: lower slips more in turns (authors: 0.85; rubber on '
            'dry concrete 0.6-1.0)',
            0.02,
        ),
        fit.FitParameter(
            'pid_ki_nm_per_m',
            50.0,
            1000.0,
            'N',
            'wheel PID integral gain: lower is a slower wheel speed loop (authors: 500 N)',
            20.0,
        ),
        fit.FitParameter(
            'pid_kp_nm_per_mps',
            0.5,
            20.0,
            'N s',
            'wheel PID proportional gain: lower is a softer wheel speed loop (authors: 4 N s)',
            0.4,
        ),
        fit.FitParameter(
            'wheel_torque_limit_nm',
            2.0,
            15.0,
            'N m',
            'wheel torque limit: lower saturates the skid turn sooner (authors: 7 N m)',
            0.5,
        ),
    )
}
RUNS = 'config/real_runs_course_c.yaml'


def _ratios(comparisons: Sequence[Comparison]) -> dict[str, float]:
    return {
        c.run.name: round(c.simulated.score.rmse_m / c.run.score.rmse_m, 4) for c in comparisons
    }


def main() -> None:
    """Fit with one more free parameter, or screen fixed values."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--free', choices=[*sorted(CANDIDATES), 'none'])
    parser.add_argument('--screen', nargs='*', default=None, metavar='NAME=VALUE[,NAME=VALUE]')
    parser.add_argument('--alone', action='store_true')
    parser.add_argument('--control-rate', type=float, default=50.0, metavar='HZ')
    args = parser.parse_args()
    rate = args.control_rate
    runs = load_runs(RUNS)
    preset = load_jackal_params('config/jackal_real.yaml')
    if args.alone:
        for run in runs:
            alone = fit.fit_runs(
                [run],
                model='dynamic',
                start=preset,
                global_stage=False,
                max_evaluations=12,
                control_rate_hz=rate,
            )
            fitted = {v.parameter.name: round(v.value, 5) for v in alone.values}
            row = {'fitted_on': run.name, 'cost': round(alone.cost, 1), 'fitted': fitted}
            print(json.dumps({**row, 'rmse_ratio': _ratios(alone.comparisons)}), flush=True)
        return
    if args.screen is not None:
        for item in args.screen or ['']:
            changes = dict(pair.split('=') for pair in item.split(',') if pair)
            fixed = {name: float(value) for name, value in changes.items()}
            params = replace(preset, **fixed)  # type: ignore[arg-type]
            comparisons = [
                compare_run(run, params, label='screen', control_rate_hz=rate) for run in runs
            ]
            r = fit.residual_vector(comparisons)
            row = {'set': item, 'cost': round(0.5 * float(r @ r), 1)}
            print(json.dumps({**row, 'rmse_ratio': _ratios(comparisons)}), flush=True)
        return
    if args.free is None:
        parser.error('give --free NAME or --screen NAME=VALUE ...')
    free = None if args.free == 'none' else (*fit.DYNAMIC_PARAMETERS, CANDIDATES[args.free])
    kinematic = make_vehicle('kinematic', config_path='config/kinematic_real.yaml')
    assert isinstance(kinematic, KinematicJackal)  # noqa: S101
    joint = fit.fit_runs(
        runs,
        model='dynamic',
        start=kinematic.params,
        max_evaluations=10,
        free=free,
        control_rate_hz=rate,
    )
    values = {v.parameter.name: [round(v.value, 5), round(v.sigma, 5)] for v in joint.values}
    print(
        json.dumps(
            {
                'fitted_on': [run.name for run in runs],
                'fitted': values,
                'cost': round(joint.cost, 1),
                'rmse_ratio': _ratios(joint.comparisons),
            }
        ),
        flush=True,
    )
    for result, prediction in fit.leave_one_out(
        runs,
        model='dynamic',
        start=joint.params,
        global_stage=False,
        max_evaluations=4,
        free=free,
        control_rate_hz=rate,
    ):
        print_leave_one_out(result, prediction)


if __name__ == '__main__':
    main()
