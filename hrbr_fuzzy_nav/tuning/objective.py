"""The tuning objective: the paper's metrics over training courses and plant variants (issue 11).

A candidate (one parameter vector) is driven on every training course under every plant
variant. Each run r on course c gives the paper's metrics (PAPER.md §7) and the run's cost

    J_r = RMSE_r / RMSE⁰_c + w_me · ME_r / ME⁰_c + w_cct · (CCT_r / CCT⁰_c − 1)
          + w_smooth · A_r / A⁰_c + penalty · [run not completed]

relative to the nominal controller on the nominal plant on that course (⁰), so that every
course weighs the same whatever its length or difficulty (A is the mean |dω/dt| of the
commands, the metrics module's ``mean_abs_angular_accel_radps2``: a smoothness term that keeps
the optimiser from buying RMSE with a chattering command); the candidate's cost is the mean of
J_r over its runs. RMSE is the primary term, max error and CCT are secondary (small weights);
a run that does not complete — or leaves the course by more than ``abort_error_m`` — costs
``penalty`` more than any completed run could.

Robustness: the plant variants bracket the preset's uncertainty, so the optimiser cannot
exploit one exact model. The default variants are a late, slow plant (delay + δ, speed × (1 −
ε)) and an early, fast one (delay − δ, speed × (1 + ε)), δ = 15 ms and ε = 5 % (the order of
the delay and speed differences between the paper's simulation, its robot and the calibrated
preset, issue 10).

The kinematic model evaluates a whole population in lock-step (:mod:`.batch`); the dynamic
model runs one by one (:func:`hrbr_fuzzy_nav.runner.run_course`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.tuning.batch import run_batch

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.dynamic.params import JackalParams
    from sim_jackal.kinematic import KinematicParams

__all__ = [
    'CostWeights',
    'EvalTask',
    'LawCandidate',
    'PlantVariant',
    'RunMetrics',
    'evaluate_dynamic',
    'evaluate_kinematic',
    'evaluate_task',
    'plant_variants',
    'run_costs',
]


@dataclass(frozen=True)
class CostWeights:
    """Weights of the cost terms (module doc).

    Attributes:
        max_error: w_me, weight of the relative max error.
        cct: w_cct, weight of the relative CCT excess.
        smoothness: w_smooth, weight of the relative mean |dω/dt|.
        penalty: added for a run that does not complete.
        abort_error_m: a run is stopped (not completed) beyond this |dist_err_line| [m].
    """

    max_error: float = 0.25
    cct: float = 1.0
    smoothness: float = 0.1
    penalty: float = 10.0
    abort_error_m: float = 3.0


@dataclass(frozen=True)
class PlantVariant:
    """One plant the candidates are evaluated on: a label and the delay / speed change.

    Attributes:
        label: e.g. ``late-slow``.
        delay_offset_s: added to the preset's delay [s].
        speed_factor: multiplies the preset's speed gain (kinematic) or command gain (dynamic).
    """

    label: str
    delay_offset_s: float
    speed_factor: float

    def kinematic(self, base: KinematicParams) -> KinematicParams:
        """Return the kinematic preset ``base`` changed by this variant."""
        return replace(
            base,
            delay_s=max(0.0, base.delay_s + self.delay_offset_s),
            speed_gain=base.speed_gain * self.speed_factor,
        )

    def dynamic(self, base: JackalParams) -> JackalParams:
        """Return the dynamic preset ``base`` changed by this variant."""
        return replace(
            base,
            delay_s=max(0.0, base.delay_s + self.delay_offset_s),
            cmd_linear_gain=base.cmd_linear_gain * self.speed_factor,
        )


def plant_variants(
    count: int = 2, *, delay_spread_s: float = 0.015, speed_spread: float = 0.05
) -> tuple[PlantVariant, ...]:
    """Return ``count`` plant variants around the preset (module doc).

    ``count`` 1: the preset itself; 2: late-slow and early-fast; 3: those and the preset.

    Raises:
        ParamError: ``count`` not 1, 2 or 3, or a negative spread.
    """
    if count not in (1, 2, 3):
        msg = f'variants must be 1, 2 or 3, got {count!r}'
        raise ParamError(msg)
    if delay_spread_s < 0.0 or not 0.0 <= speed_spread < 1.0:
        msg = f'spreads must be >= 0 (speed < 1), got {delay_spread_s!r}, {speed_spread!r}'
        raise ParamError(msg)
    nominal = PlantVariant('preset', 0.0, 1.0)
    late = PlantVariant('late-slow', delay_spread_s, 1.0 - speed_spread)
    early = PlantVariant('early-fast', -delay_spread_s, 1.0 + speed_spread)
    if count == 1:
        return (nominal,)
    if count == 2:
        return (late, early)
    return (nominal, late, early)


@dataclass(frozen=True)
class LawCandidate:
    """What one candidate changes in the law: a fuzzy system and k, or a lookahead distance."""

    system: FuzzySystem | None = None
    far_point_k: float = 0.95
    lookahead_distance: float = 0.5


@dataclass(frozen=True)
class RunMetrics:
    """The paper's metrics of runs, arrays of one shape (module doc)."""

    rmse_m: FloatArray
    max_error_m: FloatArray
    cct_s: FloatArray
    completed: np.ndarray[tuple[int, ...], np.dtype[np.bool_]]
    angular_accel: FloatArray | None = None


