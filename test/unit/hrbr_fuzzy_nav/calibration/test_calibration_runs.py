"""Closed-loop calibration to runs (hrbr_fuzzy_nav/calibration/runs.py, fit.py, validate.py).

A kinematic plant with known parameters drives course C with pure pursuit; its run is recorded
as a bag, either timed (one sample per pose, monotonic stamps, twist) or pose-only (each pose
repeated over several logging rows, stamps = rows × 0.01 s, zero twist, as in the paper's logs).
The closed-loop fit must recover the plant's parameters within the uncertainty it states. The
kinematic model is used as the plant because a dynamic closed-loop fit costs minutes.
"""

from __future__ import annotations

from dataclasses import replace
import math
from typing import TYPE_CHECKING

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.calibration.fit import fit_runs
from hrbr_fuzzy_nav.calibration.runs import load_manifest, load_runs
from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.control.registry import law_params
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from hrbr_fuzzy_nav.geometry.course import load_course
from hrbr_fuzzy_nav.runner import run_law
from sim_jackal.errors import SimConfigError
from sim_jackal.kinematic import KinematicJackal, KinematicParams

if TYPE_CHECKING:
    from pathlib import Path

    from hrbr_fuzzy_nav.types import FloatArray

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
ODOMETRY = 'nav_msgs/msg/Odometry'
TWIST = 'geometry_msgs/msg/Twist'


def twist_cdr(linear_vel: float, angular_vel: float) -> bytes:
    """A serialized geometry_msgs/Twist."""
    vector3 = TYPESTORE.types['geometry_msgs/msg/Vector3']
    msg = TYPESTORE.types[TWIST](
        linear=vector3(x=linear_vel, y=0.0, z=0.0), angular=vector3(x=0.0, y=0.0, z=angular_vel)
    )
    return bytes(TYPESTORE.serialize_cdr(msg, TWIST))


def yaw_quaternion(yaw_rad: float) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w) of a pure yaw."""
    return (0.0, 0.0, math.sin(yaw_rad / 2.0), math.cos(yaw_rad / 2.0))


PLANT = KinematicParams(
    use_wheel_saturation=False,
    speed_gain=0.8,
    delay_s=0.06,
    turn_time_constant_s=0.08,
    speed_time_constant_s=0.1,
    dt_s=0.005,
)
"""A robot slower than commanded with a long delay (the fit starts from 1.0 / 0.075 / 0.1)."""

POSE_NOISE_M = 0.0005
"""Odometry jitter added to the plant's poses (seeded), so that the residual is not zero."""

BIAS_ALLOWANCE = 0.02
"""Relative allowance beyond 3σ: the σ are statistical, and pose noise biases the measured path
length (fit.py docstring) by an amount they do not include."""


def _odometry_cdr(  # noqa: PLR0917 - one message's fields
    stamp_ns: int, x_m: float, y_m: float, yaw_rad: float, v_mps: float, omega_radps: float
) -> bytes:
    t = TYPESTORE.types
    qx, qy, qz, qw = yaw_quaternion(yaw_rad)
    vector3 = t['geometry_msgs/msg/Vector3']
    msg = t[ODOMETRY](
        header=t['std_msgs/msg/Header'](
            stamp=t['builtin_interfaces/msg/Time'](
                sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9
            ),
            frame_id='odom',
        ),
        child_frame_id='base_link',
        pose=t['geometry_msgs/msg/PoseWithCovariance'](
            pose=t['geometry_msgs/msg/Pose'](
                position=t['geometry_msgs/msg/Point'](x=x_m, y=y_m, z=0.0),
                orientation=t['geometry_msgs/msg/Quaternion'](x=qx, y=qy, z=qz, w=qw),
            ),
            covariance=np.zeros(36),
        ),
        twist=t['geometry_msgs/msg/TwistWithCovariance'](
            twist=t['geometry_msgs/msg/Twist'](
                linear=vector3(x=v_mps, y=0.0, z=0.0),
                angular=vector3(x=0.0, y=0.0, z=omega_radps),
            ),
            covariance=np.zeros(36),
        ),
    )
    return bytes(TYPESTORE.serialize_cdr(msg, ODOMETRY))


