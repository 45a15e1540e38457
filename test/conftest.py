"""Shared pytest configuration: the hypothesis profiles (issue 9, "Hypothesis").

* ``ci`` — reproducible: derandomized (the examples are a function of the test's code only),
  no example database (nothing read from or written to ``.hypothesis/``), no deadline (a loaded
  machine must not fail a test by its speed), 200 examples unless a test asks for another
  number, and on a failure the reproducing example is printed with its ``@reproduce_failure``
  blob. Used when ``CI`` is set, and also by default: a fresh clone must pass, and fail, the
  same way every time, so what ``scripts/test.sh`` reports on one machine it reports on all.
* ``explore`` (alias ``dev``) — random examples each run, to search for new counterexamples
  locally: ``HYPOTHESIS_PROFILE=explore scripts/test.sh test/property``. It keeps the example
  database in ``.hypothesis/`` so that a failure found is replayed first on the next run; copy
  the printed example into an ``@example`` (as test/property/test_metrics_properties.py does)
  to keep it for CI.

``HYPOTHESIS_PROFILE`` selects a profile explicitly and wins over ``CI``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

CI_EXAMPLES = 200
"""Examples per property test in the ``ci`` profile (tests may set their own number)."""

settings.register_profile(
    'ci',
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=CI_EXAMPLES,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    'explore',
    derandomize=False,
    deadline=None,
    max_examples=1000,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile('dev', settings.get_profile('explore'))

# CI set or not, the default is the reproducible profile (module doc: why).
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE') or 'ci')
