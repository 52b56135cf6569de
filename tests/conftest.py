"""Shared test configuration: hypothesis profiles.

``HYPOTHESIS_PROFILE=ci`` runs many more examples than the fast default profile.
Neither profile has a deadline: timings belong in ``benchmarks/``, not in tests.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "ci", max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
