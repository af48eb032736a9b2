"""Bit-identity check between two inchm binaries: run the same scenes with both and compare
every result bit (snapshots, CSV tables, summary.json) exactly.

    scripts/compare_runs --base BIN_A --new BIN_B [--threads 1,2] [--max-steps 300]
                         [--work DIR] [--jobs N] [--reuse-base] [--plan-must-match]
                         [--extra-set KEY=VALUE]... [SCENE.toml ...]

Without scenes: every *.toml under verification/ and validation/ that `BIN_A check` accepts
(the rest, e.g. verification/bad_input/, is listed as skipped). Each (scene, threads) runs as
`BIN run SCENE --out DIR --threads T --quiet --set run.max_steps=N` (OMP_WAIT_POLICY=passive)
with the repository root as working directory. Base runs live in WORK/base/<scene>/t<T>, new
runs in WORK/new/<scene>/t<T>; with --reuse-base a base folder is reused when its summary.json
exists and its stamp (binary and scene hashes, arguments) matches this invocation.
`--extra-set` passes `--set KEY=VALUE` to the new binary only (negative tests).

Compared: the exit codes; the set of fields/*.h5 files and in each every group, dataset
(shape, dtype, values bit for bit, so NaN positions and signed zeros count) and attribute
(except `revision` and the `checksum` that covers it); every top-level *.csv (history.csv, materials.csv, rod_*.csv) cell by
cell as text; summary.json recursively, numbers exactly, without the timing keys. A differing
`step_plan` is reported, and fails only with --plan-must-match.
Exit status: 0 all identical, 1 any difference, 2 usage error.
"""

import argparse
import concurrent.futures
import csv
import hashlib
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np

REPO = Path(__file__).resolve().parent.parent
SCENE_DIRS = ("verification", "validation")
# summary.json keys left out of the comparison: timings, memory, the build's revision, the SIMD target, and
# step_plan (compared on its own: a note, or a difference with --plan-must-match)
SKIPPED_SUMMARY_KEYS = {"wall_seconds", "simd_target", "particle_steps_per_second", "peak_memory_bytes",
                        "stage_seconds", "revision", "step_plan", "pid"}
# The checksum covers the revision string, so it differs with it; every value it covers is
# compared on its own.
IGNORED_H5_ATTRS = {"revision", "checksum"}
MAX_SHOWN = 5          # differences printed per (scene, threads)
ADDED = "added: "      # prefix of a difference that is only something the new run has in addition
NOTE = "note: "        # prefix of a remark that is never a difference
STAMP = "compare_runs_stamp.json"


# ---------------------------------------------------------------------------------------------
# scenes and runs

def sha256(path):
    """Hex SHA-256 of a file's content."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def scene_path(scene):
    """The scene's path relative to the repository root, or absolute if it lies outside."""
    path = Path(scene).resolve()
    try:
        return path.relative_to(REPO)
    except ValueError:
        return path


def default_scenes():
    """Every *.toml under verification/ and validation/, sorted, relative to the repository."""
    return sorted(p.relative_to(REPO) for d in SCENE_DIRS for p in (REPO / d).rglob("*.toml"))


