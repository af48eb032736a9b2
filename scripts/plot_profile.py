"""Draw a run's final particle profiles against an exact solution.

    scripts/python scripts/plot_profile.py OUT_DIR --exact sod|sod_y|noh_planar|noh_cylindrical|noh_spherical|sedov_cylindrical --png FILE

Reads the last fields/snapshot_*.h5 of OUT_DIR (through python/inchm_results). Planar 1D cases are plotted against x (or y for
sod_y); radial cases against the distance from the origin. The exact solution comes from
verification/exact (never from the solver).
"""
import argparse
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from verification.exact.riemann import RiemannProblem  # noqa: E402
from verification.exact.noh import Noh  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from inchm_results import Run  # noqa: E402


def last_snapshot(out):
    try:
        return Run(out).last().as_dict()
    except FileNotFoundError as e:
        sys.exit(f"plot_profile: {e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--exact", required=True)
    ap.add_argument("--png", required=True)
    args = ap.parse_args()

    d = last_snapshot(args.out)
    t = d["time"]
    pos, vel = d["position"], d["velocity"]
    if args.exact in ("sod", "sod_y"):
        axis = 0 if args.exact == "sod" else 1
        coord, speed = pos[:, axis], vel[:, axis]
        exact = RiemannProblem(rho_l=1, u_l=0, p_l=1, rho_r=0.125, u_r=0, p_r=0.1, gamma=1.4, x0=0.0)
        grid = np.linspace(coord.min(), coord.max(), 2000)
        label = "x" if axis == 0 else "y"
    elif args.exact.startswith("noh_"):
        geometry = args.exact[4:]
        if geometry == "planar":
            coord, speed = pos[:, 0], vel[:, 0]
        else:
            coord = np.hypot(pos[:, 0], pos[:, 1])
            speed = (pos[:, 0] * vel[:, 0] + pos[:, 1] * vel[:, 1]) / np.maximum(coord, 1e-300)
        exact = Noh(geometry=geometry, gamma=5.0 / 3.0)
        grid = np.linspace(1e-4, coord.max(), 2000)
        label = "r"
    else:
        sys.exit(f"plot_profile: unknown --exact {args.exact}")

    e = exact.evaluate(grid, t)
    fields = [("density", d["density"]), ("velocity", speed), ("pressure", d["pressure"]),
              ("specific_internal_energy", d["specific_internal_energy"])]
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.8))
    for ax, (name, values) in zip(axes, fields):
        ax.plot(coord, values, ".", ms=2, alpha=0.5, label="inchm particles")
        ax.plot(grid, e[name], "k-", lw=1, label="exact")
        ax.set_xlabel(label)
        ax.set_title(name)
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(f"{args.exact}: t = {t:g}, {len(coord)} particles ({os.path.basename(os.path.normpath(args.out))})")
    fig.tight_layout()
    fig.savefig(args.png, dpi=90)
    print(f"plot_profile: wrote {args.png}")


if __name__ == "__main__":
    main()
