"""A pytest plugin for tools/mutate.py: a small, fixed Hypothesis profile (``HYPOTHESIS_PROFILE=mutate``).

30 examples chosen the same way at every run, no example database: a mutant's result does not
depend on what an earlier mutant taught Hypothesis, and the property tests cost a fifth of CI's.
"""

from hypothesis import HealthCheck, settings

settings.register_profile("mutate", max_examples=30, deadline=None, derandomize=True, database=None,
                          suppress_health_check=[HealthCheck.too_slow])
