"""Azad & Featherstone contact (PAPER.md §5): forces by hand, Jᵀ f vs Pinocchio, u dynamics."""

from __future__ import annotations

import math

import numpy as np
from numpy.testing import assert_allclose
import pinocchio as pin
import pytest

from sim_jackal.dynamic.contact import GroundContact, rim_point_angles_rad
from sim_jackal.dynamic.model_builder import build_model, configuration
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.dynamic.terrain import FlatTerrain, PlaneTerrain

K, D, MU, R = 1e6, 1000.0, 0.85, 0.098
HUB_Z = -0.0345


def _reference_force(model: pin.Model, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, int]:
    """Brute force over every rim point and corner with Pinocchio's point Jacobians (u = 0)."""
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    points: list[tuple[int, np.ndarray]] = []
    for j in range(4):
        for phi in rim_point_angles_rad(32, 0.0):  # wheel frame: the joint adds the rotation
            points.append((2 + j, np.array([R * math.cos(phi), 0.0, R * math.sin(phi)])))
    for sx in (1, -1):
        for sy in (1, -1):
            for sz in (1, -1):
                points.append((1, np.array([sx * 0.21, sy * 0.155, sz * 0.092])))
    tau = np.zeros(model.nv)
    count = 0
    for joint, local in points:
        world = data.oMi[joint].act(local)
        if world[2] >= 0.0:
            continue
        jac = pin.getFrameJacobian(
            model, data, joint, pin.SE3(np.eye(3), local), pin.LOCAL_WORLD_ALIGNED
        )[:3]
        vel = jac @ v
        delta = -world[2]
        f_n = math.sqrt(delta) * (K * delta - D * vel[2])
        if f_n <= 0.0:
            continue
        f_t = -math.sqrt(delta) * D * vel[:2]
        if np.linalg.norm(f_t) > MU * f_n:
            f_t *= MU * f_n / np.linalg.norm(f_t)
        tau += jac.T @ np.array([f_t[0], f_t[1], f_n])
        count += 1
    return tau, count


CASES = [
    # (z, roll, pitch, yaw, wheel angles, velocity)
    (
        0.1300,
        0.01,
        -0.02,
        0.7,
        (0.1, 2.0, -3.0, 7.0),
        (0.5, 0.1, -0.05, 0.2, -0.1, 1.0, 5, 6, 4, 3),
    ),
    (0.1290, 0.0, 0.0, -2.0, (0.0, 0.0, 0.0, 0.0), (2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0, 0, 0)),
    (
        0.1310,
        -0.03,
        0.01,
        3.0,
        (1.0, 1.1, 1.2, 1.3),
        (-1.0, 0.5, 0.1, 0.3, 0.2, -3.0, -9, 9, -9, 9),
    ),
    # On its side: chassis corners in the ground too.
    (0.1500, 1.45, 0.1, 0.0, (0.3, 0.3, 0.3, 0.3), (0.1, 0.0, -0.1, 0.0, 0.0, 0.0, 0, 0, 0, 0)),
]


@pytest.mark.parametrize('case', CASES)
def test_generalized_force_matches_a_brute_force_reference(
    case: tuple[float, float, float, float, tuple[float, ...], tuple[float, ...]],
) -> None:
    z, roll, pitch, yaw, wheels, vel = case
    params = JackalParams()
    model = build_model(params)
    q = configuration(model, position_m=(0.3, -0.2, z), rpy_rad=(roll, pitch, yaw))
    q[7:] = wheels
    v = np.array(vel, dtype=float)
    expected, count = _reference_force(model, q, v)
    contact = GroundContact(params)
    # h = 0 and u = 0: the stick force is −√δ D v_t, as in the reference.
    got = contact.generalized_force(q.tolist(), v.tolist(), 0.0, 0.0)
    assert count > 0
    assert contact.summary.contact_count == count
    assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


def test_level_robot_at_rest_by_hand() -> None:
    params = JackalParams()
    model = build_model(params)
    delta = 1e-3
    q = configuration(model, position_m=(0.0, 0.0, R - HUB_Z - delta), rpy_rad=(0.0, 0.0, 0.0))
    contact = GroundContact(params)
    tau = contact.generalized_force(q.tolist(), [0.0] * 10, 0.0, 5e-4)
    f_point = K * delta**1.5  # 31.62 N; the neighbours 11.25° away are 1.88 mm higher: free
    assert contact.summary.contact_count == 4
    assert contact.summary.normal_force_n == pytest.approx(4 * f_point)
    assert contact.summary.penetration_sum_m == pytest.approx(4 * delta)
    assert tau[2] == pytest.approx(4 * f_point)
    # Symmetric hubs: no moment from the wheels about x, y; nothing turns the wheels.
    assert_allclose(tau[3:], 0.0, atol=1e-9)
    assert_allclose(tau[:2], 0.0, atol=1e-12)