def runnable(binary, scene):
    """Exit status of `binary check scene` (0: a runnable scene)."""
    return subprocess.run([binary, "check", str(scene)], cwd=REPO, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode


def run_args(scene, threads, max_steps, extra_sets):
    """The `inchm run` arguments after the binary, without --out."""
    args = ["run", str(scene), "--threads", str(threads), "--quiet",
            "--set", f"run.max_steps={max_steps}"]
    for item in extra_sets:
        args += ["--set", item]
    return args


def cached_rc(out, stamp):
    """The exit status recorded in `out`'s stamp if `out` holds a finished run made with the
    same stamp (binary, scene, arguments), else None."""
    try:
        old = json.loads((out / STAMP).read_text())
    except (OSError, ValueError):
        return None
    if not (out / "summary.json").exists() or {k: old.get(k) for k in stamp} != stamp:
        return None
    return old["rc"]


def run_once(binary, binary_hash, scene, args, out, reuse):
    """Run `binary args --out out` (fresh folder; stderr to out.log) unless `reuse` and `out`
    holds the same run already. Returns (exit status, wall seconds, reused)."""
    stamp = {"binary_sha256": binary_hash,
             "scene_sha256": sha256(REPO / scene), "args": args}
    if reuse:
        rc = cached_rc(out, stamp)
        if rc is not None:
            return rc, 0.0, True
    shutil.rmtree(out, ignore_errors=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    start = time.monotonic()
    with open(out.with_name(out.name + ".log"), "wb") as log:
        rc = subprocess.run([str(binary)] + args + ["--out", str(out)], cwd=REPO, env=env,
                            stdout=log, stderr=subprocess.STDOUT).returncode
    wall = time.monotonic() - start
    if out.is_dir():
        (out / STAMP).write_text(json.dumps(dict(stamp, rc=rc, wall_seconds=wall), indent=1))
    return rc, wall, False


# ---------------------------------------------------------------------------------------------
# comparisons: each returns a list of difference strings (empty: identical)

def describe_numeric(a, b, differ):
    """Max |a - b| over the differing entries that are finite in both, and NaN mismatches."""
    a, b = a.reshape(-1)[differ], b.reshape(-1)[differ]
    if a.dtype.kind not in "fiu":
        return ""
    a, b = a.astype(np.float64), b.astype(np.float64)
    finite = np.isfinite(a) & np.isfinite(b)
    gap = np.abs(a[finite] - b[finite]).max() if finite.any() else None
    text = "" if gap is None else f", max |diff| {gap:.3g}" + (
        " (bit patterns only: signed zero or NaN payload)" if gap == 0 else "")
    nan_mismatch = np.count_nonzero(np.isnan(a) != np.isnan(b))
    return text + (f", {nan_mismatch} NaN in one run only" if nan_mismatch else "")


def compare_arrays(label, a, b):
    """Shape, dtype and bit-for-bit values of two arrays (or scalars)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return [f"{label}: {a.dtype}{list(a.shape)} vs {b.dtype}{list(b.shape)}"]
    if a.dtype.kind == "O":            # variable-length strings
        differ = np.array([x != y for x, y in zip(a.reshape(-1), b.reshape(-1))], dtype=bool)
    else:
        as_bytes = lambda x: np.ascontiguousarray(x).reshape(-1).view(np.uint8).reshape(
            x.size, x.dtype.itemsize)
        differ = (as_bytes(a) != as_bytes(b)).any(axis=1)
    count = int(np.count_nonzero(differ))
    if count == 0:
        return []
    if a.size == 1:
        return [f"{label}: {a.reshape(-1)[0]!r} vs {b.reshape(-1)[0]!r}"
                f"{describe_numeric(a, b, differ)}"]
    return [f"{label}: {count} of {a.size} entries differ{describe_numeric(a, b, differ)}"]


def compare_attrs(label, a, b):
    """The attributes of two HDF5 objects, except IGNORED_H5_ATTRS."""
    names_a, names_b = set(a.attrs) - IGNORED_H5_ATTRS, set(b.attrs) - IGNORED_H5_ATTRS
    diffs = [f"{ADDED if side == 'new' else ''}{label}: attribute {n} only in {side}"
             for side, names in (("base", names_a - names_b), ("new", names_b - names_a))
             for n in sorted(names)]
    for name in sorted(names_a & names_b):
        if name == "scene" and scene_lines_only_added(a.attrs[name], b.attrs[name]):
            diffs.append(f"{ADDED}{label}@{name}: the new scene text only adds lines (a new key's default)")
            continue
        diffs += compare_arrays(f"{label}@{name}", a.attrs[name], b.attrs[name])
    return diffs


def scene_lines_only_added(a, b):
    """Whether the effective scene text b is a (different) with lines added and none changed or
    removed: a key the new binary has and the old did not, written with its default."""
    def text(v):
        if isinstance(v, np.ndarray):
            v = v.reshape(-1)[0] if v.size == 1 else None
        if isinstance(v, (bytes, np.bytes_)):
            return bytes(v).decode(errors="replace")
        return v if isinstance(v, str) else None
    ta, tb = text(a), text(b)
    if ta is None or tb is None or ta == tb:
        return False
    lines_a, rest = ta.splitlines(), iter(tb.splitlines())
    return all(any(line == other for other in rest) for line in lines_a)


def h5_objects(h5file):
    """{"/path": group or dataset} for the root and everything below it."""
    objects = {"/": h5file}
    h5file.visititems(lambda name, obj: objects.update({"/" + name: obj}))
    return objects


def compare_h5(label, path_a, path_b):
    """Every group, dataset and attribute of two HDF5 files."""
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        objects_a, objects_b = h5_objects(fa), h5_objects(fb)
        diffs = [f"{ADDED if side == 'new' else ''}{label}:{n} only in {side}"
                 for side, only in (("base", objects_a.keys() - objects_b.keys()),
                                    ("new", objects_b.keys() - objects_a.keys()))
                 for n in sorted(only)]
        common = sorted(objects_a.keys() & objects_b.keys())
        for name in common:          # the values first: the more telling differences
            obj_a, obj_b = objects_a[name], objects_b[name]
            if isinstance(obj_a, h5py.Dataset) != isinstance(obj_b, h5py.Dataset):
                diffs.append(f"{label}:{name}: a dataset in one file, a group in the other")
            elif isinstance(obj_a, h5py.Dataset):
                diffs += compare_arrays(f"{label}:{name}", obj_a[()], obj_b[()])
        for name in common:
            diffs += compare_attrs(f"{label}:{name}", objects_a[name], objects_b[name])
        return diffs


def read_csv(path):
    """A CSV file as (header, rows of strings)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return (rows[0], rows[1:]) if rows else ([], [])


def as_float(text):
    """The cell as a float, or None when it is not a number."""
    try:
        return float(text)
    except ValueError:
        return None


def compare_csv(label, path_a, path_b):
    """Row count and every cell (as text) of two CSV files, matched and reported per column
    name. A reordered header is a NOTE, a column only in the new file an ADDED line."""
    (head_a, rows_a), (head_b, rows_b) = read_csv(path_a), read_csv(path_b)
    diffs = [f"{label}: column {n} only in base" for n in head_a if n not in head_b]
    diffs += [f"{ADDED}{label}: column {n} only in new" for n in head_b if n not in head_a]
    common = [n for n in head_a if n in head_b]
    if [n for n in head_b if n in head_a] != common:
        diffs.append(f"{NOTE}{label}: columns reordered")
    if len(rows_a) != len(rows_b):
        diffs.append(f"{label}: {len(rows_a)} vs {len(rows_b)} rows")
    rows = list(zip(rows_a, rows_b))
    for name in common:
        ca, cb = head_a.index(name), head_b.index(name)
        pairs = [(ra[ca] if ca < len(ra) else "", rb[cb] if cb < len(rb) else "")
                 for ra, rb in rows]
        bad = [(x, y) for x, y in pairs if x != y]
        if not bad:
            continue
        nums = [(as_float(x), as_float(y)) for x, y in bad]
        gaps = [abs(x - y) for x, y in nums
                if x is not None and y is not None and math.isfinite(x - y)]
        gap = f", max |diff| {max(gaps):.3g}" if gaps else ""
        diffs.append(f"{label}: column {name}: {len(bad)} of {len(rows)} rows differ{gap}")
    return diffs


def is_timing_key(key):
    """Keys whose values are wall times, speeds or memory use, not results."""
    return key in SKIPPED_SUMMARY_KEYS or key.endswith("seconds") or key.endswith("per_second")


def same_value(a, b):
    """Exact equality of JSON scalars: same type, floats bit for bit."""
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return struct.pack("<d", a) == struct.pack("<d", b)
    return a == b


def compare_json(label, a, b):
    """Two JSON values recursively; dict keys that is_timing_key names are left out."""
    if isinstance(a, dict) and isinstance(b, dict):
        keys_a = {k for k in a if not is_timing_key(k)}
        keys_b = {k for k in b if not is_timing_key(k)}
        diffs = [f"{ADDED if side == 'new' else ''}{label}.{k}: only in {side}"
                 for side, only in (("base", keys_a - keys_b), ("new", keys_b - keys_a))
                 for k in sorted(only)]
        for key in sorted(keys_a & keys_b):
            diffs += compare_json(f"{label}.{key}", a[key], b[key])
        return diffs
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{label}: {len(a)} vs {len(b)} items"]
        return [d for i, (x, y) in enumerate(zip(a, b))
                for d in compare_json(f"{label}[{i}]", x, y)]
    if same_value(a, b):
        return []
    gap = (f" (|diff| {abs(a - b):.3g})" if all(isinstance(v, (int, float)) and
                                              not isinstance(v, bool) for v in (a, b)) else "")
    return [f"{label}: {a!r} vs {b!r}{gap}"]


def compare_file_sets(label, names_a, names_b):
    """Differences between two sets of file names (a file only the new run writes is ADDED)."""
    return [f"{ADDED if side == 'new' else ''}{label}{n} only in {side}"
            for side, only in (("base", names_a - names_b), ("new", names_b - names_a))
            for n in sorted(only)]


def compare_folders(dir_a, dir_b):
    """All results of two output folders. Returns (differences, step plans (a, b))."""
    files = {}
    for key, pattern in (("h5", "fields/*.h5"), ("csv", "*.csv"), ("json", "summary.json")):
        names_a = {p.relative_to(dir_a).as_posix() for p in dir_a.glob(pattern)}
        names_b = {p.relative_to(dir_b).as_posix() for p in dir_b.glob(pattern)}
        files[key] = (names_a, names_b)
    diffs = [d for key, (na, nb) in files.items() for d in compare_file_sets("", na, nb)]
    for key, compare in (("h5", compare_h5), ("csv", compare_csv)):
        for name in sorted(files[key][0] & files[key][1]):
            diffs += compare(name, dir_a / name, dir_b / name)
    plans = (None, None)
    if "summary.json" in files["json"][0] & files["json"][1]:
        summary_a = json.loads((dir_a / "summary.json").read_text())
        summary_b = json.loads((dir_b / "summary.json").read_text())
        diffs += compare_json("summary.json", summary_a, summary_b)
        plans = (summary_a.get("step_plan"), summary_b.get("step_plan"))
    return diffs, plans


# ---------------------------------------------------------------------------------------------
# driver

def parse_args(argv):
    """The command line (argparse exits 2 on usage errors)."""
    parser = argparse.ArgumentParser(prog="scripts/compare_runs", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--base", required=True, type=Path, help="reference inchm binary")
    parser.add_argument("--new", required=True, type=Path, help="inchm binary under test")
    parser.add_argument("--threads", default="1", help="comma-separated thread counts (default 1)")
    parser.add_argument("--max-steps", type=int, default=300, help="run.max_steps (default 300)")
    parser.add_argument("--work", type=Path, default=Path("/tmp/compare_runs"),
                        help="run folders (default /tmp/compare_runs)")
    parser.add_argument("--jobs", type=int, default=1, help="runs at once (default 1)")
    parser.add_argument("--reuse-base", action="store_true",
                        help="reuse finished base runs with the same binary, scene and arguments")
    parser.add_argument("--plan-must-match", action="store_true",
                        help="a differing step_plan is a difference, not a note")
    parser.add_argument("--allow-added", action="store_true",
                        help="what only the new run writes (files, datasets, attributes, summary keys, "
                             "history columns, lines of the snapshots' scene text: a new key's default) is a note, "
                             "not a difference: for a deliberate extension of the output")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="--set KEY=VALUE for both binaries (a variant of every scene)")
    parser.add_argument("--extra-set", action="append", default=[], metavar="KEY=VALUE",
                        help="--set KEY=VALUE for the new binary only (negative tests)")
    parser.add_argument("scenes", nargs="*", type=Path, help="scene files (default: all)")
    args = parser.parse_args(argv)
    try:
        args.threads = [int(t) for t in args.threads.split(",")]
    except ValueError:
        parser.error(f"--threads: expected comma-separated integers, got {args.threads!r}")
    for binary in (args.base, args.new):
        if not os.access(binary, os.X_OK):
            parser.error(f"not an executable: {binary}")
    if args.jobs < 1 or args.max_steps < 1 or min(args.threads) < 1:
        parser.error("--jobs, --max-steps and --threads must be positive")
    if any("=" not in item for item in args.extra_set + args.set):
        parser.error("--set and --extra-set expect KEY=VALUE")
    missing = [str(s) for s in args.scenes if not s.is_file()]
    if missing:
        parser.error(f"no such scene: {', '.join(missing)}")
    args.base, args.new, args.work = (p.resolve() for p in (args.base, args.new, args.work))
    return args


def select_scenes(binary, scenes, jobs):
    """Split the scenes into (runnable, [(skipped, check exit status)]) by `binary check`."""
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        codes = list(pool.map(lambda s: runnable(binary, s), scenes))
    return ([s for s, rc in zip(scenes, codes) if rc == 0],
            [(s, rc) for s, rc in zip(scenes, codes) if rc != 0])


def verdict(case, base, new, plan_must_match, allow_added=False):
    """Compare one (scene, threads) pair of finished runs; print its line. Returns identical.
    With allow_added, what only the new run has (datasets, attributes, keys, columns) is a note:
    a deliberate extension of the output, not a changed result."""
    (rc_a, dir_a), (rc_b, dir_b) = base, new
    diffs = [] if rc_a == rc_b else [f"exit code {rc_a} vs {rc_b}"]
    plan_a = plan_b = None
    if dir_a.is_dir() and dir_b.is_dir():
        folder_diffs, (plan_a, plan_b) = compare_folders(dir_a, dir_b)
        diffs += folder_diffs
    elif dir_a.is_dir() != dir_b.is_dir():
        diffs.append(f"output folder only from {'base' if dir_a.is_dir() else 'new'}")
    notes = [f"step_plan differs:\n      base {plan_a}\n      new  {plan_b}"] \
        if plan_a != plan_b else []
    notes += [d[len(NOTE):] for d in diffs if d.startswith(NOTE)]
    diffs = [d for d in diffs if not d.startswith(NOTE)]
    if allow_added:
        notes += [d[len(ADDED):] for d in diffs if d.startswith(ADDED)]
        diffs = [d for d in diffs if not d.startswith(ADDED)]
    if plan_must_match:
        diffs, notes = [n for n in notes if n.startswith("step_plan")] + diffs, [
            n for n in notes if not n.startswith("step_plan")]
    rc_note = f" (exit {rc_a})" if rc_a == rc_b and rc_a != 0 else ""
    print(f"{'IDENTICAL' if not diffs else 'DIFFERENT'}  {case}{rc_note}")
    for line in diffs[:MAX_SHOWN]:
        print(f"    {line}")
    if len(diffs) > MAX_SHOWN:
        print(f"    ... and {len(diffs) - MAX_SHOWN} more differences")
    for line in notes:
        print(f"    note: {line}")
    sys.stdout.flush()
    return not diffs


def main(argv):
    """Run every (scene, threads) with both binaries, compare, print; exit status 0/1/2."""
    args = parse_args(argv)
    scenes = [scene_path(s) for s in args.scenes] if args.scenes else default_scenes()
    scenes, skipped = select_scenes(args.base, scenes, max(args.jobs, 2))
    for scene, rc in skipped:
        print(f"skipped    {scene} (`check` exit {rc})")
    if not scenes:
        print("no runnable scenes", file=sys.stderr)
        return 2
    hashes = {b: sha256(b) for b in (args.base, args.new)}
    start = time.monotonic()
    cases = [(scene, t) for scene in scenes for t in args.threads]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        def submit(side, scene, threads):
            """Queue one run; its future gives (exit status, wall s, reused, out folder)."""
            binary, extra = (args.base, args.set) if side == "base" else (args.new, args.set + args.extra_set)
            out = args.work / side / str(scene).lstrip("/") / f"t{threads}"
            argv = run_args(scene, threads, args.max_steps, extra)
            reuse = side == "base" and args.reuse_base
            return pool.submit(lambda: run_once(binary, hashes[binary], scene, argv, out, reuse)
                               + (out,))
        futures = [(submit("base", s, t), submit("new", s, t)) for s, t in cases]
        identical, run_seconds, reused = 0, 0.0, 0
        for (scene, threads), (fa, fb) in zip(cases, futures):
            (rc_a, wall_a, reuse_a, dir_a), (rc_b, wall_b, _, dir_b) = fa.result(), fb.result()
            run_seconds += wall_a + wall_b
            reused += reuse_a
            identical += verdict(f"{scene} t{threads}", (rc_a, dir_a), (rc_b, dir_b),
                                 args.plan_must_match, args.allow_added)
    print(f"{identical} of {len(cases)} identical, {len(cases) - identical} different, "
          f"{len(skipped)} scenes skipped; {reused} base runs reused; "
          f"wall {time.monotonic() - start:.1f} s (runs {run_seconds:.1f} s)")
    return 0 if identical == len(cases) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
