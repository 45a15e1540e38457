"""Declare a node's parameters from a settings schema, with descriptors and ranges.

Descriptors carry the description, the range (``FloatingPointRange``, which ``ros2 param
describe`` shows and rclpy enforces for doubles) and ``read_only``. Typing is dynamic so that
``-p linear_velocity:=1`` is the number 1.0 rather than a type error, and every value is then
checked by the pure layer's :func:`~hrbr_fuzzy_nav.schema.check_value`, which
names the parameter. A bad start-up value raises :class:`~hrbr_fuzzy_nav.errors.ParamError`
(the node exits 2); cross-field and file checks happen in the node's on-set callback.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, ParameterType
from rclpy.exceptions import ParameterException

from hrbr_fuzzy_nav.errors import ParamError
from hrbr_fuzzy_nav.schema import check_value

if TYPE_CHECKING:
    from collections.abc import Iterable

    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from hrbr_fuzzy_nav.schema import ParamSpec

__all__ = ['check_parameters', 'declare_settings', 'parameter_values']

_TYPES = {
    bool: ParameterType.PARAMETER_BOOL,
    float: ParameterType.PARAMETER_DOUBLE,
    str: ParameterType.PARAMETER_STRING,
    int: ParameterType.PARAMETER_INTEGER,
}


def declare_settings(node: Node, schema: Iterable[ParamSpec]) -> None:
    """Declare one parameter per spec, with its range and description, and check its value.

    Raises:
        ParamError: a start-up value (``-p``, a parameter file) is out of range, of the wrong
            type or not one of the choices; the message names the parameter.
    """
    for spec in schema:
        descriptor = ParameterDescriptor(
            name=spec.name,
            type=_TYPES[type(spec.default)],
            description=spec.description
            + (f' (one of: {", ".join(spec.choices)})' if spec.choices else ''),
            read_only=spec.read_only,
            dynamic_typing=True,
        )
        if isinstance(spec.default, float) and spec.min_value is not None:
            descriptor.floating_point_range = [
                FloatingPointRange(
                    from_value=float(spec.min_value),
                    to_value=float(spec.max_value if spec.max_value is not None else 1e300),
                    step=0.0,
                )
            ]
        try:
            value = node.declare_parameter(spec.name, spec.default, descriptor).value
        except ParameterException as err:
            msg = f'parameter {spec.name}: {err}'
            raise ParamError(msg) from None
        check_value(spec, value)


def check_parameters(parameters: Iterable[Parameter], schema: Iterable[ParamSpec]) -> None:
    """Check proposed values (an on-set callback's list) against ``schema``.

    Raises:
        ParamError: naming the first parameter whose value is refused.
    """
    specs = {spec.name: spec for spec in schema}
    for parameter in parameters:
        spec = specs.get(parameter.name)
        if spec is not None:
            check_value(spec, parameter.value)


def parameter_values(node: Node, schema: Iterable[ParamSpec]) -> dict[str, Any]:
    """Return ``{name: value}`` of the declared parameters of ``schema``."""
    return {spec.name: node.get_parameter(spec.name).value for spec in schema}
