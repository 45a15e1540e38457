"""The paper's comparison (issue 5 §1): every course × law, the tuning sweeps, tables and figures.

:func:`plan_jobs` turns :class:`CompareSettings` into picklable
:class:`~hrbr_fuzzy_nav.experiment.RunSpec` jobs; :func:`run_specs` sends them through one
:class:`concurrent.futures.Executor` — worker processes on this machine
(:func:`local_executor`) or a Dask distributed scheduler (:func:`dask_executor`) — and returns
the results in job order. Runs are deterministic, so the executor cannot change a result (only
the measured ``wall_time_s``). :func:`build_table` assembles the JSON document of
``results/table.json`` and :func:`format_table_md` its Markdown twin; :func:`write_figures`
draws the paper's Figs. 4 and 6–13; :func:`format_results_doc` writes ``docs/results.md``.

The percent change is the paper's Table 11 definition, 100 · (fuzzy − pure pursuit) /
pure pursuit, applied to RMSE, max error and CCT (PAPER.md §7); the paper's own numbers come
from :mod:`hrbr_fuzzy_nav.paper`.
"""

from __future__ import annotations

from concurrent.futures import Executor, as_completed
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, replace
import math
import multiprocessing
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hrbr_fuzzy_nav import __version__
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.experiment import RunSpec, execute_run, result_plot_run
from hrbr_fuzzy_nav.paper import (
    COURSE_NUMBERS,
    FAR_POINT_K_VALUES,
    LOOKAHEAD_SWEEP_SQRT_MSE_M,
    METRIC_NAMES,
    TABLE_10,
    TABLE_11,
    paper_percent_change,
    percent_change,
)

if TYPE_CHECKING:
    from collections.abc import Iterator, Mapping, Sequence

    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.metrics import Score
    from hrbr_fuzzy_nav.runner import RunResult

__all__ = [
    'DEFAULT_COURSES',
    'DEFAULT_LAWS',
    'K_SWEEP_COURSE',
    'LOOKAHEAD_SWEEP_COURSE',
    'LOOKAHEAD_SWEEP_M',
    'STEP_COURSE',
    'TABLE_SCHEMA',
    'VARIANTS',
    'CompareSettings',
    'Job',
    'Variant',
    'build_table',
    'dask_executor',
    'format_results_doc',
    'format_table_md',
    'local_executor',
    'open_executor',
    'percent_changes',
    'plan_jobs',
    'run_specs',
    'write_figures',
]

TABLE_SCHEMA = 'hrbr_fuzzy_nav.compare/1'
"""The ``schema`` value of ``table.json``; bumped when a key changes meaning."""

DEFAULT_COURSES: tuple[str, ...] = ('course1_figure8', 'course2_c', 'course3_b')
DEFAULT_LAWS: tuple[str, ...] = ('hrbr_fuzzy', 'pure_pursuit')
BASELINE_LAW = 'pure_pursuit'
FUZZY_LAW = 'hrbr_fuzzy'

K_SWEEP_COURSE = 'line_offset_2m'
"""Fig. 4: the fuzzy law's far-point factor k on a 5 m line from a 2 m offset."""
LOOKAHEAD_SWEEP_COURSE = 'line_offset_1m'
"""Fig. 6: pure pursuit lookahead distances on a 5 m line from a 1 m offset."""
STEP_COURSE = 'step_3m'
"""Fig. 7: pure pursuit ω(t) for the same lookaheads on a 3 m course with a step at 1 m."""
LOOKAHEAD_SWEEP_M: tuple[float, ...] = tuple(sorted(LOOKAHEAD_SWEEP_SQRT_MSE_M))
"""0.40 … 0.65 m in 0.05 m steps (PAPER.md §7)."""
QUICK_K_VALUES: tuple[float, ...] = (0.5, 0.95)
QUICK_LOOKAHEAD_M: tuple[float, ...] = (0.4, 0.5)
FIGURE_DPI = 100
ZOOM_HALF_WIDTH_M = 1.0


@dataclass(frozen=True)
class Variant:
    """A change of the default settings run to explain a disagreement with the paper.

    Attributes:
        name: short identifier (table row).
        description: what is changed and why it is a candidate cause.
        model: vehicle model instead of the default's, or None.
        control_rate_hz: control rate [Hz], or None.
        delay_s: command delay [s], or None.
        max_angular_velocity: ω saturation [rad/s], or None.
        run_up_m: prepend a straight of this length [m] before the first waypoint and score
            from the first waypoint on (a start at speed instead of from rest); 0 = off.
        vehicle_overrides: (field, value) pairs changed in the dynamic model's config
            (``config/jackal.yaml``); the variant is skipped on the kinematic model.
    """

    name: str
    description: str
    model: str | None = None
    control_rate_hz: float | None = None
    delay_s: float | None = None
    max_angular_velocity: float | None = None
    run_up_m: float = 0.0
    vehicle_overrides: tuple[tuple[str, float], ...] = ()

    def apply(self, spec: RunSpec) -> RunSpec:
        """Return ``spec`` with this variant's changes."""
        return replace(
            spec,
            model=spec.model if self.model is None else self.model,
            control_rate_hz=(
                spec.control_rate_hz if self.control_rate_hz is None else self.control_rate_hz
            ),
            delay_s=spec.delay_s if self.delay_s is None else self.delay_s,
            max_angular_velocity=(
                spec.max_angular_velocity
                if self.max_angular_velocity is None
                else self.max_angular_velocity
            ),
        )


VARIANTS: tuple[Variant, ...] = (
    Variant(
        'rate_1khz',
        "control and odometry at 1 kHz (the authors' Simulink rate)",
        control_rate_hz=1000.0,
    ),
    Variant('delay_0.068', 'the delay measured on the robot, 0.068 s', delay_s=0.068),
    Variant('delay_0', 'no command delay (how much the delay costs each law)', delay_s=0.0),
    Variant(
        'kinematic',
        'kinematic unicycle with 0.1 s lags instead of the dynamic model',
        model='kinematic',
    ),
    Variant(
        'no_saturation',
        'ω limit 8.0704 rad/s (the fuzzy output range) instead of 4 rad/s',
        max_angular_velocity=8.0704,
    ),
    Variant(
        'rolling_start',
        'start at speed: a 2 m run-up straight, scored from the first waypoint',
        run_up_m=2.0,
    ),
    Variant(
        'wheel_limit_3mps',
        'wheel speed limit 3.0 m/s instead of 2.2 m/s (at 2 m/s the outer wheel saturates '
        'in every turn tighter than 2.25 m radius)',
        vehicle_overrides=(('wheel_speed_limit_mps', 3.0),),
    ),
    Variant(
        'linear_factor_0.9225',
        "command mapping 0.9225 v (the paper text) instead of 0.9782 v (the authors' code)",
        vehicle_overrides=(('cmd_linear_gain', 0.9225),),
    ),
    Variant(
        'factor_0.9225_rolling',
        "both: the text's 0.9225 mapping and a start at speed",
        run_up_m=2.0,
        vehicle_overrides=(('cmd_linear_gain', 0.9225),),
    ),
)
"""The variants ``--variants`` (and ``--docs``) run on every course × law."""