def _plant_trace(plant: KinematicParams, law: str, course_name: str) -> tuple[FloatArray, ...]:
    course = load_course(course_name)
    result = run_law(
        course, law_params(law, speed_mps=course.speed_mps), KinematicJackal(params=plant)
    )
    rng = np.random.default_rng(7)
    noise = rng.normal(0.0, POSE_NOISE_M, size=(result.trace.shape[0], 2))
    noise[:5] = 0.0  # at rest at the start
    return (
        result.column('t_s'),
        result.column('x_m') + noise[:, 0],
        result.column('y_m') + noise[:, 1],
        result.column('yaw_rad'),
        result.column('omega_cmd'),
    )


def record_plant_bag(
    path: Path,
    *,
    timed: bool,
    plant: KinematicParams = PLANT,
    law: str = 'pure_pursuit',
    course: str = 'course2_c',
) -> Path:
    """Drive the plant on ``course`` (C) and record it, timed or pose-only (module docstring)."""
    t_s, x_m, y_m, yaw_rad, omega = _plant_trace(plant, law, course)
    topics = {'/odometry/filtered': ODOMETRY, '/cmd_vel': TWIST}
    with BagRecorder(path, topics=topics) as recorder:
        row = 0
        for k in range(t_s.size):
            if timed:
                v = 0.0 if k == 0 else math.hypot(x_m[k] - x_m[k - 1], y_m[k] - y_m[k - 1]) / 0.02
                stamps = [round(t_s[k] * 1e9)]
                twist = (v, float(omega[k - 1]) if k else 0.0)
            else:
                repeats = 3 + k % 5  # 3..7 rows per pose, as irregular as the paper's logger
                stamps = [round((row + j) * 0.01 * 1e9) for j in range(repeats)]
                row += repeats
                twist = (0.0, 0.0)
            for stamp_ns in stamps:
                recorder.write(
                    '/odometry/filtered',
                    stamp_ns,
                    _odometry_cdr(
                        stamp_ns, float(x_m[k]), float(y_m[k]), float(yaw_rad[k]), *twist
                    ),
                )
                recorder.write('/cmd_vel', stamp_ns, twist_cdr(2.0, float(omega[k])))
    return path


def write_manifest(path: Path, runs: list[dict[str, object]]) -> Path:
    """A manifest with these entries (YAML flow mappings)."""
    import yaml

    path.write_text(yaml.safe_dump({'runs': runs}), encoding='utf-8')
    return path


