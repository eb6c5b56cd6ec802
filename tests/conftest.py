"""Test-session settings: hypothesis searches deterministically (the same examples on every machine and run),
so a green suite is reproducible; `HYPOTHESIS_PROFILE=explore` searches afresh each run to find new cases."""
import os

from hypothesis import settings

settings.register_profile("deterministic", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))