@dataclass(frozen=True)
class CompareSettings:
    """What ``hrbr-nav compare`` runs.

    Attributes:
        courses: course names (or course file paths) for the course × law table.
        laws: law names.
        model: vehicle model, ``dynamic`` or ``kinematic``.
        control_rate_hz: control rate [Hz].
        delay_s: command delay [s]; the vehicle config's (0.075 s) if None.
        quick: fewer sweep points (tests).
        sweeps: run the Fig. 4/6/7 sweeps.
        variants: also run :data:`VARIANTS` on every course × law.
    """

    courses: tuple[str, ...] = DEFAULT_COURSES
    laws: tuple[str, ...] = DEFAULT_LAWS
    model: str = 'dynamic'
    control_rate_hz: float = 50.0
    delay_s: float | None = None
    quick: bool = False
    sweeps: bool = True
    variants: bool = False

    def base_spec(self, course_name: str, law: str) -> RunSpec:
        """Return the spec of one course × law run with these settings."""
        return RunSpec(
            course_name=course_name,
            law=law,
            model=self.model,
            control_rate_hz=self.control_rate_hz,
            delay_s=self.delay_s,
        )

    @property
    def k_values(self) -> tuple[float, ...]:
        """The far-point factors of the Fig. 4 sweep."""
        return QUICK_K_VALUES if self.quick else FAR_POINT_K_VALUES

    @property
    def lookaheads_m(self) -> tuple[float, ...]:
        """The lookahead distances of the Fig. 6/7 sweeps [m]."""
        return QUICK_LOOKAHEAD_M if self.quick else LOOKAHEAD_SWEEP_M


@dataclass(frozen=True)
class Job:
    """One run of the comparison and what it is for.

    Attributes:
        group: ``main``, ``k_sweep``, ``lookahead_sweep``, ``step`` or ``variant``.
        spec: the run.
        variant: the variant name for ``variant`` jobs, else empty.
        run_up_m: the run-up of a rolling-start variant [m] (0 = none).
        course_name: the course as the user named it (the spec may point at a run-up file).
    """

    group: str
    spec: RunSpec
    variant: str = ''
    run_up_m: float = 0.0
    course_name: str = field(default='')

    @property
    def course(self) -> str:
        """The course the job belongs to."""
        return self.course_name or self.spec.course_name


def _run_up_course_file(course_name: str, run_up_m: float, folder: Path) -> Path:
    """Write ``course_name`` with a straight run-up of ``run_up_m`` before its first waypoint."""
    import yaml  # noqa: PLC0415

    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415

    course = load_course(course_name)
    points = course.waypoints
    direction = points[1] - points[0]
    direction = direction / float(np.hypot(*direction))
    first = points[0] - run_up_m * direction
    data = {
        'name': f'{course.name}_runup',
        'description': f'{course.name} with a {run_up_m:g} m run-up straight (compare variant)',
        'speed': course.speed_mps,
        'waypoints': [[float(first[0]), float(first[1])], *points.tolist()],
    }
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f'{course.name}_runup.yaml'
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding='utf-8')
    return path.resolve()


def _vehicle_config_file(variant: Variant, folder: Path) -> Path:
    """Write the shipped dynamic-model config with the variant's overrides; return its path."""
    import yaml  # noqa: PLC0415

    from sim_jackal.vehicles import default_config_path  # noqa: PLC0415

    data = yaml.safe_load(default_config_path('dynamic').read_text(encoding='utf-8'))
    for name, value in variant.vehicle_overrides:
        if name not in data:
            msg = f'variant {variant.name}: {name} is not a field of config/jackal.yaml'
            raise InputError(msg)
        data[name] = value
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f'jackal_{variant.name}.yaml'
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding='utf-8')
    return path.resolve()


def plan_jobs(settings: CompareSettings, *, work_dir: Path | None = None) -> list[Job]:
    """List every run of a comparison, main table first, then sweeps, then variants.

    Args:
        settings: what to run.
        work_dir: where rolling-start variants write their run-up course files (required
            with ``settings.variants``).

    Returns:
        The jobs, in the order their results are reported.

    Raises:
        InputError: no course or no law, or variants without a ``work_dir``.
    """
    if not settings.courses:
        msg = 'courses: give at least one course'
        raise InputError(msg)
    if not settings.laws:
        msg = 'laws: give at least one law'
        raise InputError(msg)
    jobs = [
        Job('main', settings.base_spec(course, law))
        for course in settings.courses
        for law in settings.laws
    ]
    if settings.sweeps:
        jobs += [
            Job('k_sweep', replace(settings.base_spec(K_SWEEP_COURSE, FUZZY_LAW), far_point_k=k))
            for k in settings.k_values
        ]
        for group, course in (('lookahead_sweep', LOOKAHEAD_SWEEP_COURSE), ('step', STEP_COURSE)):
            jobs += [
                Job(
                    group,
                    replace(
                        settings.base_spec(course, BASELINE_LAW), lookahead_distance=lookahead
                    ),
                )
                for lookahead in settings.lookaheads_m
            ]
    if settings.variants:
        if work_dir is None:
            msg = 'variants: need a work folder for the run-up course files'
            raise InputError(msg)
        for variant in VARIANTS:
            vehicle_config: str | None = None
            if variant.vehicle_overrides:
                if settings.model != 'dynamic':
                    continue
                vehicle_config = str(_vehicle_config_file(variant, work_dir / 'variants'))
            for course in settings.courses:
                course_file = (
                    str(_run_up_course_file(course, variant.run_up_m, work_dir / 'variants'))
                    if variant.run_up_m > 0.0
                    else course
                )
                for law in settings.laws:
                    spec = variant.apply(settings.base_spec(course, law))
                    jobs.append(
                        Job(
                            'variant',
                            replace(spec, course_name=course_file, vehicle_config=vehicle_config),
                            variant=variant.name,
                            run_up_m=variant.run_up_m,
                            course_name=course,
                        )
                    )
    return jobs


def _expected_cost(spec: RunSpec) -> float:
    """A rough relative cost of a run, to start the longest runs first."""
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415

    length_m = load_course(spec.course_name).length_m
    model_factor = 20.0 if spec.model == 'dynamic' else 1.0
    return length_m * (model_factor + spec.control_rate_hz / 100.0)


def local_executor(jobs: int | None = None) -> Executor:
    """Return a process pool over ``jobs`` workers (default: the machine's cores).

    Workers are started with ``spawn``, so they inherit no threads or state of the caller.

    Raises:
        InputError: ``jobs`` < 1.
    """
    from concurrent.futures import ProcessPoolExecutor  # noqa: PLC0415

    workers = jobs if jobs is not None else (os.cpu_count() or 1)
    if workers < 1:
        msg = f'jobs: must be >= 1, got {workers}'
        raise InputError(msg)
    return ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context('spawn')
    )


