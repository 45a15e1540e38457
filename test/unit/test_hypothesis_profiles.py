"""The hypothesis profile the suite runs with is reproducible unless exploring was asked for."""

from __future__ import annotations

import os

from hypothesis import settings
import pytest


def test_the_default_and_ci_profile_is_derandomized_and_uses_no_database() -> None:
    if os.environ.get('HYPOTHESIS_PROFILE') not in (None, '', 'ci'):
        pytest.skip(f'HYPOTHESIS_PROFILE={os.environ["HYPOTHESIS_PROFILE"]} asked for another')
    current = settings()
    assert current.derandomize is True
    assert current.database is None
    assert current.deadline is None
    assert current.print_blob is True
    assert current.max_examples >= 100


def test_the_explore_profile_is_random_and_larger() -> None:
    explore = settings.get_profile('explore')
    assert explore.derandomize is False
    assert explore.max_examples > settings.get_profile('ci').max_examples
    assert settings.get_profile('dev') == explore
