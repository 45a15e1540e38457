"""Exception types of hrbr_fuzzy_nav: one base, narrow subclasses.

Input errors also inherit :class:`ValueError`, so callers may catch either the project's type or
the builtin (the python-control pattern). The CLI maps every :class:`InputError` to exit code 2
and any other :class:`HrbrFuzzyNavError` to exit code 1.
"""

from __future__ import annotations

__all__ = [
    'BagError',
    'BagInputError',
    'ControlError',
    'CourseError',
    'FisError',
    'HrbrFuzzyNavError',
    'InputError',
    'ParamError',
]


class HrbrFuzzyNavError(Exception):
    """Base of every error this package raises on purpose."""


class InputError(HrbrFuzzyNavError, ValueError):
    """Bad input from a user: a file, a field, an argument or a parameter value."""


class CourseError(InputError):
    """A course file or course definition is invalid; the message names the file and field."""


class FisError(InputError):
    """A ``.fis`` file or fuzzy system is invalid or uses an unsupported feature."""


class ParamError(InputError):
    """A parameter value is out of range or inconsistent with another parameter."""


class BagError(HrbrFuzzyNavError):
    """A bag cannot be read or holds none of the messages needed."""


class BagInputError(BagError, InputError):
    """A bag given as input is unusable; the message names the path. The CLI exits 2.

    Missing, not a bag, without the topic asked for, or (for writing) existing already.
    """


class ControlError(HrbrFuzzyNavError):
    """A control law cannot compute a command (for example a non-finite pose)."""
