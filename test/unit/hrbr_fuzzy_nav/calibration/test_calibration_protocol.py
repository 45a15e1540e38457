"""Tests of the kinematic model's step fit (hrbr_fuzzy_nav/calibration/protocol.py), ``sim``."""

from __future__ import annotations

from dataclasses import replace
import math
from typing import TYPE_CHECKING

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from hrbr_fuzzy_nav.calibration.protocol import (
    FIT_FIELDS,
    QUICK_PROTOCOL,
    CommandSchedule,
    StepCommand,
    calibrate_dynamic,
    calibrate_from_bag,
    fit_kinematic,
    fitted_fields,
    kinematic_config_text,
    pose_rates,
    protocol_schedule,
    record_protocol,
)
from hrbr_fuzzy_nav.cli import main
from hrbr_fuzzy_nav.evaluation.recorder import BagRecorder
from sim_jackal.dynamic.jackal import DynamicJackal
from sim_jackal.errors import SimConfigError
from sim_jackal.kinematic import KinematicJackal, KinematicParams
from sim_jackal.vehicles import make_vehicle

if TYPE_CHECKING:
    from pathlib import Path

    from hrbr_fuzzy_nav.calibration.protocol import CalibrationResult, Recording

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
ODOMETRY = 'nav_msgs/msg/Odometry'
TWIST = 'geometry_msgs/msg/Twist'

# A plant with parameters far from the defaults (0.075, 0.1, 0.1, 1, 0.275 m): wheel mode.
KNOWN = KinematicParams(
    delay_s=0.11,
    speed_time_constant_s=0.17,
    turn_time_constant_s=0.06,
    speed_gain=0.93,
    effective_half_track_m=0.22,
)
# The same for the pure unicycle (use_wheel_saturation false), whose turn is a gain.
KNOWN_UNICYCLE = KinematicParams(
    use_wheel_saturation=False,
    delay_s=0.11,
    speed_time_constant_s=0.17,
    turn_time_constant_s=0.06,
    speed_gain=0.93,
    turn_gain=1.12,
)
# QUICK_PROTOCOL stays below the rim clamp; this one drives the outer wheel into it:
# at (2, ±4) the outer rim target is 0.9782·2 + 0.275·4 = 3.0564 m/s > 2.2 m/s.
SATURATING = (
    *QUICK_PROTOCOL[:-1],
    StepCommand(2.0, 4.0, 2.0),
    StepCommand(2.0, -1.5, 1.0),
    StepCommand(0.0, 0.0, 0.6),
)


def _values(params: KinematicParams) -> list[float]:
    return [getattr(params, name) for name in fitted_fields(params)]


def test_fitted_fields_depend_on_the_mode() -> None:
    common = ('delay_s', 'speed_time_constant_s', 'turn_time_constant_s', 'speed_gain')
    assert fitted_fields(KinematicParams()) == (*common, 'effective_half_track_m')
    assert fitted_fields(KinematicParams(use_wheel_saturation=False)) == (*common, 'turn_gain')
    assert set(FIT_FIELDS) == {*common, 'turn_gain', 'effective_half_track_m'}


def test_protocol_schedule_gives_one_command_per_period() -> None:
    protocol = (StepCommand(1.0, 0.0, 0.04), StepCommand(2.0, -1.0, 0.06))
    schedule, sample_t_s = protocol_schedule(protocol, period_s=0.02)
    np.testing.assert_allclose(schedule.t_s, [0.0, 0.02, 0.04, 0.06, 0.08])
    np.testing.assert_allclose(sample_t_s, [0.02, 0.04, 0.06, 0.08, 0.10])
    np.testing.assert_array_equal(schedule.linear_vel, [1.0, 1.0, 2.0, 2.0, 2.0])
    np.testing.assert_array_equal(schedule.angular_vel, [0.0, 0.0, -1.0, -1.0, -1.0])


@pytest.mark.parametrize(
    ('protocol', 'match'),
    [
        ((StepCommand(1.0, 0.0, 0.03),), r'protocol\[0\]\.hold_s'),
        ((StepCommand(1.0, 0.0, 0.02), StepCommand(math.nan, 0.0, 0.02)), r'protocol\[1\]'),
        ((), 'empty'),
    ],
)
def test_protocol_schedule_rejects_bad_steps(
    protocol: tuple[StepCommand, ...], match: str
) -> None:
    with pytest.raises(SimConfigError, match=match):
        protocol_schedule(protocol)


