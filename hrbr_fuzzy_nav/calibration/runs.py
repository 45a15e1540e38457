"""Real runs for a calibration: the manifest, and a bag → the arrays a closed-loop fit compares.

A manifest (``RUNS.yaml``) lists real runs::

    runs:
      - bag: ../../shared/data/real_runs/pp_C    # a rosbag2 directory or a bare .mcap/.db3
        course: course2_c                        # a shipped course name or a course file
        law: pure_pursuit                        # pure_pursuit | hrbr_fuzzy
        speed: 2.0                               # optional: the commanded speed [m/s]
        name: pp_C                               # optional: a label (default: the bag's stem)

Relative ``bag`` and ``course`` paths are resolved **relative to the manifest file** (a course
that is not a file there is looked up among the shipped courses), so a manifest can be used
from any working directory.

Each bag is read with :func:`hrbr_fuzzy_nav.evaluation.bag_reader.read_bag` and classified:

* ``timed``: every sample carries a new pose and the stamps increase (a proper recording of
  the robot's odometry). The time base is trusted; the twist is used when it is filled.
* ``pose-only``: most samples repeat the previous pose (a logger that wrote a row each step
  whether a new pose had arrived or not, like the paper's Simulink logs: 1 row in 9–12 carries
  a new pose). The stamps are logging steps, not pose times, and are not used for anything.

Either way the fit compares the run *in space* (:class:`RealRun`): the distinct poses, each
one's distance along the course (:func:`course_stations`) and dist_err_line, and the path
length (CCT = length / commanded speed, PAPER.md §7). The real metrics are those
``hrbr-nav score`` gives for the bag as recorded (for the paper's logs, Table 10).

A fixed-rate publisher leaves a trace in a pose-only log: at constant speed the distance between
new poses is constant and gaps are whole multiples of it (poses that were not logged).
:attr:`RealRun.pose_step_m` is that distance and :attr:`RealRun.pose_step_spread` its relative
spread; the rate itself cannot be read from positions (see :mod:`hrbr_fuzzy_nav.calibration.fit`).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
import yaml

from hrbr_fuzzy_nav.control.registry import law_names
from hrbr_fuzzy_nav.errors import InputError
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.geometry.tracking import SegmentTracker
from hrbr_fuzzy_nav.params import MAX_SPEED_MPS
from hrbr_fuzzy_nav.types import Pose2D
from sim_jackal.errors import SimConfigError

if TYPE_CHECKING:
    import numpy.typing as npt

    from hrbr_fuzzy_nav.geometry.course import Course
    from hrbr_fuzzy_nav.metrics import Score
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'MIN_PATH_M',
    'MIN_POSES',
    'Manifest',
    'RealRun',
    'RunEntry',
    'classify_poses',
    'course_stations',
    'distinct_poses',
    'load_manifest',
    'load_run',
    'load_runs',
]

MIN_POSES = 20
"""A run needs at least this many distinct poses to be fitted."""

MIN_PATH_M = 2.0
"""A run must drive at least this far [m] (less is no motion to fit)."""

REPEAT_FRACTION_POSE_ONLY = 0.5
"""Above this share of samples repeating the previous pose, the stamps are not pose times."""

_START_HEADING_M = 0.2
"""The start heading is the direction of the first this many metres driven [m]."""

_RUN_KEYS = ('bag', 'course', 'law', 'speed', 'name')


@dataclass(frozen=True, slots=True)
class RunEntry:
    """One manifest entry (paths already resolved).

    Attributes:
        manifest: the manifest file it came from.
        index: its position in ``runs``.
        name: a label.
        bag: the bag path.
        course: a course file path or a shipped course name.
        law: ``pure_pursuit`` or ``hrbr_fuzzy``.
        speed_mps: the commanded speed [m/s]; the course's when None.
    """

    manifest: Path
    index: int
    name: str
    bag: Path
    course: str
    law: str
    speed_mps: float | None

    @property
    def where(self) -> str:
        """``<manifest>: runs[i]``, the prefix of error messages about this entry."""
        return f'{self.manifest}: runs[{self.index}]'


@dataclass(frozen=True, slots=True)
class Manifest:
    """A validated runs manifest.

    Attributes:
        path: the manifest file.
        runs: its entries, in order.
    """

    path: Path
    runs: tuple[RunEntry, ...]


@dataclass(frozen=True, eq=False)
class RealRun:
    """One real run, reduced to what a closed-loop comparison needs.

    Attributes:
        entry: the manifest entry.
        course: the course driven.
        speed_mps: the commanded speed [m/s].
        kind: ``timed`` or ``pose-only`` (module docstring).
        kind_reason: why it was classified so (one line).
        x_m: the distinct poses, x [m].
        y_m: the distinct poses, y [m].
        t_s: their stamps from the start [s] (``timed`` only; None for ``pose-only``).
        station_m: each distinct pose's distance along the course [m].
        dist_err_line: each distinct pose's cross-track error [m] (PAPER.md §2).
        score: the metrics of the bag as recorded (``hrbr-nav score``).
        n_samples: odometry samples in the bag.
        pose_step_m: median distance between consecutive distinct poses [m].
        pose_step_spread: interquartile range of those distances / the median [1].
        has_twist: the odometry's twist is filled (non-zero somewhere).
        mean_speed_mps: along-course distance / duration for ``timed`` runs [m/s]; else None.
        start: where the run started: the first pose, heading along the first 0.2 m driven.
    """

    entry: RunEntry
    course: Course
    speed_mps: float
    kind: Literal['timed', 'pose-only']
    kind_reason: str
    x_m: FloatArray
    y_m: FloatArray
    t_s: FloatArray | None
    station_m: FloatArray
    dist_err_line: FloatArray
    score: Score
    n_samples: int
    pose_step_m: float
    pose_step_spread: float
    has_twist: bool
    mean_speed_mps: float | None
    start: Pose2D

    @property
    def name(self) -> str:
        """The run's label."""
        return self.entry.name

    @property
    def law(self) -> str:
        """The law driven."""
        return self.entry.law

    def describe(self) -> str:
        """One line: name, law, kind and why, poses and path."""
        return (
            f'{self.name} ({self.law} on {self.course.name}): {self.kind} — {self.kind_reason}; '
            f'{self.x_m.size} distinct poses of {self.n_samples} samples, '
            f'{self.score.path_length_m:.2f} m driven'
        )