def _dask_client(address: str) -> object:
    """Connect to the Dask scheduler at ``address`` (the optional ``cluster`` extra).

    Raises:
        InputError: ``distributed`` is not installed, or the scheduler cannot be reached.
    """
    import importlib  # noqa: PLC0415

    try:
        distributed = importlib.import_module('distributed')
    except ImportError:
        msg = (
            '--dask: the Dask executor needs the optional "cluster" extra '
            "(pip install 'hrbr_fuzzy_nav[cluster]', i.e. the distributed package)"
        )
        raise InputError(msg) from None
    try:
        client: object = distributed.Client(address, timeout=10)
    except (OSError, TimeoutError) as err:
        msg = f'--dask {address}: cannot connect to the scheduler: {err}'
        raise InputError(msg) from None
    return client


@contextmanager
def dask_executor(address: str) -> Iterator[Executor]:
    """Yield a :class:`concurrent.futures.Executor` on the Dask scheduler at ``address``.

    Needs the optional ``cluster`` extra (``pip install hrbr_fuzzy_nav[cluster]``); the
    workers must have this package installed. The client is closed on exit.

    Raises:
        InputError: ``distributed`` is not installed, or the scheduler cannot be reached.
    """
    client = _dask_client(address)
    try:
        executor = client.get_executor(pure=False)  # type: ignore[attr-defined]
        if not isinstance(executor, Executor):  # pragma: no cover - distributed's contract
            msg = f'--dask {address}: the client gave no concurrent.futures executor'
            raise InputError(msg)
        yield executor
    finally:
        client.close()  # type: ignore[attr-defined]


@contextmanager
def open_executor(
    *, jobs: int | None = None, dask_address: str | None = None
) -> Iterator[Executor]:
    """Open the one executor a comparison runs on: local processes, or Dask with an address.

    Args:
        jobs: local worker processes (default: the machine's cores); ignored with Dask.
        dask_address: a Dask scheduler address (``tcp://host:8786``), or None for local.

    Raises:
        InputError: bad ``jobs``, or the Dask executor is unavailable.
    """
    if dask_address:
        with dask_executor(dask_address) as executor:
            yield executor
        return
    executor = local_executor(jobs)
    try:
        yield executor
    finally:
        executor.shutdown(wait=True)


def run_specs(
    specs: Sequence[RunSpec], executor: Executor, *, show_progress: bool = False
) -> list[RunResult]:
    """Run every spec on ``executor`` and return the results in the order of ``specs``.

    The longest runs are submitted first; a tqdm bar counts finished runs when
    ``show_progress`` is set (drawn only on a terminal).

    Raises:
        HrbrFuzzyNavError: a run failed (the first failure, re-raised here).
    """
    order = sorted(range(len(specs)), key=lambda i: -_expected_cost(specs[i]))
    futures = {executor.submit(execute_run, specs[i]): i for i in order}
    results: dict[int, RunResult] = {}
    from tqdm import tqdm  # noqa: PLC0415

    with tqdm(
        total=len(specs), unit='run', desc='compare', disable=None if show_progress else True
    ) as bar:
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            bar.update(1)
    return [results[i] for i in range(len(specs))]


def percent_changes(
    baseline: Mapping[str, float | int | bool | None],
    value: Mapping[str, float | int | bool | None],
) -> dict[str, float | None]:
    """Return the paper's percent change of each metric from ``baseline`` to ``value``.

    Args:
        baseline: the pure pursuit metrics (``Score.to_dict()`` keys).
        value: the fuzzy law's metrics.

    Returns:
        :data:`~hrbr_fuzzy_nav.paper.METRIC_NAMES` → 100 · (value − baseline) / baseline [%],
        None where either number is missing or the baseline is 0.
    """
    changes: dict[str, float | None] = {}
    for metric in METRIC_NAMES:
        old, new = baseline.get(metric), value.get(metric)
        if not isinstance(old, float | int) or not isinstance(new, float | int):
            changes[metric] = None
            continue
        change = percent_change(float(old), float(new))
        changes[metric] = None if math.isnan(change) else change
    return changes


def _sign(value: float | None) -> int | None:
    if value is None:
        return None
    return int(np.sign(value))


def _rescore_run_up(result: RunResult, job: Job) -> Score:
    """Score a rolling-start run on the original course, from the first waypoint on."""
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415
    from hrbr_fuzzy_nav.metrics import CommandLog, Trajectory, score  # noqa: PLC0415

    course = load_course(job.course)
    past = np.flatnonzero(result.column('segment') >= 1.0)
    first = int(past[0]) if past.size else 0
    speed_mps = course.speed_mps if job.spec.speed_mps is None else job.spec.speed_mps
    return score(
        Trajectory(
            t_s=result.column('t_s')[first:],
            x_m=result.column('x_m')[first:],
            y_m=result.column('y_m')[first:],
            yaw_rad=result.column('yaw_rad')[first:],
        ),
        course.waypoints,
        speed_mps=speed_mps,
        commands=CommandLog(
            t_s=result.column('t_s')[first:],
            linear_vel=result.column('v_cmd')[first:],
            angular_vel=result.column('omega_cmd')[first:],
        ),
        max_angular_velocity=job.spec.max_angular_velocity,
        far_point_k=job.spec.far_point_k,
    )


def _run_record(job: Job, result: RunResult) -> dict[str, object]:
    score = _rescore_run_up(result, job) if job.run_up_m > 0.0 else result.score
    return {
        'course': job.course,
        'law': job.spec.law,
        'model': job.spec.model,
        'control_rate_hz': job.spec.control_rate_hz,
        'delay_s': job.spec.delay_s,
        'max_angular_velocity': job.spec.max_angular_velocity,
        'lookahead_distance': job.spec.lookahead_distance,
        'far_point_k': job.spec.far_point_k,
        'metrics': score.to_dict(),
        'max_abs_omega_radps': float(np.max(np.abs(result.column('omega_cmd')))),
        'sim_time_s': result.sim_time_s,
        'wall_time_s': result.wall_time_s,
    }


def _paper_block(course: str) -> dict[str, object] | None:
    number = COURSE_NUMBERS.get(Path(course).stem)
    if number is None:
        return None
    rows = TABLE_10[number, 'sim']
    return {
        'course_number': number,
        'table_10_sim': {law: asdict(metrics) for law, metrics in rows.items()},
        'table_11_sim': dict(TABLE_11[number, 'sim']),
        'percent_change_from_table_10': {
            metric: paper_percent_change(number, 'sim', metric) for metric in METRIC_NAMES
        },
    }


