"""A run folder (what `inchm run SCENE --out DIR` writes) and its snapshots."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import numpy as np

from .fields import COMPONENTS, DERIVED_FIELDS, Field
from .tables import Table, read_table

PathLike = Union[str, os.PathLike]

#: Tables a monitor may write into the run folder (docs/monitors.md).
MONITOR_FILES = ("fragments.csv", "efp.csv", "efp_hole.csv", "rod_profile.csv", "rod_history.csv")

#: history.csv columns before the ledger terms.
_HISTORY_TOTALS = 11


def _decode(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value


class Snapshot:
    """One fields/*.h5 file: ``time`` [us], ``step``, ``names`` (its datasets), ``attrs`` (file
    attributes: ledger, baseline, revision, ...). ``field(name)`` reads a stored or derived field
    with its unit; ``snapshot["pressure"]`` is the bare numpy array. Arrays are read on first use
    and kept."""

    def __init__(self, path: PathLike, index: Optional[int] = None):
        import h5py  # here, so the package imports without h5py

        self.path = Path(path)
        m = re.search(r"(\d+)\.h5$", self.path.name)
        self.index = index if index is not None else (int(m.group(1)) if m else -1)
        with h5py.File(self.path, "r") as f:
            self.attrs: Dict[str, Any] = {k: _decode(v) for k, v in f.attrs.items()}
            self.names: List[str] = [k for k, v in f.items() if isinstance(v, h5py.Dataset)]
            self._units = {k: _decode(f[k].attrs.get("unit", "")) for k in self.names}
        self.time = float(self.attrs.get("time", np.nan))
        self.step = int(self.attrs.get("step", -1))
        self._data: Dict[str, np.ndarray] = {}

    def __repr__(self) -> str:
        return f"Snapshot({str(self.path)!r}, time={self.time:g} us, step={self.step})"

    def __contains__(self, name: str) -> bool:
        return name in self.names or self._derivable(name)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.field(name).values

    @property
    def particles(self) -> int:
        return len(self.read("position"))

    @property
    def materials(self) -> List[str]:
        """Material names in id order (the file attribute "materials")."""
        names = self.attrs.get("materials", "")
        return names.split(",") if names else []

    def read(self, name: str) -> np.ndarray:
        """A stored dataset as written (N, or N x components)."""
        if name not in self.names:
            raise KeyError(f"{self.path} has no dataset '{name}'; it has: {', '.join(self.names)}")
        if name not in self._data:
            import h5py

            with h5py.File(self.path, "r") as f:
                self._data[name] = f[name][()]
        return self._data[name]

    def read_all(self) -> None:
        """Read every dataset now, in one opening of the file."""
        missing = [n for n in self.names if n not in self._data]
        if missing:
            import h5py

            with h5py.File(self.path, "r") as f:
                for name in missing:
                    self._data[name] = f[name][()]

    def unit(self, name: str) -> str:
        """The unit of a stored or derived field ("1": dimensionless)."""
        return self._units[name] if name in self._units else self.field(name).unit

    def _derivable(self, name: str) -> bool:
        return name in DERIVED_FIELDS and all(n in self.names for n in DERIVED_FIELDS[name][0])

    @property
    def fields(self) -> List[str]:
        """Every name field() accepts here: the stored datasets, then the derived fields."""
        return self.names + [n for n in DERIVED_FIELDS if self._derivable(n)]

    def field(self, name: str) -> Field:
        """A stored dataset or a derived field (fields.DERIVED_FIELDS: x, y, velocity_x,
        velocity_magnitude, stress_deviator_xy, von_mises_stress, ...) with its unit."""
        if name in self.names:
            values = self.read(name)
            comps = COMPONENTS.get(values.shape[1], []) if values.ndim == 2 else []
            return Field(name, values, self._units[name], comps)
        if name in DERIVED_FIELDS:
            needs, fn, unit_of, _ = DERIVED_FIELDS[name]
            missing = [n for n in needs if n not in self.names]
            if missing:
                raise KeyError(f"{self.path}: '{name}' needs the dataset(s) {', '.join(missing)}")
            values = fn(_Lazy(self))
            return Field(name, np.asarray(values), self._units[unit_of], [], derived=True)
        raise KeyError(f"{self.path} has no field '{name}'; it has: {', '.join(self.fields)}")

    def as_dict(self) -> Dict[str, Any]:
        """Every dataset plus ``time``, ``attrs`` and ``path`` (the V&V helpers' shape)."""
        self.read_all()
        out: Dict[str, Any] = {name: self._data[name] for name in self.names}
        out["attrs"] = dict(self.attrs)
        out["time"] = self.time
        out["path"] = str(self.path)
        return out


class _Lazy:
    """Mapping view that reads a snapshot's datasets when a derived field asks for them."""

    def __init__(self, snap: Snapshot):
        self._snap = snap

    def __getitem__(self, name):
        return self._snap.read(name)

    def __contains__(self, name):
        return name in self._snap.names


def snapshot_files(folder: PathLike, prefix: str = "snapshot_") -> List[Path]:
    """The fields/PREFIX*.h5 files of a run folder, in number order."""

    def number(p: Path) -> int:
        m = re.search(r"(\d+)\.h5$", p.name)
        return int(m.group(1)) if m else -1

    return sorted((Path(folder) / "fields").glob(prefix + "*.h5"), key=number)


class Run:
    """A run folder. ``snapshots`` (in order, snapshot 0 the start state), ``times`` [us],
    ``at(t)`` (nearest), ``last()``, ``run[k]``; ``history()``, ``materials()``, ``ledger()``,
    ``summary()``, ``metrics()``, ``fragments()``, ``table(file)``, ``monitor_files()``;
    ``failures()`` (fields/failure_*.h5 dumps of a run that stopped on a numerical failure)."""

    def __init__(self, folder: PathLike):
        self.folder = Path(folder)
        if not self.folder.is_dir():
            raise FileNotFoundError(f"no run folder {self.folder}")
        self._snapshots: Optional[List[Snapshot]] = None

    def __repr__(self) -> str:
        return f"Run({str(self.folder)!r})"

    # -- snapshots ---------------------------------------------------------------------------
    @property
    def snapshots(self) -> List[Snapshot]:
        """Every fields/snapshot_*.h5, in order (read again by refresh())."""
        if self._snapshots is None:
            self._snapshots = [Snapshot(p) for p in snapshot_files(self.folder)]
        return self._snapshots

    def refresh(self) -> None:
        """Forget the snapshot list (a run still writing has added some)."""
        self._snapshots = None

    @property
    def times(self) -> np.ndarray:
        return np.array([s.time for s in self.snapshots])

    def __len__(self) -> int:
        return len(self.snapshots)

    def __getitem__(self, k: int) -> Snapshot:
        return self.snapshots[k]

    def __iter__(self):
        return iter(self.snapshots)

    def _require_snapshots(self) -> List[Snapshot]:
        if not self.snapshots:
            raise FileNotFoundError(f"no fields/snapshot_*.h5 in {self.folder}")
        return self.snapshots

    def at(self, time: float) -> Snapshot:
        """The snapshot whose time is nearest ``time`` [us] (the earlier one on a tie)."""
        snaps = self._require_snapshots()
        return snaps[int(np.argmin(np.abs(self.times - float(time))))]

    def last(self) -> Snapshot:
        """The final state: the highest-numbered snapshot."""
        if self._snapshots is None:  # without opening every snapshot
            files = snapshot_files(self.folder)
            if files:
                return Snapshot(files[-1])
        return self._require_snapshots()[-1]

    def failures(self) -> List[Snapshot]:
        return [Snapshot(p) for p in snapshot_files(self.folder, "failure_")]

    # -- tables and summary ------------------------------------------------------------------
    def _file(self, name: str) -> Path:
        path = self.folder / name
        if not path.is_file():
            raise FileNotFoundError(f"{self.folder} has no {name}")
        return path

    def history(self) -> Table:
        """history.csv: step, time, dt, totals, energy_imbalance, particles, the ledger terms."""
        return read_table(self._file("history.csv"))

    def materials(self, material: Optional[str] = None) -> Table:
        """materials.csv (one row per material and history row); ``material``: that one's rows."""
        table = read_table(self._file("materials.csv"))
        return table.select(material=material) if material is not None else table

    def ledger(self) -> Table:
        """The ledger terms of history.csv (every row), with step and time."""
        h = self.history()
        names = ["step", "time"] + h.columns[_HISTORY_TOTALS:]
        return Table({n: h[n] for n in names}, h.path)

    def summary(self) -> Dict[str, Any]:
        with open(self._file("summary.json"), encoding="utf-8") as f:
            return json.load(f)

    def metrics(self) -> Dict[str, Any]:
        """summary.json's ``metrics`` (one object per [[monitors]] table)."""
        return self.summary().get("metrics", {})

    def monitor_files(self) -> List[str]:
        """The monitor tables this run wrote (fragments.csv, efp.csv, rod_history.csv, ...)."""
        return [n for n in MONITOR_FILES if (self.folder / n).is_file()]

    def table(self, name: str) -> Table:
        """Any CSV table of the run folder by file name ("efp.csv", "rod_profile.csv")."""
        return read_table(self._file(name))

    def fragments(self) -> Table:
        """fragments.csv of an efp / fragments monitor: one row per fragment and search."""
        return self.table("fragments.csv")

    @property
    def xdmf(self) -> Path:
        """fields.xdmf, for ParaView / VisIt / meshio."""
        return self.folder / "fields.xdmf"

    def effective_scene(self) -> str:
        return self._file("effective_scene.toml").read_text(encoding="utf-8")


def open_run(folder: PathLike) -> Run:
    """Run(folder)."""
    return Run(folder)