def test_pose_rates_of_a_circle() -> None:
    # A circle of radius 2 m at ω = 0.5 rad/s (v = 1 m/s), sampled at 10 Hz, starting at
    # heading 3.0 rad so that the heading wraps past ±π. Over an interval the chord is
    # 2 R sin(ωΔt/2) along the mid heading, so the differenced speed is
    # v sinc(ωΔt/2) = 1 · sin(0.025)/0.025 and the yaw rate exactly 0.5.
    t_s = np.asarray(0.1 * np.arange(40), dtype=np.float64)
    yaw = 3.0 + 0.5 * t_s
    x_m = np.asarray(2.0 * np.sin(yaw), dtype=np.float64)
    y_m = np.asarray(-2.0 * np.cos(yaw), dtype=np.float64)
    wrapped = np.asarray(np.remainder(yaw + math.pi, 2 * math.pi) - math.pi, dtype=np.float64)
    rates = pose_rates(t_s, x_m, y_m, wrapped)
    np.testing.assert_allclose(rates.t_s, t_s[:-1] + 0.05)
    np.testing.assert_allclose(rates.v_mps, math.sin(0.025) / 0.025, rtol=1e-12)
    np.testing.assert_allclose(rates.omega_radps, 0.5, rtol=1e-9)


@pytest.mark.parametrize('protocol', [QUICK_PROTOCOL, SATURATING], ids=['quick', 'saturating'])
def test_fit_recovers_known_kinematic_parameters(protocol: tuple[StepCommand, ...]) -> None:
    # Identity check: the plant is itself a kinematic model, so the fit must find its
    # parameters (the effective half track included) and a zero residual, from the defaults.
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN), protocol)
    result = fit_kinematic(schedule, recording.t_s, recording.response())
    np.testing.assert_allclose(_values(result.params), _values(KNOWN), rtol=1e-6, atol=1e-7)
    assert result.params.effective_half_track_m == pytest.approx(0.22, rel=1e-6)
    assert result.params.turn_gain == 1.0  # not fitted in this mode
    assert result.rms_v_mps < 1e-9
    assert result.rms_omega_radps < 1e-9
    assert result.initial_rms_v_mps > 0.05  # the defaults are visibly wrong for this plant
    assert result.initial_params == KinematicParams()


def test_saturating_protocol_reaches_the_rim_clamp() -> None:
    # The plant's steady state at (2, 4) is the hand-worked clamped one (test_kinematic.py):
    # v* = 0.93 · 1.5282 = 1.42123 m/s, ω* = 1.3436 / (2 · 0.22) = 3.05364 rad/s, so the fit
    # above really had a saturated wheel in its data. The step lasts 11 τ_v after the delay:
    # e^(−11) ≈ 2e-5 of the gap is left.
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN), SATURATING)
    at_end_of_step = np.flatnonzero(schedule.angular_vel == 4.0)[-1]
    assert recording.v_mps[at_end_of_step] == pytest.approx(0.93 * 1.5282, abs=1e-4)
    assert recording.omega_radps[at_end_of_step] == pytest.approx(1.3436 / 0.44, abs=1e-4)


def test_fit_recovers_known_unicycle_parameters() -> None:
    # The flag off: the old five parameters, the turn gain among them, are recovered.
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN_UNICYCLE), QUICK_PROTOCOL)
    initial = KinematicParams(use_wheel_saturation=False)
    result = fit_kinematic(schedule, recording.t_s, recording.response(), initial=initial)
    np.testing.assert_allclose(
        _values(result.params), _values(KNOWN_UNICYCLE), rtol=1e-6, atol=1e-7
    )
    assert result.params.use_wheel_saturation is False
    assert result.params.effective_half_track_m == KinematicParams().effective_half_track_m


