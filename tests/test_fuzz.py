"""Issue 7: the readers under fuzzing (a fixed, small budget here; bench/fuzz.py hunts
longer). Each reader returns valid data or raises InputError, whatever the bytes."""
import os
import sys

import pytest
from hypothesis import HealthCheck, given, settings

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fuzz_targets as F  # noqa: E402

# derandomize: the same examples in every run, so CI is reproducible; bench/fuzz.py explores
BUDGET = settings(max_examples=150, deadline=None, derandomize=True, database=None,
                  suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@BUDGET
@given(F.las_mutation())
def test_las_reader(case):
    F.fuzz_las(*case)


@BUDGET
@given(F.trajectory_text())
def test_trajectory_reader(text):
    F.fuzz_trajectory(text)


@BUDGET
@given(F.standard_document())
def test_standard_profile_reader(text):
    F.fuzz_standard(text)


@BUDGET
@given(F.config_document())
def test_config_reader(case):
    F.fuzz_config(*case)


@pytest.mark.parametrize("name", sorted(F.REGRESSIONS))
def test_regressions(name):
    """Files the fuzzer found crashing the readers are refused with an InputError."""
    assert F.fuzz_las(*F.REGRESSIONS[name]()) == "refused"


@pytest.mark.parametrize("text", ['{"min_region_points": Infinity}', '{"split_radius_m": NaN}',
                                  '{"walk_fragment_min_area_m2": Infinity}', '{"k_normals": 1e400}'])
def test_config_regressions(text):
    """Config values bench/fuzz.py found crashing load_params (OverflowError) or slipping
    through (an infinite area) are refused with an InputError."""
    assert F.fuzz_config("config.json", text) == "refused"
