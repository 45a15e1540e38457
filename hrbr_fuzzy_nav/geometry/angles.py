"""Angles: wrapping to (−π, π] (the range of every angle error of PAPER.md §2) and yaw."""

from __future__ import annotations

import math
from typing import overload

import numpy as np

from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['quaternion_to_yaw', 'wrap_to_pi']

_TWO_PI = 2.0 * math.pi


@overload
def wrap_to_pi(angle: float) -> float: ...


@overload
def wrap_to_pi(angle: FloatArray) -> FloatArray: ...


def wrap_to_pi(angle: float | FloatArray) -> float | FloatArray:
    """Wrap an angle (or each angle of an array) to the half-open interval (−π, π].

    Angles already in range are returned unchanged (bit for bit), so the function is exactly
    idempotent. Otherwise the result is ``π − ((π − angle) mod 2π)``; −π maps to +π, as MATLAB's
    ``abs_lt_pi`` helper of the authors' code does (PAPER.md §2).

    Args:
        angle: angle [rad], a float or a float array of any shape.

    Returns:
        The wrapped angle [rad], a float for a float input, else a new float64 array. NaN and
        ±inf give NaN.
    """
    if isinstance(angle, np.ndarray):
        values = np.asarray(angle, dtype=np.float64)
        in_range = (values > -math.pi) & (values <= math.pi)
        if in_range.all():  # the common case, in half the array operations
            unchanged: FloatArray = values.copy()
            return unchanged
        with np.errstate(invalid='ignore'):
            wrapped = math.pi - np.mod(math.pi - values, _TWO_PI)
        wrapped = np.where(wrapped <= -math.pi, math.pi, wrapped)
        result: FloatArray = np.where(in_range, values, wrapped)
        return result
    value = float(angle)
    if -math.pi < value <= math.pi:
        return value
    if not math.isfinite(value):
        return math.nan
    # Python's float % is numpy's np.mod (fmod, then + 2π for a negative remainder), so a
    # float and an array element wrap to the same bits.
    wrapped_value = math.pi - (math.pi - value) % _TWO_PI
    if wrapped_value <= -math.pi:
        wrapped_value = math.pi
    return wrapped_value


@overload
def quaternion_to_yaw(qx: float, qy: float, qz: float, qw: float) -> float: ...


@overload
def quaternion_to_yaw(
    qx: FloatArray, qy: FloatArray, qz: FloatArray, qw: FloatArray
) -> FloatArray: ...


def quaternion_to_yaw(
    qx: FloatArray | float, qy: FloatArray | float, qz: FloatArray | float, qw: FloatArray | float
) -> float | FloatArray:
    """Yaw (rotation about z, REP-103) of a quaternion, which need not be normalised.

    ``yaw = atan2(2 (w z + x y), w² + x² − y² − z²)``, the z-y-x Euler yaw; the scale of the
    quaternion cancels, so no normalisation is needed (a zero quaternion gives 0).

    Four Python floats take the scalar path (:func:`math.atan2`, no numpy: this runs once per
    odometry message in the controller, before its command goes out); anything else is
    broadcast with numpy.

    Args:
        qx: quaternion x component(s).
        qy: quaternion y component(s).
        qz: quaternion z component(s).
        qw: quaternion w component(s).

    Returns:
        Yaw [rad] in [−π, π]: a float for float components, else a float64 array of the
        broadcast shape.
    """
    if type(qx) is float and type(qy) is float and type(qz) is float and type(qw) is float:
        return math.atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz)
    x, y, z, w = (np.asarray(q, dtype=np.float64) for q in (qx, qy, qz, qw))
    yaw: FloatArray = np.arctan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)
    return yaw
