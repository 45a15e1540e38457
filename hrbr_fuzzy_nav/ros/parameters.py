"""Declare a node's parameters from a settings schema, with descriptors and ranges.

rclpy itself then refuses out-of-range numbers (``FloatingPointRange``) with a reason naming
the parameter; cross-field and file checks happen in the pure layer's builder, called from the
node's on-set callback.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, ParameterType

if TYPE_CHECKING:
    from collections.abc import Iterable

    from rclpy.node import Node

    from hrbr_fuzzy_nav.control.settings import SettingSpec

__all__ = ['declare_settings', 'parameter_values']

_TYPES = {
    bool: ParameterType.PARAMETER_BOOL,
    float: ParameterType.PARAMETER_DOUBLE,
    str: ParameterType.PARAMETER_STRING,
    int: ParameterType.PARAMETER_INTEGER,
}


def declare_settings(node: Node, schema: Iterable[SettingSpec]) -> None:
    """Declare one parameter per spec, typed by its default, with its range and description."""
    for spec in schema:
        descriptor = ParameterDescriptor(
            name=spec.name,
            type=_TYPES[type(spec.default)],
            description=spec.description
            + (f' (one of: {", ".join(spec.choices)})' if spec.choices else ''),
            read_only=spec.read_only,
        )
        if isinstance(spec.default, float) and spec.min_value is not None:
            descriptor.floating_point_range = [
                FloatingPointRange(
                    from_value=float(spec.min_value),
                    to_value=float(spec.max_value if spec.max_value is not None else 1e300),
                    step=0.0,
                )
            ]
        node.declare_parameter(spec.name, spec.default, descriptor)


def parameter_values(node: Node, schema: Iterable[SettingSpec]) -> dict[str, Any]:
    """Return ``{name: value}`` of the declared parameters of ``schema``."""
    return {spec.name: node.get_parameter(spec.name).value for spec in schema}