def _fail(where: str, field: str, problem: str) -> SimConfigError:
    return SimConfigError(f'{where}: {field}: {problem}')


def load_manifest(path: Path | str) -> Manifest:
    """Read and check a runs manifest (module docstring).

    Args:
        path: the YAML file.

    Returns:
        The manifest with resolved paths.

    Raises:
        SimConfigError: unreadable, not YAML, or a field missing or invalid; the message names
            the file and the field (``runs[1].law``).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding='utf-8')
    except PermissionError:
        raise
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise _fail(str(path), 'runs', f'cannot read the manifest: {reason}') from None
    try:
        data: object = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, 'problem_mark', None)
        field = f'line {mark.line + 1}, column {mark.column + 1}' if mark else 'runs'
        problem = getattr(err, 'problem', None) or str(err).splitlines()[0]
        raise _fail(str(path), field, f'invalid YAML: {problem}') from None
    if not isinstance(data, dict) or 'runs' not in data:
        raise _fail(str(path), 'runs', 'missing: the manifest is a mapping with a runs: list')
    unknown = sorted(str(key) for key in data if key != 'runs')
    if unknown:
        raise _fail(str(path), unknown[0], 'unknown key (the manifest holds only runs:)')
    raw_runs = data['runs']
    if not isinstance(raw_runs, list) or not raw_runs:
        raise _fail(str(path), 'runs', 'must be a non-empty list of runs')
    base = path.parent
    entries = [_entry(path, base, index, raw) for index, raw in enumerate(raw_runs)]
    names = [entry.name for entry in entries]
    for index, name in enumerate(names):
        if names.index(name) != index:
            raise _fail(str(path), f'runs[{index}].name', f'duplicate run name {name!r}')
    return Manifest(path=path, runs=tuple(entries))


def _entry(path: Path, base: Path, index: int, raw: object) -> RunEntry:
    where = f'runs[{index}]'
    if not isinstance(raw, dict):
        raise _fail(str(path), where, 'must be a mapping with bag, course and law')
    for key in raw:
        if key not in _RUN_KEYS:
            known = ', '.join(_RUN_KEYS)
            raise _fail(str(path), f'{where}.{key}', f'unknown key (known: {known})')
    for key in ('bag', 'course', 'law'):
        if key not in raw:
            raise _fail(str(path), f'{where}.{key}', 'missing')
        if not isinstance(raw[key], str) or not raw[key].strip():
            raise _fail(
                str(path), f'{where}.{key}', f'must be a non-empty string, got {raw[key]!r}'
            )
    law = raw['law']
    if law not in law_names():
        raise _fail(
            str(path), f'{where}.law', f'must be one of {", ".join(law_names())}, got {law!r}'
        )
    speed = raw.get('speed')
    if speed is not None and (
        isinstance(speed, bool)
        or not isinstance(speed, (int, float))
        or not math.isfinite(speed)
        or not 0.0 < speed <= MAX_SPEED_MPS
    ):
        # Checked here, so the message names this field, not the bag scored with it.
        raise _fail(
            str(path),
            f'{where}.speed',
            f'must be a speed in (0, {MAX_SPEED_MPS:g}] m/s, got {speed!r}',
        )
    bag = Path(raw['bag'])
    bag = bag if bag.is_absolute() else base / bag
    course = str(raw['course'])
    course_path = Path(course)
    if not course_path.is_absolute() and (base / course_path).exists():
        course = str(base / course_path)
    name = raw.get('name', bag.name.removesuffix('.mcap').removesuffix('.db3'))
    if not isinstance(name, str) or not name:
        raise _fail(str(path), f'{where}.name', f'must be a non-empty string, got {name!r}')
    return RunEntry(
        manifest=path,
        index=index,
        name=name,
        bag=bag,
        course=course,
        law=law,
        speed_mps=None if speed is None else float(speed),
    )


def distinct_poses(x_m: FloatArray, y_m: FloatArray) -> npt.NDArray[np.intp]:
    """Indices of the samples whose position differs from the previous sample's.

    Args:
        x_m: positions x [m].
        y_m: positions y [m].

    Returns:
        Indices into the arrays, the first sample always included.
    """
    changed = (np.diff(x_m) != 0.0) | (np.diff(y_m) != 0.0)
    return np.flatnonzero(np.concatenate(([True], changed)))


def course_stations(
    course: Course, x_m: FloatArray, y_m: FloatArray, yaw_rad: FloatArray | None = None
) -> tuple[FloatArray, FloatArray, int]:
    """Distance along the course and dist_err_line of each pose, by the segment tracker.

    The station is the length of the segments passed plus the projection's progress on the
    active one (PAPER.md §2); it stops at the pose where the tracker reports the course complete.

    Args:
        course: the course.
        x_m: positions x [m].
        y_m: positions y [m].
        yaw_rad: headings [rad] (only θ errors depend on it; zeros if None).

    Returns:
        (station [m], dist_err_line [m], number of poses up to completion).
    """
    waypoints = course.waypoints
    lengths = np.hypot(*np.diff(waypoints, axis=0).T)
    offsets = np.concatenate(([0.0], np.cumsum(lengths)))
    tracker = SegmentTracker(waypoints)
    yaws = np.zeros_like(x_m) if yaw_rad is None else yaw_rad
    station = np.empty(x_m.size)
    error = np.empty(x_m.size)
    n = x_m.size
    for k, (x, y, yaw) in enumerate(zip(x_m.tolist(), y_m.tolist(), yaws.tolist(), strict=True)):
        state = tracker.update(Pose2D(x, y, yaw))
        station[k] = offsets[state.segment] + state.progress * lengths[state.segment]
        error[k] = state.errors.dist_err_line
        if state.complete:
            n = k + 1
            break
    return station[:n], error[:n], n


def classify_poses(
    t_s: FloatArray, x_m: FloatArray, y_m: FloatArray
) -> tuple[Literal['timed', 'pose-only'], str]:
    """Say whether odometry samples are ``timed`` or ``pose-only`` (module docstring), and why.

    The one test ``--from-runs`` and ``--from-bag`` both apply (issue 17 §6).

    Args:
        t_s: the stamps [s].
        x_m: positions x [m].
        y_m: positions y [m].

    Returns:
        The kind and a one-line reason.
    """
    keep = distinct_poses(x_m, y_m)
    return _classify(t_s[keep], len(t_s), keep.size)


def _classify(
    t_s: FloatArray, n_samples: int, n_distinct: int
) -> tuple[Literal['timed', 'pose-only'], str]:
    repeated = 1.0 - n_distinct / n_samples
    if repeated > REPEAT_FRACTION_POSE_ONLY:
        per_pose = n_samples / n_distinct
        return (
            'pose-only',
            f'{100.0 * repeated:.0f} % of the samples repeat the previous pose (one new pose '
            f'per {per_pose:.1f} samples): the stamps are logging steps, not pose times',
        )
    if np.any(np.diff(t_s) <= 0.0):
        return 'pose-only', 'the stamps of distinct poses do not increase'
    return 'timed', 'distinct poses with increasing stamps'


def _has_twist(linear_vel: FloatArray | None, angular_vel: FloatArray | None) -> bool:
    """The odometry's twist is filled: both present, finite, and not all zero."""
    return bool(
        linear_vel is not None
        and angular_vel is not None
        and np.all(np.isfinite(linear_vel))
        and np.all(np.isfinite(angular_vel))
        and (np.any(linear_vel != 0.0) or np.any(angular_vel != 0.0))
    )


