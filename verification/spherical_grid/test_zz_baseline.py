"""The regression gate of the spherical_grid case: it runs after test_spherical_grid.py (pytest
collects a folder's modules in name order), whose metrics it checks against the baseline."""
import pytest

from verification.vv import record

pytestmark = pytest.mark.quick


def test_baseline():
    record.check_baseline("spherical_grid")