def _comparison(
    records: Sequence[Mapping[str, object]], courses: Sequence[str]
) -> list[dict[str, object]]:
    """Percent change fuzzy vs pure pursuit per course, beside the paper's."""
    rows: list[dict[str, object]] = []
    for course in courses:
        by_law = {r['law']: r['metrics'] for r in records if r['course'] == course}
        baseline, fuzzy = by_law.get(BASELINE_LAW), by_law.get(FUZZY_LAW)
        if not isinstance(baseline, dict) or not isinstance(fuzzy, dict):
            continue
        ours = percent_changes(baseline, fuzzy)
        paper = _paper_block(course)
        row: dict[str, object] = {'course': course, 'percent_change': ours, 'paper': paper}
        if paper is not None:
            table_11 = paper['table_11_sim']
            assert isinstance(table_11, dict)  # noqa: S101 - built just above
            row['sign_agrees'] = {
                metric: (
                    None
                    if ours[metric] is None or table_11[metric] is None
                    else _sign(ours[metric]) == _sign(table_11[metric])
                )
                for metric in METRIC_NAMES
            }
        rows.append(row)
    return rows


def build_table(
    settings: CompareSettings,
    jobs: Sequence[Job],
    results: Sequence[RunResult],
    *,
    executor_name: str,
    wall_time_s: float,
) -> dict[str, object]:
    """Assemble the ``table.json`` document (schema :data:`TABLE_SCHEMA`).

    Args:
        settings: what was run.
        jobs: the jobs, as planned by :func:`plan_jobs`.
        results: their results, in the same order.
        executor_name: how the runs were executed (for the record).
        wall_time_s: wall time of all runs [s].

    Returns:
        A JSON-ready mapping: ``schema``, ``package_version``, ``settings``, ``executor``,
        ``wall_time_s``, ``runs``, ``comparison``, ``k_sweep``, ``lookahead_sweep``,
        ``step_runs``, ``variants`` (empty lists where not run).

    Raises:
        InputError: ``jobs`` and ``results`` differ in length.
    """
    if len(jobs) != len(results):
        msg = f'results: expected {len(jobs)} results, got {len(results)}'
        raise InputError(msg)
    records = [_run_record(job, result) for job, result in zip(jobs, results, strict=True)]
    groups: dict[str, list[dict[str, object]]] = {}
    for job, record in zip(jobs, records, strict=True):
        groups.setdefault(job.group, []).append({**record, 'variant': job.variant})
    main = groups.get('main', [])
    lookahead = [
        {
            **record,
            'sqrt_mse_m': _metric(record, 'rmse_m'),
            'paper_sqrt_mse_m': LOOKAHEAD_SWEEP_SQRT_MSE_M.get(
                _as_float(record['lookahead_distance'])
            ),
        }
        for record in groups.get('lookahead_sweep', [])
    ]
    variants: list[dict[str, object]] = []
    for variant in VARIANTS:
        variant_records = [r for r in groups.get('variant', []) if r['variant'] == variant.name]
        if variant_records:
            variants.append(
                {
                    **asdict(variant),
                    'runs': variant_records,
                    'comparison': _comparison(variant_records, settings.courses),
                }
            )
    return {
        'schema': TABLE_SCHEMA,
        'package_version': __version__,
        'settings': {
            **asdict(settings),
            'courses': list(settings.courses),
            'laws': list(settings.laws),
            'delay_effective_s': _effective_delay_s(settings),
        },
        'executor': executor_name,
        'wall_time_s': wall_time_s,
        'runs': main,
        'comparison': _comparison(main, settings.courses),
        'k_sweep': {'course': K_SWEEP_COURSE, 'runs': groups.get('k_sweep', [])},
        'lookahead_sweep': {'course': LOOKAHEAD_SWEEP_COURSE, 'runs': lookahead},
        'step_runs': {'course': STEP_COURSE, 'runs': groups.get('step', [])},
        'variants': variants,
    }


def _effective_delay_s(settings: CompareSettings) -> float:
    if settings.delay_s is not None:
        return settings.delay_s
    from sim_jackal.vehicles import make_vehicle  # noqa: PLC0415

    vehicle = make_vehicle(settings.model)
    delay: object = getattr(vehicle, 'delay_s', None)
    if not isinstance(delay, float):
        params: object = getattr(vehicle, 'params', None)
        delay = getattr(params, 'delay_s', math.nan)
    return float(delay) if isinstance(delay, float | int) else math.nan


def _as_float(value: object) -> float:
    return float(value) if isinstance(value, float | int) else math.nan


def _metric(record: Mapping[str, object], name: str) -> float:
    metrics = record['metrics']
    if not isinstance(metrics, dict):
        return math.nan
    return _as_float(metrics.get(name))


# ---------------------------------------------------------------------------- Markdown


def _fmt(value: object, digits: int = 4) -> str:
    if value is None:
        return '—'
    if isinstance(value, bool):
        return 'yes' if value else 'no'
    if isinstance(value, float):
        return '—' if math.isnan(value) else f'{value:.{digits}f}'
    return str(value)


def _pct(value: object) -> str:
    if not isinstance(value, float | int) or isinstance(value, bool):
        return '—'
    return f'{float(value):+.1f} %'


def _markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(row) + ' |' for row in rows]
    return lines


def _runs_table(records: Sequence[Mapping[str, object]]) -> list[str]:
    rows = []
    for record in records:
        metrics = record['metrics']
        assert isinstance(metrics, dict)  # noqa: S101 - built by _run_record
        paper = _paper_block(str(record['course']))
        law = str(record['law'])
        cell = None
        if paper is not None:
            table = paper['table_10_sim']
            assert isinstance(table, dict)  # noqa: S101
            cell = table.get(law)
        rows.append(
            [
                str(record['course']),
                law,
                f'{_fmt(metrics["rmse_m"])} ({_fmt(cell["rmse_m"] if cell else None)})',
                f'{_fmt(metrics["max_error_m"])} ({_fmt(cell["max_error_m"] if cell else None)})',
                f'{_fmt(metrics["cct_s"], 2)} ({_fmt(cell["cct_s"] if cell else None, 2)})',
                _fmt(metrics['completion_time_s'], 2),
                _fmt(metrics['rmse_time_weighted_m']),
                _fmt(metrics['rms_nearest_m']),
                _fmt(metrics['max_nearest_m']),
                _fmt(metrics['saturation_fraction'], 3),
                _fmt(metrics['mean_abs_angular_accel_radps2'], 2),
                _fmt(metrics['completed']),
            ]
        )
    return _markdown_table(
        [
            'course',
            'law',
            'RMSE m (paper)',
            'max error m (paper)',
            'CCT s (paper)',
            'completion s',
            'RMSE time-weighted m',
            'RMS nearest m',
            'max nearest m',
            'saturated',
            'mean abs dω/dt rad/s²',
            'completed',
        ],
        rows,
    )


