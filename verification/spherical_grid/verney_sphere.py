"""Run the spherical Verney shell collapse on a grid: seed, impose u_r = -A0 / r^2, run, measure.

As verification/verney/collapse.py does for the cylinder: the scene seeds the particles (a
one-step run writes snapshot_00000), their velocity is replaced by the incompressible inward
field u_r = -A0 / r^2, A0 = r_i0^2 v_i0, and the run restarts from that state with
--initial-state. The inner radius is measured on every output snapshot (inner_radius); the
smallest over the run is the collapse radius (afterwards the shell rings elastically).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from verification.inchm_io import edited_dump, read_snapshot, run_inchm, snapshot_files

HERE = Path(__file__).resolve().parent
SCENES = {"spherical": HERE / "verney_sphere.toml", "axisymmetric": HERE / "verney_sphere_axisymmetric.toml"}
R_IN, R_OUT = 2.0, 3.0
V_IN = 0.032063  # inward speed of the inner surface: rigid-plastic final radius 1.500 cm
SECTORS = 8  # of the quarter plane, for the angular spread of the inner radius


def initial_state(scene: Path, seed_out: Path, path: Path) -> None:
    proc = run_inchm(scene, seed_out, sets=["run.max_steps=1"])
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr)
    shutil.copyfile(snapshot_files(seed_out)[0], path)
    with edited_dump(path) as f:
        pos = f["position"][()]
        r = np.hypot(pos[:, 0], pos[:, 1])
        a0 = R_IN ** 2 * V_IN
        f["velocity"][...] = np.column_stack([-a0 * pos[:, 0] / r ** 3, -a0 * pos[:, 1] / r ** 3])


def inner_radii(first, snap, band: float = 0.2) -> np.ndarray:
    """Inner radius per angular sector from the particles of the innermost band (R0 < r_i0 + band).

    Incompressible radial motion keeps r^3 - R0^3 the same for every material point (the
    volume between it and the inner surface is conserved), so each of these particles gives
    r_i^3 = r^3 - R0^3 + r_i0^3; the mean over a sector's particles is its inner radius."""
    ids0, ids = np.asarray(first["id"]), np.asarray(snap["id"])
    order = np.argsort(ids0)
    where = order[np.searchsorted(ids0[order], ids)]
    x0, y0 = first["position"][where].T
    r0 = np.hypot(x0, y0)
    x, y = snap["position"].T
    r = np.hypot(x, y)
    sel = r0 < R_IN + band
    ri = np.cbrt(np.maximum(r[sel] ** 3 - r0[sel] ** 3 + R_IN ** 3, 0.0))
    sector = np.minimum((np.arctan2(y0[sel], x0[sel]) / (0.5 * np.pi) * SECTORS).astype(int), SECTORS - 1)
    return np.array([ri[sector == k].mean() for k in range(SECTORS)])


def run(out: Path, geometry: str, end_time: float = 60.0, every: float = 1.0, threads: int = 1):
    """(run folder, [(t, sector radii)]) of the collapse on the `geometry` grid."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    scene = SCENES[geometry]
    state = out / "initial_state.h5"
    initial_state(scene, out / "seed", state)
    times = "[" + ", ".join(f"\"{t:.1f} us\"" for t in np.arange(every, end_time + 1e-9, every)) + "]"
    proc = run_inchm(scene, out / "run", sets=[f"run.end_time=\"{end_time} us\"", f"output.times={times}"],
                     threads=threads, extra_args=["--initial-state", str(state)], timeout=1800)
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr)
    snaps = [read_snapshot(f) for f in snapshot_files(out / "run")]
    return out / "run", [(s["time"], inner_radii(snaps[0], s)) for s in snaps]