def _mean_speed(t_s: FloatArray, station_m: FloatArray) -> float | None:
    """Mean speed along the course of a timed run: station span / duration (None if no time)."""
    duration = float(t_s[-1] - t_s[0])
    span = float(station_m[-1] - station_m[0])
    return span / duration if duration > 0.0 else None


def _start_pose(x_m: FloatArray, y_m: FloatArray) -> Pose2D:
    """The start: the first pose, heading to the first one :data:`_START_HEADING_M` away."""
    away = np.flatnonzero(np.hypot(x_m - x_m[0], y_m - y_m[0]) >= _START_HEADING_M)
    ahead = int(away[0]) if away.size else x_m.size - 1
    return Pose2D(
        float(x_m[0]),
        float(y_m[0]),
        math.atan2(float(y_m[ahead] - y_m[0]), float(x_m[ahead] - x_m[0])),
    )


def _fittable_poses(entry: RunEntry, x_m: FloatArray, y_m: FloatArray) -> npt.NDArray[np.intp]:
    """The indices of the distinct poses of a bag's trajectory, if there is a run to fit.

    Raises:
        SimConfigError: a single pose, less than :data:`MIN_PATH_M` driven or fewer than
            :data:`MIN_POSES` distinct poses; the message names the entry's ``bag``.
    """
    where, field = str(entry.manifest), f'runs[{entry.index}].bag'
    keep = distinct_poses(x_m, y_m)
    if keep.size < 2:
        problem = f'{entry.bag}: a single pose ({x_m.size} samples): nothing to fit'
        raise _fail(where, field, problem)
    path_m = float(np.sum(np.hypot(np.diff(x_m[keep]), np.diff(y_m[keep]))))
    if path_m < MIN_PATH_M:
        problem = (
            f'{entry.bag}: no motion to fit: the robot drove {path_m:.3f} m '
            f'(need >= {MIN_PATH_M:g} m)'
        )
        raise _fail(where, field, problem)
    if keep.size < MIN_POSES:
        problem = f'{entry.bag}: too short: {keep.size} distinct poses (need >= {MIN_POSES})'
        raise _fail(where, field, problem)
    return keep


