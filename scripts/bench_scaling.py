"""Cost against particle count (1e4 to 4e6) and bytes streamed per stage (issue 17).

    scripts/bench_scaling [--threads 1] [--steps 40] [--sizes 50,100,200,400,1000] [--out reports/bench]

Cylindrical Noh (verification/noh/noh_cylindrical.toml, gas, 2 x 2 particles per cell) on
N x N cells of the 1.2 x 1.2 quarter plane for each N in --sizes (4 N^2 particles: 1e4 ... 4e6),
and the steel Taylor bar (validation/taylor_bar/taylor_steel.toml, solid, axisymmetric) at cell
0.08 ... 0.01 cm (6 k ... 390 k particles), each a fixed number of steps (--steps) with no
intermediate output. Reported per run: the solver's own particle_steps_per_second and
stage_seconds, ns per particle-step, peak resident memory (VmHWM) and memory per particle as
the difference between consecutive sizes (the fixed cost of binary and libraries removed).
Cost is linear in the particle count when ns per particle-step is flat.

Bytes per stage: each stage streams the particle arrays and the shape cache listed in STREAMED
(counted from the code, solver/stages/*.cpp: 8 bytes a double, the shape cache 4 + 4 + 1 + 1
bytes of stencil origin and counts and 4 doubles per weight array); node arrays are left out
(a row of nodes is reused by the particles around it and stays in cache: the node arrays of the
largest Noh grid are 1000^2 x 9 x 8 B = 72 MB, read once per stage from memory at most, against
the particle arrays' several hundred MB). Achieved bandwidth = bytes / stage time; the machine's
one-core triad bandwidth (~25 GB/s, ../shared/reference/peer_baselines.md) is the limit it is
compared with. Flops are not counted: this VM exposes no hardware counters (perf stat:
instructions and cycles "not supported").
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("INCHM_BIN", os.path.join(ROOT, "build", "bin", "inchm"))
TRIAD_GB_S = 25.0

SHAPE_PLANAR = 4 + 4 + 1 + 1 + 4 * 4 * 8  # first_i/j, count_i/j, wx dwx wy dwy (4 nodes each)
# Bytes per particle each gas stage streams (planar GIMP, pure FLIP): particle arrays read and
# written (8 B each) plus the shape cache where the stage reads or writes it.
STREAMED = {
    "locate_particles": 4 * 8 + SHAPE_PLANAR,  # x y half_x half_y -> the cache
    "project_to_grid": 3 * 8 + (10 + 2 * 32),  # mass u w; origin, counts, wx wy
    "pressure_at_n": 6 * 8 + SHAPE_PLANAR,  # div gather; density sound_speed pressure -> div_n visc_q stress_half
    "predict_density_energy": 6 * 8,  # density energy div_n stress_half -> rho_work energy_work
    "pressure_at_half_step": 5 * 8,  # rho_work energy_work visc_q -> stress_half, c* into sound_speed
    "node_forces": 2 * 8 + SHAPE_PLANAR,  # volume stress_half
    "update_particles": 19 * 8 + SHAPE_PLANAR,  # reads 10 arrays, writes 9 (particles.cpp)
    "equation_of_state": 4 * 8,  # density energy -> pressure sound_speed
    "choose_time_step": 4 * 8,  # sound_speed u w div_n
}


TRIAD_C = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
int main(void) {
  const long n = 1L << 23; /* 3 arrays of 64 MiB: far beyond the caches */
  double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *c = malloc(n * sizeof *c);
  for (long i = 0; i < n; ++i) a[i] = 0, b[i] = 1, c[i] = 2;
  double best = 1e30;
  for (int r = 0; r < 10; ++r) {
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    if (s < best) best = s;
  }
  printf("%.3f %g\n", 24.0 * n / best / 1e9, a[n / 2]); /* STREAM's count: 24 bytes an element */
  return 0;
}
"""


def measure_triad(work):
    """One-core STREAM-style triad bandwidth [GB/s], compiled and run here (None without cc)."""
    src, exe = os.path.join(work, "triad.c"), os.path.join(work, "triad")
    with open(src, "w") as f:
        f.write(TRIAD_C)
    try:
        subprocess.run(["cc", "-O2", "-o", exe, src], check=True, capture_output=True)
        return float(subprocess.run([exe], check=True, capture_output=True, text=True).stdout.split()[0])
    except (OSError, subprocess.CalledProcessError):
        return None


