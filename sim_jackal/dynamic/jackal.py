"""The dynamic Jackal: Pinocchio rigid bodies, compliant ground, PID wheels (PAPER.md §5).

:class:`DynamicJackal` implements :class:`sim_jackal.base.VehicleModel` (``name = 'dynamic'``).
Each ``step`` pushes the command into the delay FIFO and advances exactly ``duration_s`` in
equal substeps no longer than ``dt_s``; each substep evaluates the contact forces
(:mod:`sim_jackal.dynamic.contact`) and the wheel PIDs (:mod:`sim_jackal.dynamic.drive`) at the
current state, then integrates (:mod:`sim_jackal.dynamic.integrator`). No wall clock is read and
nothing is random, so the same commands give the same trajectory bit for bit.

What the model reports as its pose is its odometry (``JackalParams.odometry_model``): the body's
pose (``ground_truth``, the authors' simulation), or the pose as the real Jackal's EKF
estimates it (``wheel_imu``), dead-reckoned in every substep along the body's yaw at the mean
rim speed of the wheels (trapezoidal speed, mid-substep heading). The controller of a real
Jackal and the metrics of its runs see the latter; :attr:`DynamicJackal.ground_truth` is the
body's pose in either case.
"""

from __future__ import annotations

from dataclasses import replace
import math
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from hrbr_fuzzy_nav.geometry.angles import wrap_to_pi
from sim_jackal.base import VehicleState
from sim_jackal.delay import CommandDelay
from sim_jackal.dynamic import integrator
from sim_jackal.dynamic.contact import GroundContact
from sim_jackal.dynamic.drive import WheelPid, command_to_rim_speeds
from sim_jackal.dynamic.model_builder import build_model, configuration
from sim_jackal.dynamic.params import JackalParams
from sim_jackal.dynamic.terrain import FlatTerrain
from sim_jackal.errors import SimConfigError

if TYPE_CHECKING:
    from sim_jackal.dynamic.contact import ContactSummary
    from sim_jackal.dynamic.model_builder import FloatArray
    from sim_jackal.dynamic.terrain import Terrain

__all__ = ['DynamicJackal', 'static_equilibrium']


def _body_yaw(q: FloatArray) -> float:
    """The ZYX yaw of the base's orientation quaternion q[3:7] = (x, y, z, w) [rad]."""
    qx, qy, qz, qw = q.item(3), q.item(4), q.item(5), q.item(6)
    return math.atan2(2.0 * (qx * qy + qw * qz), 1.0 - 2.0 * (qy * qy + qz * qz))


