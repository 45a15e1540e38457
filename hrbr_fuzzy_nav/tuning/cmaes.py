"""Seeded CMA-ES over a law's parameter vector (``cma``), locally or on a Dask cluster.

The loop is ask/tell: each generation's population is decoded to candidates (:mod:`.vector`),
every candidate is driven on every training course under every plant variant
(:mod:`.objective`), and the mean cost goes back to CMA-ES. ``budget`` counts closed-loop
course runs: the reference runs of the nominal controller (one per course and variant) and
``popsize × courses × variants`` per generation; the loop stops before a generation would
exceed it. The same seed gives the same result bit for bit: ``cma`` draws from its own seeded
generator, the runs are deterministic, and with ``--dask`` each course's batch is the same
batch as in the local run, only computed elsewhere.

``cma`` treats a seed of 0 as "draw a random seed", so the seed given here is passed on as
``seed + 1``.
"""

from __future__ import annotations

from concurrent.futures import Executor
from dataclasses import dataclass, field
import time
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem
from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.tuning.objective import (
    CostWeights,
    EvalTask,
    PlantVariant,
    RunMetrics,
    evaluate_task,
    run_costs,
)
from hrbr_fuzzy_nav.tuning.space import law_space

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    import cma

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.types import FloatArray
    from sim_jackal.dynamic.params import JackalParams
    from sim_jackal.kinematic import KinematicParams

__all__ = [
    'Generation',
    'TuneProblem',
    'TuneResult',
    'budget_message',
    'minimum_budget',
    'tune',
]


@dataclass(frozen=True)
class TuneProblem:
    """What to tune, on what, and how hard.

    Attributes:
        base: the starting law record (the law, its values, a starting fuzzy system); the
            tuned parameters move around it (:func:`~hrbr_fuzzy_nav.tuning.space.law_space`).
        courses: the training courses.
        model: ``kinematic`` or ``dynamic``.
        kinematic: the kinematic preset (model ``kinematic``).
        dynamic: the dynamic preset (model ``dynamic``).
        variants: the plant variants every candidate is evaluated on.
        tune_far_point: tune k too (the fuzzy law).
        weights: the cost weights.
        budget: closed-loop course runs allowed.
        seed: the seed (≥ 0).
        popsize: CMA-ES population size; cma's default 4 + 3 ln(d) if None.
        sigma0: CMA-ES initial step size in the [−1, 1] box.
    """

    base: LawParams
    courses: tuple[Course, ...]
    model: str = 'kinematic'
    kinematic: KinematicParams | None = None
    dynamic: JackalParams | None = None
    variants: tuple[PlantVariant, ...] = ()
    tune_far_point: bool = False
    weights: CostWeights = field(default_factory=CostWeights)
    budget: int = 2000
    seed: int = 0
    popsize: int | None = None
    sigma0: float = 0.3

    @property
    def law(self) -> str:
        """The law tuned."""
        return self.base.law


@dataclass(frozen=True)
class Generation:
    """One CMA-ES generation: runs used so far, the best cost so far, the population's costs."""

    runs: int
    best_cost: float
    median_cost: float
    min_cost: float


@dataclass(frozen=True)
class TuneResult:
    """The outcome of :func:`tune`.

    Attributes:
        x_best: the best vector evaluated.
        cost_best: its cost (the nominal controller's is ``cost_nominal``).
        cost_nominal: the cost of the nominal vector (x = 0) on the same runs.
        names: the coordinates' names.
        history: one entry per generation.
        runs: closed-loop course runs used.
        wall_time_s: wall-clock time [s].
        params: the tuned law record (the fuzzy law's system attached to ``fis_file``).
    """

    x_best: FloatArray
    cost_best: float
    cost_nominal: float
    names: tuple[str, ...]
    history: tuple[Generation, ...]
    runs: int
    wall_time_s: float
    params: LawParams

    @property
    def system(self) -> FuzzySystem | None:
        """The tuned fuzzy system of the fuzzy law, else None."""
        system = self.params.attachments.get('fis_file')
        return system if isinstance(system, FuzzySystem) else None


def _nominal(reference: RunMetrics) -> RunMetrics:
    """The nominal candidate's metrics (row 0 of the reference runs), one row per variant."""
    return RunMetrics(
        rmse_m=reference.rmse_m[0][None, :],
        max_error_m=reference.max_error_m[0][None, :],
        cct_s=reference.cct_s[0][None, :],
        completed=reference.completed[0][None, :],
        angular_accel=None
        if reference.angular_accel is None
        else reference.angular_accel[0][None, :],
    )


