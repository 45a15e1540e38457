"""The one bounded least-squares call of both fitters (step fit and closed-loop fit).

:func:`bounded_least_squares` is :func:`scipy.optimize.least_squares` with what both fits share:
trust-region reflective within the box, the variables scaled by the Jacobian's columns
(``x_scale='jac'``: the parameters differ in units by orders of magnitude). What differs is
passed: the Jacobian (the step fit's central differences, the closed-loop fit's forward
differences with a step per parameter), the evaluation budget and the tolerances.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np
from scipy.optimize import least_squares

if TYPE_CHECKING:
    from collections.abc import Callable

    from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['bounded_least_squares']

_SCIPY_GTOL = 1e-8
"""scipy's own default of ``gtol``."""


def bounded_least_squares(
    residual: Callable[[FloatArray], FloatArray],
    x0: FloatArray,
    *,
    lower: FloatArray,
    upper: FloatArray,
    jac: Callable[[FloatArray], FloatArray] | Literal['2-point', '3-point'],
    max_evaluations: int,
    xtol: float,
    ftol: float,
    gtol: float = _SCIPY_GTOL,
) -> tuple[FloatArray, int]:
    """Minimise ½‖residual(x)‖² for ``lower`` ≤ x ≤ ``upper`` (module docstring).

    Args:
        residual: the residual vector of a parameter vector.
        x0: the start, inside the bounds.
        lower: lower bounds, one per parameter.
        upper: upper bounds, one per parameter.
        jac: the Jacobian of ``residual``, or scipy's finite-difference scheme.
        max_evaluations: scipy's ``max_nfev`` (evaluations of ``residual`` it makes itself).
        xtol: tolerance on the change of x.
        ftol: tolerance on the change of the cost.
        gtol: tolerance on the gradient.

    Returns:
        The minimiser and the number of evaluations of ``residual`` scipy made.
    """
    result = least_squares(
        residual,
        x0,
        bounds=(lower, upper),
        method='trf',
        jac=jac,
        x_scale='jac',
        max_nfev=max_evaluations,
        xtol=xtol,
        ftol=ftol,
        gtol=gtol,
    )
    return np.asarray(result.x, dtype=np.float64), int(result.nfev)
