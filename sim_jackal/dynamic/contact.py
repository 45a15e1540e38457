"""Compliant ground contact of Azad & Featherstone (2010), as the authors use it (PAPER.md §5).

Equations, per contact point (32 on each wheel rim, the 8 chassis box corners), with the ground
taken as its tangent plane at the point (unit upward normal n, tangent basis t1, t2, see
:mod:`sim_jackal.dynamic.terrain`):

- penetration δ = max(0, n_z (h(x, y) − z)) ≥ 0 and normal velocity ż = n · ṗ (> 0 moving away);
- normal force f_n = √δ (K δ − D ż); the point is in contact only if f_n > 0;
- tangential force, stick: f_t = −√δ (K u + D v_t) with u̇ = v_t, where u is the point's
  tangential ground deformation (a 2-vector in (t1, t2), one per point) and v_t = (t1 · ṗ, t2 · ṗ);
- slip when |f_t| > μ f_n: f_t ← μ f_n f_t / |f_t| and u̇ = −(f_t + K √δ u) / (D √δ);
- out of contact: f_t = 0 and u̇ = −(K / D) u.

Sign conventions: forces act on the robot, f = f_n n + f_t1 t1 + f_t2 t2 in the world frame; u has
the sign of the point's displacement along the ground since it stuck, so the spring −K √δ u
pulls the point back.

Discretisation (semi-implicit, one step of length h from t): in contact the deformation is
advanced first, u⁺ = u + h v_t, and the stick force uses u⁺ (position before force, as in
symplectic Euler; the paper's law with the step's end deformation). If that force exceeds the
friction cone, the slip force is used and u⁺ = u + h u̇ with the slip rate above. Out of contact
u decays by the exact solution u(t + τ) = u(t) e^{−(K/D) τ}, applied lazily when the point next
touches, so points far from the ground cost nothing.

Generalised force: with the base pose (R, p) and the base twist (v_b, ω_b) in the body frame
(Pinocchio's free-flyer convention), a point at b in the body frame carries the world force f;
its body-frame force is f_b = Rᵀ f, and Jᵀ f is (f_b, b × f_b) for the base and, for a point on
wheel j with hub at c_j, e_y · ((b − c_j) × f_b) for the wheel joint (a revolute joint about body
y). Forming Jᵀ f directly avoids building Pinocchio forces or Jacobians in the inner loop.

Only points that can touch are visited: the lowest point of a rim circle is found analytically
(the direction of −n projected on the wheel plane), and the rim points within the angular window
where the circle is below the tangent plane are the only candidates. The chassis corners are
checked only when the lowest corner is below the terrain's local upper bound.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from sim_jackal.dynamic.terrain import FlatTerrain

if TYPE_CHECKING:
    from sim_jackal.dynamic.model_builder import FloatArray
    from sim_jackal.dynamic.params import JackalParams
    from sim_jackal.dynamic.terrain import Terrain

__all__ = ['ContactSummary', 'GroundContact', 'rim_point_angles_rad']

_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_DECAY_EXPONENT_MAX = 700.0  # e^{-700} underflows to 0 in double precision anyway


def rim_point_angles_rad(rim_points: int, wheel_angle_rad: float) -> FloatArray:
    """Return the body-frame angles α_k of the rim points of a wheel turned by θ [rad].

    Rim point k sits at b = c + r (cos α_k, 0, sin α_k) in the body frame with
    α_k = −π/2 + 2π k / N − θ, so at θ = 0 point 0 is straight below the hub and a positive
    wheel rate (about +y) moves the bottom point backwards (the robot rolls forwards).

    Args:
        rim_points: N, the number of rim points.
        wheel_angle_rad: wheel joint angle θ [rad].
    """
    k = np.arange(rim_points, dtype=float)
    return -_HALF_PI + _TWO_PI * k / rim_points - wheel_angle_rad


class ContactSummary:
    """What the last contact evaluation found (for tests and diagnostics).

    Attributes:
        normal_force_n: sum of f_n over the points in contact [N].
        world_force_z_n: world z component of the total contact force [N].
        contact_count: number of points in contact.
        penetration_sum_m: sum of δ over the points in contact [m].
        chassis_contact: True if a chassis corner touched.
    """

    __slots__ = (
        'chassis_contact',
        'contact_count',
        'normal_force_n',
        'penetration_sum_m',
        'world_force_z_n',
    )

    def __init__(self) -> None:
        self.normal_force_n = 0.0
        self.world_force_z_n = 0.0
        self.contact_count = 0
        self.penetration_sum_m = 0.0
        self.chassis_contact = False


class GroundContact:
    """The contact points of the Jackal and their tangential deformation states u.

    Args:
        params: the vehicle parameters (K, D, μ, wheel geometry, chassis box).
        terrain: the ground (default: the flat plane z = 0).
        rim_points: points per rim (default ``params.rim_points``).
    """

    def __init__(
        self,
        params: JackalParams,
        *,
        terrain: Terrain | None = None,
        rim_points: int | None = None,
    ) -> None:
        self.terrain: Terrain = terrain if terrain is not None else FlatTerrain()
        self._flat = isinstance(self.terrain, FlatTerrain)
        self._flat_height_m = self.terrain.height(0.0, 0.0) if self._flat else 0.0
        self.rim_points = params.rim_points if rim_points is None else int(rim_points)
        self._stiffness = params.ground_stiffness_npm1p5
        self._damping = params.ground_damping_nspm1p5
        self._mu = params.ground_friction_mu
        self._radius_m = params.wheel_radius_m
        self._hubs = tuple(tuple(hub) for hub in params.wheel_hub_positions_m)
        half = [0.5 * size for size in params.chassis_box_size_m]
        self._half_box = (half[0], half[1], half[2])
        self._corners = tuple(
            (sx * half[0], sy * half[1], sz * half[2])
            for sx in (1.0, -1.0)
            for sy in (1.0, -1.0)
            for sz in (1.0, -1.0)
        )
        self._half_diagonal_m = math.sqrt(half[0] ** 2 + half[1] ** 2)
        self.point_count = 4 * self.rim_points + len(self._corners)
        self._ux = [0.0] * self.point_count
        self._uy = [0.0] * self.point_count
        self._t_valid = [0.0] * self.point_count
        self.summary = ContactSummary()

    def reset(self) -> None:
        """Set every deformation state u to zero at time 0."""
        n = self.point_count
        self._ux = [0.0] * n
        self._uy = [0.0] * n
        self._t_valid = [0.0] * n

    def deformation_m(self, t_s: float) -> FloatArray:
        """Return every point's deformation u at time ``t_s`` as an (N_points, 2) array [m].

        Rows 0..4N−1 are the rim points wheel by wheel, then the 8 chassis corners.
        """
        rate = self._stiffness / self._damping
        out = np.empty((self.point_count, 2))
        for i in range(self.point_count):
            factor = math.exp(-min(_DECAY_EXPONENT_MAX, rate * max(0.0, t_s - self._t_valid[i])))
            out[i, 0] = self._ux[i] * factor
            out[i, 1] = self._uy[i] * factor
        return out

    def _candidates(
        self, q: list[float], rot: tuple[float, ...]
    ) -> list[tuple[int, float, float, float, int, float, float]]:
        """Return the points that may touch: (index, b_x, b_y, b_z, wheel or −1, r_x, r_z)."""
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
        px, py, pz = q[0], q[1], q[2]
        terrain = self.terrain
        radius = self._radius_m
        count = self.rim_points
        spacing = _TWO_PI / count
        found: list[tuple[int, float, float, float, int, float, float]] = []
        flat = self._flat
        ground = self._flat_height_m
        nx, ny, nz = 0.0, 0.0, 1.0
        # On flat ground the direction of −n in the wheel plane is the same for all wheels.
        dx, dz = -r20, -r22
        in_plane = math.sqrt(dx * dx + dz * dz)
        lowest_angle = math.atan2(dz, dx)
        for j in range(4):
            hx, hy, hz = self._hubs[j]
            cz_w = pz + r20 * hx + r21 * hy + r22 * hz
            if flat:
                gap_low = cz_w - ground - radius * in_plane
            else:
                cx_w = px + r00 * hx + r01 * hy + r02 * hz
                cy_w = py + r10 * hx + r11 * hy + r12 * hz
                nx, ny, nz = terrain.normal(cx_w, cy_w)
                # Direction of −n in the wheel plane (body x-z); the hub's height over the plane.
                dx = -(nx * r00 + ny * r10 + nz * r20)
                dz = -(nx * r02 + ny * r12 + nz * r22)
                in_plane = math.sqrt(dx * dx + dz * dz)
                lowest_angle = math.atan2(dz, dx)
                gap_low = (cz_w - terrain.height(cx_w, cy_w)) * nz - radius * in_plane
            if gap_low >= 0.0:
                continue
            if radius * in_plane > 1e-12:
                cos_window = 1.0 + gap_low / (radius * in_plane)
                half_window = math.acos(cos_window) if cos_window > -1.0 else math.pi
            else:
                half_window = math.pi
            centre = (lowest_angle + q[7 + j] + _HALF_PI) / spacing
            k_lo = math.ceil(centre - half_window / spacing)
            k_hi = min(math.floor(centre + half_window / spacing), k_lo + count - 1)
            base_index = j * count
            theta = q[7 + j]
            for k in range(k_lo, k_hi + 1):
                alpha = -_HALF_PI + spacing * k - theta
                rx = radius * math.cos(alpha)
                rz = radius * math.sin(alpha)
                found.append((base_index + k % count, hx + rx, hy, hz + rz, j, rx, rz))
        ax, ay, az = self._half_box
        lowest_corner_z = pz - (abs(r20) * ax + abs(r21) * ay + abs(r22) * az)
        bound = ground if flat else terrain.max_height_m(px, py, self._half_diagonal_m)
        if lowest_corner_z < bound:
            first = 4 * count
            found.extend(
                (first + c, bx, by, bz, -1, 0.0, 0.0)
                for c, (bx, by, bz) in enumerate(self._corners)
            )
        return found

    def generalized_force(  # noqa: PLR0912, PLR0915 (one inlined hot loop, for speed)
        self, q: list[float], v: list[float], t_s: float, h_s: float
    ) -> list[float]:
        """Return Jᵀ f of all contact forces and advance the deformations u from t to t + h.

        Args:
            q: configuration (nq = 11, see :mod:`sim_jackal.dynamic.model_builder`), as a list.
            v: velocity (nv = 10), as a list.
            t_s: time of ``q``, ``v`` [s].
            h_s: step length [s]; u is advanced to ``t_s + h_s``.

        Returns:
            The generalised contact force (nv = 10): body-frame force and moment on the base,
            then the four wheel-joint torques [N, N m].
        """
        qx, qy, qz, qw = q[3], q[4], q[5], q[6]
        xx, yy, zz = qx * qx, qy * qy, qz * qz
        xy, xz, yz = qx * qy, qx * qz, qy * qz
        wx_, wy_, wz_ = qw * qx, qw * qy, qw * qz
        r00, r01, r02 = 1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz_), 2.0 * (xz + wy_)
        r10, r11, r12 = 2.0 * (xy + wz_), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx_)
        r20, r21, r22 = 2.0 * (xz - wy_), 2.0 * (yz + wx_), 1.0 - 2.0 * (xx + yy)
        rot = (r00, r01, r02, r10, r11, r12, r20, r21, r22)
        px, py, pz = q[0], q[1], q[2]
        vx, vy, vz, wx, wy, wz = v[0], v[1], v[2], v[3], v[4], v[5]
        stiffness, damping, mu = self._stiffness, self._damping, self._mu
        decay_rate = stiffness / damping
        terrain = self.terrain
        flat = self._flat
        ground = self._flat_height_m
        ux, uy, t_valid = self._ux, self._uy, self._t_valid
        t_next = t_s + h_s
        fx_b = fy_b = fz_b = mx_b = my_b = mz_b = 0.0
        wheel_tau = [0.0, 0.0, 0.0, 0.0]
        normal_sum = force_z_sum = penetration_sum = 0.0
        contacts = 0
        chassis = False
        for i, bx, by, bz, wheel, rx, rz in self._candidates(q, rot):
            z_w = pz + r20 * bx + r21 * by + r22 * bz
            if flat:
                gap = z_w - ground
            else:
                x_w = px + r00 * bx + r01 * by + r02 * bz
                y_w = py + r10 * bx + r11 * by + r12 * bz
                nx, ny, nz = terrain.normal(x_w, y_w)
                gap = (z_w - terrain.height(x_w, y_w)) * nz
            if gap >= 0.0:
                continue
            # Point velocity in the body frame: base twist, plus the wheel's spin about y.
            vbx = vx + wy * bz - wz * by
            vby = vy + wz * bx - wx * bz
            vbz = vz + wx * by - wy * bx
            if wheel >= 0:
                rate = v[6 + wheel]
                vbx += rate * rz
                vbz -= rate * rx
            vx_w = r00 * vbx + r01 * vby + r02 * vbz
            vy_w = r10 * vbx + r11 * vby + r12 * vbz
            vz_w = r20 * vbx + r21 * vby + r22 * vbz
            delta = -gap
            root = math.sqrt(delta)
            if flat:
                f_n = root * (stiffness * delta - damping * vz_w)
                if f_n <= 0.0:
                    continue
                vt1, vt2 = vx_w, vy_w
            else:
                f_n = root * (stiffness * delta - damping * (nx * vx_w + ny * vy_w + nz * vz_w))
                if f_n <= 0.0:
                    continue
                scale = 1.0 / math.sqrt(1.0 - nx * nx)
                t1x, t1y, t1z = (1.0 - nx * nx) * scale, -nx * ny * scale, -nx * nz * scale
                t2x, t2y, t2z = ny * t1z - nz * t1y, nz * t1x - nx * t1z, nx * t1y - ny * t1x
                vt1 = t1x * vx_w + t1y * vy_w + t1z * vz_w
                vt2 = t2x * vx_w + t2y * vy_w + t2z * vz_w
            u1, u2 = ux[i], uy[i]
            elapsed = t_s - t_valid[i]
            if elapsed > 0.0 and (u1 != 0.0 or u2 != 0.0):
                factor = math.exp(-min(_DECAY_EXPONENT_MAX, decay_rate * elapsed))
                u1 *= factor
                u2 *= factor
            u1_next = u1 + h_s * vt1
            u2_next = u2 + h_s * vt2
            f1 = -root * (stiffness * u1_next + damping * vt1)
            f2 = -root * (stiffness * u2_next + damping * vt2)
            f_t = math.sqrt(f1 * f1 + f2 * f2)
            f_max = mu * f_n
            if f_t > f_max:
                ratio = f_max / f_t
                f1 *= ratio
                f2 *= ratio
                # Slip: u̇ = −(f_t + K √δ u) / (D √δ).
                u1_next = u1 - h_s * (f1 / root + stiffness * u1) / damping
                u2_next = u2 - h_s * (f2 / root + stiffness * u2) / damping
            ux[i] = u1_next
            uy[i] = u2_next
            t_valid[i] = t_next
            if flat:
                fx_w, fy_w, fz_w = f1, f2, f_n
            else:
                fx_w = f_n * nx + f1 * t1x + f2 * t2x
                fy_w = f_n * ny + f1 * t1y + f2 * t2y
                fz_w = f_n * nz + f1 * t1z + f2 * t2z
            fbx = r00 * fx_w + r10 * fy_w + r20 * fz_w
            fby = r01 * fx_w + r11 * fy_w + r21 * fz_w
            fbz = r02 * fx_w + r12 * fy_w + r22 * fz_w
            fx_b += fbx
            fy_b += fby
            fz_b += fbz
            mx_b += by * fbz - bz * fby
            my_b += bz * fbx - bx * fbz
            mz_b += bx * fby - by * fbx
            if wheel >= 0:
                wheel_tau[wheel] += rz * fbx - rx * fbz
            else:
                chassis = True
            normal_sum += f_n
            force_z_sum += fz_w
            penetration_sum += delta
            contacts += 1
        summary = self.summary
        summary.normal_force_n = normal_sum
        summary.world_force_z_n = force_z_sum
        summary.contact_count = contacts
        summary.penetration_sum_m = penetration_sum
        summary.chassis_contact = chassis
        return [fx_b, fy_b, fz_b, mx_b, my_b, mz_b, *wheel_tau]