def load_run(entry: RunEntry) -> RealRun:
    """Read one manifest entry's bag and reduce it (module docstring).

    Args:
        entry: the manifest entry.

    Returns:
        The run.

    Raises:
        SimConfigError: the course or the bag cannot be used, or the run cannot be fitted (too
            short, no motion, a single pose); the message names the manifest entry and the field.
    """
    from hrbr_fuzzy_nav.evaluation.bag_score import score_bag  # noqa: PLC0415 - rosbags/mcap: heavy

    where = str(entry.manifest)
    prefix = f'runs[{entry.index}].'
    try:
        course = load_course(entry.course)
    except InputError as err:
        raise _fail(where, f'{prefix}course', str(err)) from None
    speed_mps = course.speed_mps if entry.speed_mps is None else entry.speed_mps
    try:
        real_score, bag = score_bag(entry.bag, course=course, speed_mps=speed_mps)
    except InputError as err:
        raise _fail(where, f'{prefix}bag', str(err)) from None
    trajectory = bag.trajectory
    n_samples = len(trajectory)
    keep = _fittable_poses(entry, trajectory.x_m, trajectory.y_m)
    x_m, y_m = trajectory.x_m[keep], trajectory.y_m[keep]
    steps = np.hypot(np.diff(x_m), np.diff(y_m))
    kind, reason = _classify(trajectory.t_s[keep], n_samples, keep.size)
    station, error, n = course_stations(course, x_m, y_m, trajectory.yaw_rad[keep])
    if station[-1] - station[0] < MIN_PATH_M:
        raise _fail(
            where,
            f'{prefix}course',
            f'the run advances only {station[-1] - station[0]:.2f} m along {course.name}: '
            'is it the course that was driven?',
        )
    q1, median, q3 = np.percentile(steps[:n], [25.0, 50.0, 75.0])
    t_s: FloatArray | None = None
    mean_speed: float | None = None
    if kind == 'timed':
        t_s = trajectory.t_s[keep][:n] - float(trajectory.t_s[keep][0])
        mean_speed = _mean_speed(t_s, station)
    return RealRun(
        entry=entry,
        course=course,
        speed_mps=speed_mps,
        kind=kind,
        kind_reason=reason,
        x_m=x_m[:n],
        y_m=y_m[:n],
        t_s=t_s,
        station_m=station,
        dist_err_line=error,
        score=real_score,
        n_samples=n_samples,
        pose_step_m=float(median),
        pose_step_spread=float((q3 - q1) / median) if median > 0.0 else math.inf,
        has_twist=_has_twist(bag.odom_linear_vel, bag.odom_angular_vel),
        mean_speed_mps=mean_speed,
        start=_start_pose(x_m, y_m),
    )


def load_runs(path: Path | str) -> tuple[RealRun, ...]:
    """Load a manifest and every run it lists (:func:`load_manifest`, :func:`load_run`)."""
    manifest = load_manifest(path)
    return tuple(load_run(entry) for entry in manifest.runs)