def test_fit_from_poses_recovers_known_parameters() -> None:
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN), QUICK_PROTOCOL)
    rates = pose_rates(recording.t_s, recording.x_m, recording.y_m, recording.yaw_rad)
    result = fit_kinematic(schedule, recording.t_s, rates, from_poses=True)
    np.testing.assert_allclose(_values(result.params), _values(KNOWN), rtol=1e-5, atol=1e-6)


def test_fit_rejects_too_few_samples() -> None:
    schedule = CommandSchedule(np.zeros(3), np.ones(3), np.zeros(3))
    plant = pose_rates(np.arange(4.0), np.arange(4.0), np.zeros(4), np.zeros(4))
    with pytest.raises(SimConfigError, match='at least 10'):
        fit_kinematic(schedule, np.arange(4.0), plant)


def test_quick_dynamic_fit_beats_the_defaults() -> None:
    result = calibrate_dynamic(protocol=QUICK_PROTOCOL, protocol_name='quick')
    assert result.rms_v_mps < result.initial_rms_v_mps
    assert result.rms_omega_radps < result.initial_rms_omega_radps
    # The dynamic model's own delay is 0.075 s and its wheel loop adds lag, never lead.
    assert 0.070 < result.params.delay_s < 0.12
    assert "protocol 'quick'" in result.source


def _t(name: str) -> type:
    """A message class of the Jazzy typestore (as bag_builders.py of the evaluation tests)."""
    return TYPESTORE.types[name]


def _odometry_cdr(stamp_ns: int, x_m: float, y_m: float, yaw_rad: float) -> bytes:
    msg = _t(ODOMETRY)(
        header=_t('std_msgs/msg/Header')(
            stamp=_t('builtin_interfaces/msg/Time')(
                sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9
            ),
            frame_id='odom',
        ),
        child_frame_id='base_link',
        pose=_t('geometry_msgs/msg/PoseWithCovariance')(
            pose=_t('geometry_msgs/msg/Pose')(
                position=_t('geometry_msgs/msg/Point')(x=x_m, y=y_m, z=0.0),
                orientation=_t('geometry_msgs/msg/Quaternion')(
                    x=0.0, y=0.0, z=math.sin(yaw_rad / 2), w=math.cos(yaw_rad / 2)
                ),
            ),
            covariance=np.zeros(36),
        ),
        twist=_t('geometry_msgs/msg/TwistWithCovariance')(
            twist=_twist(0.0, 0.0), covariance=np.zeros(36)
        ),
    )
    return bytes(TYPESTORE.serialize_cdr(msg, ODOMETRY))


def _twist(linear_vel: float, angular_vel: float) -> object:
    vector3 = _t('geometry_msgs/msg/Vector3')
    return _t(TWIST)(
        linear=vector3(x=linear_vel, y=0.0, z=0.0), angular=vector3(x=0.0, y=0.0, z=angular_vel)
    )


def _write_bag(
    path: Path, schedule: CommandSchedule, recording: Recording, *, with_commands: bool = True
) -> None:
    """Record a run as a robot would: 50 Hz odometry and the controller's Twist answers.

    Odometry is received 0.5 ms after its stamp; each command answers an odometry sample the
    moment it arrives. Commands are logged on the receive clock, so read_bag places each one
    on the stamp of the sample it answers, which is when the simulated vehicle received it.
    """
    t0_ns = 1_700_000_000_000_000_000
    topics = {'/odometry/filtered': ODOMETRY}
    if with_commands:
        topics['/cmd_vel'] = TWIST
    with BagRecorder(path, topics=topics) as recorder:
        # The pose at time 0 (rest at the origin), then one sample per period.
        samples = [
            (0.0, 0.0, 0.0, 0.0),
            *zip(
                recording.t_s.tolist(),
                recording.x_m.tolist(),
                recording.y_m.tolist(),
                recording.yaw_rad.tolist(),
                strict=True,
            ),
        ]
        for k, (t_s, x_m, y_m, yaw_rad) in enumerate(samples):
            stamp_ns = t0_ns + round(t_s * 1e9)
            odometry = _odometry_cdr(stamp_ns, x_m, y_m, yaw_rad)
            recorder.write('/odometry/filtered', stamp_ns + 500_000, odometry)
            if with_commands and k < schedule.t_s.size:
                data = TYPESTORE.serialize_cdr(
                    _twist(float(schedule.linear_vel[k]), float(schedule.angular_vel[k])), TWIST
                )
                recorder.write('/cmd_vel', stamp_ns + 500_000, bytes(data))


