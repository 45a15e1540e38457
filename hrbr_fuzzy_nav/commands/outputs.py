"""Checks of the output paths a command writes, made before any work is done.

A command that runs a course for a minute and then fails to write its plot because ``--plot``
names a folder has lost the run; these checks turn such paths into an
:class:`~hrbr_fuzzy_nav.errors.InputError` (exit code 2) up front.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import InputError

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ['check_output_dir', 'check_output_file']


def check_output_file(path: Path, option: str, *, make_parents: bool = False) -> None:
    """Check that ``path`` can be created (or replaced) as a file.

    Args:
        path: the output file.
        option: the command-line option that named it, for the message (``--plot``).
        make_parents: the writer creates missing parent folders itself.

    Raises:
        InputError: ``path`` is a folder, an existing ancestor is not a folder, or (without
            ``make_parents``) its folder does not exist. The message names the path and option.
    """
    if path.is_dir():
        msg = f'{path}: {option}: is a directory, not a file'
        raise InputError(msg)
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if ancestor.exists() and not ancestor.is_dir():
        msg = f'{path}: {option}: {ancestor} is not a directory'
        raise InputError(msg)
    if not make_parents and not path.parent.is_dir():
        msg = f'{path}: {option}: directory {path.parent} does not exist'
        raise InputError(msg)


def check_output_dir(path: Path, option: str) -> None:
    """Check that ``path`` is, or can be created as, a folder.

    Raises:
        InputError: ``path`` or an existing ancestor is not a folder; the message names the
            path and option.
    """
    ancestor = path
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if ancestor.exists() and not ancestor.is_dir():
        what = 'is not a directory' if ancestor == path else f'{ancestor} is not a directory'
        msg = f'{path}: {option}: {what}'
        raise InputError(msg)