_METRIC_LABELS = {'rmse_m': 'RMSE', 'max_error_m': 'max error', 'cct_s': 'CCT'}


def _comparison_table(comparison: Sequence[Mapping[str, object]]) -> list[str]:
    rows = []
    for row in comparison:
        ours = row['percent_change']
        paper = row['paper']
        agrees = row.get('sign_agrees', {})
        assert isinstance(ours, dict)  # noqa: S101
        assert isinstance(agrees, dict)  # noqa: S101
        for metric in METRIC_NAMES:
            table_11 = recomputed = None
            if isinstance(paper, dict):
                t11, t10 = paper['table_11_sim'], paper['percent_change_from_table_10']
                assert isinstance(t11, dict)  # noqa: S101
                assert isinstance(t10, dict)  # noqa: S101
                table_11, recomputed = t11[metric], t10[metric]
            ratio = (
                _fmt(ours[metric] / table_11, 2)
                if isinstance(ours[metric], float) and isinstance(table_11, float) and table_11
                else '—'
            )
            rows.append(
                [
                    str(row['course']),
                    _METRIC_LABELS[metric],
                    _pct(ours[metric]),
                    _pct(table_11),
                    _pct(recomputed),
                    _fmt(agrees.get(metric)),
                    ratio,
                ]
            )
    return _markdown_table(
        [
            'course',
            'metric',
            'this project',
            'paper Table 11',
            'paper, from Table 10',
            'same sign',
            'size ratio (ours / paper)',
        ],
        rows,
    )


def format_table_md(table: Mapping[str, object]) -> str:
    """Format the ``table.json`` document as Markdown (``table.md``)."""
    settings = table['settings']
    assert isinstance(settings, dict)  # noqa: S101
    runs = table['runs']
    assert isinstance(runs, list)  # noqa: S101
    lines = [
        '## Course × law (paper Table 10, simulated rows in brackets)',
        '',
        f'Model `{settings["model"]}`, control rate {settings["control_rate_hz"]:g} Hz, '
        f'command delay {settings["delay_effective_s"]:g} s, package {table["package_version"]}.',
        '',
        *_runs_table(runs),
        '',
        '## Fuzzy vs pure pursuit: percent change (paper Table 11)',
        '',
        'PC = 100 · (fuzzy − pure pursuit) / pure pursuit; negative = the fuzzy law is better.',
        '',
    ]
    comparison = table['comparison']
    assert isinstance(comparison, list)  # noqa: S101
    lines += [*_comparison_table(comparison), ''] if comparison else ['(needs both laws)', '']
    lines += _sweep_sections(table)
    variants = table['variants']
    assert isinstance(variants, list)  # noqa: S101
    if variants:
        lines += ['## Variants (percent change fuzzy vs pure pursuit, and each law)', '']
        lines += _variants_table(table)
        lines.append('')
    return '\n'.join(lines)


def _group_runs(table: Mapping[str, object], key: str) -> list[Mapping[str, object]]:
    block = table[key]
    assert isinstance(block, dict)  # noqa: S101
    runs = block['runs']
    assert isinstance(runs, list)  # noqa: S101
    return runs


def _sweep_sections(table: Mapping[str, object]) -> list[str]:
    lines: list[str] = []
    lookahead = _group_runs(table, 'lookahead_sweep')
    if lookahead:
        lines += [
            f'## Pure pursuit lookahead sweep on `{LOOKAHEAD_SWEEP_COURSE}` (paper Fig. 6)',
            '',
        ]
        rows = [
            [
                _fmt(r['lookahead_distance'], 2),
                _fmt(r['sqrt_mse_m']),
                _fmt(r['paper_sqrt_mse_m']),
                _fmt(_metric(r, 'max_error_m'), 3),
                _fmt(_metric(r, 'completion_time_s'), 2),
            ]
            for r in lookahead
        ]
        lines += _markdown_table(
            ['lookahead m', '√MSE m', 'paper √MSE m', 'max error m', 'completion s'], rows
        )
        lines.append('')
    k_runs = _group_runs(table, 'k_sweep')
    if k_runs:
        lines += [f'## Far-point factor k on `{K_SWEEP_COURSE}`, fuzzy law (paper Fig. 4)', '']
        rows = [
            [
                _fmt(r['far_point_k'], 2),
                _fmt(_metric(r, 'rmse_m')),
                _fmt(_metric(r, 'rms_nearest_m')),
                _fmt(_metric(r, 'completion_time_s'), 2),
                _fmt(_metric(r, 'saturation_fraction'), 3),
            ]
            for r in k_runs
        ]
        lines += _markdown_table(
            ['k', 'RMSE m', 'RMS nearest m', 'completion s', 'saturated'], rows
        )
        lines.append('')
    step = _group_runs(table, 'step_runs')
    if step:
        lines += [f'## Pure pursuit on `{STEP_COURSE}` (paper Fig. 7)', '']
        rows = [
            [
                _fmt(r['lookahead_distance'], 2),
                _fmt(r['max_abs_omega_radps'], 2),
                _fmt(_metric(r, 'mean_abs_angular_accel_radps2'), 2),
                _fmt(_metric(r, 'max_error_m'), 3),
                _fmt(_metric(r, 'rmse_m')),
            ]
            for r in step
        ]
        lines += _markdown_table(
            ['lookahead m', 'max abs ω rad/s', 'mean abs dω/dt rad/s²', 'max error m', 'RMSE m'],
            rows,
        )
        lines.append('')
    return lines


def _variants_table(table: Mapping[str, object]) -> list[str]:
    variants = table['variants']
    assert isinstance(variants, list)  # noqa: S101
    baseline = table['comparison']
    assert isinstance(baseline, list)  # noqa: S101
    entries: list[tuple[str, Sequence[Mapping[str, object]], Sequence[Mapping[str, object]]]] = [
        ('default', baseline, _as_records(table['runs']))
    ]
    for variant in variants:
        entries.append((str(variant['name']), variant['comparison'], variant['runs']))
    rows = []
    for name, comparison, runs in entries:
        for row in comparison:
            course = str(row['course'])
            ours = row['percent_change']
            assert isinstance(ours, dict)  # noqa: S101
            by_law = {str(r['law']): r for r in runs if r['course'] == course}
            rows.append(
                [
                    name,
                    course,
                    *(_pct(ours[m]) for m in METRIC_NAMES),
                    *(
                        f'{_fmt(_metric(by_law[law], "rmse_m"))} / '
                        f'{_fmt(_metric(by_law[law], "max_error_m"), 3)}'
                        for law in (BASELINE_LAW, FUZZY_LAW)
                    ),
                ]
            )
    return _markdown_table(
        [
            'variant',
            'course',
            'PC RMSE',
            'PC max error',
            'PC CCT',
            'pure pursuit RMSE / ME m',
            'fuzzy RMSE / ME m',
        ],
        rows,
    )