@pytest.fixture(scope='module')
def plant_bags(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Timed and pose-only recordings of the plant, and manifests for each."""
    folder = tmp_path_factory.mktemp('plant')
    record_plant_bag(folder / 'timed', timed=True)
    record_plant_bag(folder / 'pose_only', timed=False)
    entry = {'course': 'course2_c', 'law': 'pure_pursuit'}
    return {
        'timed': write_manifest(folder / 'timed.yaml', [{**entry, 'bag': 'timed'}]),
        'pose-only': write_manifest(folder / 'pose_only.yaml', [{**entry, 'bag': 'pose_only'}]),
    }


@pytest.mark.parametrize('kind', ['timed', 'pose-only'])
def test_runs_are_classified_and_reduced(plant_bags: dict[str, Path], kind: str) -> None:
    (run,) = load_runs(plant_bags[kind])
    assert run.kind == kind
    assert run.has_twist == (kind == 'timed')
    assert (run.t_s is not None) == (kind == 'timed')
    # Distinct poses only; the pose-only bag repeats each over 3..7 rows.
    assert run.n_samples > 4 * run.x_m.size if kind == 'pose-only' else True
    assert run.station_m[-1] == pytest.approx(load_course('course2_c').length_m, abs=0.5)
    assert run.score.completed


@pytest.mark.slow
@pytest.mark.parametrize('kind', ['timed', 'pose-only'])
def test_closed_loop_fit_recovers_the_plant_within_its_uncertainty(
    plant_bags: dict[str, Path], kind: str
) -> None:
    runs = load_runs(plant_bags[kind])
    fit = fit_runs(runs, model='kinematic', global_stage=False, max_evaluations=40)
    truth = {'speed_gain': 0.8, 'delay_s': 0.06, 'turn_time_constant_s': 0.08}
    if kind == 'timed':
        truth['turn_gain'] = 1.0
    assert {v.parameter.name for v in fit.values} == set(truth)
    for name, value in truth.items():
        item = fit.value(name)
        assert item.sigma > 0.0
        allowed = 3.0 * item.sigma + BIAS_ALLOWANCE * value
        assert abs(item.value - value) <= allowed, (name, item.value, item.sigma)
    # Speed is well determined: a 0.8 gain is not confused with the 1.0 start.
    assert fit.value('speed_gain').sigma < 0.02
    assert fit.cost < fit.start_cost


@pytest.mark.slow
def test_timed_runs_separate_turn_gain_from_speed(tmp_path: Path) -> None:
    plant = replace(PLANT, turn_gain=1.15)
    record_plant_bag(tmp_path / 'bag', timed=True, plant=plant)
    manifest = write_manifest(
        tmp_path / 'm.yaml', [{'bag': 'bag', 'course': 'course2_c', 'law': 'pure_pursuit'}]
    )
    fit = fit_runs(load_runs(manifest), model='kinematic', global_stage=False, max_evaluations=40)
    for name, value in (('turn_gain', 1.15), ('speed_gain', 0.8)):
        item = fit.value(name)
        allowed = 3.0 * item.sigma + BIAS_ALLOWANCE * value
        assert abs(item.value - value) <= allowed, (name, item.value, item.sigma)


def test_validate_cli_prints_the_table_and_json(
    plant_bags: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    config = tmp_path / 'plant.yaml'
    values = '\n'.join(
        f'  {name}: {getattr(PLANT, name)}'
        for name in ('speed_gain', 'delay_s', 'turn_time_constant_s', 'speed_time_constant_s')
    )
    config.write_text(f'kinematic:\n  use_wheel_saturation: false\n{values}\n', encoding='utf-8')
    plot = tmp_path / 'v.png'
    args = ['sim', 'validate', '--runs', str(plant_bags['pose-only']), '--model', 'kinematic']
    assert main([*args, '--vehicle-config', str(config), '--plot', str(plot)]) == 0
    out = capsys.readouterr().out
    assert 'pose-only' in out
    assert 'RMSE m sim / real' in out
    assert plot.stat().st_size > 10_000
    assert main([*args, '--vehicle-config', str(config), '--json']) == 0
    import json

    row = json.loads(capsys.readouterr().out.splitlines()[0])
    # The plant's own parameters predict its run (up to the pose noise).
    assert row['rmse_ratio'] == pytest.approx(1.0, abs=0.05)
    assert row['cct_ratio'] == pytest.approx(1.0, abs=0.002)
    assert row['path_rms_m'] < 3 * POSE_NOISE_M


def test_manifest_paths_resolve_relative_to_the_manifest(tmp_path: Path) -> None:
    (tmp_path / 'sub').mkdir()
    manifest = write_manifest(
        tmp_path / 'sub' / 'm.yaml',
        [{'bag': '../bags/a', 'course': 'course2_c', 'law': 'hrbr_fuzzy', 'speed': 1.5}],
    )
    (entry,) = load_manifest(manifest).runs
    assert entry.bag == tmp_path / 'sub' / '../bags/a'
    assert entry.course == 'course2_c'
    assert entry.speed_mps == 1.5
    assert entry.name == 'a'


BAD_MANIFESTS = [
    ('not yaml', 'runs: [', 'invalid YAML'),
    ('no runs', 'other: 1\n', 'runs'),
    ('empty runs', 'runs: []\n', 'runs'),
    ('unknown top key', 'runs: [{bag: b, course: course2_c, law: hrbr_fuzzy}]\nx: 1\n', 'x'),
    ('entry not a mapping', 'runs: [3]\n', 'runs[0]'),
    ('missing law', 'runs: [{bag: b, course: course2_c}]\n', 'runs[0].law'),
    ('bad law', 'runs: [{bag: b, course: course2_c, law: pid}]\n', 'runs[0].law'),
    ('bad speed', 'runs: [{bag: b, course: course2_c, law: hrbr_fuzzy, speed: -1}]', 'speed'),
    ('unknown key', 'runs: [{bag: b, course: course2_c, law: hrbr_fuzzy, lag: 1}]', 'lag'),
    ('missing bag', 'runs: [{bag: nothing, course: course2_c, law: hrbr_fuzzy}]', 'runs[0].bag'),
    ('bad course', 'runs: [{bag: b, course: nowhere, law: hrbr_fuzzy}]', 'runs[0].course'),
    (
        'duplicate name',
        'runs: [{bag: b, course: course2_c, law: hrbr_fuzzy},'
        ' {bag: b, course: course2_c, law: pure_pursuit}]',
        'runs[1].name',
    ),
]


@pytest.mark.parametrize(
    ('text', 'field'), [c[1:] for c in BAD_MANIFESTS], ids=[c[0] for c in BAD_MANIFESTS]
)
def test_bad_manifests_exit_2_naming_file_and_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, field: str
) -> None:
    manifest = tmp_path / 'runs.yaml'
    manifest.write_text(text, encoding='utf-8')
    assert main(['sim', 'validate', '--runs', str(manifest)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f'error: {manifest}')
    assert field in err[0]


def _bag_with(path: Path, poses: list[tuple[float, float]], *, odometry: bool = True) -> Path:
    topics = {'/odometry/filtered': ODOMETRY, '/cmd_vel': TWIST} if odometry else {'/c': TWIST}
    with BagRecorder(path, topics=topics) as recorder:
        for k, (x_m, y_m) in enumerate(poses):
            stamp_ns = (k + 1) * 20_000_000
            if odometry:
                recorder.write(
                    '/odometry/filtered', stamp_ns, _odometry_cdr(stamp_ns, x_m, y_m, 0.0, 0, 0)
                )
            else:
                recorder.write('/c', stamp_ns, twist_cdr(2.0, 0.0))
    return path


@pytest.mark.parametrize(
    ('case', 'poses', 'odometry', 'problem'),
    [
        ('single pose', [(0.0, 0.0)] * 30, True, 'a single pose'),
        ('no motion', [(0.001 * k, 0.0) for k in range(30)], True, 'no motion'),
        ('too short', [(0.3 * k, 0.0) for k in range(10)], True, 'too short'),
        ('no odometry topic', [(0.0, 0.0)] * 3, False, 'no nav_msgs/msg/Odometry topic'),
    ],
)
def test_unfittable_bags_exit_2_naming_the_entry(  # noqa: PLR0917 - parametrized
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    case: str,
    poses: list[tuple[float, float]],
    odometry: bool,
    problem: str,
) -> None:
    del case
    _bag_with(tmp_path / 'bag', poses, odometry=odometry)
    manifest = write_manifest(
        tmp_path / 'm.yaml', [{'bag': 'bag', 'course': 'course2_c', 'law': 'hrbr_fuzzy'}]
    )
    out = tmp_path / 'k.yaml'
    args = ['sim', 'calibrate', '--from-runs', str(manifest), '--model', 'kinematic', '-o']
    assert main([*args, str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(f'error: {manifest}: runs[0].bag')
    assert problem in err[0]
    assert not out.exists()


def test_fit_refuses_no_runs() -> None:
    with pytest.raises(SimConfigError, match='no runs'):
        fit_runs([], model='kinematic')


def _markdown_row(text: str, first_cells: str) -> list[str]:
    """The cells of the one Markdown table row starting with ``first_cells``."""
    (line,) = [line for line in text.splitlines() if line.startswith(f'| {first_cells} |')]
    return [cell.strip() for cell in line.strip('|').split('|')]


def test_sim_report_tables_agree_with_sim_validate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A reduced report: two pose-only runs of the plant on the short figure eight (a paper
    # course, so the paper's row is there too), two evaluations per leave-one-out fit.
    import json

    import yaml

    from hrbr_fuzzy_nav.resources import config_dir

    for law in ('pure_pursuit', 'hrbr_fuzzy'):
        record_plant_bag(tmp_path / law, timed=False, law=law, course='course1_figure8')
    manifest = write_manifest(
        tmp_path / 'runs.yaml',
        [
            {'name': name, 'bag': law, 'course': 'course1_figure8', 'law': law}
            for name, law in (('pp_8', 'pure_pursuit'), ('fzy_8', 'hrbr_fuzzy'))
        ],
    )
    preset = config_dir() / 'kinematic_real.yaml'
    docs, figure = tmp_path / 'docs' / 'report.md', tmp_path / 'docs' / 'figures' / 'r.png'
    docs.parent.mkdir()
    report = ['sim', 'report', '--runs', str(manifest), '--docs', str(docs)]
    report += ['--figure', str(figure), '--loo-evaluations', '2', '--no-dynamic-loo']
    report += ['--kinematic-preset', str(preset)]
    report += ['--dynamic-preset', str(config_dir() / 'jackal_real.yaml')]
    assert main(report) == 0
    capsys.readouterr()
    text = docs.read_text(encoding='utf-8')
    assert '![paths and e(s)](figures/r.png)' in text
    assert figure.stat().st_size > 10_000
    validate = ['sim', 'validate', '--runs', str(manifest), '--model', 'kinematic']
    assert main([*validate, '--vehicle-config', str(preset), '--json']) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines() if line]
    assert [row['run'] for row in rows] == ['pp_8', 'fzy_8']
    for row in rows:
        cells = _markdown_row(
            text, f'kinematic preset (config/kinematic_real.yaml) | {row["run"]} ({row["law"]})'
        )
        assert cells[2] == (
            f'{row["rmse_sim_m"]:.4f} / {row["rmse_real_m"]:.4f} (×{row["rmse_ratio"]:.2f})'
        )
        assert cells[3].startswith(f'{row["max_error_sim_m"]:.4f} / {row["max_error_real_m"]:.4f}')
        assert cells[4].startswith(f'{row["cct_sim_s"]:.2f} / {row["cct_real_s"]:.2f}')
        assert cells[5] == f'{row["path_rms_m"]:.4f}'
        off = 100 * abs(row['rmse_ratio'] - 1.0)
        assert f'- kinematic preset, {row["run"]}: RMSE off by {off:.1f} %' in text
    # The paper's simulation on course 1 (Table 10) against the same real metrics.
    fuzzy = rows[1]
    cells = _markdown_row(text, "paper's simulation (Table 10) | fzy_8 (hrbr_fuzzy)")
    assert cells[2] == (
        f'0.0828 / {fuzzy["rmse_real_m"]:.4f} (×{0.0828 / fuzzy["rmse_real_m"]:.2f})'
    )
    assert cells[5] == '—'
    # Fitted values as recorded in the preset; one leave-one-out row per run left out.
    fitted = yaml.safe_load(preset.read_text(encoding='utf-8'))['calibration']['fitted']
    cells = _markdown_row(text, 'kinematic | `speed_gain`')
    assert cells[2:4] == [
        f'{fitted["speed_gain"]["value"]:.4f}',
        f'{fitted["speed_gain"]["sigma"]:.4f}',
    ]
    assert _markdown_row(text, 'kinematic | fzy_8')[3] == 'pp_8'
    assert _markdown_row(text, 'kinematic | pp_8')[3] == 'fzy_8'
    assert '| dynamic | pp_8 |' not in text  # --no-dynamic-loo
