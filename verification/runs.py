"""Shared, parallel solver runs for the verification tests.

A test module declares the solver runs it needs at import time::

    from verification import runs
    runs.register("sod_x", "sod/sod_x.toml")
    runs.register("box_ledger", "conservation/closed_box.toml",
                  sets=["numerics.flip=0.95"])

and its tests fetch them with ``runs.get("sod_x")`` (a :class:`Run`: the
completed process and the output folder).  After collection, conftest.py
calls :func:`start` with the collected test modules: every run those modules
registered is started in a pool of worker threads (``$INCHM_VV_JOBS``
workers, default 2; each solver run itself uses ``threads`` OpenMP threads,
default 1), in the order the tests will need them, so the solver runs
overlap with each other and with the analysis of finished ones.  A run is
done once per session however many tests look at it.

Output folders live under ``$INCHM_VV_OUT`` if set (kept after the session,
for inspection), else under a temporary folder removed at the end.

With ``$INCHM_VV_REUSE=1`` a run whose folder already holds a finished run of the same scene,
overrides and thread count is read instead of run again (re-blessing or re-reporting the long
full tier; the summary keeps the revision that made it).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence

from .inchm_io import VERIFICATION_DIR, run_inchm


@dataclass
class Spec:
    name: str
    scene: Path
    sets: List[str]
    threads: int
    module: str
    timeout: float
    tier: str = "quick"


@dataclass
class Run:
    """A finished solver run."""
    name: str
    out: Path
    returncode: int
    stdout: str
    stderr: str
    seconds: float
    command_sets: List[str] = field(default_factory=list)

    def check_ok(self) -> "Run":
        assert self.returncode == 0, (
            f"solver run {self.name} exited with {self.returncode}:\n"
            f"{self.stderr}")
        return self


_specs: Dict[str, Spec] = {}
_futures: Dict[str, Future] = {}
_lock = threading.Lock()
_pool: Optional[ThreadPoolExecutor] = None
_root: Optional[Path] = None
_root_is_temp = False


def register(name: str, scene: str, sets: Sequence[str] = (), threads: int = 1,
             module: Optional[str] = None, timeout: float = 600.0,
             tier: str = "quick") -> None:
    """Declare a solver run (scene relative to verification/ or absolute).

    ``tier``: the tier whose tests need it ("quick" or "full"); a session starts
    ahead of time only the runs of the tiers it selected (a run of another tier
    still starts when a test asks for it)."""
    if tier not in ("quick", "full"):
        raise ValueError(f"run {name!r}: tier must be 'quick' or 'full', not {tier!r}")
    if module is None:
        import inspect
        frame = inspect.currentframe().f_back
        module = frame.f_globals.get("__name__", "")
    path = Path(scene)
    if not path.is_absolute():
        path = VERIFICATION_DIR / path
    spec = Spec(name, path, list(sets), threads, module, timeout, tier)
    with _lock:
        old = _specs.get(name)
        if old is not None and (old.scene, old.sets) != (spec.scene, spec.sets):
            raise ValueError(f"run {name!r} registered twice, differently")
        _specs[name] = spec


def _root_dir() -> Path:
    global _root, _root_is_temp
    if _root is None:
        env = os.environ.get("INCHM_VV_OUT")
        if env:
            _root = Path(env)
            _root.mkdir(parents=True, exist_ok=True)
        else:
            _root = Path(tempfile.mkdtemp(prefix="inchm_vv_"))
            _root_is_temp = True
    return _root


def _workers() -> int:
    try:
        return max(1, int(os.environ.get("INCHM_VV_JOBS", "2")))
    except ValueError:
        return 2


def finished_run(name: str, out: Path, sets: Sequence[str], scene=None, threads=None) -> Optional[Run]:
    """The finished run in folder ``out`` if it is this run: status ok and the same --set
    overrides (as effective_scene.toml records them), and, where given, the same scene and
    thread count; else None. The revision that made it stays in its summary.json."""
    try:
        summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
        text = (out / "effective_scene.toml").read_text(encoding="utf-8")
    except (OSError, ValueError):
        return None
    overrides = re.findall(r"^# override: --set (.*)$", text, flags=re.M)
    if summary.get("status") != "ok" or overrides != list(sets):
        return None
    if scene is not None and Path(summary.get("scene", "")).resolve() != Path(scene).resolve():
        return None
    if threads is not None and summary.get("threads") != threads:
        return None
    return Run(name, out, 0, "", "", float(summary.get("wall_seconds", 0.0)), list(sets))


def _execute(spec: Spec) -> Run:
    out = _root_dir() / spec.name
    if os.environ.get("INCHM_VV_REUSE") == "1":  # re-blessing or re-reporting the long full tier
        reused = finished_run(spec.name, out, spec.sets, spec.scene, spec.threads)
        if reused is not None:
            return reused
    if out.exists():
        shutil.rmtree(out)
    start = time.monotonic()
    proc = run_inchm(spec.scene, out, sets=spec.sets, threads=spec.threads,
                     timeout=spec.timeout)
    return Run(spec.name, out, proc.returncode, proc.stdout, proc.stderr,
               time.monotonic() - start, spec.sets)


def _submit(name: str) -> Future:
    global _pool
    with _lock:
        fut = _futures.get(name)
        if fut is None:
            if name not in _specs:
                raise KeyError(f"no solver run registered as {name!r}")
            if _pool is None:
                _pool = ThreadPoolExecutor(max_workers=_workers(),
                                           thread_name_prefix="inchm")
            fut = _pool.submit(_execute, _specs[name])
            _futures[name] = fut
        return fut


def start(modules: Iterable[str], tiers: Iterable[str] = ("quick", "full")) -> List[str]:
    """Start the runs of ``tiers`` registered by ``modules`` (in that order); their names."""
    started = []
    tiers = set(tiers)
    for module in modules:
        for name, spec in list(_specs.items()):
            if spec.module == module and spec.tier in tiers and name not in _futures:
                _submit(name)
                started.append(name)
    return started


def get(name: str) -> Run:
    """The finished run ``name`` (started now if it was not yet)."""
    return _submit(name).result()


def shutdown() -> None:
    """Stop the pool (waiting for running runs) and remove the temp folder."""
    global _pool, _root, _root_is_temp
    with _lock:
        pool, _pool = _pool, None
    if pool is not None:
        pool.shutdown(wait=True, cancel_futures=True)
    if _root is not None and _root_is_temp:
        shutil.rmtree(_root, ignore_errors=True)
        _root, _root_is_temp = None, False
    _futures.clear()
