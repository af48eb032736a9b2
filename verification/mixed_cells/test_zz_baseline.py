"""The regression gate of the mixed_cells case (its metrics with rtol against the stored
baseline reference_data/baselines/quick/mixed_cells.json); runs after the case's other module."""
from verification.vv import record


def test_baseline():
    record.check_baseline("mixed_cells")
