"""Angle wrapping to (−π, π], the range of every angle error of PAPER.md §2."""

from __future__ import annotations

import math
from typing import overload

import numpy as np

from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['wrap_to_pi']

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
    wrapped_value = math.pi - math.fmod(math.pi - value, _TWO_PI)
    if wrapped_value > math.pi:  # fmod keeps the sign of a negative dividend
        wrapped_value -= _TWO_PI
    if wrapped_value <= -math.pi:
        wrapped_value = math.pi
    return wrapped_value