def run(scene, sets, threads, work, tag):
    out = os.path.join(work, tag)
    cmd = [BIN, "run", os.path.join(ROOT, scene), "--out", out, "--threads", str(threads), "--quiet",
           "--set", "output.times=[]"] + [a for s in sets for a in ("--set", s)]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True,
                          env=dict(os.environ, OMP_WAIT_POLICY="passive"))
    if proc.returncode != 0:
        sys.exit(f"bench_scaling: {' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def row(case, label, s):
    rate = s["particle_steps_per_second"]
    # The step itself: the stages' time (wall_seconds also holds the first and last snapshot).
    step_seconds = sum(s.get("stage_seconds", {}).values())
    step_ns = step_seconds / (s["particles"] * s["steps"]) * 1e9 if step_seconds else None
    return {"case": case, "size": label, "particles": s["particles"], "rate": rate, "ns_per_particle_step": 1e9 / rate,
            "step_ns_per_particle_step": step_ns, "steps": s["steps"],
            "peak_memory_bytes": s.get("peak_memory_bytes"), "stage_seconds": s.get("stage_seconds", {}),
            "wall_seconds": s.get("wall_seconds"), "simd_target": s.get("simd_target"),
            "revision": s.get("revision")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--sizes", default="50,100,200,400,1000", help="Noh cells per side")
    ap.add_argument("--taylor-cells", default="0.08,0.04,0.02,0.01", help="Taylor bar cells [cm]")
    ap.add_argument("--out", default=os.path.join(ROOT, "reports", "bench"))
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as work:
        triad = measure_triad(work)
        print(f"triad: {triad} GB/s", flush=True)
        for n in (int(x) for x in a.sizes.split(",")):
            cell = round(1.2 / n, 12)
            s = run("verification/noh/noh_cylindrical.toml", [f"grid.cell={cell!r} cm", f"run.max_steps={a.steps}"],
                    a.threads, work, f"noh{n}")
            rows.append(row("noh", f"{n}x{n}", s))
            print(f"noh {n}x{n}: {s['particles']} particles, {s['particle_steps_per_second'] / 1e6:.2f} M/s", flush=True)
        for c in a.taylor_cells.split(","):
            s = run("validation/taylor_bar/taylor_steel.toml",
                    [f"grid.cell={c} cm", 'bodies.0.velocity=["-0.12 km/s", "0 km/s"]', f"run.max_steps={a.steps}"],
                    a.threads, work, f"taylor{c}")
            rows.append(row("taylor", f"{c} cm", s))
            print(f"taylor {c}: {s['particles']} particles, {s['particle_steps_per_second'] / 1e6:.2f} M/s", flush=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "scaling.json"), "w") as f:
        json.dump({"threads": a.threads, "steps": a.steps, "triad_gb_s": triad, "rows": rows}, f, indent=1)
    limit = triad or TRIAD_GB_S
    lines = [f"# Cost against particle count ({a.threads} thread(s), {a.steps} steps a run)", "",
             "Written by `scripts/bench_scaling` (its docstring says what is measured).", "",
             "M particle-steps/s is the solver's figure (wall clock of the time loop, with the first and last "
             "snapshot); the step's ns / particle-step is the sum of its stages' times.", "",
             "| case | size | particles | M particle-steps/s | step ns / particle-step | peak RSS | "
             "bytes / particle (vs previous size) |",
             "|---|---|---:|---:|---:|---:|---:|"]
    prev = None
    for r in rows:
        inc = ""
        if prev and prev["case"] == r["case"] and r["peak_memory_bytes"] and prev["peak_memory_bytes"]:
            inc = f"{(r['peak_memory_bytes'] - prev['peak_memory_bytes']) / (r['particles'] - prev['particles']):.0f}"
        lines.append(f"| {r['case']} | {r['size']} | {r['particles']} | {r['rate'] / 1e6:.2f} | "
                     f"{r['step_ns_per_particle_step']:.1f} | {r['peak_memory_bytes'] / 2**20:.0f} MiB | {inc} |")
        prev = r
    big = max((r for r in rows if r["case"] == "noh"), key=lambda r: r["particles"])
    steps = a.steps
    lines += ["", f"## Bytes streamed per stage: Noh {big['size']} ({big['particles']} particles)", "",
              f"Limit: the one-core triad measured in this run, {limit:.1f} GB/s (STREAM's count, 24 bytes an "
              "element)" + ("" if triad else " (not measured: the reference figure)") + ".", "",
              "| stage | bytes / particle-step | ns / particle-step | achieved GB/s | share of the triad |",
              "|---|---:|---:|---:|---:|"]
    for stage, b in STREAMED.items():
        t = big["stage_seconds"].get(stage)
        if not t:
            continue
        ns = t / (big["particles"] * steps) * 1e9
        gbs = b / ns
        lines.append(f"| {stage} | {b} | {ns:.1f} | {gbs:.1f} | {100 * gbs / limit:.0f} % |")
    total_b = sum(STREAMED.values())
    total_ns = sum(big["stage_seconds"].get(k, 0) for k in STREAMED) / (big["particles"] * steps) * 1e9
    lines.append(f"| all listed | {total_b} | {total_ns:.1f} | {total_b / total_ns:.1f} | "
                 f"{100 * total_b / total_ns / limit:.0f} % |")
    lines += ["", f"The memory-bound floor of a gas step at {limit:.1f} GB/s is {total_b / limit:.0f} ns per "
              f"particle-step ({limit / total_b * 1e3:.0f} M particle-steps/s) for the bytes listed."]
    with open(os.path.join(a.out, "scaling.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
