"""Membership functions with the semantics of MATLAB's Fuzzy Logic Toolbox (PAPER.md §3).

Each function takes either a Python float (returns a float, no numpy overhead) or a numpy array
(returns a float64 array of the same shape) and follows MATLAB's piecewise definition exactly,
including its degenerate shoulders:

* ``trapmf(x, [a b c d])``: 0 left of ``a`` and right of ``d``; rises ``(x-a)/(b-a)`` on
  ``[a, b)``; 1 on ``[b, c]``; falls ``(d-x)/(d-c)`` on ``(c, d]``. With ``a == b`` the
  membership is 1 from ``a`` on (a left shoulder), with ``c == d`` it is 1 up to ``d``.
* ``trimf(x, [a b c])``: 0 outside ``(a, c)``; ``(x-a)/(b-a)`` on ``(a, b)``; ``(c-x)/(c-b)``
  on ``(b, c)``; exactly 1 at ``x == b`` (also when ``a == b`` or ``b == c``).
* ``gaussmf(x, [sigma c])``: ``exp(-(x-c)^2 / (2 sigma^2))``.
* ``gbellmf(x, [a b c])``: ``1 / (1 + |(x-c)/a|^(2b))``.

A NaN input gives a NaN membership (MATLAB returns 0; the inference layer rejects NaN before
it gets here). Parameters are checked once, when a :class:`MembershipFunction` is built.
"""

from __future__ import annotations

from dataclasses import dataclass
import itertools
import math
from typing import TYPE_CHECKING, Literal, get_args, overload

import numpy as np

from hrbr_fuzzy_nav.errors import FisError

if TYPE_CHECKING:
    from collections.abc import Sequence

    from hrbr_fuzzy_nav.types import FloatArray

__all__ = [
    'MF_KINDS',
    'MF_PARAM_COUNTS',
    'MembershipFunction',
    'MfKind',
    'evaluate_mf',
    'gaussmf',
    'gbellmf',
    'mf_param_problem',
    'trapmf',
    'trimf',
]

MfKind = Literal['trapmf', 'trimf', 'gaussmf', 'gbellmf']
"""The membership-function types this package evaluates (MATLAB names)."""

MF_KINDS: tuple[MfKind, ...] = get_args(MfKind)
"""Every supported :data:`MfKind`, in MATLAB's spelling."""

MF_PARAM_COUNTS: dict[MfKind, int] = {'trapmf': 4, 'trimf': 3, 'gaussmf': 2, 'gbellmf': 3}
"""Number of parameters each kind takes."""


def _trap_scalar(x: float, a: float, b: float, c: float, d: float) -> float:
    if math.isnan(x):
        return x
    rise = 1.0
    if x < b:
        rise = 0.0 if (x < a or a == b) else (x - a) / (b - a)
    fall = 1.0
    if x > c:
        fall = 0.0 if (x > d or c == d) else (d - x) / (d - c)
    return rise if rise < fall else fall


def _tri_scalar(x: float, a: float, b: float, c: float) -> float:
    if math.isnan(x):
        return x
    if x == b:
        return 1.0
    if a < x < b:
        return (x - a) / (b - a)
    if b < x < c:
        return (c - x) / (c - b)
    return 0.0


@overload
def trapmf(x: float, params: Sequence[float]) -> float: ...
@overload
def trapmf(x: FloatArray, params: Sequence[float]) -> FloatArray: ...
def trapmf(x: float | FloatArray, params: Sequence[float]) -> float | FloatArray:
    """Trapezoid membership ``trapmf(x, [a b c d])`` as MATLAB defines it (module doc).

    Args:
        x: value(s) of the variable, in the variable's unit.
        params: ``(a, b, c, d)`` with ``a <= b <= c <= d``.

    Returns:
        The membership degree(s) in [0, 1], a float for a float input.
    """
    a, b, c, d = (float(p) for p in params)
    if not isinstance(x, np.ndarray):
        return _trap_scalar(float(x), a, b, c, d)
    arr = np.asarray(x, dtype=np.float64)
    rise = np.where(arr >= b, 1.0, 0.0)
    if a != b:
        band = (arr >= a) & (arr < b)
        rise[band] = (arr[band] - a) / (b - a)
    fall = np.where(arr <= c, 1.0, 0.0)
    if c != d:
        band = (arr > c) & (arr <= d)
        fall[band] = (d - arr[band]) / (d - c)
    out = np.minimum(rise, fall)
    out[np.isnan(arr)] = np.nan
    return out


@overload
def trimf(x: float, params: Sequence[float]) -> float: ...
@overload
def trimf(x: FloatArray, params: Sequence[float]) -> FloatArray: ...
def trimf(x: float | FloatArray, params: Sequence[float]) -> float | FloatArray:
    """Triangle membership ``trimf(x, [a b c])`` as MATLAB defines it (module doc).

    Args:
        x: value(s) of the variable, in the variable's unit.
        params: ``(a, b, c)`` with ``a <= b <= c``.

    Returns:
        The membership degree(s) in [0, 1], a float for a float input.
    """
    a, b, c = (float(p) for p in params)
    if not isinstance(x, np.ndarray):
        return _tri_scalar(float(x), a, b, c)
    arr = np.asarray(x, dtype=np.float64)
    out = np.zeros_like(arr)
    if a != b:
        band = (arr > a) & (arr < b)
        out[band] = (arr[band] - a) / (b - a)
    if b != c:
        band = (arr > b) & (arr < c)
        out[band] = (c - arr[band]) / (c - b)
    out[arr == b] = 1.0
    out[np.isnan(arr)] = np.nan
    return out


