"""The Pinocchio model of the Jackal: tree, inertias and joint axes (PAPER.md §5)."""

from __future__ import annotations

import math

import numpy as np
from numpy.testing import assert_allclose
import pinocchio as pin

from sim_jackal.dynamic.model_builder import WHEEL_JOINT_NAMES, build_model, configuration
from sim_jackal.dynamic.params import JackalParams


def test_tree_shape_and_names() -> None:
    model = build_model(JackalParams())
    assert (model.nq, model.nv, model.njoints) == (11, 10, 6)
    assert list(model.names) == ['universe', 'base_link', *WHEEL_JOINT_NAMES]
    assert WHEEL_JOINT_NAMES[0] == 'front_left_wheel'
    assert model.joints[1].shortname() == 'JointModelFreeFlyer'
    for joint_id in range(2, 6):
        assert model.joints[joint_id].shortname() == 'JointModelRY'
        assert model.parents[joint_id] == 1
    assert_allclose(model.gravity.linear, [0.0, 0.0, -9.81])


def test_mass_and_centre_of_mass_by_hand() -> None:
    model = build_model(JackalParams())
    data = model.createData()
    assert pin.computeTotalMass(model) == 16.523 + 4 * 0.477
    # Wheels are symmetric in x and y, so the robot's COM is the chassis COM weighted, plus
    # the wheels' mean height -0.0345 m.
    expected = (
        16.523 * np.array([0.012, 0.002, 0.067]) + 4 * 0.477 * np.array([0.0, 0.0, -0.0345])
    ) / 18.431
    assert_allclose(pin.centerOfMass(model, data, pin.neutral(model)), expected, atol=1e-12)


def test_inertias_are_the_paper_values() -> None:
    model = build_model(JackalParams())
    chassis = model.inertias[1]
    assert chassis.mass == 16.523
    assert_allclose(chassis.lever, [0.012, 0.002, 0.067])
    assert_allclose(chassis.inertia[0], [0.3136, -0.0008, 0.0164])
    wheel = model.inertias[2]
    assert wheel.mass == 0.477
    assert_allclose(np.diag(wheel.inertia), [0.0013, 0.0024, 0.0013])


def test_wheels_turn_about_body_y_at_the_hubs() -> None:
    model = build_model(JackalParams())
    data = model.createData()
    q = pin.neutral(model)
    q[7] = math.pi / 2  # front-left wheel a quarter turn
    pin.forwardKinematics(model, data, q)
    assert_allclose(data.oMi[2].translation, [0.131, 0.187795, -0.0345])
    assert_allclose(data.oMi[5].translation, [-0.131, -0.187795, -0.0345])
    # Rotation about +y by π/2 maps x to -z.
    assert_allclose(data.oMi[2].rotation @ np.array([1.0, 0.0, 0.0]), [0, 0, -1], atol=1e-15)


def test_configuration_places_the_base() -> None:
    model = build_model(JackalParams())
    q = configuration(model, position_m=(1.0, -2.0, 0.13), rpy_rad=(0.0, 0.0, math.pi / 2))
    assert_allclose(q[:3], [1.0, -2.0, 0.13])
    # Yaw π/2 about z: quaternion (0, 0, sin π/4, cos π/4).
    assert_allclose(q[3:7], [0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-15)
    assert_allclose(q[7:], 0.0)
