"""Hypothesis profiles, loaded by tests/conftest.py.

- ``ci`` (chosen when the CI environment variable is set): derandomized, no example database —
  every run on every machine draws the same examples, so a failure is reproducible and a pass
  does not depend on luck;
- ``thorough`` (HYPOTHESIS_PROFILE=thorough, for local runs): THOROUGH_FACTOR times each test's
  examples, drawn anew every run;
- otherwise Hypothesis's defaults (random examples, the local database).

A test states its usual count as ``max_examples=examples(n)``."""

from __future__ import annotations

import os

from hypothesis import settings

THOROUGH_FACTOR = 10

settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
settings.register_profile("thorough", deadline=None)
PROFILE = os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "default")
settings.load_profile(PROFILE)


def examples(count: int) -> int:
    """A test's number of examples under the loaded profile."""
    return count * THOROUGH_FACTOR if PROFILE == "thorough" else count
