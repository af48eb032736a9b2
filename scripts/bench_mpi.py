"""Strong and weak scaling of the MPI build against threads (scripts/bench_mpi).

Each configuration runs `run.max_steps` steps (`--steps`) with output only at the end; the
time per step is the run's wall_seconds / steps (summary.json), so set-up and the final
snapshot count, as a user would see them. Configurations are interleaved, `--repeats` times,
and the fastest of each is kept (this machine's speed drifts: compare within one call only).

- strong: the scene as it is; 1 rank x 1 thread (the reference), 1 x 2 threads, 2 ranks x 1;
- weak: 3 x 3 particles per cell instead of 2 x 2 (2.25 times the particles, the same grid and
  time step) on 2 ranks x 1, against the scene on 1 rank x 1 and against the same on 1 rank:
  the efficiency is (time per step, 1 rank, scene) x 2.25 / 2 / (time per step, 2 ranks, 2.25x).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SERIAL = REPO / "build/bin/inchm"
MPI = REPO / "build-mpi/bin/inchm"
DEFAULT_SCENES = ["validation/taylor_bar/taylor_copper.toml", "validation/efp/efp_4.0.toml"]


def denser(scene: Path) -> list:
    """--set values for 3 x 3 particles per cell in every body of the scene."""
    bodies = len(re.findall(r"^\[\[bodies\]\]", scene.read_text(), re.M))
    return [f"bodies.{b}.particles_per_cell=3" for b in range(bodies)]


def run(scene, out: Path, ranks: int, threads: int, steps: int, sets=()):
    cmd = [str(SERIAL if ranks == 0 else MPI), "run", str(scene), "--out", str(out), "--threads", str(threads),
           "--quiet", "--set", f"run.max_steps={steps}"]
    for s in sets:
        cmd += ["--set", s]
    if ranks > 0:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(ranks)] + cmd
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    r = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-3000:]}")
    s = json.loads((out / "summary.json").read_text())
    d = s.get("decomposition", {})
    comm = d.get("communication_seconds", 0.0)
    # The largest rank's grid window over the whole grid (1 for a serial run: it stores it all).
    share = max(d["grid_nodes_per_rank"]) / d["grid_nodes_whole"] if "grid_nodes_per_rank" in d else 1.0
    return {"wall": s["wall_seconds"], "steps": s["steps"], "particles": s["particles"], "comm": comm,
            "memory": s["peak_memory_bytes"], "grid_share": share}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", default=DEFAULT_SCENES)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--out", default=str(REPO / "out/bench_mpi"))
    args = ap.parse_args(argv)
    out = Path(args.out)
    rows = []
    for scene in map(Path, args.scenes):
        finer = denser(REPO / scene)
        configs = {"serial 1 thread": (0, 1, []), "serial 2 threads": (0, 2, []), "2 ranks x 1 thread": (2, 1, []),
                   "2 ranks x 1 thread, 2.25x particles": (2, 1, finer),
                   "serial 2 threads, 2.25x particles": (0, 2, finer),
                   "serial 1 thread, 2.25x particles": (0, 1, finer)}
        best = {}
        for rep in range(args.repeats):
            for name, (ranks, threads, sets) in configs.items():
                r = run(scene, out / scene.stem / f"{len(best)}_{rep}_{name.replace(' ', '_')}", ranks, threads,
                        args.steps, sets)
                per_step = r["wall"] / max(r["steps"], 1)
                if name not in best or per_step < best[name]["per_step"]:
                    best[name] = dict(r, per_step=per_step)
        ref = best["serial 1 thread"]
        for name, r in best.items():
            work = r["particles"] / ref["particles"]
            speedup = ref["per_step"] * work / r["per_step"]
            rows.append((scene.stem, name, r["particles"], r["per_step"] * 1e3, speedup, r["comm"] / max(r["steps"], 1) * 1e3,
                         r["memory"] / 1e6, r["grid_share"]))
    print("| scene | configuration | particles | ms / step | speed-up per particle vs 1 thread | communication ms / step | peak memory MB (largest rank) | grid stored by the largest rank |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for row in rows:
        print(f"| {row[0]} | {row[1]} | {row[2]} | {row[3]:.1f} | {row[4]:.2f} | {row[5]:.1f} | {row[6]:.0f} | {row[7]:.2f} |")
    (out / "bench_mpi.json").parent.mkdir(parents=True, exist_ok=True)
    (out / "bench_mpi.json").write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