def test_bag_fit_of_a_known_kinematic_plant(tmp_path: Path) -> None:
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN), QUICK_PROTOCOL)
    _write_bag(tmp_path / 'bag', schedule, recording)
    result = calibrate_from_bag(tmp_path / 'bag')
    np.testing.assert_allclose(_values(result.params), _values(KNOWN), rtol=1e-4, atol=1e-5)
    assert result.n_samples == recording.t_s.size  # one rate per odometry interval


@pytest.fixture(scope='module')
def dynamic_quick() -> tuple[CommandSchedule, Recording]:
    """The dynamic model driven through the quick protocol (about 0.4 s of wall time)."""
    return record_protocol(DynamicJackal(), QUICK_PROTOCOL)


def test_bag_fit_agrees_with_direct_fit_on_the_dynamic_model(
    tmp_path: Path, dynamic_quick: tuple[CommandSchedule, Recording]
) -> None:
    schedule, recording = dynamic_quick
    direct = fit_kinematic(schedule, recording.t_s, recording.response())
    _write_bag(tmp_path / 'bag', schedule, recording)
    from_bag = calibrate_from_bag(tmp_path / 'bag')
    # Tolerances: the two fits see the same motion through different sensors (the state's
    # velocities vs pose differences over 20 ms, which average the dynamic model's
    # 25-50 Hz wheel-loop ripple differently). Agreement is asked to a level below what
    # matters in closed loop: delay within 2 ms (a tenth of the odometry period, the
    # tolerance of the delay validation test), speed gain and effective half track (the turn
    # gain of this mode) within 1 % (2 cm/s at 2 m/s), time constants within 10 ms (a tenth of
    # their size).
    assert from_bag.params.delay_s == pytest.approx(direct.params.delay_s, abs=0.002)
    assert from_bag.params.speed_gain == pytest.approx(direct.params.speed_gain, rel=0.01)
    assert from_bag.params.effective_half_track_m == pytest.approx(
        direct.params.effective_half_track_m, rel=0.01
    )
    for name in ('speed_time_constant_s', 'turn_time_constant_s'):
        assert getattr(from_bag.params, name) == pytest.approx(
            getattr(direct.params, name), abs=0.01
        )


def test_bag_without_commands_is_refused(
    tmp_path: Path, dynamic_quick: tuple[CommandSchedule, Recording]
) -> None:
    schedule, recording = dynamic_quick
    _write_bag(tmp_path / 'bag', schedule, recording, with_commands=False)
    with pytest.raises(SimConfigError, match='no velocity command topic'):
        calibrate_from_bag(tmp_path / 'bag')


def _result() -> CalibrationResult:
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN), QUICK_PROTOCOL)
    return fit_kinematic(schedule, recording.t_s, recording.response(), source='test plant')


def test_config_text_loads_back_through_make_vehicle(tmp_path: Path) -> None:
    result = _result()
    path = tmp_path / 'kinematic.yaml'
    text = kinematic_config_text(result)
    path.write_text(text, encoding='utf-8')
    vehicle = make_vehicle('kinematic', config_path=path)
    assert isinstance(vehicle, KinematicJackal)
    np.testing.assert_allclose(_values(vehicle.params), _values(KNOWN), atol=5e-5)
    assert vehicle.params.dt_s == KinematicParams().dt_s
    assert vehicle.params.use_wheel_saturation is True
    assert text.startswith('# Kinematic Jackal (sim_jackal/kinematic.py)')
    assert 'against the test plant' in text
    assert '  use_wheel_saturation: true\n' in text


def test_config_text_of_a_unicycle_fit_loads_back(tmp_path: Path) -> None:
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN_UNICYCLE), QUICK_PROTOCOL)
    result = fit_kinematic(
        schedule,
        recording.t_s,
        recording.response(),
        initial=KinematicParams(use_wheel_saturation=False),
    )
    path = tmp_path / 'kinematic.yaml'
    path.write_text(kinematic_config_text(result), encoding='utf-8')
    vehicle = make_vehicle('kinematic', config_path=path)
    assert isinstance(vehicle, KinematicJackal)
    assert vehicle.params.use_wheel_saturation is False
    np.testing.assert_allclose(_values(vehicle.params), _values(KNOWN_UNICYCLE), atol=5e-5)


