"""Test configuration: the hypothesis profiles of the fuzz suite.

``HYPOTHESIS_PROFILE=ci`` (the default) is derandomized with a modest number of
examples, so CI runs the same inputs every time; ``HYPOTHESIS_PROFILE=long`` draws many
more, randomly, for local hunting. A deadline per example catches hangs.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile("ci", derandomize=True, max_examples=100, deadline=10000, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=1000, deadline=20000, print_blob=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
