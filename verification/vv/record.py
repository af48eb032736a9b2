"""What a verification case measured: metrics, gates, series and profiles.

Tests record through a :class:`CaseRecord` (``record.case("sod")``) so that

- ``scripts/vv report`` can build the report (pass/fail table with gates and
  measured values, convergence and work-precision plots, profiles, drift);
- regression baselines under ``reference_data/baselines/<tier>/<case>.json``
  gate the solver: every metric recorded with a tolerance (``rtol`` and/or
  ``atol``) is compared by the case's :func:`check_baseline` test.

The tier of a record is the tier of the test that made it (``full`` if the
test is marked ``full`` only, else ``quick``), found through the pytest hook in
conftest.py that calls :func:`set_current_test`.

Results are written by :func:`write_results` at the end of a pytest session
into ``$INCHM_VV_RESULTS`` (when set; ``scripts/vv run`` sets it): one
``<case>.json`` per case and ``profiles/<case>__<name>.npz``.

Baselines change only through ``scripts/vv bless CASE`` (environment
``INCHM_VV_BLESS=1``), which prints the differences; a test never rewrites a
baseline on failure.
"""

from __future__ import annotations

import json
import math
import operator
import os
import shutil
import threading
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[2]
BASELINE_DIR = REPO_ROOT / "reference_data" / "baselines"
TIERS = ("quick", "full")

_OPS = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt}


@dataclass
class Metric:
    name: str
    value: float
    unit: str = ""
    doc: str = ""
    rtol: Optional[float] = None
    atol: Optional[float] = None
    tier: str = "quick"
    test: str = ""
    headline: bool = False


@dataclass
class Gate:
    name: str
    value: float
    op: str
    limit: float
    passed: bool
    doc: str = ""
    tier: str = "quick"
    test: str = ""
    headline: bool = False


@dataclass
class Series:
    name: str
    x: List[float]
    y: List[float]
    xlabel: str
    ylabel: str
    kind: str
    fit: bool = True
    slope: Optional[float] = None
    peer: Optional[Dict[str, Any]] = None
    label: Optional[str] = None
    tier: str = "quick"


@dataclass
class Profile:
    name: str
    file: str
    xlabel: str
    ylabel: str
    tier: str = "quick"


SERIES_KINDS = ("convergence", "work_precision", "drift", "cost")


