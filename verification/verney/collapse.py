"""Run the Verney shell collapse: seed with the scene, impose u_r = -A0 / r, run, measure.

The scene seeds the particle layout (a one-step run writes it as snapshot_00000); the
velocity of every particle is then replaced by the incompressible inward field
u_r = -A0 / r, A0 = r_i0 v_i0, and the run restarts from that state with --initial-state.
The inner radius is measured on every output snapshot from the innermost particles (see
inner_radius); the smallest value over the run is the collapse radius (afterwards the shell
rings elastically).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from verification.inchm_io import edited_dump, read_snapshot, run_inchm, snapshot_files

HERE = Path(__file__).resolve().parent
SCENE = HERE / "verney_cylinder.toml"
R_IN, R_OUT = 2.0, 3.0
V_IN = 0.033233  # inward speed of the inner surface: rigid-plastic final radius 1.0 cm


def initial_state(seed_out: Path, path: Path, cell: float) -> None:
    proc = run_inchm(SCENE, seed_out, sets=[f"grid.cell={cell!r}", "run.max_steps=1"])
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr)
    src = snapshot_files(seed_out)[0]
    shutil.copyfile(src, path)
    with edited_dump(path) as f:
        pos = f["position"][()]
        r = np.hypot(pos[:, 0], pos[:, 1])
        a0 = R_IN * V_IN
        vel = np.column_stack([-a0 * pos[:, 0] / r ** 2, -a0 * pos[:, 1] / r ** 2])
        f["velocity"][...] = vel


def inner_radius(first, snap, band: float = 0.2) -> float:
    """Inner radius from the particles of the innermost band (initial radius R0 < r_i0 + band).

    Incompressible radial motion keeps r^2 - R0^2 the same for every material point (the
    area between it and the inner surface is conserved), so each of these particles gives
    r_i^2 = r^2 - R0^2 + r_i0^2; their mean is the inner radius. It uses particle centres
    only (domain shapes get sheared and no longer tile the material) and is exact at t = 0.
    The shell's elastic compression (P / K ~ 1e-3) makes it a slight underestimate."""
    ids0, ids = np.asarray(first["id"]), np.asarray(snap["id"])
    order = np.argsort(ids0)
    where = order[np.searchsorted(ids0[order], ids)]
    r0 = np.hypot(*first["position"][where].T)
    r = np.hypot(*snap["position"].T)
    sel = r0 < R_IN + band
    return float(np.mean(np.sqrt(np.maximum(r[sel] ** 2 - r0[sel] ** 2 + R_IN ** 2, 0.0))))


def run(out: Path, cell: float, end_time: float = 60.0, every: float = 1.0, threads: int = 1):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    state = out / "initial_state.h5"
    initial_state(out / "seed", state, cell)
    times = "[" + ", ".join(f"{t:.1f}" for t in np.arange(every, end_time + 1e-9, every)) + "]"
    proc = run_inchm(SCENE, out / "run", sets=[f"grid.cell={cell!r}", f"run.end_time={end_time!r}",
                                              f"output.times={times}"],
                     threads=threads, extra_args=["--initial-state", str(state)], timeout=1800)
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr)
    snaps = [read_snapshot(f) for f in snapshot_files(out / "run")]
    radii = [(s["time"], inner_radius(snaps[0], s)) for s in snaps]
    return out / "run", radii
