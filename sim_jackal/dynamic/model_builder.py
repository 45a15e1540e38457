"""Build the Pinocchio model of the Jackal from :class:`~sim_jackal.dynamic.params.JackalParams`.

The kinematic tree (PAPER.md §5): a free-flyer joint carries the chassis (the body frame,
``base_link``), and four revolute joints about the body y axis (``pin.JointModelRY``) carry the
wheels, placed at the hub positions with no rotation. Configuration
q = (x, y, z, qx, qy, qz, qw, θ_fl, θ_fr, θ_rl, θ_rr) (nq = 11); velocity
v = (v_base__base, ω_base__base, θ̇_fl, θ̇_fr, θ̇_rl, θ̇_rr) (nv = 10), the base twist expressed in
the body frame (Pinocchio's LOCAL convention). A positive wheel rate rolls the robot forward.

The :class:`pin.Model` holds constants only; each user creates its own ``pin.Data`` with
``model.createData()`` (the Pinocchio habit of keeping the two apart).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from sim_jackal.dynamic.params import WHEEL_NAMES

if TYPE_CHECKING:
    from sim_jackal.dynamic.params import JackalParams

__all__ = [
    'BASE_JOINT_NAME',
    'WHEEL_JOINT_NAMES',
    'FloatArray',
    'build_model',
    'configuration',
]

FloatArray = npt.NDArray[np.float64]
"""A float64 numpy array (q, v, τ); shapes are given where it is used."""

BASE_JOINT_NAME = 'base_link'
WHEEL_JOINT_NAMES: tuple[str, ...] = tuple(f'{name}_wheel' for name in WHEEL_NAMES)


def build_model(params: JackalParams) -> pin.Model:
    """Return the Jackal's kinematic tree with its inertias.

    Args:
        params: the vehicle parameters.

    Returns:
        A model with joints ``universe``, ``base_link`` (free flyer) and the four wheel joints
        in :data:`WHEEL_JOINT_NAMES` order (joint ids 2..5), and a frame per joint.
    """
    model = pin.Model()
    model.name = 'jackal'
    model.gravity.linear = np.array([0.0, 0.0, -params.gravity_mps2])
    base_id = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), BASE_JOINT_NAME)
    chassis_inertia = pin.Inertia(
        params.chassis_mass_kg,
        np.array(params.chassis_com_m),
        np.array(params.chassis_inertia_kgm2),
    )
    model.appendBodyToJoint(base_id, chassis_inertia, pin.SE3.Identity())
    model.addJointFrame(base_id)
    wheel_inertia = pin.Inertia(
        params.wheel_mass_kg, np.zeros(3), np.diag(np.array(params.wheel_inertia_kgm2))
    )
    for name, hub in zip(WHEEL_JOINT_NAMES, params.wheel_hub_positions_m, strict=True):
        placement = pin.SE3(np.eye(3), np.array(hub))
        wheel_id = model.addJoint(base_id, pin.JointModelRY(), placement, name)
        model.appendBodyToJoint(wheel_id, wheel_inertia, pin.SE3.Identity())
        model.addJointFrame(wheel_id)
    return model


def configuration(
    model: pin.Model,
    *,
    position_m: tuple[float, float, float],
    rpy_rad: tuple[float, float, float],
) -> FloatArray:
    """Return q with the base at ``position_m`` and roll-pitch-yaw ``rpy_rad``, wheels at 0.

    Args:
        model: a model from :func:`build_model`.
        position_m: base origin in the world [m].
        rpy_rad: roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) [rad].
    """
    q = np.asarray(pin.neutral(model), dtype=np.float64)
    q[0:3] = position_m
    rotation = pin.rpy.rpyToMatrix(*rpy_rad)
    q[3:7] = pin.Quaternion(rotation).coeffs()
    return q
