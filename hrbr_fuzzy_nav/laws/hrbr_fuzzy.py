"""``hrbr_fuzzy``: the HRBR fuzzy law of Dekhterman et al. (2024), PAPER.md §3.

The segment tracker's five error signals (PAPER.md §2) into the 40-rule hierarchical fuzzy
system (the authors' ``fuzzyControl.fis``, or any ``.fis`` of the same inputs named by
``fis_file``), ω saturated to ±max_angular_velocity, v the run's constant speed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.base import LawDefinition
from hrbr_fuzzy_nav.control.fuzzy import (
    CompiledFis,
    FuzzySystem,
    load_shipped_controller,
    read_fis,
)
from hrbr_fuzzy_nav.errors import FisError
from hrbr_fuzzy_nav.laws.tracked import STOP, TrackedLaw, saturate
from hrbr_fuzzy_nav.schema import ParamSpec
from hrbr_fuzzy_nav.types import Command

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.tuning.batch_laws import BatchFis, TrackedErrors
    from hrbr_fuzzy_nav.tuning.space import FisSpace
    from hrbr_fuzzy_nav.types import FloatArray, Pose2D

__all__ = ['LAW', 'SCHEMA', 'HrbrFuzzyLaw', 'fuzzy_system']

SCHEMA: tuple[ParamSpec, ...] = (
    ParamSpec(
        'fis_file',
        '',
        '.fis file of the fuzzy system; empty = the shipped controller (config/fuzzy)',
        path=True,
    ),
)
"""The fuzzy law's own parameter; its membership functions are tuned through the ``.fis``."""


def fuzzy_system(params: LawParams) -> FuzzySystem:
    """Return the fuzzy system of ``params``: attached, read from ``fis_file``, or shipped.

    Raises:
        FisError: ``fis_file`` cannot be read (the message names the file and line), or is
            not a 5-input, 1-output system.
    """
    attached = params.attachments.get('fis_file')
    if isinstance(attached, FuzzySystem):
        return attached
    path = params.text('fis_file')
    if not path:
        return load_shipped_controller()
    system = read_fis(path)
    if len(system.inputs) != 5 or len(system.outputs) != 1:  # the five signals, PAPER.md §3
        msg = (
            f'{path}: NumInputs/NumOutputs: the HRBR law needs 5 inputs and 1 output, got '
            f'{len(system.inputs)} and {len(system.outputs)}'
        )
        raise FisError(msg)
    return system


class HrbrFuzzyLaw(TrackedLaw):
    """The HRBR fuzzy law (PAPER.md §3) over the segment tracker's error signals.

    Args:
        params: the law's record (ω limit, far-point k, ``fis_file``).
        fis: the fuzzy system; :func:`fuzzy_system` of ``params`` if None.
    """

    name = 'hrbr_fuzzy'

    def __init__(self, params: LawParams, *, fis: FuzzySystem | None = None) -> None:
        super().__init__(params)
        self._fis = CompiledFis(fis if fis is not None else fuzzy_system(params))
        self._max_angular_velocity = params.max_angular_velocity
        self._linear_velocity = params.linear_velocity

    def step(
        self,
        pose: Pose2D,
        t_s: float,  # noqa: ARG002 - a time-invariant law
        twist: Command | None = None,  # noqa: ARG002 - it needs no measured twist
    ) -> Command:
        """Return (v, ω) for ``pose``: ω = sat(FIS(errors)), v = linear_velocity."""
        state = self._track(pose)
        raw, fired = (
            (0.0, ())
            if state.complete
            else self._fis.evaluate_with_fired(state.errors.as_fis_inputs())
        )
        angular_vel = saturate(raw, self._max_angular_velocity)
        self._diagnose(
            state,
            aim_point=(float(state.far_point[0]), float(state.far_point[1])),
            raw=raw,
            angular_vel=angular_vel,
            fired_rules=fired,
        )
        if state.complete:
            return STOP
        return Command(self._linear_velocity, angular_vel)


class _BatchHrbrFuzzy:
    """N fuzzy systems in lock-step (:class:`~hrbr_fuzzy_nav.tuning.batch_laws.BatchFis`)."""

    def __init__(self, fis: BatchFis, max_angular_velocity: float | FloatArray) -> None:
        self._fis = fis
        self._limit = max_angular_velocity

    def reset(self) -> None:
        """The fuzzy law keeps no state between steps."""

    def step(
        self,
        rx: FloatArray,  # noqa: ARG002 - the fuzzy law's inputs are the tracker's errors
        ry: FloatArray,  # noqa: ARG002 - idem
        yaw: FloatArray,  # noqa: ARG002 - idem
        errors: TrackedErrors,
    ) -> FloatArray:
        """Return sat(FIS(errors)) of every candidate [rad/s]."""
        raw = self._fis.evaluate(errors.fis_inputs())
        omega: FloatArray = np.maximum(-self._limit, np.minimum(self._limit, raw))
        return omega


def _batch(course: Course, candidates: Sequence[LawParams]) -> _BatchHrbrFuzzy:  # noqa: ARG001
    from hrbr_fuzzy_nav.tuning.batch_laws import BatchFis  # noqa: PLC0415 - tuning path only

    systems: dict[int, FuzzySystem] = {}
    by_file: dict[str, FuzzySystem] = {}
    for index, params in enumerate(candidates):
        attached = params.attachments.get('fis_file')
        if isinstance(attached, FuzzySystem):
            systems[index] = attached
        else:
            path = params.text('fis_file')
            if path not in by_file:
                by_file[path] = fuzzy_system(params)
            systems[index] = by_file[path]
    limits = np.array([p.max_angular_velocity for p in candidates])
    limit: float | FloatArray = float(limits[0]) if np.all(limits == limits[0]) else limits
    return _BatchHrbrFuzzy(BatchFis([systems[i] for i in range(len(candidates))]), limit)


def _space(base: LawParams, tune_far_point: bool) -> FisSpace:
    from hrbr_fuzzy_nav.tuning.space import FisSpace  # noqa: PLC0415 - tuning path only

    return FisSpace(base, tune_far_point=tune_far_point)


LAW = LawDefinition(
    name='hrbr_fuzzy',
    summary='HRBR fuzzy: 5 inputs, 40 rules (Dekhterman et al. 2024; PAPER.md §3)',
    schema=SCHEMA,
    build=HrbrFuzzyLaw,
    batch=_batch,
    space=_space,
    option_names={'fis_file': '--fis'},
)
"""The registry's entry (entry point ``hrbr_fuzzy``)."""
