"""pytest set-up for the verification suite (the V&V harness's test runner).

- puts the repository root on sys.path, so ``import verification.xxx`` works
  whichever folder pytest is started from;
- tiers as markers: ``quick`` (the CI tier) and ``full`` (the published
  resolutions, for report regeneration). A test with neither marker (e.g. the
  exact-solution unit tests) counts as ``quick``; every ``test_baseline`` (the
  regression gate of a case) belongs to both tiers. Select with ``-m quick`` or
  ``-m full``;
- fixture ``out_dir``: a fresh output folder (not yet created) per test;
- after collection, starts the solver runs (of the selected tiers) that the
  selected test modules registered with :func:`verification.runs.register`, in
  a pool of worker threads (see runs.py), so that they overlap;
- tells :mod:`verification.vv.record` which test is running (the tier of what it
  records) and, when ``$INCHM_VV_RESULTS`` is set, writes every case's record
  and the session's outcomes there at the end (``scripts/vv run`` does this).
"""

from __future__ import annotations

import datetime
import json
import os
import sys
import time
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

_outcomes = {}
_started = {"wall": time.time()}


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "quick: fast verification tests (CI tier, minutes)")
    config.addinivalue_line(
        "markers", "full: long verification runs (published resolutions)")
    config.pluginmanager.register(_FullTierFilter(), "inchm_full_tier_filter")


@pytest.fixture
def out_dir(tmp_path):
    """A fresh, empty output folder for one solver run."""
    path = tmp_path / "out"
    return path


def _tier_of(item) -> str:
    """A test marked ``full`` anywhere (function or module) is full tier, even when its module
    carries ``pytestmark = pytest.mark.quick``; baseline tests run in both tiers."""
    if item.name != "test_baseline" and item.get_closest_marker("full") is not None:
        return "full"
    return "quick"


def _selected_tiers(config):
    env = os.environ.get("INCHM_VV_TIER")
    if env:
        return {env}
    expr = (config.option.markexpr or "").strip()
    if expr in ("quick", "not full"):
        return {"quick"}
    if expr in ("full", "not quick"):
        return {"full"}
    return {"quick", "full"}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Unmarked tests are quick; baseline tests belong to both tiers (before -m selects)."""
    for item in items:
        if item.name == "test_baseline":
            item.add_marker(pytest.mark.quick)
            item.add_marker(pytest.mark.full)
        elif item.get_closest_marker("quick") is None and \
                item.get_closest_marker("full") is None:
            item.add_marker(pytest.mark.quick)


class _FullTierFilter:
    """After -m has selected: a quick-only session drops full-tier tests that matched
    through their module's ``quick`` mark."""

    @pytest.hookimpl(trylast=True)
    def pytest_collection_modifyitems(self, config, items):
        if _selected_tiers(config) != {"quick"}:
            return
        drop = [item for item in items if _tier_of(item) == "full"]
        if drop:
            config.hook.pytest_deselected(items=drop)
            items[:] = [item for item in items if _tier_of(item) != "full"]


def pytest_collection_finish(session):
    """Start the solver runs of the collected test modules, in test order."""
    from verification.vv import record
    tiers = _selected_tiers(session.config)
    record.set_session_tiers(tiers)
    if session.config.option.collectonly:
        return
    from verification import runs

    modules = []
    for item in session.items:
        module = getattr(item, "module", None)
        name = getattr(module, "__name__", None)
        if name and name not in modules:
            modules.append(name)
    runs.start(modules, tiers)


def pytest_runtest_setup(item):
    from verification.vv import record
    record.set_current_test(item.nodeid, _tier_of(item))


def pytest_runtest_logreport(report):
    if report.when == "call" or (report.when == "setup" and report.outcome != "passed"):
        outcome = report.outcome
        if hasattr(report, "wasxfail"):
            outcome = "xpassed" if report.outcome == "passed" else "xfailed"
        _outcomes[report.nodeid] = {
            "outcome": outcome, "duration": round(report.duration, 3),
            "reason": getattr(report, "wasxfail", "") or (
                str(report.longrepr).splitlines()[-1][:300]
                if report.outcome == "failed" and report.longrepr else ""),
        }


def pytest_sessionfinish(session, exitstatus):
    from verification import runs
    from verification.vv import record

    results = os.environ.get("INCHM_VV_RESULTS")
    if results:
        from verification.vv.machine import machine_summary, revision
        folder = Path(results)
        record.write_results(folder)
        info = {
            "revision": revision(),
            "machine": machine_summary(),
            "tiers": sorted(_selected_tiers(session.config)),
            "started": datetime.datetime.fromtimestamp(
                _started["wall"], datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "wall_seconds": round(time.time() - _started["wall"], 1),
            "exit_status": int(exitstatus),
            "vv_jobs": os.environ.get("INCHM_VV_JOBS", "2"),
            "tests": _outcomes,
        }
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "session.json").write_text(json.dumps(info, indent=1) + "\n",
                                             encoding="utf-8")
    runs.shutdown()
