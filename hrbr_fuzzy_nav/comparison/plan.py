"""The comparison's run plan: which course × law runs, sweeps and variants (issue 5 §1).

:func:`plan_jobs` turns :class:`CompareSettings` into picklable
:class:`~hrbr_fuzzy_nav.experiment.RunSpec` jobs, main table first, then the Fig. 4/6/7
sweeps, then the :data:`VARIANTS` that explain disagreements with the paper.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import yaml

from hrbr_fuzzy_nav.control.registry import get_law
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.experiment import RunSpec
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.paper import FAR_POINT_K_VALUES, LOOKAHEAD_SWEEP_SQRT_MSE_M
from hrbr_fuzzy_nav.resources import config_dir
from sim_jackal.vehicles import default_config_path, make_vehicle

if TYPE_CHECKING:
    from hrbr_fuzzy_nav.schema import ParamValue

__all__ = [
    'BASELINE_LAW',
    'DEFAULT_COURSES',
    'DEFAULT_LAWS',
    'FUZZY_LAW',
    'K_SWEEP_COURSE',
    'LOOKAHEAD_SWEEP_COURSE',
    'LOOKAHEAD_SWEEP_M',
    'QUICK_K_VALUES',
    'QUICK_LOOKAHEAD_M',
    'STEP_COURSE',
    'VARIANTS',
    'CompareSettings',
    'Job',
    'Variant',
    'effective_delay_s',
    'plan_jobs',
]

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
        speed_ramp_distance_m: ramp the speed from rest over this distance [m]
            (:class:`~hrbr_fuzzy_nav.control.ramp.SpeedRamp`, issue 12); 0 = off.
        vehicle_preset: a shipped vehicle config in ``config/`` run as ``--vehicle-config``
            (e.g. ``kinematic_real.yaml``, the preset calibrated to the real runs, issue 10);
            empty = the model's default config.
    """

    name: str
    description: str
    model: str | None = None
    control_rate_hz: float | None = None
    delay_s: float | None = None
    max_angular_velocity: float | None = None
    run_up_m: float = 0.0
    vehicle_overrides: tuple[tuple[str, float], ...] = ()
    speed_ramp_distance_m: float = 0.0
    vehicle_preset: str = ''

    def apply(self, spec: RunSpec) -> RunSpec:
        """Return ``spec`` with this variant's changes."""
        return replace(
            spec,
            model=spec.model if self.model is None else self.model,
            control_rate_hz=(
                spec.control_rate_hz if self.control_rate_hz is None else self.control_rate_hz
            ),
            delay_s=spec.delay_s if self.delay_s is None else self.delay_s,
            law_values=(
                spec.law_values
                if self.max_angular_velocity is None
                else spec.with_law_values(
                    max_angular_velocity=self.max_angular_velocity
                ).law_values
            ),
            speed_ramp_distance_m=spec.speed_ramp_distance_m + self.speed_ramp_distance_m,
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
    Variant(
        'speed_ramp_0.5m',
        'v and ω ramped from rest over the first 0.5 m (the Jackal preset of issue 12) '
        'instead of the full speed from the first command',
        speed_ramp_distance_m=0.5,
    ),
    Variant(
        'kinematic_real',
        'kinematic model with the preset calibrated to the real course-2 runs '
        '(config/kinematic_real.yaml, issue 10, docs/sim_to_real.md) instead of the '
        "authors' simulation",
        model='kinematic',
        vehicle_preset='kinematic_real.yaml',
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
        law_values: per law, the parameters given on the command line (``--fis``,
            ``--lookahead-distance``, ...) as ``(law, ((name, value), ...))`` pairs; used by
            every run of that law (table, sweeps, variants), the swept parameter excepted.
        law_params_files: per law, a law-parameter YAML (``--law-params``), ``(law, path)``.
    """

    courses: tuple[str, ...] = DEFAULT_COURSES
    laws: tuple[str, ...] = DEFAULT_LAWS
    model: str = 'dynamic'
    control_rate_hz: float = 50.0
    delay_s: float | None = None
    quick: bool = False
    sweeps: bool = True
    variants: bool = False
    law_values: tuple[tuple[str, tuple[tuple[str, ParamValue], ...]], ...] = ()
    law_params_files: tuple[tuple[str, str], ...] = ()

    def base_spec(self, course_name: str, law: str) -> RunSpec:
        """Return the spec of one course × law run with these settings."""
        values = dict(dict(self.law_values).get(law, ()))
        definition = get_law(law)
        for spec in definition.full_schema:  # a run may execute in another folder (Dask)
            value = values.get(spec.name)
            if spec.path and isinstance(value, str) and value:
                values[spec.name] = str(Path(value).resolve())
        params_file = dict(self.law_params_files).get(law)
        return RunSpec(
            course_name=course_name,
            law=law,
            model=self.model,
            control_rate_hz=self.control_rate_hz,
            delay_s=self.delay_s,
            law_values=tuple(values.items()),
            law_params_file=None if params_file is None else str(Path(params_file).resolve()),
        )

    @property
    def fis_path(self) -> str | None:
        """The ``.fis`` of the ``hrbr_fuzzy`` runs as the user named it; None = shipped."""
        named = dict(dict(self.law_values).get(FUZZY_LAW, ())).get('fis_file')
        if isinstance(named, str) and named:
            return named
        params_file = dict(self.law_params_files).get(FUZZY_LAW)
        if params_file is not None:
            value = self.base_spec('', FUZZY_LAW).law_value('fis_file')
            return str(value) if value else None
        return None

    @property
    def fis_label(self) -> str:
        """Which fuzzy system the ``hrbr_fuzzy`` runs use, for the tables and the report."""
        if self.fis_path is None:
            return 'the shipped controller (config/fuzzy/hrbr_fuzzy.fis)'
        return f'`{self.fis_path}`'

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
            Job(
                'k_sweep',
                settings.base_spec(K_SWEEP_COURSE, FUZZY_LAW).with_law_values(far_point_k=k),
            )
            for k in settings.k_values
        ]
        for group, course in (('lookahead_sweep', LOOKAHEAD_SWEEP_COURSE), ('step', STEP_COURSE)):
            jobs += [
                Job(
                    group,
                    settings.base_spec(course, BASELINE_LAW).with_law_values(
                        lookahead_distance=lookahead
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
            elif variant.vehicle_preset:
                vehicle_config = str(config_dir() / variant.vehicle_preset)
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


def effective_delay_s(settings: CompareSettings) -> float:
    """Return the command delay the runs use [s]: the settings', else the vehicle config's."""
    if settings.delay_s is not None:
        return settings.delay_s
    vehicle = make_vehicle(settings.model)
    delay: object = getattr(vehicle, 'delay_s', None)
    if not isinstance(delay, float):
        params: object = getattr(vehicle, 'params', None)
        delay = getattr(params, 'delay_s', math.nan)
    return float(delay) if isinstance(delay, float | int) else math.nan