def run_costs(metrics: RunMetrics, reference: RunMetrics, weights: CostWeights) -> FloatArray:
    """Return J_r for each run (module doc); ``reference`` broadcasts against ``metrics``."""
    cost: FloatArray = (
        metrics.rmse_m / reference.rmse_m
        + weights.max_error * metrics.max_error_m / reference.max_error_m
        + weights.cct * (metrics.cct_s / reference.cct_s - 1.0)
        + weights.penalty * ~metrics.completed
    )
    if (
        weights.smoothness
        and metrics.angular_accel is not None
        and reference.angular_accel is not None
    ):
        cost = cost + weights.smoothness * metrics.angular_accel / reference.angular_accel
    return cost


def evaluate_kinematic(
    course: Course,
    law: str,
    candidates: Sequence[LawCandidate],
    plants: Sequence[KinematicParams],
    abort_error_m: float | None = None,
    *,
    control_rate_hz: float = 50.0,
) -> RunMetrics:
    """Run every candidate on every plant on ``course``, in one batch.

    Returns:
        Metrics of shape (candidates, plants).
    """
    rows = [(c, p) for c in candidates for p in plants]
    result = run_batch(
        course,
        law=law,
        plants=[p for _, p in rows],
        systems=[c.system for c, _ in rows if c.system is not None]
        if law == 'hrbr_fuzzy'
        else None,
        far_point_k=[c.far_point_k for c, _ in rows],
        lookahead_distance=[c.lookahead_distance for c, _ in rows],
        abort_error_m=abort_error_m,
        control_rate_hz=control_rate_hz,
    )
    shape = (len(candidates), len(plants))
    return RunMetrics(
        rmse_m=result.rmse_m.reshape(shape),
        max_error_m=result.max_error_m.reshape(shape),
        cct_s=result.cct_s.reshape(shape),
        completed=result.completed.reshape(shape),
        angular_accel=result.mean_abs_angular_accel_radps2.reshape(shape),
    )


def evaluate_dynamic(
    course: Course,
    law: str,
    candidates: Sequence[LawCandidate],
    plants: Sequence[JackalParams],
    *,
    control_rate_hz: float = 50.0,
) -> RunMetrics:
    """Run every candidate on every dynamic plant on ``course``, one run at a time.

    Returns:
        Metrics of shape (candidates, plants).
    """
    from hrbr_fuzzy_nav.control.laws import HrbrFuzzyLaw, PurePursuitLaw  # noqa: PLC0415
    from hrbr_fuzzy_nav.params import LawParams  # noqa: PLC0415
    from hrbr_fuzzy_nav.runner import run_course  # noqa: PLC0415
    from sim_jackal.dynamic.jackal import DynamicJackal  # noqa: PLC0415

    shape = (len(candidates), len(plants))
    rmse = np.zeros(shape)
    max_error = np.zeros(shape)
    cct = np.zeros(shape)
    completed = np.zeros(shape, dtype=bool)
    accel = np.zeros(shape)
    for i, candidate in enumerate(candidates):
        params = LawParams(
            linear_velocity=course.speed_mps,
            far_point_k=candidate.far_point_k,
            lookahead_distance=candidate.lookahead_distance,
        )
        for j, plant in enumerate(plants):
            tracker = (
                HrbrFuzzyLaw(params, fis=candidate.system)
                if law == 'hrbr_fuzzy'
                else PurePursuitLaw(params)
            )
            run = run_course(
                course,
                tracker,
                DynamicJackal(plant),
                speed_mps=course.speed_mps,
                max_angular_velocity=params.max_angular_velocity,
                far_point_k=params.far_point_k,
                control_rate_hz=control_rate_hz,
            )
            s = run.score
            rmse[i, j], max_error[i, j], cct[i, j] = s.rmse_m, s.max_error_m, s.cct_s
            completed[i, j] = s.completed
            accel[i, j] = s.mean_abs_angular_accel_radps2
    return RunMetrics(
        rmse_m=rmse, max_error_m=max_error, cct_s=cct, completed=completed, angular_accel=accel
    )


@dataclass(frozen=True)
class EvalTask:
    """One course's batch: every candidate under every plant variant (picklable for Dask)."""

    model: str
    course: Course
    law: str
    candidates: tuple[LawCandidate, ...]
    plants: tuple[KinematicParams, ...] | tuple[JackalParams, ...]
    abort_error_m: float | None = None


def evaluate_task(task: EvalTask) -> RunMetrics:
    """Run one :class:`EvalTask` (kinematic: one batch; dynamic: one run at a time)."""
    if task.model == 'kinematic':
        return evaluate_kinematic(
            task.course,
            task.law,
            task.candidates,
            task.plants,  # type: ignore[arg-type]
            task.abort_error_m,
        )
    return evaluate_dynamic(task.course, task.law, task.candidates, task.plants)  # type: ignore[arg-type]