class _Evaluator:
    """Turns vectors into candidates and candidates into costs (module doc)."""

    def __init__(
        self,
        problem: TuneProblem,
        executor: Executor | None,
    ) -> None:
        self.problem = problem
        self.executor = executor
        self.space = law_space(problem.base, tune_far_point=problem.tune_far_point)
        if problem.model == 'kinematic':
            if problem.kinematic is None:
                msg = 'tune: the kinematic model needs a kinematic preset'
                raise ParamError(msg)
            base_k = problem.kinematic
            self.plants: tuple[KinematicParams, ...] | tuple[JackalParams, ...] = tuple(
                v.kinematic(base_k) for v in problem.variants
            )
        elif problem.model == 'dynamic':
            if problem.dynamic is None:
                msg = 'tune: the dynamic model needs a dynamic preset'
                raise ParamError(msg)
            base_d = problem.dynamic
            self.plants = tuple(v.dynamic(base_d) for v in problem.variants)
        else:
            msg = f'model must be kinematic or dynamic, got {problem.model!r}'
            raise ParamError(msg)
        self.runs = 0
        self.reference: list[RunMetrics] = []

    def candidate(self, x: FloatArray) -> LawParams:
        return self.space.decode(x)

    def metrics(self, candidates: Sequence[LawParams]) -> list[RunMetrics]:
        problem = self.problem
        tasks = [
            EvalTask(
                model=problem.model,
                course=course,
                candidates=tuple(candidates),
                plants=self.plants,
                abort_error_m=problem.weights.abort_error_m,
            )
            for course in problem.courses
        ]
        if self.executor is None:
            results = [evaluate_task(task) for task in tasks]
        else:
            results = list(self.executor.map(evaluate_task, tasks))
        self.runs += len(candidates) * len(problem.courses) * len(self.plants)
        return results

    def costs(self, vectors: Sequence[FloatArray]) -> FloatArray:
        candidates = [self.candidate(np.asarray(x)) for x in vectors]
        per_course = self.metrics(candidates)
        total = np.zeros(len(candidates))
        for metrics, reference in zip(per_course, self.reference, strict=True):
            ref = _nominal(reference)
            total += np.mean(run_costs(metrics, ref, self.problem.weights), axis=1)
        result: FloatArray = total / len(per_course)
        return result


def _strategy(problem: TuneProblem, x0: FloatArray) -> cma.CMAEvolutionStrategy:
    """The seeded CMA-ES of ``problem``, started at ``x0``."""
    import cma  # noqa: PLC0415 - heavy import

    options: dict[str, object] = {
        'bounds': [-1.0, 1.0],
        'seed': problem.seed + 1,
        'verbose': -9,
        'CMA_diagonal': False,
    }
    if problem.popsize is not None:
        options['popsize'] = problem.popsize
    return cma.CMAEvolutionStrategy(x0.tolist(), problem.sigma0, options)


def minimum_budget(problem: TuneProblem) -> int:
    """The smallest budget that runs one generation: the reference runs and one population.

    Both cost ``len(courses) × len(variants)`` runs per candidate; the population is
    ``popsize`` (cma's default 4 + 3 ln(d) if None).

    Raises:
        ParamError: a bad law or model (:func:`tune`).
    """
    evaluator = _Evaluator(problem, None)
    per_candidate = len(problem.courses) * len(evaluator.plants)
    popsize = int(_strategy(problem, evaluator.space.nominal()).popsize)
    return per_candidate * (1 + popsize)


def budget_message(problem: TuneProblem, lowest: int) -> str:
    """Say why ``problem.budget`` is below ``lowest`` (:func:`minimum_budget`), as the CLI does."""
    popsize = lowest // max(1, len(problem.courses) * len(problem.variants)) - 1
    return (
        f'--budget: must be >= {lowest} closed-loop runs for these options (the default '
        f"controller's reference runs and one CMA-ES generation of {popsize} candidates, each "
        f'driven on {len(problem.courses)} course(s) x {len(problem.variants)} plant '
        f'variant(s)), got {problem.budget}'
    )


def tune(
    problem: TuneProblem,
    *,
    executor: Executor | None = None,
    on_generation: Callable[[Generation], None] | None = None,
) -> TuneResult:
    """Minimise the objective of :mod:`.objective` with seeded CMA-ES (module doc).

    Args:
        problem: the problem.
        executor: runs the per-course batches (in this process if None; a Dask one:
            :func:`hrbr_fuzzy_nav.comparison.execute.dask_executor`).
        on_generation: called after each generation (progress output).

    Raises:
        ParamError: a bad law, model, budget or seed, or a budget too small for one generation.
    """
    if problem.seed < 0:
        msg = f'seed must be >= 0, got {problem.seed!r}'
        raise ParamError(msg)
    if not problem.courses:
        msg = 'tune: needs at least one training course'
        raise ParamError(msg)
    start = time.perf_counter()
    evaluator = _Evaluator(problem, executor)
    space = evaluator.space
    x0 = space.nominal()
    lowest = minimum_budget(problem)
    if problem.budget < lowest:
        raise ParamError(budget_message(problem, lowest))
    evaluator.reference = evaluator.metrics([evaluator.candidate(x0)])
    es = _strategy(problem, x0)
    per_candidate = len(problem.courses) * len(evaluator.plants)
    runs_per_generation = es.popsize * per_candidate
    # The nominal vector's cost, from the reference runs themselves (J of x = 0).
    reference_costs = np.zeros(1)
    for reference in evaluator.reference:
        reference_costs += np.mean(
            run_costs(reference, _nominal(reference), problem.weights), axis=1
        )
    nominal_cost = float(reference_costs[0]) / len(evaluator.reference)
    best_x = x0.copy()
    best_cost = nominal_cost
    history: list[Generation] = []
    while evaluator.runs + runs_per_generation <= problem.budget and not es.stop():
        vectors = [np.asarray(x, dtype=np.float64) for x in es.ask()]
        costs = evaluator.costs(vectors)
        es.tell(vectors, costs.tolist())
        winner = int(np.argmin(costs))
        if costs[winner] < best_cost:
            best_cost = float(costs[winner])
            best_x = vectors[winner].copy()
        generation = Generation(
            runs=evaluator.runs,
            best_cost=best_cost,
            median_cost=float(np.median(costs)),
            min_cost=float(np.min(costs)),
        )
        history.append(generation)
        if on_generation is not None:
            on_generation(generation)
    best = evaluator.candidate(best_x)
    return TuneResult(
        x_best=best_x,
        cost_best=best_cost,
        cost_nominal=nominal_cost,
        names=tuple(space.names),
        history=tuple(history),
        runs=evaluator.runs,
        wall_time_s=time.perf_counter() - start,
        params=best,
    )
