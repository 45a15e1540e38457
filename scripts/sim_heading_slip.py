"""The heading the controller saw against the direction the odometry moved (docs/sim_to_real.md).

Not part of the package: the evidence for the dynamic preset's ``odometry_model: wheel_imu``.
The real runs log no orientation, but the law is a function of the pose, so the heading the
robot's controller was given can be solved for: at every distinct pose, the heading within
±0.4 rad of the direction of travel (the central difference of the neighbouring poses) for
which the shipped law, tracking the course pose by pose, gives the logged ω (0.01 rad grid).
Its offset β from the direction of travel is the sideways slip that the odometry contains.

For each real run of the manifest it prints, as JSON lines, the RMS residual of the replay
with β = 0 and the mean of β · sign(ω) over the poses where |ω| > 0.5 rad/s (a skidding body
slides outwards: β · sign(ω) > 0, by a few degrees). With ``--config FILE`` it also drives
each run's law on that dynamic model (closed loop, as ``sim validate``) and prints the same mean
for the model's reported pose and for its body (``DynamicJackal.ground_truth``), the first solved
exactly as for the robot (every second sample, about the robot's 0.074 m pose spacing), which
checks the method.

Example: ``.venv/bin/python scripts/sim_heading_slip.py --config config/jackal_real.yaml``.
"""

from __future__ import annotations

import argparse
import copy
from dataclasses import replace
import json
import math

import numpy as np

from hrbr_fuzzy_nav.calibration.runs import RealRun, load_runs
from hrbr_fuzzy_nav.control.registry import law_params, make_law
from hrbr_fuzzy_nav.evaluation.bag_reader import read_bag
from hrbr_fuzzy_nav.runner import run_law
from hrbr_fuzzy_nav.types import FloatArray, Pose2D
from sim_jackal.dynamic.jackal import DynamicJackal
from sim_jackal.dynamic.params import load_jackal_params

OFFSETS = np.linspace(-0.4, 0.4, 81)
TURN_RADPS = 0.5


def travel_direction(x_m: FloatArray, y_m: FloatArray) -> FloatArray:
    """Direction of travel at each pose: central differences of the neighbours [rad]."""
    direction: FloatArray = np.arctan2(np.gradient(y_m), np.gradient(x_m))
    return direction


def solve_heading_offset(
    run: RealRun, x_m: FloatArray, y_m: FloatArray, omega: FloatArray
) -> tuple[FloatArray, float]:
    """β per pose and the replay's RMS ω residual with β = 0 (module docstring)."""
    direction = travel_direction(x_m, y_m)
    params = law_params(run.law, speed_mps=run.speed_mps)
    plain = make_law(params)
    plain.reset(run.course.waypoints)
    replayed = np.array(
        [
            plain.step(Pose2D(float(x), float(y), float(h)), 0.0).angular_vel
            for x, y, h in zip(x_m, y_m, direction, strict=True)
        ]
    )
    law = make_law(params)
    law.reset(run.course.waypoints)
    beta = np.zeros(x_m.size)
    for i, (x, y, h) in enumerate(zip(x_m, y_m, direction, strict=True)):
        errors = []
        for offset in OFFSETS:
            trial = copy.deepcopy(law)
            w = trial.step(Pose2D(float(x), float(y), float(h + offset)), 0.0).angular_vel
            errors.append(abs(w - omega[i]))
        beta[i] = OFFSETS[int(np.argmin(errors))]
        law.step(Pose2D(float(x), float(y), float(h + beta[i])), 0.0)
    return beta, float(np.sqrt(np.mean((replayed - omega) ** 2)))


def outward(beta: FloatArray, omega: FloatArray) -> dict[str, float]:
    """Mean and RMS of β · sign(ω) where |ω| > :data:`TURN_RADPS` [rad]."""
    turn = np.abs(omega) > TURN_RADPS
    signed = beta[turn] * np.sign(omega[turn])
    return {
        'mean_beta_sign_omega_rad': round(float(np.mean(signed)), 4),
        'rms_beta_rad': round(float(np.sqrt(np.mean(beta[turn] ** 2))), 4),
        'turn_poses': int(turn.sum()),
    }


def real_run(run: RealRun) -> dict[str, object]:
    """β of a real run: its distinct poses and the ω logged with each."""
    bag = read_bag(run.entry.bag)
    if bag.commands is None:
        msg = f'{run.entry.bag}: no command topic'
        raise SystemExit(msg)
    traj = bag.trajectory
    x, y = traj.x_m, traj.y_m
    new = np.r_[True, (np.diff(x) != 0.0) | (np.diff(y) != 0.0)]
    index = np.searchsorted(bag.commands.t_s, traj.t_s[new], side='right') - 1
    omega = bag.commands.angular_vel[np.clip(index, 0, None)]
    beta, residual = solve_heading_offset(run, x[new], y[new], omega)
    return {'run': run.name, 'replay_rms_radps': round(residual, 4), **outward(beta, omega)}


def model_run(run: RealRun, config: str) -> dict[str, object]:
    """β of a dynamic model driving the run: reported pose (solved and exact) and body."""
    params = load_jackal_params(config)
    vehicle = DynamicJackal(params)
    body: list[tuple[float, float, float]] = []

    class Recorder:
        """The model, with its body pose kept after every step."""

        name = vehicle.name

        def reset(self, *, x_m: float, y_m: float, yaw_rad: float) -> object:
            state = vehicle.reset(x_m=x_m, y_m=y_m, yaw_rad=yaw_rad)
            truth = vehicle.ground_truth  # row k of the trace is the pose before step k
            body.append((truth.x_m, truth.y_m, truth.yaw_rad))
            return state

        def step(self, v: float, w: float, duration_s: float) -> object:
            state = vehicle.step(v, w, duration_s)
            truth = vehicle.ground_truth
            body.append((truth.x_m, truth.y_m, truth.yaw_rad))
            return state

        @property
        def state(self) -> object:
            return vehicle.state

    result = run_law(
        replace(run.course, start=run.start),
        law_params(run.law, speed_mps=run.speed_mps),
        Recorder(),  # type: ignore[arg-type]
    )
    x, y, yaw = (result.column(name)[::2] for name in ('x_m', 'y_m', 'yaw_rad'))
    omega = result.column('omega_cmd')[::2]
    reported = np.angle(np.exp(1j * (yaw - travel_direction(x, y))))
    solved, _ = solve_heading_offset(run, x, y, omega)
    bx, by, byaw = (np.array(column)[::2] for column in zip(*body, strict=True))
    n = min(bx.size, omega.size)
    truth = np.angle(np.exp(1j * (byaw[:n] - travel_direction(bx[:n], by[:n]))))
    return {
        'run': run.name,
        'config': config,
        'odometry_model': params.odometry_model,
        'reported': outward(reported, omega),
        'reported_solved': outward(solved, omega),
        'body': outward(truth, omega[:n]),
        'degrees_per_rad': round(180.0 / math.pi, 3),
    }


def main() -> None:
    """Print β on the real runs and, with ``--config``, on a dynamic model."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--runs', default='config/real_runs_course_c.yaml')
    parser.add_argument('--config', action='append', default=[], metavar='FILE')
    parser.add_argument('--no-real', action='store_true', help='only the models')
    args = parser.parse_args()
    runs = load_runs(args.runs)
    for run in runs:
        if not args.no_real:
            print(json.dumps(real_run(run)), flush=True)
        for config in args.config:
            print(json.dumps(model_run(run, config)), flush=True)


if __name__ == '__main__':
    main()
