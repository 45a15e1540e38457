"""Find the package's shared data (``config/``, ``courses/``) in every kind of install.

Looked for, in order: ``$HRBR_FUZZY_NAV_SHARE``; the source checkout (an editable pip install or
running from the tree); ``<prefix>/share/hrbr_fuzzy_nav`` above this module (colcon's
``install/hrbr_fuzzy_nav`` and a plain pip install into a venv both put ``data_files`` there);
then every ``$AMENT_PREFIX_PATH`` entry. No ROS import is needed.
"""

from __future__ import annotations

import os
from pathlib import Path
import sys

from hrbr_fuzzy_nav.errors import HrbrFuzzyNavError

__all__ = ['config_dir', 'courses_dir', 'share_dir']

PACKAGE_NAME = 'hrbr_fuzzy_nav'


def _candidates() -> list[Path]:
    found: list[Path] = []
    env = os.environ.get('HRBR_FUZZY_NAV_SHARE')
    if env:
        found.append(Path(env))
    here = Path(__file__).resolve().parent
    found.append(here.parent)  # source checkout: <repo>/hrbr_fuzzy_nav/resources.py
    found.extend(parent / 'share' / PACKAGE_NAME for parent in here.parents)
    found.append(Path(sys.prefix) / 'share' / PACKAGE_NAME)
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            found.append(Path(prefix) / 'share' / PACKAGE_NAME)
    return found


def share_dir() -> Path:
    """Return the folder holding ``package.xml``, ``config/`` and ``courses/``.

    Raises:
        HrbrFuzzyNavError: no install or checkout of the package data was found.
    """
    for candidate in _candidates():
        if (candidate / 'package.xml').is_file() and (candidate / 'config').is_dir():
            return candidate
    msg = (
        f'cannot find the {PACKAGE_NAME} data folder (config/, courses/); '
        'set HRBR_FUZZY_NAV_SHARE to it'
    )
    raise HrbrFuzzyNavError(msg)


def config_dir() -> Path:
    """Return the shipped ``config/`` folder."""
    return share_dir() / 'config'


def courses_dir() -> Path:
    """Return the shipped ``courses/`` folder."""
    return share_dir() / 'courses'
