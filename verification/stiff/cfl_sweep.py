"""CFL sweep: the largest stable CFL number of each scheme variant, on a smooth and a
shock case.

Cases
-----
smooth  the standing acoustic wave of verification/acoustic (eps = 1e-6, 32 cells,
        viscosity off) run to t = 8 (4.7 periods): a weak instability needs time to show.
        Error: L1 particle velocity against linear theory / (eps c).
shock   Toro's test 1 at 100 cells (verification/toro/toro1.toml). Error: L1 density
        over [0, 1] against the exact Riemann solution.

A CFL number is *stable* for a variant when the run exits 0, applies no energy floor
(ledger ``energy_floor_count`` == 0) and its error is within ``BOUND_FACTOR`` times the
error of the default scheme at the scenes' default CFL 0.4 on the same case. The factor
separates accuracy from stability: a consistent variant's time error raises the error by a
bounded factor at CFL 1 (measured: <= 4.2x, linear hats on the shock case), while an
instability raises it by orders of magnitude (measured: 1e4 - 1e6x).

The *limit* of a variant is the largest ladder value c such that every ladder value <= c is
stable (0 when the smallest is not); the full tier then bisects between the limit and the
next ladder value. The scene's CFL is capped at 1 (inchm rejects more), so a limit of 1.0
means "at least the largest accepted value".
"""

from __future__ import annotations

import os
import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np

from verification.acoustic import standing_wave as sw
from verification.inchm_io import (VERIFICATION_DIR, last_snapshot, read_summary,
                                   run_inchm)
from verification.toro.cases import CASES as TORO, INTERVAL
from verification.toro.strip import l1_errors

#: scheme variants: name -> --set overrides (key names from `inchm keys`)
VARIANTS = {
    "default": [],
    "pressure_at_n": ["numerics.time_centred_pressure=false"],
    "linear_hats": ["numerics.shape=linear"],
    "pic_blend_0.95": ["numerics.flip=0.95"],
}
CASE_NAMES = ("smooth", "shock")
LADDER = [round(0.1 * k, 10) for k in range(1, 11)]
REFERENCE_CFL = 0.4
BOUND_FACTOR = 5.0
SMOOTH_CELLS, SMOOTH_END = 32, 8.0
SHOCK_CELLS = 100
TIMEOUT = 120.0


def _jobs() -> int:
    try:
        return max(1, int(os.environ.get("INCHM_VV_JOBS", "2")))
    except ValueError:
        return 2


def run_point(case: str, variant: str, cfl: float, root: Path) -> Dict:
    """One run: exit code, floors, error, steps, wall seconds, stderr tail."""
    out = root / f"{case}_{variant}_{cfl:.4f}"
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    sets = [f"run.cfl={cfl!r}"] + VARIANTS[variant]
    if case == "smooth":
        init = out / "initial_state.h5"
        height = sw.write_initial_state(str(init), SMOOTH_CELLS)
        sets = [f"grid.cell={1.0 / SMOOTH_CELLS!r}", f"grid.y_max={height!r}",
                f"bodies.0.shape.y_max={height!r}", f"run.end_time={SMOOTH_END!r}"] + sets
        proc = run_inchm(VERIFICATION_DIR / "acoustic" / "standing_wave.toml", out, sets=sets,
                         extra_args=["--initial-state", str(init)], timeout=TIMEOUT)
    else:
        c = TORO[1]
        proc = run_inchm(VERIFICATION_DIR / c.scene, out, sets=c.sets(SHOCK_CELLS) + sets,
                         timeout=TIMEOUT)
    point = {"case": case, "variant": variant, "cfl": cfl, "returncode": proc.returncode,
             "stderr": proc.stderr[-1000:], "error": float("nan"), "floors": None,
             "steps": None, "wall_seconds": None}
    if (out / "summary.json").is_file():
        s = read_summary(out)
        point["floors"] = s["ledger"]["energy_floor_count"]
        point["steps"], point["wall_seconds"] = s["steps"], s["wall_seconds"]
    if proc.returncode == 0:
        snap = last_snapshot(out)
        if case == "smooth":
            x = snap["position"][:, 0]
            u_exact, _ = sw.exact(x, snap["time"])
            point["error"] = float(np.mean(np.abs(snap["velocity"][:, 0] - u_exact))
                                   / (sw.EPS * sw.C))
        else:
            point["error"] = l1_errors(snap, TORO[1].exact, INTERVAL,
                                       fields=("density",))["density"]
    shutil.rmtree(out, ignore_errors=True)
    return point


def run_points(specs: Sequence, root: Path) -> List[Dict]:
    """Run (case, variant, cfl) triples in parallel ($INCHM_VV_JOBS workers)."""
    with ThreadPoolExecutor(max_workers=_jobs()) as pool:
        return list(pool.map(lambda s: run_point(*s, root), specs))


def is_stable(point: Dict, bound: float) -> bool:
    return (point["returncode"] == 0 and point["floors"] == 0
            and np.isfinite(point["error"]) and point["error"] <= bound)


def limit_of(points: Sequence[Dict], bound: float) -> float:
    """Largest CFL with every smaller ladder value stable (points sorted by CFL)."""
    best = 0.0
    for p in sorted(points, key=lambda p: p["cfl"]):
        if not is_stable(p, bound):
            break
        best = p["cfl"]
    return best


def bisect(case: str, variant: str, low: float, high: float, bound: float, root: Path,
           halvings: int = 3) -> float:
    """Narrow [low stable, high unstable] by bisection; the largest stable CFL found."""
    for _ in range(halvings):
        mid = round(0.5 * (low + high), 10)
        if is_stable(run_point(case, variant, mid, root), bound):
            low = mid
        else:
            high = mid
    return low


def next_value(limit: float) -> Optional[float]:
    above = [c for c in LADDER if c > limit + 1e-12]
    return above[0] if above else None
