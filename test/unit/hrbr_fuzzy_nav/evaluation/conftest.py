"""Fixtures of the bag tests."""

from __future__ import annotations

from bag_builders import RecordedRun, record_run
import pytest


@pytest.fixture(scope='module')
def recorded_run(tmp_path_factory: pytest.TempPathFactory) -> RecordedRun:
    """One bag shared by the read-only tests of a module."""
    return record_run(tmp_path_factory.mktemp('bags') / 'run')
