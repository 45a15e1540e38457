"""One integration step of the Jackal's rigid-body dynamics (PAPER.md §5).

Equations: the model's equation of motion M(q) v̇ + C(q, v) v + g(q) = τ + Jᵀ f is solved for v̇
by the articulated-body algorithm (``pin.aba``), with τ the wheel torques and Jᵀ f the contact
forces already in generalised coordinates (:mod:`sim_jackal.dynamic.contact`). Semi-implicit Euler:

    v⁺ = v + h v̇(q, v, τ)
    q⁺ = q ⊕ h v⁺           (``pin.integrate``: the base moves on SE(3), so the quaternion
                             stays a unit quaternion; it is never added to by hand)

Conventions: q and v as in :mod:`sim_jackal.dynamic.model_builder` (base twist in the body
frame). Nothing here reads a clock; the caller owns simulated time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pinocchio as pin

if TYPE_CHECKING:
    from sim_jackal.dynamic.model_builder import FloatArray

__all__ = ['step']


def step(
    model: pin.Model,
    data: pin.Data,
    q: FloatArray,
    v: FloatArray,
    tau: FloatArray,
    *,
    dt_s: float,
) -> tuple[FloatArray, FloatArray]:
    """Advance (q, v) by one semi-implicit Euler step under the generalised force ``tau``.

    Args:
        model: the Jackal model (:func:`sim_jackal.dynamic.model_builder.build_model`).
        data: its work buffers (``model.createData()``), overwritten.
        q: configuration (nq).
        v: velocity (nv).
        tau: total generalised force: wheel torques plus contact Jᵀ f (nv) [N, N m].
        dt_s: step length h [s].

    Returns:
        The new (q, v), as new arrays.
    """
    a: FloatArray = pin.aba(model, data, q, v, tau)
    v_next = v + dt_s * a
    q_next: FloatArray = pin.integrate(model, q, dt_s * v_next)
    return q_next, v_next