def static_equilibrium(
    model: pin.Model,
    params: JackalParams,
    *,
    ground_height_m: float = 0.0,
    x_m: float = 0.0,
    y_m: float = 0.0,
    yaw_rad: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Return the resting configuration on a horizontal ground, and the wheel normal forces.

    With the wheels at angle 0, rim point 0 of each wheel is the only one that touches; at rest
    its force is K δ^1.5 upwards (PAPER.md §5 with ż = 0, u = 0). Newton's method finds the
    height, roll and pitch at which these four forces carry the weight with no moment about
    the centre of mass.

    Args:
        model: the Jackal model.
        params: the vehicle parameters.
        ground_height_m: height of the horizontal ground [m].
        x_m: base position [m].
        y_m: base position [m].
        yaw_rad: heading [rad].

    Returns:
        q at equilibrium, and the four normal forces [N] (wheel order of ``params``).

    Raises:
        SimConfigError: Newton's method did not converge (not expected for sane parameters).
    """
    data = model.createData()
    weight_n = params.total_mass_kg * params.gravity_mps2
    stiffness = params.ground_stiffness_npm1p5
    hubs = np.array(params.wheel_hub_positions_m)
    bottoms = hubs - np.array([0.0, 0.0, params.wheel_radius_m])

    def residual(unknowns: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        z, roll, pitch = (float(value) for value in unknowns)
        q = configuration(model, position_m=(x_m, y_m, z), rpy_rad=(roll, pitch, yaw_rad))
        rotation = pin.rpy.rpyToMatrix(roll, pitch, yaw_rad)
        points = np.array([x_m, y_m, z]) + bottoms @ rotation.T
        delta = np.maximum(0.0, ground_height_m - points[:, 2])
        forces = stiffness * delta**1.5
        com = pin.centerOfMass(model, data, q)
        arms = points - com
        res = np.array(
            [forces.sum() - weight_n, (arms[:, 1] * forces).sum(), -(arms[:, 0] * forces).sum()]
        )
        return res, q, forces

    delta0 = (weight_n / (4.0 * stiffness)) ** (2.0 / 3.0)
    unknowns = np.array([ground_height_m - float(bottoms[0, 2]) - delta0, 0.0, 0.0])
    steps = np.array([1e-7, 1e-6, 1e-6])
    for _ in range(50):
        res, q, forces = residual(unknowns)
        if abs(res[0]) < 1e-9 * weight_n and np.all(np.abs(res[1:]) < 1e-9 * weight_n):
            return q, forces
        jac = np.empty((3, 3))
        for col in range(3):
            bump = np.zeros(3)
            bump[col] = steps[col]
            jac[:, col] = (residual(unknowns + bump)[0] - residual(unknowns - bump)[0]) / (
                2.0 * steps[col]
            )
        unknowns = unknowns - np.linalg.solve(jac, res)
    msg = f'static equilibrium did not converge (residual {res})'
    raise SimConfigError(msg)


class DynamicJackal:
    """The Jackal simulated with Pinocchio and the compliant ground of PAPER.md §5.

    Args:
        params: vehicle parameters (default: PAPER.md §5, the values of ``config/jackal.yaml``).
        terrain: the ground (default: the flat plane z = 0).
        rim_points: contact points per rim (default ``params.rim_points``, 32).
        dt_s: integration step (default ``params.dt_s``, 0.5 ms) [s].
        delay_s: command delay (default ``params.delay_s``, 0.075 s) [s].
        settle_s: on a terrain that is not flat, ``reset`` lets the robot settle this long
            before time 0 [s]; on flat ground the equilibrium is computed exactly.

    Raises:
        SimConfigError: an option is out of range (checked as :class:`JackalParams` fields).
    """

    name = 'dynamic'

    def __init__(
        self,
        params: JackalParams | None = None,
        *,
        terrain: Terrain | None = None,
        rim_points: int | None = None,
        dt_s: float | None = None,
        delay_s: float | None = None,
        settle_s: float = 1.0,
    ) -> None:
        params = params if params is not None else JackalParams()
        if rim_points is not None:
            params = replace(params, rim_points=rim_points)
        if dt_s is not None:
            params = replace(params, dt_s=dt_s)
        if delay_s is not None:
            params = replace(params, delay_s=delay_s)
        if not (math.isfinite(settle_s) and 0.0 <= settle_s <= 60.0):
            msg = f'settle_s must be in [0, 60] s, got {settle_s!r}'
            raise SimConfigError(msg)
        self.params = params
        self.terrain: Terrain = terrain if terrain is not None else FlatTerrain()
        self.settle_s = settle_s
        self.model = build_model(params)
        self.data = self.model.createData()
        self.contact = GroundContact(params, terrain=self.terrain)
        self.pid = WheelPid(params)
        self.delay = CommandDelay(
            params.delay_s,
            cmd_max_linear_accel_mps2=params.cmd_max_linear_accel_mps2,
            cmd_max_angular_accel_radps2=params.cmd_max_angular_accel_radps2,
        )
        self.wheel_torques_nm = [0.0, 0.0, 0.0, 0.0]
        self._q: FloatArray = np.asarray(pin.neutral(self.model), dtype=np.float64)
        self._v: FloatArray = np.zeros(self.model.nv)
        self._t_s = 0.0
        self._active_cmd = (0.0, 0.0)
        self._targets_mps = (0.0, 0.0)
        self._wheel_imu = params.odometry_model == 'wheel_imu'
        self._odom = (0.0, 0.0, 0.0, 0.0)  # x, y, yaw of the estimate; encoder speed
        self.reset(x_m=0.0, y_m=0.0, yaw_rad=0.0)

    @property
    def q(self) -> FloatArray:
        """Return a copy of the configuration (see :mod:`sim_jackal.dynamic.model_builder`)."""
        return np.array(self._q, dtype=np.float64)

    @property
    def v(self) -> FloatArray:
        """Return a copy of the velocity (base twist in the body frame, wheel rates)."""
        return np.array(self._v, dtype=np.float64)

    @property
    def time_s(self) -> float:
        """Return the simulated time [s]."""
        return self._t_s

    @property
    def contact_summary(self) -> ContactSummary:
        """Return what the last substep's contact evaluation found."""
        return self.contact.summary

    def kinetic_energy_j(self) -> float:
        """Return the kinetic energy ½ vᵀ M(q) v of chassis and wheels [J]."""
        return float(pin.computeKineticEnergy(self.model, self.data, self._q, self._v))

    def _clear(self) -> None:
        self._v = np.zeros(self.model.nv)
        self._t_s = 0.0
        self.contact.reset()
        self.pid.reset()
        self.delay.reset()
        self._active_cmd = (0.0, 0.0)
        self._targets_mps = (0.0, 0.0)
        self.wheel_torques_nm = [0.0, 0.0, 0.0, 0.0]

    def reset(self, *, x_m: float, y_m: float, yaw_rad: float) -> VehicleState:
        """Put the robot at rest at (x, y, yaw), time 0, with an empty delay line.

        On flat ground the base is placed at its static equilibrium (height, roll and pitch,
        :func:`static_equilibrium`). On another terrain it is placed there relative to the
        ground height under (x, y), tilted to the local normal, and left to settle for
        ``settle_s`` with zero command (so x, y may move by the settling).

        Args:
            x_m: position [m].
            y_m: position [m].
            yaw_rad: heading [rad].

        Returns:
            The state at time 0.

        Raises:
            SimConfigError: a value is not finite.
        """
        for name, value in (('x_m', x_m), ('y_m', y_m), ('yaw_rad', yaw_rad)):
            if not math.isfinite(value):
                msg = f'reset: {name} must be finite, got {value!r}'
                raise SimConfigError(msg)
        self._clear()
        ground = self.terrain.height(x_m, y_m)
        q, _ = static_equilibrium(
            self.model, self.params, ground_height_m=ground, x_m=x_m, y_m=y_m, yaw_rad=yaw_rad
        )
        if isinstance(self.terrain, FlatTerrain):
            self._q = q
            self._restart_odometry()
            return self.state
        nx, ny, nz = self.terrain.normal(x_m, y_m)
        cos_yaw, sin_yaw = math.cos(yaw_rad), math.sin(yaw_rad)
        along = cos_yaw * nx + sin_yaw * ny
        across = -sin_yaw * nx + cos_yaw * ny
        roll, pitch = -math.asin(across), math.atan2(along, nz)
        lift = (float(q[2]) - ground) / nz + 0.002
        self._q = configuration(
            self.model, position_m=(x_m, y_m, ground + lift), rpy_rad=(roll, pitch, yaw_rad)
        )
        if self.settle_s > 0.0:
            self.step(0.0, 0.0, self.settle_s)
        q_settled, v_settled = self._q, self._v
        ux, uy, tv = self.contact._ux, self.contact._uy, self.contact._t_valid
        integral = list(self.pid.integral_m)
        self._clear()
        self._q, self._v = q_settled, v_settled
        # Keep the settled contact and PID state; re-base their clocks to time 0.
        self.contact._ux, self.contact._uy = ux, uy
        self.contact._t_valid = [t - self.settle_s for t in tv]
        self.pid.integral_m = integral
        self._restart_odometry()
        return self.state

    def _restart_odometry(self) -> None:
        """Start the wheel-IMU estimate at the body's pose (as the EKF starts at the robot's)."""
        q, v = self._q, self._v
        self._odom = (q.item(0), q.item(1), _body_yaw(q), self._encoder_speed(v))

    def _encoder_speed(self, v: FloatArray) -> float:
        """The wheel odometry's forward speed: the mean rim speed of the four wheels [m/s]."""
        return self.params.wheel_radius_m * 0.25 * (v.item(6) + v.item(7) + v.item(8) + v.item(9))

    @property
    def ground_truth(self) -> VehicleState:
        """The body's own pose and velocities (what :attr:`state` is with ``ground_truth``)."""
        return self._body_state()

    def step(
        self, linear_vel_cmd: float, angular_vel_cmd: float, duration_s: float
    ) -> VehicleState:
        """Apply the command for ``duration_s`` and return the new state.

        The command enters the delay FIFO at the current time and reaches the wheels
        ``delay_s`` later. The interval is split into ⌈duration / dt_s⌉ equal substeps.

        Args:
            linear_vel_cmd: forward speed command v [m/s].
            angular_vel_cmd: yaw rate command ω [rad/s].
            duration_s: how long to hold the command [s], ≥ 0.

        Returns:
            The state at the end of the interval.

        Raises:
            SimConfigError: a value is not finite or the duration is negative.
        """
        for name, value in (
            ('linear_vel_cmd', linear_vel_cmd),
            ('angular_vel_cmd', angular_vel_cmd),
            ('duration_s', duration_s),
        ):
            if not math.isfinite(value):
                msg = f'step: {name} must be finite, got {value!r}'
                raise SimConfigError(msg)
        if duration_s < 0.0:
            msg = f'step: duration_s must be >= 0, got {duration_s!r}'
            raise SimConfigError(msg)
        t_start = self._t_s
        self.delay.push(
            t_start, float(linear_vel_cmd), float(angular_vel_cmd), period_s=duration_s
        )
        if duration_s == 0.0:
            return self.state
        p = self.params
        substeps = max(1, math.ceil(duration_s / p.dt_s - 1e-9))
        h = duration_s / substeps
        model, data = self.model, self.data
        contact_force = self.contact.generalized_force
        pid_torques = self.pid.torques
        active = self.delay.active
        integrate = integrator.step
        q, v, t = self._q, self._v, t_start
        cmd, (left, right) = self._active_cmd, self._targets_mps
        wheel_tau = self.wheel_torques_nm
        wheel_imu, encoder_speed = self._wheel_imu, self._encoder_speed
        odom_x, odom_y, odom_yaw, odom_v = self._odom
        for _ in range(substeps):
            new_cmd = active(t)
            if new_cmd != cmd:
                cmd = new_cmd
                left, right = command_to_rim_speeds(
                    cmd[0],
                    cmd[1],
                    linear_gain=p.cmd_linear_gain,
                    angular_gain_m=p.cmd_angular_gain_m,
                    speed_limit_mps=p.wheel_speed_limit_mps,
                )
            q_list = q.tolist()
            v_list = v.tolist()
            tau = contact_force(q_list, v_list, t, h)
            wheel_tau = pid_torques(left, right, v_list[6:], h)
            tau[6] += wheel_tau[0]
            tau[7] += wheel_tau[1]
            tau[8] += wheel_tau[2]
            tau[9] += wheel_tau[3]
            q, v = integrate(model, data, q, v, np.array(tau), dt_s=h)
            t += h
            if wheel_imu:
                # Dead reckoning over the substep: mid-step heading, mean encoder speed.
                yaw, speed = _body_yaw(q), encoder_speed(v)
                heading = odom_yaw + 0.5 * wrap_to_pi(yaw - odom_yaw)
                step_m = 0.5 * (speed + odom_v) * h
                odom_x += step_m * math.cos(heading)
                odom_y += step_m * math.sin(heading)
                odom_yaw, odom_v = yaw, speed
        self._odom = (odom_x, odom_y, odom_yaw, odom_v)
        self._q, self._v = q, v
        self._t_s = t_start + duration_s
        self._active_cmd, self._targets_mps = cmd, (left, right)
        self.wheel_torques_nm = wheel_tau
        return self.state

    @property
    def state(self) -> VehicleState:
        """Return the current state as the odometry reports it (``params.odometry_model``).

        ``ground_truth``: the body's pose and body-frame velocities (ZYX roll-pitch-yaw).
        ``wheel_imu`` (:data:`sim_jackal.dynamic.params.ODOMETRY_MODELS`): the Jackal EKF's
        estimate: the body's yaw, yaw rate, height, roll and pitch (the IMU), the position
        dead-reckoned along that yaw at the encoders' mean rim speed, which is also the
        forward speed, and no lateral speed.
        """
        body = self._body_state()
        if not self._wheel_imu:
            return body
        odom_x, odom_y, _, odom_v = self._odom
        return replace(body, x_m=odom_x, y_m=odom_y, v_mps=odom_v, v_lateral_mps=0.0)

    def _body_state(self) -> VehicleState:
        q, v = self._q.tolist(), self._v.tolist()
        qx, qy, qz, qw = q[3], q[4], q[5], q[6]
        r00 = 1.0 - 2.0 * (qy * qy + qz * qz)
        r10 = 2.0 * (qx * qy + qw * qz)
        r20 = 2.0 * (qx * qz - qw * qy)
        r21 = 2.0 * (qy * qz + qw * qx)
        r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
        yaw = math.atan2(r10, r00)
        pitch = math.asin(max(-1.0, min(1.0, -r20)))
        roll = math.atan2(r21, r22)
        # ZYX Euler rate: ψ̇ = (sin φ ω_y + cos φ ω_z) / cos θ, with body rates ω.
        yaw_rate = (math.sin(roll) * v[4] + math.cos(roll) * v[5]) / math.cos(pitch)
        return VehicleState(
            t_s=self._t_s,
            x_m=q[0],
            y_m=q[1],
            yaw_rad=wrap_to_pi(yaw),
            v_mps=v[0],
            omega_radps=yaw_rate,
            v_lateral_mps=v[1],
            z_m=q[2],
            roll_rad=roll,
            pitch_rad=pitch,
        )