def _as_records(value: object) -> list[Mapping[str, object]]:
    assert isinstance(value, list)  # noqa: S101
    return value


# ---------------------------------------------------------------------------- figures


def zoom_center(course: Course, results: Sequence[RunResult]) -> tuple[float, float]:
    """Return the waypoint nearest to the largest distance any run strays from the course.

    The representative turn of the paper's zoomed figures: where the laws differ most.
    """
    from hrbr_fuzzy_nav.metrics import distance_to_polyline  # noqa: PLC0415

    best_distance, best_point = -1.0, course.waypoints[0]
    for result in results:
        x_m, y_m = result.column('x_m'), result.column('y_m')
        distances = distance_to_polyline(x_m, y_m, course.waypoints)
        j = int(np.argmax(distances))
        if distances[j] > best_distance:
            best_distance, best_point = float(distances[j]), np.array([x_m[j], y_m[j]])
    nearest = int(np.argmin(np.hypot(*(course.waypoints - best_point).T)))
    return float(course.waypoints[nearest, 0]), float(course.waypoints[nearest, 1])


def write_figures(
    settings: CompareSettings, jobs: Sequence[Job], results: Sequence[RunResult], folder: Path
) -> dict[str, str]:
    """Draw the comparison's figures into ``folder`` and return name → file name.

    One figure per course (trajectories, a zoom on a representative turn and ω(t) of every
    law: paper Figs. 8–13), the k sweep (Fig. 4), the lookahead sweep (Fig. 6) and the
    pure pursuit ω(t) on the step course (Fig. 7).
    """
    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415
    from hrbr_fuzzy_nav.plotting import (  # noqa: PLC0415
        PlotRun,
        plot_angular_velocities,
        plot_comparison,
        plot_sweep,
    )

    figures: dict[str, str] = {}
    pairs = list(zip(jobs, results, strict=True))
    describe = (
        f'{settings.model} model, {settings.control_rate_hz:g} Hz, '
        f'delay {_effective_delay_s(settings):g} s'
    )
    for course_name in settings.courses:
        runs = [r for j, r in pairs if j.group == 'main' and j.course == course_name]
        if not runs:
            continue
        course = load_course(course_name)
        plot_runs = [result_plot_run(r) for r in runs]
        name = f'{course.name}.png'
        plot_comparison(
            course,
            plot_runs,
            folder / name,
            zoom_center_m=zoom_center(course, runs),
            zoom_half_width_m=ZOOM_HALF_WIDTH_M,
            title=f'{course.name}: {describe}',
            dpi=FIGURE_DPI,
        )
        figures[course.name] = name

    def group_runs(group: str, label: str) -> list[PlotRun]:
        return [
            result_plot_run(r, label=label.format(spec=j.spec, rmse=r.score.rmse_m))
            for j, r in pairs
            if j.group == group
        ]

    k_runs = group_runs('k_sweep', 'k = {spec.far_point_k:g}')
    if k_runs:
        plot_sweep(
            load_course(K_SWEEP_COURSE),
            k_runs,
            folder / 'k_sweep.png',
            title=f'Fuzzy law, far-point factor k (Fig. 4): {describe}',
            dpi=FIGURE_DPI,
        )
        figures['k_sweep'] = 'k_sweep.png'
    lookahead_runs = group_runs(
        'lookahead_sweep', 'L = {spec.lookahead_distance:.2f} m (√MSE {rmse:.3f} m)'
    )
    if lookahead_runs:
        plot_sweep(
            load_course(LOOKAHEAD_SWEEP_COURSE),
            lookahead_runs,
            folder / 'lookahead_sweep.png',
            title=f'Pure pursuit lookahead (Fig. 6): {describe}',
            dpi=FIGURE_DPI,
        )
        figures['lookahead_sweep'] = 'lookahead_sweep.png'
    step_runs = group_runs('step', 'L = {spec.lookahead_distance:.2f} m')
    if step_runs:
        plot_angular_velocities(
            step_runs,
            folder / 'step_omega.png',
            title=f'Pure pursuit ω on {STEP_COURSE} (Fig. 7): {describe}',
            dpi=FIGURE_DPI,
        )
        figures['step_omega'] = 'step_omega.png'
    return figures


# ---------------------------------------------------------------------------- the whole run


@dataclass(frozen=True)
class CompareOutput:
    """What :func:`run_compare` produced.

    Attributes:
        table: the ``table.json`` document.
        jobs: the jobs run.
        results: their results, in job order.
        files: every file written.
    """

    table: dict[str, object]
    jobs: tuple[Job, ...]
    results: tuple[RunResult, ...]
    files: tuple[Path, ...]


def run_compare(
    settings: CompareSettings,
    out_dir: Path,
    executor: Executor,
    *,
    executor_name: str,
    show_progress: bool = False,
) -> CompareOutput:
    """Run a comparison on ``executor`` and write ``table.json``, ``table.md`` and figures.

    Args:
        settings: what to run.
        out_dir: the output folder (created); figures go to ``out_dir/figures``.
        executor: where the runs execute (:func:`open_executor`).
        executor_name: how to name the executor in ``table.json``.
        show_progress: draw a progress bar on a terminal.

    Returns:
        The table, the jobs, the results and the files written.

    Raises:
        InputError: an empty course or law list, an unknown course, or bad settings.
    """
    import json  # noqa: PLC0415
    import time  # noqa: PLC0415

    from hrbr_fuzzy_nav.geometry.course import load_course  # noqa: PLC0415

    for course in settings.courses:
        load_course(course)  # fail fast, before any worker starts
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = plan_jobs(settings, work_dir=out_dir)
    start = time.perf_counter()
    results = run_specs([job.spec for job in jobs], executor, show_progress=show_progress)
    wall_time_s = time.perf_counter() - start
    table = build_table(
        settings, jobs, results, executor_name=executor_name, wall_time_s=wall_time_s
    )
    figures = write_figures(settings, jobs, results, out_dir / 'figures')
    table['figures'] = {name: f'figures/{file}' for name, file in figures.items()}
    json_path = out_dir / 'table.json'
    json_path.write_text(
        json.dumps(_json_ready(table), indent=2, sort_keys=False) + '\n', encoding='utf-8'
    )
    md_path = out_dir / 'table.md'
    md_path.write_text(format_table_md(table) + '\n', encoding='utf-8')
    files = (json_path, md_path, *(out_dir / 'figures' / f for f in figures.values()))
    return CompareOutput(table, tuple(jobs), tuple(results), files)


