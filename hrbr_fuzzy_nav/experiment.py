"""One run described as plain data (:class:`RunSpec`) and executed anywhere.

A :class:`RunSpec` is small and picklable, so the same description runs in this process
(``hrbr-nav run``), in worker processes or on a Dask cluster (``hrbr-nav compare``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.control.registry import (
    all_law_specs,
    get_law,
    make_law,
    resolve_law_params,
)
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.params import resolve_speed
from hrbr_fuzzy_nav.types import Pose2D
from sim_jackal.vehicles import make_vehicle

if TYPE_CHECKING:
    import argparse
    from collections.abc import Callable, Sequence

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.plotting import PlotRun
    from hrbr_fuzzy_nav.runner import RunResult
    from hrbr_fuzzy_nav.schema import ParamValue

__all__ = [
    'DEFAULT_MAX_CROSS_TRACK_ERROR_M',
    'RunSpec',
    'execute_run',
    'placed_course',
    'plot_results',
    'result_plot_run',
]

DEFAULT_MAX_CROSS_TRACK_ERROR_M = 5.0
"""The geofence of a simulated run [m]: abort when |dist_err_line| exceeds it (issue 17 §6).

No shipped run comes within a metre of it; it stops a run that has left the course (a
free-running simulator once drove 1.3 km away) instead of driving on to the time limit.
``hrbr-nav run`` and ``hrbr-nav closed-loop`` take ``--max-cross-track-error`` (0 = off)."""


@dataclass(frozen=True)
class RunSpec:
    """Everything that defines one closed-loop run.

    Attributes:
        course_name: shipped course name or course file path.
        law: a registered law (``hrbr-nav laws``).
        model: ``kinematic`` or ``dynamic``.
        speed_mps: commanded speed [m/s]; the course's speed if None.
        law_values: the law's parameters that differ from its defaults (and from the
            parameter file), as ``(name, value)`` pairs; checked against the law's schema.
        law_params_file: a law-parameter YAML whose values come before ``law_values``.
        control_rate_hz: control rate [Hz].
        delay_s: command delay [s]; the vehicle config's if None.
        vehicle_config: vehicle config file; the shipped one if None.
        max_time_s: simulated time limit [s]; a multiple of the course time if None.
        course_frame: ``odom`` (the course as written) or ``start_pose`` (placed so that its
            start pose is the robot's start pose, issue 12).
        start_pose: where the robot starts, (x [m], y [m], yaw [rad]); the course's start if
            None.
        speed_ramp_time_s: speed ramp from rest over this time [s]; 0 = off.
        speed_ramp_distance_m: or over this distance of the nominal profile [m]; 0 = off.
        max_cross_track_error_m: geofence: abort when |dist_err_line| exceeds it [m];
            0 = off.
    """

    course_name: str
    law: str
    model: str = 'kinematic'
    speed_mps: float | None = None
    law_values: tuple[tuple[str, ParamValue], ...] = ()
    law_params_file: str | None = None
    control_rate_hz: float = 50.0
    delay_s: float | None = None
    vehicle_config: str | None = None
    max_time_s: float | None = None
    course_frame: str = 'odom'
    start_pose: tuple[float, float, float] | None = None
    speed_ramp_time_s: float = 0.0
    speed_ramp_distance_m: float = 0.0
    max_cross_track_error_m: float = DEFAULT_MAX_CROSS_TRACK_ERROR_M

    def __post_init__(self) -> None:
        definition = get_law(self.law)
        for name, _ in self.law_values:
            definition.spec(name)

    def with_field_options(
        self,
        *,
        course_frame: str = 'odom',
        start_pose: tuple[float, float, float] | None = None,
        speed_ramp_time_s: float = 0.0,
        speed_ramp_distance_m: float = 0.0,
        max_cross_track_error_m: float = DEFAULT_MAX_CROSS_TRACK_ERROR_M,
    ) -> RunSpec:
        """Return a copy with the anchoring, speed-ramp and geofence options (issue 12)."""
        return replace(
            self,
            course_frame=course_frame,
            start_pose=start_pose,
            speed_ramp_time_s=speed_ramp_time_s,
            speed_ramp_distance_m=speed_ramp_distance_m,
            max_cross_track_error_m=max_cross_track_error_m,
        )

    def with_law_values(self, **values: ParamValue) -> RunSpec:
        """Return a copy with the law parameters ``values`` set (over the existing ones)."""
        merged = {**dict(self.law_values), **values}
        return replace(self, law_values=tuple(merged.items()))

    def law_params(self, speed_mps: float = 2.0) -> LawParams:
        """Return the law's complete record at ``speed_mps``: defaults, the file, the values.

        Raises:
            InputError: the parameter file is unusable, or a value is refused (naming it).
        """
        return resolve_law_params(
            self.law, dict(self.law_values), self.law_params_file, speed_mps=speed_mps
        )

    def law_value(self, name: str) -> ParamValue:
        """Return the value of law parameter ``name`` in this run.

        A parameter of another law gives that parameter's default (tables keep one column
        set whatever the law).
        """
        if any(spec.name == name for spec in get_law(self.law).full_schema):
            return self.law_params().values[name]
        return next(spec.default for spec in all_law_specs() if spec.name == name)

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> RunSpec:
        """Build a spec from the options of ``add_law_arguments``/``add_model_arguments``."""
        from hrbr_fuzzy_nav.commands.law_options import law_values_from_args  # noqa: PLC0415 - CLI only

        choice = law_values_from_args(args)
        return cls(
            course_name=str(args.course),
            law=choice.law,
            model=args.model,
            speed_mps=args.speed,
            law_values=tuple(choice.values.items()),
            law_params_file=None if choice.params_file is None else str(choice.params_file),
            control_rate_hz=args.rate,
            delay_s=args.delay,
            vehicle_config=None if args.vehicle_config is None else str(args.vehicle_config),
            max_time_s=args.max_time,
        )

    def to_dict(self) -> dict[str, object]:
        """Return the spec as a JSON-ready mapping."""
        return asdict(self)


def placed_course(spec: RunSpec) -> tuple[Course, Pose2D]:
    """Return the course of ``spec`` as the run sees it (placed with ``start_pose``) and the start.

    The one course a run is driven on, scored against and drawn over (issue 17 §6: plots
    drew the course as written beside a run placed elsewhere).

    Raises:
        CourseError: the course cannot be loaded.
    """
    from hrbr_fuzzy_nav.geometry.placement import (  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)
        place_course,
        placement_for_start,
    )

    course = load_course(spec.course_name)
    start = course.start if spec.start_pose is None else Pose2D(*spec.start_pose)
    if spec.course_frame == 'start_pose':
        course = place_course(course, placement_for_start(course.start, start))
    return course, start


def execute_run(spec: RunSpec, *, show_progress: bool = False) -> RunResult:
    """Load the course, build the law and the vehicle, and run the closed loop.

    Args:
        spec: what to run.
        show_progress: draw a progress bar on stderr (only when it is a terminal).

    Raises:
        CourseError: the course cannot be loaded.
        ParamError: a law parameter (or the speed asked for) is out of range.
        CourseError: also when the course's speed is out of range.
        SimConfigError: a vehicle parameter is invalid.
    """
    from hrbr_fuzzy_nav.control.geofence import Geofence  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)
    from hrbr_fuzzy_nav.control.ramp import SpeedRamp  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)
    from hrbr_fuzzy_nav.runner import default_max_time_s, run_course  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)

    course, start = placed_course(spec)
    speed_mps = resolve_speed(spec.speed_mps, course=course)
    params = spec.law_params(speed_mps)
    law = make_law(params)
    ramp = SpeedRamp.from_settings(
        ramp_time_s=spec.speed_ramp_time_s,
        ramp_distance_m=spec.speed_ramp_distance_m,
        speed_mps=speed_mps,
    )
    vehicle = make_vehicle(
        spec.model,
        delay_s=spec.delay_s,
        config_path=None if spec.vehicle_config is None else Path(spec.vehicle_config),
    )
    geofence = (
        Geofence(max_cross_track_error=spec.max_cross_track_error_m)
        if spec.max_cross_track_error_m > 0.0
        else None
    )
    limit_s = (
        spec.max_time_s if spec.max_time_s is not None else default_max_time_s(course, speed_mps)
    )

    def run(on_progress: Callable[[float], None] | None) -> RunResult:
        return run_course(
            course,
            law,
            vehicle,
            speed_mps=speed_mps,
            max_angular_velocity=params.max_angular_velocity,
            far_point_k=params.far_point_k,
            control_rate_hz=spec.control_rate_hz,
            max_time_s=limit_s,
            on_progress=on_progress,
            start=start,
            ramp=ramp,
            geofence=geofence,
        )

    if not show_progress:
        return run(None)
    from tqdm import tqdm  # noqa: PLC0415 - tqdm: heavy, only with a progress bar

    nominal_s = min(limit_s, course.length_m / max(speed_mps, 0.1))
    with tqdm(
        total=round(nominal_s, 1),
        unit='sim s',
        desc=f'{course.name} {spec.law}',
        disable=None,
        leave=False,
        bar_format='{l_bar}{bar}| {n:.1f}/{total:.1f} sim s',
    ) as bar:

        def progress(t_s: float) -> None:
            bar.update(min(t_s, nominal_s) - bar.n)

        return run(progress)


def result_plot_run(result: RunResult, *, label: str | None = None) -> PlotRun:
    """Return a run's trajectory and commanded ω as a plot record (label: law and RMSE)."""
    from hrbr_fuzzy_nav.plotting import PlotRun  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)

    return PlotRun(
        label=label if label is not None else f'{result.law} (RMSE {result.score.rmse_m:.3f} m)',
        x_m=result.column('x_m'),
        y_m=result.column('y_m'),
        t_s=result.column('t_s'),
        angular_vel=result.column('omega_cmd'),
    )


def plot_results(course: Course | str, results: Sequence[RunResult], out_path: Path) -> None:
    """Draw the course, each run's trajectory and ω(t) into one PNG.

    Args:
        course: the course the runs were driven on, as placed (:func:`placed_course`); a name
            or path is loaded as written (the ``odom`` frame).
        results: the runs.
        out_path: the PNG to write.
    """
    from hrbr_fuzzy_nav.plotting import plot_runs  # noqa: PLC0415 - keeps --help fast (compare's parser loads it)

    if isinstance(course, str):
        course = load_course(course)
    models = sorted({r.model for r in results})
    laws = list(dict.fromkeys(r.law for r in results))
    plot_runs(
        course,
        [result_plot_run(r) for r in results],
        out_path,
        title=f'{course.name}: {", ".join(laws)} ({", ".join(models)} model, in-process)',
    )
