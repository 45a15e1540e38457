"""The one rule for the output paths of every ``hrbr-nav`` command (issue 17 §6).

* **Missing parent folders are created**, by every command, for every output.
* **An existing output file** that a command regenerates in seconds (a plot, a trace, a CSV, a
  report page such as ``--docs``) **is replaced**.
* **An existing result** a user may have spent minutes on, or hand-edited — a controller or
  preset (``tune -o``, ``sim calibrate -o``, ``fis build -o``) or a non-empty output folder
  (``closed-loop --out``, ``compare --out``, ``sensitivity -o``, ``tune --report``) — **is
  refused** (exit 2) unless ``--force`` is given; ``--overwrite``, the old name in ``tune``, is
  an alias of ``--force``.

The checks run before any work is done, so a command that would run a course for a minute and
then fail to write its output exits 2 at once with ``error: <path>: <option>: <problem>`` (a
folder where a file is wanted, a file where a folder would have to be, an existing result).
They create nothing: :func:`make_parents` creates the folders when the output is written, so a
command refused for bad input leaves no folder behind.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from hrbr_fuzzy_nav.errors import InputError

if TYPE_CHECKING:
    import argparse
    from pathlib import Path

__all__ = ['add_force_argument', 'check_output_dir', 'check_output_file', 'make_parents']

FORCE_HELP = 'replace an existing result (%s); without it the command refuses (exit 2)'
"""Help of ``--force``; ``%s`` says which outputs it is about."""


def add_force_argument(
    parser: argparse.ArgumentParser, what: str, *, overwrite_alias: bool = False
) -> None:
    """Add ``--force`` (and, where it existed before, its old name ``--overwrite``).

    Args:
        parser: the command's parser.
        what: the outputs it replaces, for the help (``OUT.fis and the --report folder``).
        overwrite_alias: also accept ``--overwrite`` (deprecated alias, ``tune``).
    """
    names = ('--force', '--overwrite') if overwrite_alias else ('--force',)
    help_text = FORCE_HELP % what + ('; --overwrite is its old name' if overwrite_alias else '')
    parser.add_argument(*names, dest='force', action='store_true', help=help_text)


def _check_ancestors(path: Path, option: str, start: Path) -> None:
    ancestor = start
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if ancestor.exists() and not ancestor.is_dir():
        what = 'is not a directory' if ancestor == path else f'{ancestor} is not a directory'
        msg = f'{path}: {option}: {what}'
        raise InputError(msg)


def check_output_file(
    path: Path, option: str, *, result: bool = False, force: bool = False
) -> None:
    """Check that ``path`` can be written as a file under the rule of the module doc.

    Args:
        path: the output file.
        option: the command-line option that named it, for the message (``--plot``).
        result: the file is a result (a controller, a preset): an existing one is refused
            unless ``force``; otherwise an existing file is replaced.
        force: ``--force`` was given.

    Raises:
        InputError: ``path`` is a folder, an existing ancestor is not a folder, or it is an
            existing result without ``force``. The message names the path and the option.
    """
    if path.is_dir():
        msg = f'{path}: {option}: is a directory, not a file'
        raise InputError(msg)
    _check_ancestors(path, option, path.parent)
    if result and path.exists() and not force:
        msg = f'{path}: {option}: exists already (give --force to replace it)'
        raise InputError(msg)


def check_output_dir(
    path: Path, option: str, *, result: bool = False, force: bool = False
) -> None:
    """Check that ``path`` is, or can be created as, an output folder (module doc).

    Args:
        path: the output folder.
        option: the command-line option that named it (``--out``).
        result: the folder holds results: a non-empty one is refused unless ``force``.
        force: ``--force`` was given.

    Raises:
        InputError: ``path`` or an existing ancestor is not a folder, or it is a non-empty
            result folder without ``force``; the message names the path and option.
    """
    _check_ancestors(path, option, path)
    if result and not force and path.is_dir() and any(path.iterdir()):
        msg = (
            f'{path}: {option}: output folder exists and is not empty (give --force to write '
            'into it)'
        )
        raise InputError(msg)


def make_parents(path: Path) -> Path:
    """Create the missing parent folders of output file ``path`` (the rule); return ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    return path