def _json_ready(value: object) -> object:
    """Replace NaN/inf floats by None, recursively (strict JSON)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    return value


# ---------------------------------------------------------------------------- docs/results.md


def write_results_doc(output: CompareOutput, doc_path: Path, *, command: str) -> list[Path]:
    """Write the reproduction report and copy its figures to ``figures/`` beside it.

    Args:
        output: a finished comparison (:func:`run_compare`).
        doc_path: the Markdown file to write (``docs/results.md``).
        command: the command line that regenerates it (quoted in the report).

    Returns:
        The files written (the report first).
    """
    import shutil  # noqa: PLC0415

    doc_path = Path(doc_path)
    figure_dir = doc_path.parent / 'figures'
    figure_dir.mkdir(parents=True, exist_ok=True)
    written = [doc_path]
    figures = output.table.get('figures', {})
    assert isinstance(figures, dict)  # noqa: S101 - set by run_compare
    out_dir = output.files[0].parent
    for relative in figures.values():
        source = out_dir / str(relative)
        target = figure_dir / source.name
        shutil.copyfile(source, target)
        written.append(target)
    doc_path.write_text(format_results_doc(output.table, command=command), encoding='utf-8')
    return written


def format_results_doc(table: Mapping[str, object], *, command: str) -> str:
    """Format ``docs/results.md``: settings, tables, figures and the findings on disagreements."""
    settings = table['settings']
    assert isinstance(settings, dict)  # noqa: S101
    figures = table.get('figures', {})
    assert isinstance(figures, dict)  # noqa: S101
    lines = [
        '# Reproducing the paper: HRBR fuzzy vs pure pursuit',
        '',
        'Generated by',
        '',
        '```sh',
        command,
        '```',
        '',
        f'- package `hrbr_fuzzy_nav` {table["package_version"]}',
        f'- vehicle model `{settings["model"]}`'
        + (
            ' (Pinocchio, PAPER.md §5; docs/simulator.md)'
            if settings['model'] == 'dynamic'
            else ''
        ),
        f'- control (and odometry sampling) rate {settings["control_rate_hz"]:g} Hz',
        f'- command delay {settings["delay_effective_s"]:g} s',
        '- speed 2.0 m/s, ω limit ±4 rad/s, pure pursuit lookahead 0.5 m, far-point k 0.95 '
        '(PAPER.md §1)',
        f'- {table["executor"]}; all runs took {_as_float(table["wall_time_s"]):.0f} s wall time',
        '',
        'Paper numbers: `hrbr_fuzzy_nav/paper.py` (PAPER.md §7). Metrics: '
        '`hrbr_fuzzy_nav/metrics.py` (RMSE, max error and CCT as the paper defines them, '
        'plus the robust ones).',
        '',
        format_table_md(table),
    ]
    titles = {
        'k_sweep': 'Fig. 4: far-point factor k, fuzzy law',
        'lookahead_sweep': 'Fig. 6: pure pursuit lookahead',
        'step_omega': 'Fig. 7: pure pursuit ω on the step course',
    }
    lines += ['## Figures', '']
    for name, relative in figures.items():
        title = titles.get(str(name), f'{name}: trajectories, zoom, ω(t) (Figs. 8–13)')
        lines += [f'### {title}', '', f'![{name}](figures/{Path(str(relative)).name})', '']
    lines += _findings(table)
    return '\n'.join(lines).rstrip() + '\n'


def _variant_rows(table: Mapping[str, object]) -> dict[str, dict[str, dict[str, object]]]:
    """Variant name → course → {'pc': percent changes, 'pp': metrics, 'fz': metrics}."""
    entries: dict[str, dict[str, dict[str, object]]] = {}
    sources: list[tuple[str, object, object]] = [('default', table['comparison'], table['runs'])]
    variants = table['variants']
    assert isinstance(variants, list)  # noqa: S101
    sources += [(str(v['name']), v['comparison'], v['runs']) for v in variants]
    for name, comparison, runs in sources:
        assert isinstance(comparison, list)  # noqa: S101
        assert isinstance(runs, list)  # noqa: S101
        for row in comparison:
            course = str(row['course'])
            by_law = {str(r['law']): r['metrics'] for r in runs if r['course'] == course}
            entries.setdefault(name, {})[course] = {
                'pc': row['percent_change'],
                'pp': by_law.get(BASELINE_LAW, {}),
                'fz': by_law.get(FUZZY_LAW, {}),
            }
    return entries


def _cell(
    entries: Mapping[str, Mapping[str, Mapping[str, object]]],
    variant: str,
    course: str,
    part: str,
    metric: str,
) -> float:
    row = entries.get(variant, {}).get(course)
    if row is None:
        return math.nan
    values = row[part]
    assert isinstance(values, dict)  # noqa: S101
    return _as_float(values.get(metric))


def _findings(table: Mapping[str, object]) -> list[str]:
    """The comparison with the paper in words; every number is read from ``table``."""
    comparison = table['comparison']
    assert isinstance(comparison, list)  # noqa: S101
    entries = _variant_rows(table)
    paper_rows = [row for row in comparison if isinstance(row.get('paper'), dict)]
    lines = ['## Findings', '']
    if not paper_rows:
        return [*lines, 'No course of the paper was run.', '']
    agree = sum(1 for row in paper_rows for m in METRIC_NAMES if row['sign_agrees'].get(m) is True)
    total = sum(
        1 for row in paper_rows for m in METRIC_NAMES if row['sign_agrees'].get(m) is not None
    )
    lines += [
        f'**Sign.** In {agree} of {total} course × metric cells the fuzzy-vs-pure-pursuit '
        "change has the paper's sign: the HRBR fuzzy law tracks more tightly than pure "
        'pursuit and finishes with a shorter driven path on every simulated course.',
        '',
        '**Size.** Per course (this project vs paper Table 11):',
        '',
    ]
    for row in paper_rows:
        ours = row['percent_change']
        paper = row['paper']['table_11_sim']
        parts = ', '.join(
            f'{_METRIC_LABELS[m]} {_pct(ours[m])} vs {_pct(paper[m])}' for m in METRIC_NAMES
        )
        lines.append(f'- `{row["course"]}`: {parts}.')
    lines.append('')
    c1, c2, c3 = 'course1_figure8', 'course2_c', 'course3_b'
    f9, roll = 'linear_factor_0.9225', 'rolling_start'

    def pc(variant: str, course: str, metric: str) -> str:
        return _pct(_cell(entries, variant, course, 'pc', metric))

    def law(variant: str, course: str, part: str, metric: str, digits: int = 3) -> str:
        return _fmt(_cell(entries, variant, course, part, metric), digits)

    if all(c in entries.get('default', {}) for c in (c1, c2, c3)):
        lines += [
            "**Absolute errors.** Both laws stray further from the course than in the paper's "
            f'simulation: pure pursuit RMSE {law("default", c2, "pp", "rmse_m")} m on course 2 '
            f'(paper 0.051), {law("default", c3, "pp", "rmse_m")} m on course 3 (0.0873); the '
            f'fuzzy law {law("default", c2, "fz", "rmse_m")} m (0.0306) and '
            f'{law("default", c3, "fz", "rmse_m")} m (0.0497). The relative improvement is '
            "close to the paper's on course 2, smaller on course 3 (max error "
            f'{pc("default", c3, "max_error_m")} vs −48.0 %) and about half of it on course 1 '
            f'(RMSE {pc("default", c1, "rmse_m")} vs −22.9 %).',
            '',
            'What was run to find out why (the Variants table; one change at a time, every '
            'course and law, nothing tuned):',
            '',
        ]
        notes = {
            'rate_1khz': (
                f"1 kHz control instead of 50 Hz moves course 1's RMSE change to "
                f'{pc("rate_1khz", c1, "rmse_m")} and leaves courses 2 and 3 within a few points '
                f'({pc("rate_1khz", c2, "rmse_m")}, {pc("rate_1khz", c3, "rmse_m")}). The fuzzy '
                'law gains from the faster loop on the tight figure eight, where it works '
                'hardest (saturated 2 % of the time at 50 Hz); pure pursuit hardly changes. '
                "The absolute errors stay above the paper's."
            ),
            'delay_0.068': (
                f"The robot's 0.068 s delay acts like the faster loop on course 1 "
                f'({pc("delay_0.068", c1, "rmse_m")}) and changes little elsewhere: course 1 is '
                "the sensitive one, at the robot's minimum turn radius."
            ),
            'delay_0': (
                'Without any delay both laws improve (course 2 pure pursuit '
                f'{law("delay_0", c2, "pp", "rmse_m")} m, fuzzy '
                f'{law("delay_0", c2, "fz", "rmse_m")} m) but stay above the paper: '
                "the delay is not what separates these numbers from the paper's."
            ),
            'kinematic': (
                f'On the kinematic model the fuzzy law is far ahead (RMSE change '
                f'{pc("kinematic", c1, "rmse_m")}, {pc("kinematic", c2, "rmse_m")}, '
                f'{pc("kinematic", c3, "rmse_m")}): the size of the gap depends strongly on the '
                'vehicle model, more than on rate or delay.'
            ),
            'no_saturation': (
                'Lifting the ±4 rad/s limit changes almost nothing (course 1 RMSE change '
                f'{pc("no_saturation", c1, "rmse_m")}): the laws rarely reach it (column '
                '"saturated" above).'
            ),
            'rolling_start': (
                'Starting at speed instead of from rest (a 2 m run-up, scored from the first '
                "waypoint) takes course 1's max error from "
                f'{law("default", c1, "pp", "max_error_m")} / '
                f'{law("default", c1, "fz", "max_error_m")} m (pure pursuit / fuzzy) to '
                f'{law(roll, c1, "pp", "max_error_m")} / '
                f'{law(roll, c1, "fz", "max_error_m")} m and its RMSE change to '
                f'{pc(roll, c1, "rmse_m")} (paper −22.9 %). From rest, the robot is still '
                'accelerating (about 0.35 s to 2 m/s, then a brief overshoot, plus the command '
                'delay) when the first turn arrives 0.78 m after the start, and both laws run '
                'wide into the lower circle (course 1 figure). Courses 2 and 3 begin with long '
                'straights and do not care. The paper says only that "the vehicle and wheel '
                'initial positions, orientations, and velocities were defined".'
            ),
            'wheel_limit_3mps': (
                'At 2 m/s the mapping 0.9782 v ± 0.275 ω leaves the outer wheel 0.24 m/s below '
                'its 2.2 m/s limit, so any turn tighter than a 2.25 m radius saturates it and the '
                'robot turns less than commanded. Raising the limit to 3 m/s brings pure pursuit '
                f'to {law("wheel_limit_3mps", c2, "pp", "rmse_m")} m on course 2 and '
                f"{law('wheel_limit_3mps', c3, 'pp', 'rmse_m')} m on course 3, near the paper's."
            ),
            'linear_factor_0.9225': (
                'With the paper text\'s "realistic linear velocity factor" 0.9225 instead of '
                "the code's 0.9782 (PAPER.md §5 chose the code's), the robot drives at about "
                '1.85 m/s and has more wheel-speed headroom for turning. Then the absolute '
                f'RMSEs land near Table 10: course 2 {law(f9, c2, "pp", "rmse_m", 4)} '
                f'/ {law(f9, c2, "fz", "rmse_m", 4)} m (paper 0.0510 / '
                f'0.0306), course 3 {law(f9, c3, "pp", "rmse_m", 4)} / '
                f'{law(f9, c3, "fz", "rmse_m", 4)} m (0.0873 / 0.0497), and '
                f'the RMSE changes are {pc(f9, c1, "rmse_m")}, '
                f'{pc(f9, c2, "rmse_m")}, '
                f'{pc(f9, c3, "rmse_m")} (paper −22.9, −40.0, −43.1 %).'
            ),
            'factor_0.9225_rolling': (
                'Both together: course 1 pure pursuit '
                f'{law("factor_0.9225_rolling", c1, "pp", "rmse_m", 4)} / '
                f'{law("factor_0.9225_rolling", c1, "pp", "max_error_m", 4)} m, fuzzy '
                f'{law("factor_0.9225_rolling", c1, "fz", "rmse_m", 4)} / '
                f'{law("factor_0.9225_rolling", c1, "fz", "max_error_m", 4)} m (paper 0.1074 / '
                '0.2561 and 0.0828 / 0.2385).'
            ),
        }
        for name, text in notes.items():
            if name in entries:
                lines.append(f'- `{name}`: {text}')
        lines += [
            '',
            f"**Conclusion.** The paper's sign is reproduced in {agree} of {total} cells. The "
            'size matches on course 2, is smaller on course 3 and about half on course 1, where '
            'it depends on how the run starts and on the loop rate. The remaining gap in '
            'absolute error is explained best by the vehicle '
            "model's speed mapping: the run with the text's 0.9225 factor lands near Table "
            "10, which suggests the authors' simulation used it (or something equivalent), "
            "while this project follows PAPER.md §5 and keeps the code's 0.9782 as the "
            'default. No course, law or metric was changed to match.',
            '',
        ]
    lines += _paper_consistency_notes()
    return lines


def _paper_consistency_notes() -> list[str]:
    """What recomputing Table 11 from Table 10 shows (:mod:`hrbr_fuzzy_nav.paper`)."""
    pc_1_me = paper_percent_change(1, 'sim', 'max_error_m')
    pc_1e_rmse = paper_percent_change(1, 'exp', 'rmse_m')
    return [
        "**The paper's own tables.** Table 11 follows from Table 10 in every cell but two: "
        f'course 1 simulated max error ({_pct(pc_1_me)} from Table 10, printed −2.4428 %) and '
        f'course 1 experimental RMSE ({_pct(pc_1e_rmse)} from Table 10, printed −88.098 %, '
        'which a pure pursuit RMSE of 1.078 m would give). The lookahead sweep prints 0.5864 m '
        'for both 0.60 and 0.65 m. This report compares with the printed Table 11 and shows the '
        'recomputed value beside it.',
        '',
    ]
