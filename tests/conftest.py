"""Hypothesis settings profiles: 'ci' (the default) and 'dev'.

Choose one with the environment variable HYPOTHESIS_PROFILE, for example
``HYPOTHESIS_PROFILE=dev pytest tests/test_properties.py``.
"""

import os

from hypothesis import settings

settings.register_profile("ci", max_examples=30, deadline=None)
settings.register_profile("dev", max_examples=300, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
