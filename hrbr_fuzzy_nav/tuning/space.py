"""A law's tunable parameters as a box [−1, 1]^d, decoded to law records (tune, sensitivity).

:func:`law_space` gives the space of any registered law: the law's own
(:attr:`~hrbr_fuzzy_nav.control.base.LawDefinition.space`; the fuzzy law's is the ``.fis``
vector of :mod:`.vector`), or else :class:`SchemaSpace` over the parameters whose schema
declares a ``tune_range``. Coordinate x = 0 is the starting record, and every vector of the box
decodes to a valid record of the law.

:class:`SchemaSpace` maps a coordinate geometrically around the starting value v⁰ when the
range is positive, v = v⁰ · r^x with r = √(hi / lo) (``lookahead_distance``: range 0.125–2 m,
r = 4, so L_d = L⁰ · 4^x, L⁰/4 … 4 L⁰, as pure pursuit was tuned before), and linearly
otherwise, v = v⁰ + x (hi − lo) / 2; the result is clipped to the parameter's allowed range.
"""

from __future__ import annotations

from dataclasses import replace
import math
from typing import TYPE_CHECKING, Protocol

import numpy as np

from hrbr_fuzzy_nav.control.registry import get_law
from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.tuning.vector import FisVector, ParameterInfo

if TYPE_CHECKING:
    import numpy.typing as npt

    from hrbr_fuzzy_nav.control.base import LawParams
    from hrbr_fuzzy_nav.control.fuzzy.fis import FuzzySystem
    from hrbr_fuzzy_nav.schema import ParamSpec
    from hrbr_fuzzy_nav.types import FloatArray

__all__ = ['FisSpace', 'LawSpace', 'SchemaSpace', 'law_space']


class LawSpace(Protocol):
    """The tunable parameters of a law as a vector in [−1, 1]^d."""

    base: LawParams
    parameters: tuple[ParameterInfo, ...]

    @property
    def dimension(self) -> int:
        """Number of coordinates."""

    @property
    def names(self) -> list[str]:
        """The coordinates' names."""

    def nominal(self) -> FloatArray:
        """Return the vector of the starting record."""

    def decode(self, x: npt.ArrayLike) -> LawParams:
        """Return the law record of the vector ``x`` (clipped to the box)."""


class SchemaSpace:
    """The law's schema parameters that declare a ``tune_range`` (module doc).

    Raises:
        ParamError: the law declares no tunable parameter.
    """

    def __init__(self, base: LawParams) -> None:
        self.base = base
        specs = [s for s in get_law(base.law).full_schema if s.tune_range is not None]
        if not specs:
            msg = f'law {base.law}: declares no tunable parameter (no tune_range in its schema)'
            raise ParamError(msg)
        self._specs: tuple[ParamSpec, ...] = tuple(specs)
        infos = []
        for spec in specs:
            low, high = spec.tune_range or (0.0, 0.0)
            start = base.number(spec.name)
            unit = '' if spec.unit in ('', '1') else f' {spec.unit}'
            if low > 0.0:
                text = f'{spec.name} = {start:g}{unit} · {math.sqrt(high / low):g}^x'
            else:
                text = f'{spec.name} = {start:g}{unit} + x · {(high - low) / 2.0:g}{unit}'
            infos.append(ParameterInfo(spec.name, spec.name, text))
        self.parameters: tuple[ParameterInfo, ...] = tuple(infos)

    @property
    def dimension(self) -> int:
        """Number of coordinates."""
        return len(self._specs)

    @property
    def names(self) -> list[str]:
        """The coordinates' names (the parameters')."""
        return [spec.name for spec in self._specs]

    def nominal(self) -> FloatArray:
        """Return the vector of the starting record (zeros)."""
        return np.zeros(self.dimension)

    def values(self, x: npt.ArrayLike) -> dict[str, float]:
        """Return the parameter values of the vector ``x`` (clipped to the box)."""
        coords = np.clip(np.asarray(x, dtype=np.float64).reshape(-1), -1.0, 1.0)
        if coords.shape != (self.dimension,):
            msg = f'vector: needs {self.dimension} coordinates, got {coords.shape}'
            raise ParamError(msg)
        values = {}
        for spec, coord in zip(self._specs, coords, strict=True):
            low, high = spec.tune_range or (0.0, 0.0)
            start = self.base.number(spec.name)
            value = (
                start * math.sqrt(high / low) ** float(coord)
                if low > 0.0
                else start + float(coord) * (high - low) / 2.0
            )
            lower = -math.inf if spec.min_value is None else spec.min_value
            upper = math.inf if spec.max_value is None else spec.max_value
            values[spec.name] = float(min(max(value, lower), upper))
        return values

    def decode(self, x: npt.ArrayLike) -> LawParams:
        """Return the record of the vector ``x``."""
        return self.base.with_values(**self.values(x))


class FisSpace:
    """The fuzzy law's space: the ``.fis`` vector of :class:`~.vector.FisVector` (and k).

    Args:
        base: the starting record; its fuzzy system (attached or ``fis_file``) and k.
        tune_far_point: add the far-point factor k as the last coordinate.
    """

    def __init__(self, base: LawParams, *, tune_far_point: bool = False) -> None:
        from hrbr_fuzzy_nav.laws.hrbr_fuzzy import fuzzy_system  # noqa: PLC0415 - law above tuning

        self.base = base
        self.vector = FisVector(
            fuzzy_system(base), far_point_k=base.far_point_k, tune_far_point=tune_far_point
        )
        self.parameters = self.vector.parameters

    @property
    def dimension(self) -> int:
        """Number of coordinates."""
        return self.vector.dimension

    @property
    def names(self) -> list[str]:
        """The coordinates' names."""
        return self.vector.names

    @property
    def system(self) -> FuzzySystem:
        """The starting fuzzy system."""
        return self.vector.system

    def nominal(self) -> FloatArray:
        """Return the vector of the starting system (zeros)."""
        return self.vector.nominal()

    def decode(self, x: npt.ArrayLike) -> LawParams:
        """Return the record of ``x``: its fuzzy system attached to ``fis_file``, and k."""
        values = {**self.base.values, 'far_point_k': self.vector.far_point(x)}
        return replace(self.base, values=values, attachments={'fis_file': self.vector.decode(x)})


def law_space(base: LawParams, *, tune_far_point: bool = False) -> LawSpace:
    """Return the tunable space of ``base``'s law around ``base`` (module doc).

    Raises:
        ParamError: the law has nothing to tune; FisError: a ``.fis`` the vector cannot move.
    """
    definition = get_law(base.law)
    if definition.space is not None:
        return definition.space(base, tune_far_point)
    return SchemaSpace(base)
