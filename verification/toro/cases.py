"""Toro's five Riemann tests as solver runs: scenes, resolutions, run names.

Shared by test_toro.py and verification/stiff (which reuses the same runs,
registered identically so that a session runs each once).

Resolutions are counted in cells over Toro's domain [0, 1] (the sampled
interval); the grids are longer (see each scene's header for why), so a run
at ``cells`` has ``cells * (x_max - x_min)`` cells along the tube.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from typing import Dict, List, Tuple

from verification import runs
from verification.exact.riemann import TORO_TESTS, RiemannProblem, toro
from verification.inchm_io import VERIFICATION_DIR, scene_value
from verification.toro.strip import refine_sets

#: The sampled interval of every test: Toro's domain.
INTERVAL = (0.0, 1.0)
#: cells over [0, 1] of the scene files as written
BASE_CELLS = 100


@dataclass(frozen=True)
class ToroCase:
    number: int
    scene: str            # relative to verification/
    t_end: float
    grid: Tuple[float, float]  # x_min, x_max of the scene's grid

    @property
    def exact(self) -> RiemannProblem:
        return toro(self.number)

    @property
    def length(self) -> float:
        return self.grid[1] - self.grid[0]

    def cells_along(self, cells: int) -> int:
        """Cells of the whole grid for ``cells`` over [0, 1]."""
        n = self.length * cells
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"{cells} cells per unit do not tile {self.grid}")
        return int(round(n))

    def sets(self, cells: int) -> List[str]:
        if cells == BASE_CELLS:
            return []
        return refine_sets(self.length, self.cells_along(cells), bodies=2)

    def run_name(self, cells: int) -> str:
        return f"toro{self.number}_{cells}"

    def register(self, cells: int, tier: str = "quick") -> str:
        name = self.run_name(cells)
        runs.register(name, self.scene, sets=self.sets(cells), tier=tier)
        return name


def _load(number: int) -> ToroCase:
    scene = f"toro/toro{number}.toml"
    with open(VERIFICATION_DIR / scene, "rb") as f:
        data = tomllib.load(f)
    t_end = float(scene_value(data["run"]["end_time"]))
    if t_end != TORO_TESTS[number]["t_end"]:
        raise ValueError(f"{scene}: end_time {t_end} is not Toro's "
                         f"{TORO_TESTS[number]['t_end']}")
    return ToroCase(number, scene, t_end,
                    (float(scene_value(data["grid"]["x_min"])), float(scene_value(data["grid"]["x_max"]))))


CASES: Dict[int, ToroCase] = {n: _load(n) for n in range(1, 6)}