@overload
def gaussmf(x: float, params: Sequence[float]) -> float: ...
@overload
def gaussmf(x: FloatArray, params: Sequence[float]) -> FloatArray: ...
def gaussmf(x: float | FloatArray, params: Sequence[float]) -> float | FloatArray:
    """Gaussian membership ``gaussmf(x, [sigma c])``: ``exp(-(x-c)^2 / (2 sigma^2))``.

    Args:
        x: value(s) of the variable, in the variable's unit.
        params: ``(sigma, c)``, ``sigma != 0``.

    Returns:
        The membership degree(s) in [0, 1], a float for a float input.
    """
    sigma, centre = float(params[0]), float(params[1])
    if not isinstance(x, np.ndarray):
        return math.exp(-((float(x) - centre) ** 2) / (2.0 * sigma * sigma))
    arr = np.asarray(x, dtype=np.float64)
    out: FloatArray = np.exp(-((arr - centre) ** 2) / (2.0 * sigma * sigma))
    return out


@overload
def gbellmf(x: float, params: Sequence[float]) -> float: ...
@overload
def gbellmf(x: FloatArray, params: Sequence[float]) -> FloatArray: ...
def gbellmf(x: float | FloatArray, params: Sequence[float]) -> float | FloatArray:
    """Generalised bell membership ``gbellmf(x, [a b c])``: ``1 / (1 + |(x-c)/a|^(2b))``.

    Args:
        x: value(s) of the variable, in the variable's unit.
        params: ``(a, b, c)``, ``a != 0``.

    Returns:
        The membership degree(s) in [0, 1], a float for a float input.
    """
    width, slope, centre = float(params[0]), float(params[1]), float(params[2])
    if not isinstance(x, np.ndarray):
        xf = float(x)
        if math.isnan(xf):
            return xf
        try:
            power = float(abs((xf - centre) / width) ** (2.0 * slope))
        except OverflowError:
            return 0.0
        return 1.0 / (1.0 + power)
    arr = np.asarray(x, dtype=np.float64)
    with np.errstate(over='ignore'):
        out: FloatArray = 1.0 / (1.0 + np.abs((arr - centre) / width) ** (2.0 * slope))
    return out


def mf_param_problem(kind: str, params: Sequence[float]) -> str | None:
    """Say what is wrong with a membership function's type or parameters, or ``None``.

    Args:
        kind: the MATLAB type name (``'trapmf'`` ...).
        params: its parameters.

    Returns:
        A short description of the first problem found, or ``None`` when they are valid.
    """
    if kind not in MF_KINDS:
        return f'unsupported membership function type {kind!r} (supported: {", ".join(MF_KINDS)})'
    count = MF_PARAM_COUNTS[kind]
    values = list(params)
    checks = (
        (len(values) != count, f'{kind} takes {count} parameters, got {len(values)}'),
        (not all(math.isfinite(p) for p in values), f'{kind} parameters must be finite'),
        (
            kind in ('trapmf', 'trimf') and any(p > q for p, q in itertools.pairwise(values)),
            f'{kind} parameters must be non-decreasing',
        ),
        (kind in ('gaussmf', 'gbellmf') and values[0] == 0.0, f'{kind} width must be non-zero'),
    )
    for failed, problem in checks:
        if failed:
            return f'{problem}, got {values}'
    return None


@overload
def evaluate_mf(kind: MfKind, params: Sequence[float], x: float) -> float: ...
@overload
def evaluate_mf(kind: MfKind, params: Sequence[float], x: FloatArray) -> FloatArray: ...
def evaluate_mf(
    kind: MfKind, params: Sequence[float], x: float | FloatArray
) -> float | FloatArray:
    """Evaluate the membership function ``kind(x, params)``.

    Args:
        kind: the MATLAB type name.
        params: its parameters.
        x: value(s) of the variable.

    Returns:
        The membership degree(s), a float for a float input.
    """
    if kind == 'trapmf':
        return trapmf(x, params)
    if kind == 'trimf':
        return trimf(x, params)
    if kind == 'gaussmf':
        return gaussmf(x, params)
    return gbellmf(x, params)


@dataclass(frozen=True, slots=True)
class MembershipFunction:
    """One linguistic term: a name and a parametrised membership function.

    Attributes:
        name: the term's name as written in the ``.fis`` file (``'far left'``).
        kind: the MATLAB type name.
        params: the parameters, in MATLAB's order.

    Raises:
        FisError: unsupported kind or invalid parameters (count, order, non-finite).
    """

    name: str
    kind: MfKind
    params: tuple[float, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, 'params', tuple(float(p) for p in self.params))
        problem = mf_param_problem(self.kind, self.params)
        if problem is not None:
            msg = f'membership function {self.name!r}: {problem}'
            raise FisError(msg)

    @overload
    def __call__(self, x: float) -> float: ...
    @overload
    def __call__(self, x: FloatArray) -> FloatArray: ...
    def __call__(self, x: float | FloatArray) -> float | FloatArray:
        """Return the membership degree(s) of ``x`` in this term."""
        return evaluate_mf(self.kind, self.params, x)
