"""One dynamics step, and identities between Pinocchio algorithms on the Jackal model.

The identity checks follow Pinocchio's own unit tests (bindings_rnea.py, bindings_aba.py,
bindings_liegroups.py): rnea(q, v, aba(q, v, τ, fext), fext) = τ, the nonlinear effects equal
rnea(q, v, 0), and integrate/difference round-trip.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.testing import assert_allclose
import pinocchio as pin
import pytest

from sim_jackal.dynamic import integrator
from sim_jackal.dynamic.model_builder import build_model, configuration
from sim_jackal.dynamic.params import JackalParams


@pytest.fixture(scope='module')
def model() -> pin.Model:
    return build_model(JackalParams())


def _random_state(model: pin.Model, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = configuration(
        model,
        position_m=tuple(rng.uniform(-2.0, 2.0, 3)),
        rpy_rad=tuple(rng.uniform(-1.0, 1.0, 3)),
    )
    q[7:] = rng.uniform(-10.0, 10.0, 4)
    return q, rng.uniform(-3.0, 3.0, model.nv), rng.uniform(-7.0, 7.0, model.nv)


@pytest.mark.parametrize('seed', [0, 1, 2])
def test_rnea_inverts_aba_with_external_forces(model: pin.Model, seed: int) -> None:
    data = model.createData()
    q, v, tau = _random_state(model, seed)
    rng = np.random.default_rng(100 + seed)
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force(rng.uniform(-50.0, 50.0, 6)))
    a = pin.aba(model, data, q, v, tau, fext).copy()
    assert_allclose(pin.rnea(model, data, q, v, a, fext), tau, atol=1e-9)


@pytest.mark.parametrize('seed', [0, 1])
def test_nonlinear_effects_and_gravity(model: pin.Model, seed: int) -> None:
    data = model.createData()
    q, v, _ = _random_state(model, seed)
    zero = np.zeros(model.nv)
    rnea_v = pin.rnea(model, data, q, v, zero).copy()
    assert_allclose(pin.nonLinearEffects(model, data, q, v), rnea_v, atol=1e-10)
    gravity = pin.rnea(model, data, q, zero, zero).copy()
    assert_allclose(pin.computeGeneralizedGravity(model, data, q), gravity, atol=1e-10)


@pytest.mark.parametrize('seed', [0, 1, 2])
def test_integrate_difference_round_trip(model: pin.Model, seed: int) -> None:
    q, v, _ = _random_state(model, seed)
    q_next = pin.integrate(model, q, 0.01 * v)
    assert_allclose(pin.difference(model, q, q_next), 0.01 * v, atol=1e-12)
    assert np.linalg.norm(q_next[3:7]) == pytest.approx(1.0, abs=1e-14)


def test_generalized_force_of_a_point_matches_the_frame_jacobian(model: pin.Model) -> None:
    """The contact code's Jᵀ f for a rim point equals Pinocchio's point Jacobian transpose."""
    data = model.createData()
    q, _, _ = _random_state(model, 3)
    wheel_angle = q[8]  # front-right wheel, joint 3
    local = np.array([0.098 * math.cos(0.4), 0.0, 0.098 * math.sin(0.4)])
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    jac = pin.getFrameJacobian(model, data, 3, pin.SE3(np.eye(3), local), pin.LOCAL_WORLD_ALIGNED)
    force_w = np.array([3.0, -2.0, 40.0])
    expected = jac[:3].T @ force_w
    # By hand (sim_jackal.dynamic.contact docstring): f_b = Rᵀ f, base (f_b, b × f_b), wheel
    # e_y · ((b − c) × f_b), where b − c is the wheel-frame point turned into the body frame.
    rotation = data.oMi[1].rotation
    f_b = rotation.T @ force_w
    c, s = math.cos(wheel_angle), math.sin(wheel_angle)
    rel = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]) @ local
    b = np.array([0.131, -0.187795, -0.0345]) + rel
    by_hand = np.zeros(model.nv)
    by_hand[:3] = f_b
    by_hand[3:6] = np.cross(b, f_b)
    by_hand[7] = np.cross(rel, f_b)[1]
    assert_allclose(by_hand, expected, atol=1e-12)


def test_free_fall_matches_semi_implicit_euler_by_hand(model: pin.Model) -> None:
    data = model.createData()
    q = configuration(model, position_m=(0.0, 0.0, 10.0), rpy_rad=(0.0, 0.0, 0.0))
    v = np.zeros(model.nv)
    h, steps = 1e-3, 200
    for _ in range(steps):
        q, v = integrator.step(model, data, q, v, np.zeros(model.nv), dt_s=h)
    # v_n = -g n h; z_n = z0 - g h² n (n + 1) / 2 (velocity updated before position).
    assert v[2] == pytest.approx(-9.81 * steps * h, rel=1e-12)
    assert q[2] == pytest.approx(10.0 - 9.81 * h * h * steps * (steps + 1) / 2, rel=1e-12)
    assert_allclose(q[3:7], [0.0, 0.0, 0.0, 1.0], atol=1e-15)


def test_wheel_torque_spins_the_wheel_by_its_inertia(model: pin.Model) -> None:
    """In free fall a wheel torque τ spins the wheel up at about τ / I_yy.

    The chassis reacts with -τ, but its inertia about y is ~160 times the wheel's, so the
    relative acceleration is within 2 % of τ / I_yy and the base turns ~100 times slower.
    """
    data = model.createData()
    q = configuration(model, position_m=(0.0, 0.0, 10.0), rpy_rad=(0.0, 0.0, 0.0))
    v = np.zeros(model.nv)
    tau = np.zeros(model.nv)
    tau[6] = 1.0
    a = pin.aba(model, data, q, v, tau)
    # The base does not move linearly and barely turns; the wheel spins up fast.
    assert a[6] == pytest.approx(1.0 / 0.0024, rel=0.02)
    assert abs(a[4]) < 0.01 * abs(a[6])


def test_quaternion_stays_unit_while_tumbling(model: pin.Model) -> None:
    data = model.createData()
    q = configuration(model, position_m=(0.0, 0.0, 100.0), rpy_rad=(0.3, -0.2, 0.1))
    v = np.array([0.0, 0.0, 0.0, 3.0, -2.0, 5.0, 0.0, 0.0, 0.0, 0.0])
    worst = 0.0
    for _ in range(5000):
        q, v = integrator.step(model, data, q, v, np.zeros(model.nv), dt_s=5e-4)
        worst = max(worst, abs(float(np.linalg.norm(q[3:7])) - 1.0))
    assert worst < 1e-12, f'quaternion norm drifted by {worst:.3e}'
