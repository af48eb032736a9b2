"""Running the inchm solver and reading what it writes, for the V&V tests.

- :func:`run_inchm` runs ``inchm run SCENE --out DIR [--set k=v]...`` and
  returns the :class:`subprocess.CompletedProcess` (stdout/stderr as text).
  The binary is ``$INCHM_BIN`` if set, else ``<repo>/build/bin/inchm``;
  :class:`SolverNotFound` is raised (with the build command) if it is missing.
- :func:`read_summary` -> dict (summary.json).
- :func:`read_history` -> dict of numpy arrays, one per history.csv column
  (the folder or the file itself).
- :func:`read_snapshot` / :func:`last_snapshot` -> dict of numpy arrays (the
  datasets of a fields/*.h5 file) plus ``time`` (float) and ``attrs`` (dict
  of the file attributes).

The readers are thin wrappers over the results package ``python/inchm_results``
(docs/results.md), the one reader of run folders; use it directly for units,
derived fields and the other tables.

Coordinates helpers: :func:`radius` for a particle set about a centre.
"""

from __future__ import annotations

import contextlib

import os
import subprocess
import sys
from pathlib import Path
from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

#: Repository root (the folder above verification/).
REPO_ROOT = Path(__file__).resolve().parent.parent
#: Folder of this package (scenes are looked up relative to it).
VERIFICATION_DIR = Path(__file__).resolve().parent

PathLike = Union[str, os.PathLike]

if str(REPO_ROOT / "python") not in sys.path:
    sys.path.insert(0, str(REPO_ROOT / "python"))
import inchm_results  # noqa: E402  (needs the path above)


class SolverNotFound(FileNotFoundError):
    """The inchm binary is not where it was looked for."""


def solver_binary() -> Path:
    """Path of the inchm binary ($INCHM_BIN, else <repo>/build/bin/inchm)."""
    env = os.environ.get("INCHM_BIN")
    path = Path(env) if env else REPO_ROOT / "build" / "bin" / "inchm"
    if not path.is_file() or not os.access(path, os.X_OK):
        how = ("$INCHM_BIN points to " + env) if env else (
            "build it with: cmake -S {0} -B {0}/build && cmake --build "
            "{0}/build -j2 --target inchm (or set $INCHM_BIN)".format(REPO_ROOT))
        raise SolverNotFound(f"inchm solver binary not found at {path}; {how}")
    return path


def _format_set(item: Union[str, Sequence[Any]]) -> str:
    if isinstance(item, str):
        return item
    key, value = item
    if isinstance(value, bool):
        value = "true" if value else "false"
    return f"{key}={value}"


def run_inchm(scene: PathLike, out_dir: PathLike,
              sets: Union[Iterable[Any], Mapping[str, Any]] = (),
              threads: int = 1, timeout: float = 300.0, quiet: bool = True,
              check: bool = False,
              extra_args: Sequence[str] = (),
              env: Optional[Mapping[str, str]] = None) -> subprocess.CompletedProcess:
    """Run ``inchm run`` on ``scene`` writing into ``out_dir``.

    ``env``: variables added to this process's environment for the run (e.g. INCHM_SIMD).
    ``sets``: ``"key.path=value"`` strings, ``(key, value)`` pairs or a
    mapping; each becomes a ``--set``.  ``threads``: the ``--threads`` value
    (None: the solver's default).  ``check=True`` raises
    :class:`RuntimeError` (with stderr) on a non-zero exit code.  A relative
    ``scene`` is taken relative to the verification folder if it is not a
    file relative to the working directory.
    """
    scene = Path(scene)
    if not scene.is_file() and not scene.is_absolute():
        candidate = VERIFICATION_DIR / scene
        if candidate.is_file():
            scene = candidate
    if isinstance(sets, Mapping):
        sets = list(sets.items())
    cmd = [str(solver_binary()), "run", str(scene), "--out", str(out_dir)]
    for item in sets:
        cmd += ["--set", _format_set(item)]
    if threads is not None:
        cmd += ["--threads", str(int(threads))]
    if quiet:
        cmd.append("--quiet")
    cmd += list(extra_args)
    run_env = None if env is None else {**os.environ, **env}
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=run_env)
    if check and proc.returncode != 0:
        raise RuntimeError(
            f"inchm exited with {proc.returncode}: {' '.join(cmd)}\n"
            f"stderr:\n{proc.stderr}")
    return proc


