"""CSV tables of a run folder (history.csv, materials.csv, fragments.csv, efp.csv, rod_*.csv)
as numpy columns by name."""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Dict, List, Union

import numpy as np

from .units import column_unit

PathLike = Union[str, os.PathLike]


class Table(dict):
    """Column name -> numpy array (float64; a column that is not numeric, e.g. materials.csv's
    ``material``, stays an array of str). A dict, so ``table["time"]``, ``table.keys()`` and
    ``"x_cm" in table`` work; ``columns`` keeps the file's order, ``unit(name)`` gives a
    column's unit (units.column_unit), ``comments`` the file's leading ``#`` lines."""

    def __init__(self, columns: Dict[str, np.ndarray], path: PathLike = "", comments: List[str] = ()):
        super().__init__(columns)
        self.columns = list(columns)
        self.path = Path(path) if path else None
        self.comments = list(comments)

    @property
    def rows(self) -> int:
        """Number of rows (``len(table)`` is the number of columns, as for any dict)."""
        return len(next(iter(self.values()))) if self.columns else 0

    def unit(self, name: str) -> str:
        """The unit of column ``name`` ("" unknown, "1" dimensionless)."""
        if name not in self:
            raise KeyError(f"no column '{name}' in {self.path or 'table'}; columns: {', '.join(self.columns)}")
        return column_unit(name)

    def where(self, mask) -> "Table":
        """The rows where ``mask`` (a boolean array over rows) holds."""
        mask = np.asarray(mask, dtype=bool)
        return Table({k: v[mask] for k, v in self.items()}, self.path or "", self.comments)

    def select(self, **equal) -> "Table":
        """The rows whose columns equal the given values: ``materials.select(material="steel")``."""
        mask = np.ones(self.rows, dtype=bool)
        for key, value in equal.items():
            mask &= self[key] == value
        return self.where(mask)


def _column(values: List[str]) -> np.ndarray:
    text = np.array(values, dtype=str)
    try:
        return text.astype(float)
    except ValueError:
        return text


def read_table(path: PathLike) -> Table:
    """A CSV file written by inchm: optional leading ``#`` comment lines, a header, then rows."""
    path = Path(path)
    comments = []
    with open(path, encoding="utf-8", newline="") as f:
        lines = f.read().splitlines()
    while lines and lines[0].startswith("#"):
        comments.append(lines.pop(0)[1:].strip())
    if not lines:
        raise ValueError(f"{path}: no header line")
    rows = list(csv.reader(lines))
    header, body = rows[0], [r for r in rows[1:] if r]
    for k, row in enumerate(body):
        if len(row) != len(header):
            raise ValueError(f"{path}:{len(comments) + k + 2}: {len(row)} values for {len(header)} columns")
    columns = {name: _column([row[j] for row in body]) for j, name in enumerate(header)}
    return Table(columns, path, comments)
