"""Write a closed-loop fit as a vehicle preset file (``config/kinematic_real.yaml`` style).

The file is what :func:`sim_jackal.vehicles.make_vehicle` reads for the model (a
``kinematic:`` mapping, or every :class:`~sim_jackal.dynamic.params.JackalParams` field), plus
a ``calibration:`` mapping with the fit (runs, command, time base, fitted values ± 1σ, bounds,
residuals) that the loaders skip, and a comment header saying the same for a reader.
"""

from __future__ import annotations

from dataclasses import fields
import math
from typing import TYPE_CHECKING

import yaml

from hrbr_fuzzy_nav.calibration.fit import fixed_values
from sim_jackal.kinematic import KinematicParams

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.calibration.fit import ClosedLoopFit

__all__ = ['CALIBRATION_KEY', 'preset_text']

CALIBRATION_KEY = 'calibration'
"""The top-level key holding the fit's record; vehicle loaders ignore it."""


def _plain(value: object) -> object:
    """Tuples → lists and floats rounded to 6 digits, for yaml.safe_dump."""
    if isinstance(value, (tuple, list)):
        return [_plain(item) for item in value]
    if isinstance(value, float):
        return round(value, 6) if math.isfinite(value) else None
    return value


def preset_text(fit: ClosedLoopFit, *, command: str, runs: Sequence[str]) -> str:
    """The preset file's text for ``fit``.

    Args:
        fit: the closed-loop fit.
        command: the command line that produced it (for the header).
        runs: the bags fitted (for the header).

    Returns:
        YAML text.
    """
    header = [
        f'# {fit.model.capitalize()} Jackal calibrated to real runs (docs/sim_to_real.md).',
        f'# Produced by: {command}',
        '# Fitted (closed loop, in space: e(s) along the course and path length) to:',
        *(f'#   {run} ({kind})' for run, kind in zip(runs, fit.run_kinds, strict=True)),
        f'# Time base: {fit.time_base}.',
        '# Fitted values ± 1σ [bounds]:',
    ]
    for fitted in fit.values:
        p = fitted.parameter
        header.append(
            f'#   {p.name} = {fitted.value:.4f} ± {fitted.sigma:.4f} {p.unit} '
            f'[{p.lower:g}, {p.upper:g}]: {p.meaning}'
        )
    limits = fixed_values(fit.params)
    if any(limits.values()):
        header.append(
            '# Fixed, documented values (not fitted; from the start of the fit): the Jackal base '
            "controller's command acceleration limits,"
        )
        header.append('#   ' + ', '.join(f'{name} = {value:g}' for name, value in limits.items()))
        header.append(
            '#   (jackal/jackal jackal_control/config/control.yaml, jackal_velocity_controller: '
            'linear.x and angular.z max_acceleration)'
        )
    odometry = getattr(fit.params, 'odometry_model', None)
    if odometry == 'wheel_imu':
        header.append(
            '# Odometry (fixed, not fitted): odometry_model = wheel_imu: the pose is the Jackal '
            "EKF's, dead-reckoned along the IMU yaw"
        )
        header.append(
            "#   at the encoders' speed, no sideways slip (jackal/jackal "
            'jackal_control/config/robot_localization.yaml; docs/sim_to_real.md)'
        )
    elif odometry is not None:
        header.append(f'# Odometry (fixed, not fitted): odometry_model = {odometry}')
    header.append('# Residuals (RMS of e_sim(s) − e_real(s); path length sim/real − 1):')
    for name, res in fit.residuals().items():
        header.append(
            f'#   {name}: {res["profile_rms_m"]:.4f} m; {100.0 * res["path_length_error"]:+.3f} %'
        )
    for c in fit.comparisons:
        header.append(
            f'#   {c.run.name}: RMSE {c.simulated.score.rmse_m:.4f} vs real '
            f'{c.run.score.rmse_m:.4f} m, CCT {c.simulated.score.cct_s:.2f} vs real '
            f'{c.run.score.cct_s:.2f} s'
        )
    record = {
        CALIBRATION_KEY: {
            'command': command,
            'bags': list(runs),
            **fit.to_dict(),
        }
    }
    params = fit.params
    values: dict[str, object] = {}
    for item in fields(params):
        raw = getattr(params, item.name)
        values[item.name] = _plain(raw)
    body = {'kinematic': values} if isinstance(params, KinematicParams) else values
    dump = yaml.safe_dump(body, sort_keys=False, allow_unicode=True, default_flow_style=False)
    calibration = yaml.safe_dump(record, sort_keys=False, allow_unicode=True, width=99)
    return '\n'.join(header) + '\n' + dump + calibration