def fitted_slope(x: Sequence[float], y: Sequence[float]) -> Optional[float]:
    """Least-squares slope of log y against log x (None if < 2 usable points)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2:
        return None
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


class CaseRecord:
    """Everything one case recorded in this session."""

    def __init__(self, name: str):
        self.name = name
        self._metrics: Dict[str, Metric] = {}
        self._gates: Dict[str, Gate] = {}
        self._series: Dict[str, Series] = {}
        self._profiles: Dict[str, Profile] = {}
        self._runs: Dict[str, Dict[str, Any]] = {}
        self._tables: Dict[str, Dict[str, Any]] = {}
        self._pictures: Dict[str, Dict[str, Any]] = {}
        self._picture_sources: Dict[str, Path] = {}
        self._lock = threading.Lock()

    # -- recording -------------------------------------------------------------------------
    def metric(self, name: str, value: float, unit: str = "", doc: str = "",
               rtol: Optional[float] = None, atol: Optional[float] = None,
               headline: bool = False) -> float:
        """A measured number; with rtol/atol it is also a regression baseline. ``headline``:
        the report's summary shows it in the case's row."""
        value = float(value)
        tier, test = _current()
        with self._lock:
            self._metrics[name] = Metric(name, value, unit, doc, rtol, atol, tier, test, headline)
        return value

    def gate(self, name: str, value: float, op: str, limit: float, doc: str = "",
             headline: bool = False) -> bool:
        """Record measured ``value`` against the gate ``value op limit``; True if it holds.
        ``headline``: the report's summary shows it in the case's row (else the case's first
        gate stands there).

        The caller asserts the result, so the failure is reported where it happens."""
        if op not in _OPS:
            raise ValueError(f"gate {name!r}: op must be one of {sorted(_OPS)}, not {op!r}")
        value, limit = float(value), float(limit)
        passed = bool(math.isfinite(value) and _OPS[op](value, limit))
        tier, test = _current()
        with self._lock:
            self._gates[name] = Gate(name, value, op, limit, passed, doc, tier, test, headline)
        return passed

    def series(self, name: str, x: Sequence[float], y: Sequence[float], xlabel: str,
               ylabel: str, kind: str, fit: bool = True, peer: Optional[Mapping] = None,
               label: Optional[str] = None) -> Optional[float]:
        """A curve for the report; returns its fitted log-log slope (None if not fitted)."""
        if kind not in SERIES_KINDS:
            raise ValueError(f"series {name!r}: kind must be one of {SERIES_KINDS}")
        if len(x) != len(y):
            raise ValueError(f"series {name!r}: x has {len(x)} points, y {len(y)}")
        slope = fitted_slope(x, y) if fit else None
        if peer is not None:
            peer = {"label": str(peer["label"]), "x": [float(v) for v in peer["x"]],
                    "y": [float(v) for v in peer["y"]]}
        tier, _ = _current()
        with self._lock:
            self._series[name] = Series(name, [float(v) for v in x], [float(v) for v in y],
                                       xlabel, ylabel, kind, fit, slope, peer, label, tier)
        return slope

    def profile(self, name: str, x, numerical, exact=None, xlabel: str = "x",
                ylabel: str = "") -> None:
        """A profile against the exact solution (arrays kept for the plot)."""
        tier, _ = _current()
        arrays = {"x": np.asarray(x, float), "numerical": np.asarray(numerical, float)}
        if exact is not None:
            arrays["exact"] = np.asarray(exact, float)
        with self._lock:
            self._profile_arrays = getattr(self, "_profile_arrays", {})
            self._profile_arrays[name] = arrays
            self._profiles[name] = Profile(name, f"profiles/{self.name}__{name}.npz",
                                          xlabel, ylabel, tier)

    def table(self, name: str, header: Sequence[str], rows: Sequence[Sequence[Any]],
              caption: str = "") -> None:
        """A results table the report shows first in the case's section (e.g. ours beside the
        paper's), before its gates."""
        tier, _ = _current()
        with self._lock:
            self._tables[name] = {"header": [str(h) for h in header],
                                  "rows": [[_plain(v) for v in r] for r in rows],
                                  "caption": caption, "tier": tier}

    def picture(self, name: str, png: Path, caption: str) -> None:
        """A picture drawn by the test (a PNG file); copied into the results at save time."""
        tier, _ = _current()
        with self._lock:
            self._picture_sources[name] = Path(png)
            self._pictures[name] = {"file": f"pictures/{self.name}__{name}.png",
                                    "caption": caption, "tier": tier}

    def run_info(self, run) -> Dict[str, Any]:
        """Cost of a finished run (a verification.runs.Run): wall time, steps, particles."""
        from verification.inchm_io import read_summary
        info: Dict[str, Any] = {"returncode": run.returncode, "seconds": run.seconds}
        try:
            s = read_summary(run.out)
            for key in ("status", "steps", "particles", "wall_seconds",
                        "particle_steps_per_second", "peak_memory_bytes", "threads"):
                if key in s:
                    info[key] = s[key]
        except (OSError, ValueError):
            pass
        tier, _ = _current()
        info["tier"] = tier
        with self._lock:
            self._runs[run.name] = info
        return info

    def drift_from_history(self, run, name: Optional[str] = None) -> float:
        """Record |energy imbalance| / E0 against time from history.csv; returns its max."""
        from verification.inchm_io import read_history
        hist = read_history(run.out)
        e0 = abs(hist["total_energy"][0]) or 1.0
        drift = np.abs(hist["energy_imbalance"]) / e0
        self.series(name or f"energy_drift_{run.name}", hist["time"], np.maximum(drift, 1e-17),
                    "time", "|energy imbalance| / E0", "drift", fit=False, label=run.name)
        return float(drift.max())

    # -- output ----------------------------------------------------------------------------
    def to_json(self) -> Dict[str, Any]:
        return {
            "case": self.name,
            "metrics": {k: asdict(v) for k, v in self._metrics.items()},
            "gates": {k: asdict(v) for k, v in self._gates.items()},
            "series": {k: asdict(v) for k, v in self._series.items()},
            "profiles": {k: asdict(v) for k, v in self._profiles.items()},
            "runs": self._runs,
            "tables": self._tables,
            "pictures": self._pictures,
        }

    def save(self, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        for name, arrays in getattr(self, "_profile_arrays", {}).items():
            path = folder / self._profiles[name].file
            path.parent.mkdir(parents=True, exist_ok=True)
            np.savez_compressed(path, **arrays)
        for name, source in self._picture_sources.items():
            if source.is_file():
                path = folder / self._pictures[name]["file"]
                path.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(source, path)
        (folder / f"{self.name}.json").write_text(
            json.dumps(self.to_json(), indent=1, sort_keys=True) + "\n", encoding="utf-8")


def _plain(value: Any) -> Any:
    """A table cell as JSON keeps it: numbers as numbers, the rest as text."""
    if isinstance(value, (bool, type(None), str)):
        return value
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value) if math.isfinite(float(value)) else str(value)
    return str(value)


# -- session state (one pytest session per process) ----------------------------------------
_cases: Dict[str, CaseRecord] = {}
_cases_lock = threading.Lock()
_current_test = {"tier": "quick", "nodeid": ""}
_session = {"tiers": set(TIERS)}


def case(name: str) -> CaseRecord:
    """The record of case ``name`` (created on first use)."""
    with _cases_lock:
        rec = _cases.get(name)
        if rec is None:
            rec = _cases[name] = CaseRecord(name)
        return rec


def all_cases() -> Dict[str, CaseRecord]:
    return dict(_cases)


def set_current_test(nodeid: str, tier: str) -> None:
    _current_test["nodeid"], _current_test["tier"] = nodeid, tier


