"""Shared pytest configuration: the hypothesis profile used in CI and locally."""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    'ci', deadline=None, max_examples=200, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile('dev', deadline=None, max_examples=50)
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'ci'))
