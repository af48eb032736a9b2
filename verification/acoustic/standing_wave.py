"""Standing acoustic wave in a closed tube: initial state, run, and error against linear theory.

Exact (linear acoustics, walls at x = 0 and 1, rho0 = p0 = 1):
    u   = eps c sin(pi x) cos(pi c t)
    rho = 1 - eps cos(pi x) sin(pi c t),   p = 1 + c^2 (rho - 1)
The amplitude eps = 1e-6 keeps the nonlinear error (~eps^2) far below the discretisation
error at every resolution used, so the observed order is the scheme's.
"""
import os
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))
from verification.inchm_io import last_snapshot  # noqa: E402  (needs the path above)

GAMMA, EPS = 1.4, 1e-6
C = np.sqrt(GAMMA)


def exact(x, t):
    u = EPS * C * np.sin(np.pi * x) * np.cos(np.pi * C * t)
    rho = 1.0 - EPS * np.cos(np.pi * x) * np.sin(np.pi * C * t)
    return u, rho


def write_initial_state(path, cells, height_cells=2, per_cell=2):
    """Quarter-point layout (per_cell x per_cell per cell) on [0,1] x [0, height]."""
    h = 1.0 / cells
    s = h / per_cell
    xs = (np.arange(cells * per_cell) + 0.5) * s
    ys = (np.arange(height_cells * per_cell) + 0.5) * s
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    x, y = X.ravel(), Y.ravel()
    n = x.size
    u, rho = exact(x, 0.0)
    vol = np.full(n, s * s)
    with h5py.File(path, "w") as f:
        f.attrs["time"] = 0.0
        f.attrs["step"] = np.int64(0)
        f.attrs["unit_system"] = "cm-g-us"
        f.attrs["revision"] = "standing_wave.py"
        f["position"] = np.column_stack([x, y])
        f["velocity"] = np.column_stack([u, np.zeros(n)])
        f["density"] = rho
        f["specific_internal_energy"] = np.full(n, 1.0 / ((GAMMA - 1.0) * 1.0))
        f["mass"] = rho * vol
        f["volume"] = vol
        f["domain_half_width"] = np.full((n, 2), 0.5 * s)
        f["material"] = np.zeros(n, dtype=np.int32)
    return h * height_cells


def run(cells, out, binary, sets=(), end_time=0.5):
    os.makedirs(out, exist_ok=True)
    init = os.path.join(out, "initial_state.h5")
    height = write_initial_state(init, cells)
    cmd = [binary, "run", os.path.join(HERE, "standing_wave.toml"), "--out", out, "--quiet", "--threads", "1",
           "--initial-state", init, "--set", f"grid.cell={1.0 / cells!r}", "--set", f"grid.y_max={height!r}",
           "--set", f"bodies.0.shape.y_max={height!r}", "--set", f"run.end_time={end_time!r}"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    last = last_snapshot(out)
    x, u, rho, t = last["position"][:, 0], last["velocity"][:, 0], last["density"], last["time"]
    ue, rhoe = exact(x, t)
    return {"cells": cells, "L1_velocity": float(np.mean(np.abs(u - ue))) / (EPS * C),
            "Linf_velocity": float(np.max(np.abs(u - ue))) / (EPS * C),
            "L1_density": float(np.mean(np.abs(rho - rhoe))) / EPS}


def orders(errors, key):
    return [float(np.log2(errors[k][key] / errors[k + 1][key])) for k in range(len(errors) - 1)]


if __name__ == "__main__":
    binary = os.path.join(HERE, "..", "..", "build", "bin", "inchm")
    sets = sys.argv[1:]
    errs = [run(n, f"/tmp/acoustic_{n}", binary, sets) for n in (16, 32, 64, 128)]
    for e in errs:
        print(e)
    for key in ("L1_velocity", "Linf_velocity", "L1_density"):
        print(key, ["%.3f" % o for o in orders(errs, key)])
