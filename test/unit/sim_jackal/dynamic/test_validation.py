"""Validation of the dynamic Jackal (issue 3 §2); each assertion message carries the measurement.

Expected values come from hand formulas (static penetration (m g / 4K)^(2/3), the command
mapping 0.9782 · v, the kinematic skid-steer bound) or from a second run of the model that
differs in one setting only (zero delay, a finer step); never from a stored output.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from sim_jackal.dynamic import integrator
from sim_jackal.dynamic.contact import rim_point_angles_rad
from sim_jackal.dynamic.jackal import DynamicJackal, static_equilibrium
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.dynamic.terrain import PlaneTerrain

CONTROL_S = 0.02
MASS_KG = 16.523 + 4 * 0.477
WEIGHT_N = MASS_KG * 9.81
DELTA_STATIC_M = (WEIGHT_N / 4 / 1e6) ** (2 / 3)  # 1.2689 mm per wheel
HUB_DROP_M = 0.098 + 0.0345  # body origin above the lowest rim point


def _drive(sim: DynamicJackal, linear: float, angular: float, seconds: float) -> list[float]:
    """Hold a command at 50 Hz; return the unwrapped yaw after each period."""
    yaws = []
    yaw = sim.state.yaw_rad
    unwrapped = yaw
    for _ in range(round(seconds / CONTROL_S)):
        state = sim.step(linear, angular, CONTROL_S)
        unwrapped += math.remainder(state.yaw_rad - yaw, 2 * math.pi)
        yaw = state.yaw_rad
        yaws.append(unwrapped)
    return yaws


def test_at_rest_after_one_second() -> None:
    sim = DynamicJackal()
    _drive(sim, 0.0, 0.0, 1.0)
    state = sim.state
    speed = float(np.linalg.norm(sim.v[:3]))
    assert speed < 1e-3, f'body speed after 1 s at rest: {speed:.3e} m/s'
    # Hand estimate: every wheel sinks by the static penetration.
    z_hand = HUB_DROP_M - DELTA_STATIC_M
    assert abs(state.z_m - z_hand) < 1e-3, f'height {state.z_m:.6f} m vs {z_hand:.6f} m'
    assert abs(state.z_m - z_hand) < 1e-4, f'height {state.z_m:.6f} m vs {z_hand:.6f} m'
    q_eq, _ = static_equilibrium(sim.model, sim.params)
    assert abs(state.z_m - q_eq[2]) < 1e-5, f'height {state.z_m:.7f} m vs {q_eq[2]:.7f} m'
    summary = sim.contact_summary
    assert summary.world_force_z_n == pytest.approx(WEIGHT_N, rel=1e-4), (
        f'normal forces sum to {summary.world_force_z_n:.4f} N, m g = {WEIGHT_N:.4f} N'
    )
    assert summary.contact_count == 4, f'{summary.contact_count} points in contact'
    mean_delta = summary.penetration_sum_m / summary.contact_count
    # √δ law: f = K δ^1.5, so δ = (m g / 4K)^(2/3) (the COM offset loads the wheels unevenly).
    assert mean_delta == pytest.approx(DELTA_STATIC_M, rel=0.01), (
        f'mean penetration {mean_delta * 1e3:.4f} mm vs {DELTA_STATIC_M * 1e3:.4f} mm'
    )


def test_straight_two_metres_per_second() -> None:
    sim = DynamicJackal()
    speeds = []
    for _ in range(round(5.0 / CONTROL_S)):
        speeds.append(sim.step(2.0, 0.0, CONTROL_S).v_mps)
    steady = float(np.mean(speeds[-50:]))
    ripple = float(np.ptp(speeds[-50:]))
    ratio = steady / (0.9782 * 2.0)
    # Band: the rim target is 0.9782 · 2 m/s; a 32-point rim rolls like a polygon, whose hub
    # advances r sin(π/N)/(π/N) = 0.9984 r per radian, and the compliant tangential contact
    # creeps a little under rolling resistance; a sticking wheel cannot outrun its rim.
    assert 0.99 < ratio <= 1.0, f'steady speed {steady:.4f} m/s, ratio {ratio:.4f}'
    assert ripple < 0.01, f'speed ripple {ripple:.4f} m/s'


@pytest.mark.parametrize('omega', [1.0, 2.0, 4.0])
def test_steady_turn(omega: float) -> None:
    sim = DynamicJackal()
    rates, speeds = [], []
    for _ in range(round(6.0 / CONTROL_S)):
        state = sim.step(1.0, omega, CONTROL_S)
        rates.append(state.omega_radps)
        speeds.append(state.v_mps)
    achieved = float(np.mean(rates[-100:]))
    ratio = achieved / omega
    # Bounds: the mapping's 0.275 m lever exceeds the half track 0.1878 m, so a wheel that
    # never slipped sideways would turn 0.55 / 0.37559 = 1.46 times the command; lateral
    # scrubbing of the skid-steer lowers that, and the mapping aims at about the command.
    assert 0.9 < ratio < 1.46, (
        f'v=1, ω={omega}: yaw rate {achieved:.4f} rad/s (ratio {ratio:.4f}), '
        f'speed {np.mean(speeds[-100:]):.4f} m/s'
    )


def _response(delay_s: float) -> tuple[float, float]:
    """Command 1 m/s at t = 0.2 s; return (torque onset time, time speed crosses 0.5 m/s)."""
    sim = DynamicJackal(delay_s=delay_s)
    _drive(sim, 0.0, 0.0, 0.2)
    t_cmd = sim.time_s
    dt = sim.params.dt_s
    onset = math.nan
    previous = (sim.time_s, sim.state.v_mps)
    while sim.time_s < t_cmd + 0.6:
        t_before = sim.time_s
        state = sim.step(1.0, 0.0, dt)
        if math.isnan(onset) and abs(sim.wheel_torques_nm[0]) > 0.5:
            onset = t_before - t_cmd
        if state.v_mps >= 0.5 > previous[1]:
            frac = (0.5 - previous[1]) / (state.v_mps - previous[1])
            return onset, previous[0] + frac * (state.t_s - previous[0]) - t_cmd
        previous = (state.t_s, state.v_mps)
    pytest.fail('the robot never reached 0.5 m/s')


def test_command_delay_measured_from_the_response() -> None:
    onset, crossing = _response(0.075)
    onset_0, crossing_0 = _response(0.0)
    assert abs(onset - 0.075) <= 0.002, f'wheel torque responds {onset:.4f} s after the command'
    assert abs(onset_0) <= 0.002, f'without delay the torque responds after {onset_0:.4f} s'
    shift = crossing - crossing_0
    assert abs(shift - 0.075) <= 0.002, (
        f'speed response delayed by {shift:.4f} s (0.5 m/s at {crossing:.4f} s vs '
        f'{crossing_0:.4f} s without delay)'
    )


def _worst_quaternion_error(seconds: float) -> float:
    sim = DynamicJackal()
    worst = 0.0
    for k in range(round(seconds / CONTROL_S)):
        t = k * CONTROL_S
        sim.step(1.5 + 0.5 * math.sin(0.5 * t), 3.0 * math.sin(0.9 * t), CONTROL_S)
        worst = max(worst, abs(float(np.linalg.norm(sim.q[3:7])) - 1.0))
    return worst


def test_quaternion_stays_unit_over_5_s() -> None:
    worst = _worst_quaternion_error(5.0)
    assert worst < 1e-9, f'| |quat| - 1 | reached {worst:.3e}'


@pytest.mark.slow
def test_quaternion_stays_unit_over_30_s() -> None:
    worst = _worst_quaternion_error(30.0)
    assert worst < 1e-9, f'| |quat| - 1 | reached {worst:.3e}'


def test_no_command_at_rest_never_gains_kinetic_energy() -> None:
    sim = DynamicJackal()
    energies = []
    for _ in range(round(3.0 / CONTROL_S)):
        sim.step(0.0, 0.0, CONTROL_S)
        energies.append(sim.kinetic_energy_j())
    peak = max(energies)
    late = max(energies[-50:])
    assert peak < 1e-6, f'kinetic energy reached {peak:.3e} J with no command'
    assert late <= max(energies[:50]), f'kinetic energy grew: {late:.3e} J in the last second'


def _mechanical_energy(sim: DynamicJackal, q: np.ndarray, v: np.ndarray, t_s: float) -> float:
    """Kinetic + gravity + ground spring energy (0.4 K δ^2.5 + ½ K √δ |u|² per point) [J]."""
    model, data = sim.model, sim.model.createData()
    energy = pin.computeKineticEnergy(model, data, q, v) + pin.computePotentialEnergy(
        model, data, q
    )
    pin.forwardKinematics(model, data, q)
    deformation = sim.contact.deformation_m(t_s)
    angles = rim_point_angles_rad(32, 0.0)
    local = np.stack([0.098 * np.cos(angles), np.zeros(32), 0.098 * np.sin(angles)], axis=1)
    for j in range(4):
        placement = data.oMi[2 + j]
        z = (local @ placement.rotation.T + placement.translation)[:, 2]
        delta = np.maximum(0.0, -z)
        u2 = np.sum(deformation[32 * j : 32 * (j + 1)] ** 2, axis=1)
        energy += float(np.sum(0.4e6 * delta**2.5 + 0.5e6 * np.sqrt(delta) * u2))
    return float(energy)


def test_passive_coast_never_gains_mechanical_energy() -> None:
    """With no drive torque the contact only dissipates: total energy never grows, per step.

    (Kinetic energy alone does grow now and then: the 32-point rim rolls like a polygon and
    trades kinetic for potential energy as the hub rises and falls by 0.47 mm.)
    """
    sim = DynamicJackal()
    q, v = sim.q, sim.v
    v[0] = 1.0
    v[6:] = 1.0 / 0.098
    h, t = sim.params.dt_s, 0.0
    energies = [_mechanical_energy(sim, q, v, t)]
    for _ in range(2000):
        tau = np.array(sim.contact.generalized_force(q.tolist(), v.tolist(), t, h))
        q, v = integrator.step(sim.model, sim.data, q, v, tau, dt_s=h)
        t += h
        energies.append(_mechanical_energy(sim, q, v, t))
    growth = float(np.max(np.diff(energies)))
    assert growth <= 1e-9, f'mechanical energy grew by {growth:.3e} J in one step'
    assert energies[-1] < energies[0], f'{energies[0]:.4f} J -> {energies[-1]:.4f} J'


def _yaw_after_turn(**options: float) -> float:
    sim = DynamicJackal(**options)  # type: ignore[arg-type]
    return _drive(sim, 1.0, 2.0, 3.0)[-1]


def test_step_convergence_of_a_turn() -> None:
    coarse = _yaw_after_turn(dt_s=5e-4)
    fine = _yaw_after_turn(dt_s=2e-4)
    rel = abs(coarse - fine) / abs(fine)
    assert rel < 0.01, f'yaw after 3 s: {coarse:.5f} rad (0.5 ms) vs {fine:.5f} rad (0.2 ms)'


def test_rim_resolution_32_vs_128() -> None:
    coarse = _yaw_after_turn(rim_points=32)
    fine = _yaw_after_turn(rim_points=128)
    rel = abs(coarse - fine) / abs(fine)
    assert rel < 0.05, f'yaw after 3 s: {coarse:.5f} rad (32 points) vs {fine:.5f} rad (128)'


def test_same_commands_same_trajectory_bit_for_bit() -> None:
    runs = []
    for _ in range(2):
        sim = DynamicJackal()
        for k in range(100):
            sim.step(2.0, 3.0 * math.sin(0.1 * k), CONTROL_S)
        runs.append((sim.q, sim.v, sim.contact.deformation_m(sim.time_s)))
    for first, second in zip(runs[0], runs[1], strict=True):
        assert np.array_equal(first, second)


def test_step_advances_exactly_the_duration() -> None:
    sim = DynamicJackal()
    state = sim.step(0.0, 0.0, 0.0123)  # not a multiple of dt_s
    assert state.t_s == 0.0123
    assert sim.step(0.0, 0.0, 0.0).t_s == 0.0123


def test_reset_puts_the_robot_back() -> None:
    sim = DynamicJackal()
    sim.step(2.0, 1.0, 0.5)
    state = sim.reset(x_m=1.0, y_m=-2.0, yaw_rad=2.5)
    assert (state.t_s, state.x_m, state.y_m) == (0.0, 1.0, -2.0)
    assert state.yaw_rad == pytest.approx(2.5)
    assert state.v_mps == 0.0
    assert sim.name == 'dynamic'


def test_holds_still_on_a_slope() -> None:
    sim = DynamicJackal(terrain=PlaneTerrain(slope_x=math.tan(math.radians(15.0))))
    start = sim.state
    _drive(sim, 0.0, 0.0, 1.0)
    state = sim.state
    moved = math.hypot(state.x_m - start.x_m, state.y_m - start.y_m)
    assert moved < 1e-3, f'slid {moved:.2e} m down a 15° slope in 1 s'
    assert state.pitch_rad == pytest.approx(-math.radians(15.0), abs=0.01), (
        f'pitch {math.degrees(state.pitch_rad):.3f}°'
    )


def test_rejects_non_finite_commands() -> None:
    sim = DynamicJackal()
    with pytest.raises(ValueError, match='linear_vel_cmd'):
        sim.step(math.nan, 0.0, 0.02)
    with pytest.raises(ValueError, match='duration_s'):
        sim.step(0.0, 0.0, -1.0)


def test_options_reach_the_parameters() -> None:
    sim = DynamicJackal(JackalParams(), rim_points=64, dt_s=1e-3, delay_s=0.05)
    assert (sim.params.rim_points, sim.params.dt_s, sim.params.delay_s) == (64, 1e-3, 0.05)
    assert sim.contact.rim_points == 64
    with pytest.raises(ValueError, match='dt_s'):
        DynamicJackal(dt_s=0.01)


def test_command_acceleration_limit_ramps_the_command_reaching_the_wheels() -> None:
    # The Jackal controller's 25 rad/s² (jackal_control/config/control.yaml): at 50 Hz an
    # ω step of 2 rad/s reaches the wheels as 0.5, 1.0, 1.5, 2.0 rad/s, after the delay.
    params = JackalParams(cmd_max_angular_accel_radps2=25.0, cmd_max_linear_accel_mps2=20.0)
    sim = DynamicJackal(params, rim_points=8, dt_s=1e-3)
    commands = []
    for _ in range(8):
        sim.step(1.0, 2.0, 0.02)
        commands.append(sim.delay.active(sim.time_s))
    steps = 3  # the first command (t = 0) acts from 75 ms: at the end of the 4th step, 80 ms
    assert commands[steps - 1] == (0.0, 0.0)
    assert [w for _, w in commands[steps:]] == pytest.approx([0.5, 1.0, 1.5, 2.0, 2.0], abs=1e-9)
    assert [v for v, _ in commands[steps:]] == pytest.approx([0.4, 0.8, 1.0, 1.0, 1.0], abs=1e-9)
    plain = DynamicJackal(JackalParams(), rim_points=8, dt_s=1e-3)
    for _ in range(8):
        plain.step(1.0, 2.0, 0.02)
    assert plain.delay.active(plain.time_s) == (1.0, 2.0)  # off: the command itself
    assert sim.state != plain.state


def test_wheel_imu_odometry_is_the_body_pose_without_its_sideways_slip() -> None:
    """``odometry_model: wheel_imu`` reports the pose as the Jackal's EKF estimates it.

    The body is simulated identically (its ground truth is bit for bit the plain model's); the
    reported position is dead-reckoned along the body's yaw at the mean rim speed, so in a
    skidding turn it moves along its own heading while the body slides sideways.
    """
    plain = DynamicJackal(JackalParams())
    ekf = DynamicJackal(JackalParams(odometry_model='wheel_imu'))
    for sim in (plain, ekf):
        sim.reset(x_m=1.0, y_m=-2.0, yaw_rad=0.4)
    assert (ekf.state.x_m, ekf.state.y_m) == (1.0, -2.0)
    rows = []
    for k in range(150):
        omega = 0.0 if k < 50 else 2.0
        rows.append((plain.step(1.5, omega, 0.02), ekf.step(1.5, omega, 0.02), ekf.ground_truth))
    truth, odom, body = rows[-1]
    assert body == truth  # the physics is the same
    assert odom.yaw_rad == truth.yaw_rad
    assert odom.omega_radps == truth.omega_radps
    assert odom.v_lateral_mps == 0.0
    assert abs(truth.v_lateral_mps) > 0.1  # the body skids in the turn
    # The launch spins the wheels (the encoders run ahead of the ground); at a steady speed on
    # the straight the two advance alike.
    (plain_a, odom_a, _), (plain_b, odom_b, _) = rows[39], rows[49]
    advance_truth = math.hypot(plain_b.x_m - plain_a.x_m, plain_b.y_m - plain_a.y_m)
    advance_odom = math.hypot(odom_b.x_m - odom_a.x_m, odom_b.y_m - odom_a.y_m)
    assert advance_odom == pytest.approx(advance_truth, rel=0.01)
    # In the turn the estimate leaves the body's path by more than a decimetre.
    assert math.hypot(odom.x_m - truth.x_m, odom.y_m - truth.y_m) > 0.1
    # The estimate's own motion is along its heading (no sideways slip in it).
    (_, a, _), (_, b, _) = rows[-2], rows[-1]
    direction = math.atan2(b.y_m - a.y_m, b.x_m - a.x_m)
    mid_yaw = a.yaw_rad + 0.5 * math.remainder(b.yaw_rad - a.yaw_rad, math.tau)
    assert abs(math.remainder(direction - mid_yaw, math.tau)) < 1e-3
    assert odom.v_mps == pytest.approx(
        0.25 * ekf.params.wheel_radius_m * float(np.sum(ekf.v[6:10])), abs=1e-12
    )
    # reset starts the estimate again at the body's pose
    ekf.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)
    assert (ekf.state.x_m, ekf.state.y_m, ekf.state.v_mps) == (0.0, 0.0, 0.0)
