"""The regression gate of the detonation case: every module of verification/detonation/ records
metrics into the one case "detonation", so its baseline check must run after all of them.
pytest collects a folder's modules in name order; this module's name sorts last."""
from verification.vv import record


def test_baseline():
    record.check_baseline("detonation")