def set_session_tiers(tiers) -> None:
    """The tiers the session selected (from -m), for the baseline check."""
    _session["tiers"] = set(tiers)


def _current():
    return _current_test["tier"], _current_test["nodeid"]


def write_results(folder: Path) -> None:
    for rec in list(_cases.values()):
        rec.save(folder)


# -- baselines -----------------------------------------------------------------------------
def baseline_path(case_name: str, tier: str) -> Path:
    return BASELINE_DIR / tier / f"{case_name}.json"


def _baseline_metrics(rec: CaseRecord, tier: str) -> Dict[str, Metric]:
    return {k: m for k, m in rec._metrics.items()
            if m.tier == tier and (m.rtol is not None or m.atol is not None)}


def _within(value: float, ref: float, rtol: Optional[float], atol: Optional[float]) -> bool:
    tol = (atol or 0.0) + (rtol or 0.0) * abs(ref)
    if not (math.isfinite(value) and math.isfinite(ref)):
        return value == ref or (math.isnan(value) and math.isnan(ref))
    return abs(value - ref) <= tol


def _provenance(tier: str) -> Dict[str, Any]:
    from verification.vv.machine import machine_summary, revision
    import datetime
    return {
        "blessed": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "revision": revision(),
        "machine": machine_summary(),
        "command": f"scripts/vv bless CASE --tier {tier}",
        "note": os.environ.get("INCHM_VV_BLESS_NOTE", ""),
    }


def compare_with_baseline(case_name: str, tier: str):
    """(problems, diff lines) of the recorded metrics of one tier against its baseline."""
    rec = case(case_name)
    current = _baseline_metrics(rec, tier)
    path = baseline_path(case_name, tier)
    if not current:
        return [], []
    if not path.is_file():
        return [f"{path.relative_to(REPO_ROOT)} is missing: review the values and run "
                f"`scripts/vv bless {case_name} --tier {tier}`"], []
    stored = json.loads(path.read_text(encoding="utf-8"))["metrics"]
    problems, lines = [], []
    for name, m in sorted(current.items()):
        ref = stored.get(name)
        if ref is None:
            problems.append(f"{name} = {m.value:.6g} has no baseline (new metric: bless it)")
            continue
        ok = _within(m.value, ref["value"], ref.get("rtol"), ref.get("atol"))
        lines.append(f"{'  ' if ok else '! '}{name}: baseline {ref['value']:.9g} -> now "
                     f"{m.value:.9g} (rtol {ref.get('rtol')}, atol {ref.get('atol')})")
        if not ok:
            problems.append(f"{name} drifted: baseline {ref['value']:.9g}, now {m.value:.9g} "
                            f"(rtol {ref.get('rtol')}, atol {ref.get('atol')})")
    for name in sorted(set(stored) - set(current)):
        problems.append(f"{name}: in the baseline but not measured in this session")
    return problems, lines


def bless(case_name: str, tier: str) -> List[str]:
    """Write the baseline of one tier from this session's metrics; the diff lines."""
    rec = case(case_name)
    current = _baseline_metrics(rec, tier)
    failed = [g.name for g in rec._gates.values() if g.tier == tier and not g.passed]
    if failed:
        raise AssertionError(f"not blessing {case_name} ({tier}): gates failed: {failed}")
    path = baseline_path(case_name, tier)
    old = {}
    if path.is_file():
        old = json.loads(path.read_text(encoding="utf-8"))["metrics"]
    lines = []
    for name in sorted(set(old) | set(current)):
        before = old.get(name, {}).get("value")
        after = current[name].value if name in current else None
        if before != after:
            lines.append(f"{name}: {before!r} -> {after!r}")
    data = {
        "case": case_name,
        "tier": tier,
        "provenance": _provenance(tier),
        "metrics": {name: {"value": m.value, "rtol": m.rtol, "atol": m.atol, "unit": m.unit,
                           "doc": m.doc} for name, m in sorted(current.items())},
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    return lines


def check_baseline(case_name: str) -> None:
    """The regression gate of a case: its baseline metrics against the stored baseline.

    Call it from the last test of the case's module (``test_baseline``), marked for
    both tiers with :data:`baseline_marks`. With ``INCHM_VV_BLESS=1`` the baseline is
    written instead (and the differences printed).
    """
    blessing = os.environ.get("INCHM_VV_BLESS") == "1"
    problems = []
    for tier in sorted(_session["tiers"]):
        if blessing:
            if _baseline_metrics(case(case_name), tier):
                lines = bless(case_name, tier)
                print(f"\nbless {case_name} ({tier}): "
                      f"{len(lines)} value(s) changed" + "".join("\n  " + l for l in lines))
            continue
        found, lines = compare_with_baseline(case_name, tier)
        if lines:
            print(f"\nbaseline {case_name} ({tier}):\n" + "\n".join(lines))
        problems += [f"[{tier}] {p}" for p in found]
    assert not problems, f"baseline check of {case_name} failed:\n  " + "\n  ".join(problems)