def test_cli_calibrate_from_bag_writes_config_and_refuses_overwrite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    schedule, recording = record_protocol(KinematicJackal(params=KNOWN), QUICK_PROTOCOL)
    _write_bag(tmp_path / 'bag', schedule, recording)
    out = tmp_path / 'cal.yaml'
    assert main(['sim', 'calibrate', '--from-bag', str(tmp_path / 'bag'), '-o', str(out)]) == 0
    printed = capsys.readouterr().out
    assert 'RMS residual v' in printed
    assert f'wrote {out}' in printed
    vehicle = make_vehicle('kinematic', config_path=out)
    assert isinstance(vehicle, KinematicJackal)
    assert vehicle.params.delay_s == pytest.approx(KNOWN.delay_s, abs=1e-4)
    before = out.read_text(encoding='utf-8')
    out.write_text(before + '# marker\n', encoding='utf-8')
    args = ['sim', 'calibrate', '--from-bag', str(tmp_path / 'bag'), '-o', str(out)]
    assert main(args) == 2
    assert 'exists already' in capsys.readouterr().err
    assert out.read_text(encoding='utf-8').endswith('# marker\n')  # untouched
    assert main([*args, '--force']) == 0
    assert out.read_text(encoding='utf-8') == before


@pytest.mark.parametrize(
    ('extra', 'match'),
    [
        (['--from-bag', 'missing_bag'], 'missing_bag'),
        (['--initial', 'missing.yaml'], 'missing.yaml'),
        (['-o', '.'], '.: -o: is a directory, not a file'),  # a missing folder is created
        (['--from-bag', 'missing_bag', '--quick'], '--quick'),
    ],
)
def test_cli_bad_input_exits_2(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    match: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    args = ['sim', 'calibrate', '-o', str(tmp_path / 'out.yaml'), *extra]
    assert main(args) == 2
    assert match in capsys.readouterr().err
    assert not (tmp_path / 'out.yaml').exists()


def test_cli_quick_dynamic_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / 'cal.yaml'
    assert main(['sim', 'calibrate', '--quick', '--json', '-o', str(out)]) == 0
    printed = capsys.readouterr().out
    assert '"rms_v_mps"' in printed
    assert "protocol 'quick'" in out.read_text(encoding='utf-8')


def _pose_only(recording: Recording, rows_per_pose: int = 10) -> Recording:
    """The recording as the paper's Simulink logger wrote it: each pose over several rows."""
    n = recording.t_s.size * rows_per_pose
    period_s = float(recording.t_s[1] - recording.t_s[0]) / rows_per_pose
    return replace(
        recording,
        t_s=period_s * np.arange(1, n + 1, dtype=np.float64),
        **{
            name: np.repeat(getattr(recording, name), rows_per_pose)
            for name in ('x_m', 'y_m', 'yaw_rad', 'v_mps', 'omega_radps')
        },
    )


def test_a_pose_only_bag_is_refused_and_the_closed_loop_fit_named(
    tmp_path: Path,
    dynamic_quick: tuple[CommandSchedule, Recording],
    capsys: pytest.CaptureFixture[str],
) -> None:
    # Issue 17 §6: on the paper's pp_C log the step fit wrote speed_gain 0.36 (residual 2.68 m/s).
    schedule, recording = dynamic_quick
    _write_bag(tmp_path / 'bag', schedule, _pose_only(recording))
    out = tmp_path / 'k.yaml'
    assert main(['sim', 'calibrate', '--from-bag', str(tmp_path / 'bag'), '-o', str(out)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert err[0].startswith(f'error: {tmp_path / "bag"}: /odometry/filtered: a pose-only ')
    assert '90 % of the samples repeat the previous pose' in err[0]
    assert 'hrbr-nav sim calibrate --from-runs RUNS.yaml' in err[0]
    assert not out.exists()
