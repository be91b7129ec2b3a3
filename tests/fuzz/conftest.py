"""The fuzzer's Hypothesis profiles: `ci` (the default, a few hundred mutants in all) and
`long` (`pytest tests/fuzz --hypothesis-profile long`; `benchmarks/fuzz.py` is the long run
that counts outcomes and keeps every reproducer)."""

from __future__ import annotations

from hypothesis import HealthCheck, settings

SUPPRESSED = [HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much]

settings.register_profile(
    "ci",
    max_examples=100,  # scaled per test (see test_fuzz_specs.py)
    deadline=None,  # a mutant's time is judged by the harness, on CPU time, not here
    derandomize=True,  # the same mutants on every run: CI stays reproducible
    suppress_health_check=SUPPRESSED,
    print_blob=True,
)
settings.register_profile(
    "long",
    max_examples=5_000,
    deadline=None,
    suppress_health_check=SUPPRESSED,
    print_blob=True,
)
