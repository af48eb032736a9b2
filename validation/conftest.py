"""The V&V harness's pytest set-up for the validation cases (every folder below validation/).

verification/conftest.py (tiers, parallel solver runs, the case records that `scripts/vv`
writes) applies only below verification/. A session that collects a validation case
without it (`scripts/vv run taylor_bar efp`, or pytest on this folder) gets the same hooks from
here; a session that has loaded verification/conftest.py too (`scripts/vv run` of every case)
keeps its hooks only, so that nothing runs twice.
"""

from __future__ import annotations

import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

import pytest  # noqa: E402

from verification import conftest as _vc  # noqa: E402

_state = {"active": False}


def _verification_conftest_loaded(config) -> bool:
    own = Path(_vc.__file__).resolve()
    for plugin in config.pluginmanager.get_plugins():
        path = getattr(plugin, "__file__", None)
        if plugin is not _vc and path and Path(path).resolve() == own:
            return True
        if plugin is _vc:
            return True
    return False


def pytest_configure(config):
    _state["active"] = not _verification_conftest_loaded(config)
    if _state["active"]:
        _vc.pytest_configure(config)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    if _state["active"]:
        _vc.pytest_collection_modifyitems(config, items)


def pytest_collection_finish(session):
    if _state["active"]:
        _vc.pytest_collection_finish(session)


# Per-test hooks reach only the conftest files on a test's own path: verification/conftest.py
# never sees a validation test, so these forward always (before, a session of every case left
# the validation tests out of its outcomes and their records kept the previous test's tier).
def pytest_runtest_setup(item):
    _vc.pytest_runtest_setup(item)


def pytest_runtest_logreport(report):
    _vc.pytest_runtest_logreport(report)


def pytest_sessionfinish(session, exitstatus):
    if _state["active"]:
        _vc.pytest_sessionfinish(session, exitstatus)