def _sliding(speed_mps: float, h_s: float) -> tuple[GroundContact, list[float]]:
    params = JackalParams()
    model = build_model(params)
    q = configuration(model, position_m=(0.0, 0.0, R - HUB_Z - 1e-3), rpy_rad=(0.0, 0.0, 0.0))
    v = [speed_mps, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # wheels locked, sliding
    contact = GroundContact(params)
    return contact, contact.generalized_force(q.tolist(), v, 0.0, h_s)


def test_stick_force_and_deformation_by_hand() -> None:
    h, speed = 5e-4, 0.01
    contact, tau = _sliding(speed, h)
    root = math.sqrt(1e-3)
    # u⁺ = h v_t; f_t = −√δ (K u⁺ + D v_t) = −0.031623 (5e-6 K + 10) = −0.4743 N per wheel.
    f_t = -root * (K * h * speed + D * speed)
    assert f_t == pytest.approx(-0.474342, rel=1e-5)
    assert tau[0] == pytest.approx(4 * f_t)
    u = contact.deformation_m(h)
    assert_allclose(u[[0, 32, 64, 96], 0], h * speed)
    assert_allclose(u[:, 1], 0.0)


def test_slip_force_is_on_the_friction_cone_by_hand() -> None:
    h, speed = 5e-4, 1.0
    contact, tau = _sliding(speed, h)
    root = math.sqrt(1e-3)
    f_n = K * 1e-3 * root  # 31.623 N
    # Trial −√δ (K h + D) v = −47.4 N exceeds μ f_n = 26.88 N: slip at −μ f_n.
    assert tau[0] == pytest.approx(-4 * MU * f_n)
    # u⁺ = u − h (f_t / √δ + K u) / D with u = 0: h μ f_n / (D √δ) = h μ K δ / D = 4.25e-4 m.
    u = contact.deformation_m(h)
    assert_allclose(u[[0, 32, 64, 96], 0], h * MU * K * 1e-3 / D)
    # The backward friction at the bottom point (b − c = (0, 0, −r)) spins each wheel
    # forwards: e_y · ((b − c) × f_b) = −r f_x = r μ f_n.
    assert tau[6] == pytest.approx(R * MU * f_n)


def test_deformation_decays_out_of_contact() -> None:
    contact, _ = _sliding(0.01, 5e-4)
    u0 = contact.deformation_m(5e-4)[0, 0]
    later = contact.deformation_m(5e-4 + 2e-3)[0, 0]
    assert later == pytest.approx(u0 * math.exp(-(K / D) * 2e-3))
    # A point visited again later starts from the decayed value (lazy decay).
    params = JackalParams()
    q = configuration(
        build_model(params), position_m=(0.0, 0.0, R - HUB_Z - 1e-3), rpy_rad=(0.0, 0.0, 0.0)
    )
    contact.generalized_force(q.tolist(), [0.0] * 10, 5e-4 + 2e-3, 0.0)
    assert contact.deformation_m(5e-4 + 2e-3)[0, 0] == pytest.approx(later)


def test_rim_point_zero_is_below_the_hub_and_rolls_backwards() -> None:
    angles = rim_point_angles_rad(32, 0.0)
    assert angles[0] == pytest.approx(-math.pi / 2)
    assert angles[8] == pytest.approx(0.0)  # a quarter turn later: straight ahead
    # Turning the wheel forwards (θ > 0) moves point 0 from below the hub towards the back.
    assert math.cos(rim_point_angles_rad(32, 0.1)[0]) < 0.0


def test_plane_without_slope_gives_the_flat_result() -> None:
    params = JackalParams()
    model = build_model(params)
    z, roll, pitch, yaw, wheels, vel = CASES[0]
    q = configuration(model, position_m=(0.3, -0.2, z), rpy_rad=(roll, pitch, yaw))
    q[7:] = wheels
    flat = GroundContact(params, terrain=FlatTerrain())
    plane = GroundContact(params, terrain=PlaneTerrain())
    args = (q.tolist(), list(vel), 0.0, 5e-4)
    assert_allclose(plane.generalized_force(*args), flat.generalized_force(*args), atol=1e-12)


@pytest.mark.parametrize('slope_deg', [5.0, 15.0])
def test_slope_is_the_flat_ground_turned(slope_deg: float) -> None:
    """Turning robot and ground together leaves the body-frame contact forces unchanged."""
    params = JackalParams()
    model = build_model(params)
    z, roll, _, _, wheels, vel = CASES[0]
    slope = math.tan(math.radians(slope_deg))
    # Level robot on flat ground, facing +x.
    q_flat = configuration(model, position_m=(0.0, 0.0, z), rpy_rad=(roll, 0.0, 0.0))
    q_flat[7:] = wheels
    # The same robot pitched nose-up by the slope angle on the plane z = slope x, with its
    # base at the same distance from the plane.
    pitch = -math.radians(slope_deg)
    x0 = 1.0
    normal = np.array([-slope, 0.0, 1.0]) / math.sqrt(1.0 + slope * slope)
    base = np.array([x0, 0.0, slope * x0]) + normal * z
    q_slope = configuration(model, position_m=tuple(base), rpy_rad=(roll, pitch, 0.0))
    q_slope[7:] = wheels
    flat = GroundContact(params)
    sloped = GroundContact(params, terrain=PlaneTerrain(slope_x=slope))
    got = sloped.generalized_force(q_slope.tolist(), list(vel), 0.0, 5e-4)
    expected = flat.generalized_force(q_flat.tolist(), list(vel), 0.0, 5e-4)
    assert sloped.summary.contact_count == flat.summary.contact_count
    assert_allclose(got, expected, rtol=1e-8, atol=1e-8)


def test_plane_terrain_geometry() -> None:
    plane = PlaneTerrain(height_m=0.5, slope_x=0.1, slope_y=-0.2)
    assert plane.height(2.0, 1.0) == pytest.approx(0.5 + 0.2 - 0.2)
    n = np.array(plane.normal(0.0, 0.0))
    assert np.linalg.norm(n) == pytest.approx(1.0)
    assert n @ np.array([1.0, 0.0, 0.1]) == pytest.approx(0.0)  # ⟂ the x gradient direction
    assert plane.max_height_m(0.0, 0.0, 1.0) == pytest.approx(0.5 + math.hypot(0.1, 0.2))
