"""Build a vehicle model by name: ``kinematic`` (fast) or ``dynamic`` (Pinocchio, PAPER.md §5)."""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from hrbr_fuzzy_nav.resources import config_dir
from sim_jackal.errors import SimConfigError

if TYPE_CHECKING:
    from sim_jackal.base import VehicleModel

__all__ = [
    'MODEL_NAMES',
    'check_config_model',
    'config_model',
    'default_config_path',
    'make_vehicle',
]

MODEL_NAMES: tuple[str, ...] = ('dynamic', 'kinematic')
_CONFIG_FILES = {'dynamic': 'jackal.yaml', 'kinematic': 'kinematic.yaml'}


def default_config_path(model: str) -> Path:
    """Return the shipped config file of ``model`` (``config/jackal.yaml``/``kinematic.yaml``)."""
    return config_dir() / _CONFIG_FILES[model]


def _load_kinematic(path: Path) -> object:
    try:
        data = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, UnicodeDecodeError) as err:
        msg = f'{path}: cannot read: {err}'
        raise SimConfigError(msg) from None
    except yaml.YAMLError as err:
        msg = f'{path}: not valid YAML: {err}'
        raise SimConfigError(msg) from None
    if data is None:
        msg = f'{path}: empty file (expected a mapping of parameter names to numbers)'
        raise SimConfigError(msg)
    if not isinstance(data, dict):
        msg = f'{path}: must be a mapping of parameter names to numbers'
        raise SimConfigError(msg)
    return data.get('kinematic', data)


_SHARED_KEYS = frozenset(
    {'delay_s', 'dt_s', 'cmd_max_linear_accel_mps2', 'cmd_max_angular_accel_radps2', 'calibration'}
)
"""Keys a kinematic and a dynamic config may both hold."""


def config_model(path: Path) -> str | None:
    """Say which model a vehicle config file is for, from its keys; None when it cannot say.

    A kinematic config or preset has a top-level ``kinematic`` mapping (or only kinematic
    keys); a dynamic one has :class:`~sim_jackal.dynamic.params.JackalParams` fields that the
    kinematic model does not have. An unreadable file gives None (its loader says why).
    """
    from sim_jackal.dynamic.params import JackalParams  # noqa: PLC0415 - keeps --help fast (the parsers load this module)
    from sim_jackal.kinematic import KinematicParams  # noqa: PLC0415 - keeps --help fast (the parsers load this module)

    try:
        data = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return None
    if not isinstance(data, dict):
        return None
    keys = {str(k) for k in data} - _SHARED_KEYS
    if 'kinematic' in keys:
        return 'kinematic'
    dynamic = {f.name for f in fields(JackalParams)} - {f.name for f in fields(KinematicParams)}
    kinematic = {f.name for f in fields(KinematicParams)} - {f.name for f in fields(JackalParams)}
    if keys & dynamic and not keys & kinematic:
        return 'dynamic'
    if keys & kinematic and not keys & dynamic:
        return 'kinematic'
    return None


def check_config_model(path: Path, model: str, *, advice: str | None = None) -> None:
    """Refuse a config of the other model, saying which it is and what to use.

    Args:
        path: the config file.
        model: the model it is given for.
        advice: what to do instead; default: use ``--model`` of the other model.

    Raises:
        SimConfigError: ``path`` is a config of the other model (issue 17 §6: a dynamic preset
            given with ``--model kinematic`` was refused as "unknown key 'calibration'").
    """
    found = config_model(path)
    if found is not None and found != model:
        example = default_config_path(model).name
        advice = advice or f'use --model {found} with it, or a {model} config'
        msg = (
            f'{path}: model: a {found} vehicle config, given for the {model} model; {advice} '
            f'(e.g. config/{example})'
        )
        raise SimConfigError(msg)


def make_vehicle(
    name: str,
    *,
    delay_s: float | None = None,
    dt_s: float | None = None,
    config_path: Path | str | None = None,
) -> VehicleModel:
    """Build the vehicle model ``name`` from its config file.

    Args:
        name: ``dynamic`` or ``kinematic``.
        delay_s: command delay [s]; the config file's ``delay_s`` if None.
        dt_s: internal integration step [s]; the config's if None.
        config_path: the config file; the shipped one if None.

    Raises:
        SimConfigError: an unknown model, a config of the other model
            (:func:`check_config_model`) or an invalid config (naming the file and field).
    """
    if name not in MODEL_NAMES:
        msg = f'model must be one of {", ".join(MODEL_NAMES)}, got {name!r}'
        raise SimConfigError(msg)
    path = Path(config_path) if config_path is not None else default_config_path(name)
    check_config_model(path, name)
    if name == 'kinematic':
        # The CLI's parsers import this module for MODEL_NAMES: --help loads no model.
        from sim_jackal.kinematic import KinematicJackal, KinematicParams  # noqa: PLC0415 - --help

        data = _load_kinematic(path)
        if not isinstance(data, dict):
            msg = f'{path}: kinematic: must be a mapping'
            raise SimConfigError(msg)
        params = KinematicParams.from_mapping(data, source=path)
        if delay_s is not None:
            params = replace(params, delay_s=delay_s)
        if dt_s is not None:
            params = replace(params, dt_s=dt_s)
        return KinematicJackal(params=params)
    from sim_jackal.dynamic.jackal import DynamicJackal  # noqa: PLC0415 - Pinocchio: heavy
    from sim_jackal.dynamic.params import load_jackal_params  # noqa: PLC0415 - --help path

    return DynamicJackal(load_jackal_params(path), delay_s=delay_s, dt_s=dt_s)
