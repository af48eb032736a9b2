"""Serial against MPI runs of one scene: the largest relative difference of
every particle field of the last snapshot, particles matched by id, and of the
conserved totals (docs/mpi.md, "Agreement with serial").

Library: :func:`run_serial`, :func:`run_mpi`, :func:`field_differences`.
Command line (``scripts/compare_ranks``)::

    scripts/compare_ranks [--ranks 2] [--threads 1] [--max-steps 100] [--work DIR] SCENE.toml...
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent.parent
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

from verification.inchm_io import read_snapshot  # noqa: E402

SERIAL_BIN = REPO_ROOT / "build" / "bin" / "inchm"
MPI_BIN = REPO_ROOT / "build-mpi" / "bin" / "inchm"


def mpi_binary() -> Path:
    """$INCHM_MPI_BIN, else build-mpi/bin/inchm."""
    env = os.environ.get("INCHM_MPI_BIN")
    return Path(env) if env else MPI_BIN


def serial_binary() -> Path:
    env = os.environ.get("INCHM_BIN")
    return Path(env) if env else SERIAL_BIN


def mpirun_prefix(ranks: int) -> list:
    """mpirun for `ranks` ranks on this machine (oversubscribed beyond its cores; root allowed:
    CI runs as root)."""
    return ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(ranks)]


def _run(cmd, out: Path, timeout: float) -> subprocess.CompletedProcess:
    if out.exists():
        shutil.rmtree(out)
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    return subprocess.run(cmd, cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=timeout)


def run_serial(scene, out: Path, threads=1, sets=(), extra=(), timeout=900) -> subprocess.CompletedProcess:
    cmd = [str(serial_binary()), "run", str(scene), "--out", str(out), "--threads", str(threads), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    return _run(cmd + list(extra), out, timeout)


def run_mpi(scene, out: Path, ranks=2, threads=1, sets=(), extra=(), timeout=900) -> subprocess.CompletedProcess:
    cmd = mpirun_prefix(ranks) + [str(mpi_binary()), "run", str(scene), "--out", str(out), "--threads",
                                  str(threads), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    return _run(cmd + list(extra), out, timeout)


def summary(out: Path) -> dict:
    return json.loads((Path(out) / "summary.json").read_text())


def last_snapshot_path(out: Path) -> Path:
    return Path(out) / summary(out)["last_snapshot"]


def flow_scales(snap: dict) -> dict:
    """Per field, the flow's own scale that a difference is measured against: the largest
    signal speed U = max(|v|, c) for velocities, U^2 for specific energies, rho U^2 for
    pressures and stresses, U / h (h: twice the largest domain half-width) for rates; the
    field's own largest magnitude otherwise. A field at round-off (a bar's internal energy
    before any wave, ~1e-36) then does not count as a difference of order one."""
    def biggest(name):
        v = np.asarray(snap.get(name, [0.0]), dtype=float)
        return float(np.max(np.abs(v))) if v.size else 0.0
    vel = np.asarray(snap.get("velocity", np.zeros((1, 2))), dtype=float).reshape(len(snap.get("id", [0])) or 1, -1)
    speed = max(float(np.max(np.linalg.norm(vel, axis=1))) if vel.size else 0.0, biggest("sound_speed"))
    rho = biggest("density")
    h = 2.0 * biggest("domain_half_width")
    return {"velocity": speed, "specific_internal_energy": speed ** 2, "pressure": rho * speed ** 2,
            "stress_deviator": rho * speed ** 2, "stress_deviator_tt": rho * speed ** 2,
            "velocity_divergence": speed / h if h > 0 else 0.0, "plastic_strain_rate": speed / h if h > 0 else 0.0}


def field_differences(a: Path, b: Path) -> dict:
    """Per field of two snapshot files: max |a - b| over particles matched by id, relative to
    the larger of the field's own largest magnitude and the flow's scale (flow_scales).
    Also 'same_ids'."""
    A, B = read_snapshot(a), read_snapshot(b)
    ia, ib = np.asarray(A["id"]), np.asarray(B["id"])
    oa, ob = np.argsort(ia, kind="stable"), np.argsort(ib, kind="stable")
    out = {"same_ids": bool(len(ia) == len(ib) and np.array_equal(ia[oa], ib[ob])), "fields": {}}
    if not out["same_ids"]:
        return out
    n = len(ia)
    scales = flow_scales(A)
    for name, va in A.items():
        if name in ("time", "attrs", "id") or name not in B:
            continue
        va, vb = np.asarray(va), np.asarray(B[name])
        if va.shape[:1] != (n,) or vb.shape != va.shape:
            continue
        x, y = va[oa].astype(float), vb[ob].astype(float)
        scale = max(float(np.max(np.abs(x))) if x.size else 0.0, scales.get(name, 0.0))
        diff = float(np.max(np.abs(x - y))) if x.size else 0.0
        out["fields"][name] = diff / scale if scale > 0 else diff
    return out


def metrics_difference(a: Path, b: Path) -> tuple:
    """The monitors' metrics of two runs (summary.json "metrics"): the largest relative
    difference over every number (relative to max(|a|, |b|), 0 where both are 0), and the names
    that differ in kind (a number against a null, a different count of items)."""
    worst, mismatched = 0.0, []

    def walk(x, y, where):
        nonlocal worst
        if isinstance(x, bool) or isinstance(y, bool) or isinstance(x, str):
            if x != y:
                mismatched.append(where)
        elif isinstance(x, (int, float)) and isinstance(y, (int, float)):
            scale = max(abs(x), abs(y))
            if scale > 0:
                worst = max(worst, abs(x - y) / scale)
        elif isinstance(x, dict) and isinstance(y, dict):
            for k in set(x) | set(y):
                if k not in x or k not in y:
                    mismatched.append(f"{where}.{k}")
                else:
                    walk(x[k], y[k], f"{where}.{k}")
        elif isinstance(x, list) and isinstance(y, list):
            if len(x) != len(y):
                mismatched.append(where)
            for k, (u, v) in enumerate(zip(x, y)):
                walk(u, v, f"{where}[{k}]")
        elif x != y:
            mismatched.append(where)

    walk(summary(a).get("metrics", {}), summary(b).get("metrics", {}), "metrics")
    return worst, mismatched


def totals_difference(a: Path, b: Path) -> dict:
    """Relative differences of the summary's conservation figures and steps."""
    sa, sb = summary(a), summary(b)
    return {"steps": (sa["steps"], sb["steps"]), "status": (sa["status"], sb["status"]),
            "energy_error_rel": (sa["energy_error_rel"], sb["energy_error_rel"]),
            "mass_error_rel": (sa["mass_error_rel"], sb["mass_error_rel"]),
            "particles": (sa["particles"], sb["particles"])}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--max-steps", type=int, default=100)
    ap.add_argument("--work", default=str(REPO_ROOT / "out" / "compare_ranks"))
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args(argv)
    work = Path(args.work)
    worst_all = 0.0
    for scene in args.scenes:
        stem = Path(scene).stem
        sets = [f"run.max_steps={args.max_steps}"] + args.set
        s_out, m_out = work / stem / "serial", work / stem / f"np{args.ranks}"
        rs = run_serial(scene, s_out, args.threads, sets)
        rm = run_mpi(scene, m_out, args.ranks, args.threads, sets)
        if rs.returncode != 0 or rm.returncode != 0:
            print(f"{stem}: exit codes serial {rs.returncode}, mpi {rm.returncode}\n{rs.stderr[-2000:]}{rm.stderr[-2000:]}")
            worst_all = float("inf")
            continue
        d = field_differences(last_snapshot_path(s_out), last_snapshot_path(m_out))
        t = totals_difference(s_out, m_out)
        worst = max(d["fields"].values()) if d["fields"] else (0.0 if d["same_ids"] else float("inf"))
        worst_all = max(worst_all, worst)
        field = max(d["fields"], key=d["fields"].get) if d["fields"] else "-"
        print(f"{stem}: steps {t['steps'][0]}/{t['steps'][1]}, particles {t['particles'][0]}/{t['particles'][1]}, "
              f"same ids {d['same_ids']}, worst field {field} {worst:.2e}, energy error "
              f"{t['energy_error_rel'][0]:.2e}/{t['energy_error_rel'][1]:.2e}")
    print(f"worst relative difference over all scenes: {worst_all:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