def mass_bound(summary: Mapping[str, Any]) -> float:
    """What a run's relative mass error may be: 0 with constant particle masses; once particles
    have split (numerics.split_volume) the children share their parents' masses and the sum's
    order changes, so its last bits move: (n - 1) eps for n particles."""
    if summary.get("ledger", {}).get("split_particles", 0) > 0:
        return (summary["particles"] - 1) * float(np.finfo(float).eps)
    return 0.0


def mass_constant(hist: Mapping[str, np.ndarray], summary: Mapping[str, Any]) -> bool:
    """history.csv's mass column constant: exactly, or within mass_bound once particles split."""
    mass = np.asarray(hist["mass"])
    return bool(np.all(np.abs(mass - mass[0]) <= mass_bound(summary) * abs(mass[0])))


def read_summary(out: PathLike) -> Dict[str, Any]:
    """summary.json of an output folder, as a dict."""
    return inchm_results.Run(out).summary()


def read_history(out: PathLike) -> Dict[str, np.ndarray]:
    """history.csv of an output folder (or the file itself): column name -> numpy float array."""
    path = Path(out)
    if path.is_file():
        return inchm_results.read_table(path)
    return inchm_results.Run(path).history()


def read_snapshot(path: PathLike) -> Dict[str, Any]:
    """The datasets of a fields/*.h5 snapshot as numpy arrays.

    Keys: every root dataset (position (N, 2), velocity (N, 2), density,
    pressure, specific_internal_energy, sound_speed, mass, volume,
    domain_half_width, material, id), plus ``time`` (float), ``attrs`` (dict
    of all file attributes, bytes decoded) and ``path``.
    """
    return inchm_results.Snapshot(path).as_dict()


@contextlib.contextmanager
def edited_dump(path: PathLike):
    """Open a snapshot copy for editing (h5py "r+") as a prepared initial state. inchm's
    checksum no longer holds once the values change, so it is dropped: ``--initial-state``
    accepts a dump without one (a file from another program), ``--restart`` refuses it, and
    a changed dump that kept its checksum is refused as corrupt."""
    import h5py
    with h5py.File(path, "r+") as f:
        if "checksum" in f.attrs:
            del f.attrs["checksum"]
        yield f


def snapshot_files(out: PathLike, prefix: str = "snapshot_"):
    """The fields/PREFIX*.h5 files of an output folder, in step order."""
    return inchm_results.run.snapshot_files(out, prefix)


def last_snapshot(out: PathLike) -> Dict[str, Any]:
    """The final state: the snapshot with the highest number."""
    return inchm_results.Run(out).last().as_dict()


def radius(snap: Mapping[str, Any], centre=(0.0, 0.0)) -> np.ndarray:
    """Distance of each particle from ``centre``."""
    pos = np.asarray(snap["position"], dtype=float)
    return np.hypot(pos[:, 0] - centre[0], pos[:, 1] - centre[1])


# The internal units as scene files spell them ("0.25 us", "1.0 Mbar"): each is a factor of
# exactly one (core/units.cpp, internal_unit_symbol), so the number before it is the value.
INTERNAL_UNITS = ("cm", "us", "g", "cm/us", "g/cm^3", "Mbar", "g*cm^2/us^2", "cm^2/us^2", "K",
                  "cm^2/us^2/K", "cm/us^2", "1/us", "Mbar*us")


def scene_value(value: Any) -> Any:
    """A scene-file value in internal units: a number as it is, a string "X UNIT" with UNIT
    an internal unit as the float X, a list element by element. Other units are not
    converted here (ValueError): read those through `inchm check`'s effective scene."""
    if isinstance(value, list):
        return [scene_value(v) for v in value]
    if isinstance(value, str):
        number, _, unit = value.strip().partition(" ")
        if unit.strip() not in INTERNAL_UNITS:
            raise ValueError(f"scene value {value!r} is not in internal units {INTERNAL_UNITS}")
        return float(number)
    return value
