"""Runs that start from a prepared particle state (--initial-state), for the fracture cases
whose initial velocity is not uniform per body (a velocity ramp, a bar pulled apart).

The scene lays the particles out (a one-step seed run writes them as snapshot_00000); the
velocity of every particle is replaced by ``velocity(position, material)``; the run restarts
from that state with --initial-state. The runs are started by the tests themselves (the
shared pool of verification/runs.py takes scene overrides only), one OpenMP thread each.
"""

from __future__ import annotations

import csv
import shutil
from pathlib import Path
from typing import Callable, Dict, Sequence

import numpy as np

from verification.inchm_io import edited_dump, run_inchm, snapshot_files

HERE = Path(__file__).resolve().parent


def run(scene: Path, out: Path, sets: Sequence[str], velocity: Callable, timeout: float = 600.0) -> Path:
    """Seed, set the velocities, run; the output folder of the real run (out / "run")."""
    out = Path(out)
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    seed = run_inchm(scene, out / "seed", sets=list(sets) + ["run.max_steps=1"], timeout=timeout)
    if seed.returncode != 0:
        raise RuntimeError(seed.stderr)
    state = out / "initial_state.h5"
    shutil.copyfile(snapshot_files(out / "seed")[0], state)
    with edited_dump(state) as f:
        f["velocity"][...] = velocity(f["position"][()], f["material"][()])
    shutil.rmtree(out / "seed")
    proc = run_inchm(scene, out / "run", sets=sets, timeout=timeout, extra_args=["--initial-state", str(state)])
    if proc.returncode != 0:
        raise RuntimeError(f"inchm exited with {proc.returncode}:\n{proc.stderr}")
    return out / "run"


def materials(out: Path) -> Dict[str, Dict[str, np.ndarray]]:
    """materials.csv -> {material: {column: array}} (one row per history row)."""
    with open(Path(out) / "materials.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    res = {}
    for name in sorted({r["material"] for r in rows}):
        sel = [r for r in rows if r["material"] == name]
        res[name] = {k: np.array([float(r[k]) for r in sel]) for k in sel[0] if k != "material"}
    return res
