"""The Athena++ peer run of cylindrical Noh and our runs of the same set-up.

Athena++ (revision ed4d1e3e; HLLC, PLM, VL2, CFL 0.4) on cylindrical Noh in
planar geometry, domain [0, 1]^2, gamma 5/3, inflow speed 1, t = 2,
measured with Athena++ ed4d1e3e on a 2-core Debian 12 machine
(../shared/reference/peer_baselines.md). L1 = mean |rho - rho_exact| over
the cells of the box. Our set-up: noh_athena.toml (the gas that Athena++
feeds through its inflow boundary is seeded at t = 0; see the scene).
"""

from __future__ import annotations

from typing import List

from verification import runs

SCENE = "noh/noh_athena.toml"
T_END = 2.0

#: cells across the box -> (L1 density over the box, L1 density over r < 0.9 r_s,
#: shock radius, centre density, CPU seconds)
ATHENA = {
    100: (0.1823, 0.2785, 0.6729, 15.04, 1.30),
    200: (0.1458, 0.2202, 0.6718, 15.06, 11.31),
    400: (0.1216, 0.1810, 0.6709, 15.07, 101.0),
}
ATHENA_SOURCE = "Athena++ ed4d1e3e HLLC/PLM (2-core Debian 12)"

#: cells across the box [0, 1]^2. 400^2 is not in the full tier: it would take ~1.6 h
#: of one core here (the 100^2 run takes ~90 s, 200^2 ~720 s: 8x per halving of h).
LADDER = {"quick": [50, 100], "full": [50, 100, 200]}


def run_name(cells: int) -> str:
    return f"noh_athena_{cells}"


def register(module: str) -> None:
    """Register the ladder for the test module ``module`` (the runs start when that module
    is collected), the longest run of each tier first so that it overlaps the others."""
    for n in sorted(LADDER["full"], reverse=True):
        tier = "quick" if n in LADDER["quick"] else "full"
        runs.register(run_name(n), SCENE, sets=[f"grid.cell={1.0 / n:.17g}"], tier=tier,
                      module=module, timeout=600.0 if tier == "quick" else 6 * 3600.0)


def peer_line(column: int, cells: List[int] = None, label: str = "") -> dict:
    """Athena++'s points of one column against h (for a convergence series)."""
    cells = sorted(ATHENA) if cells is None else cells
    return {"label": label or "Athena++ HLLC/PLM", "x": [1.0 / n for n in cells],
            "y": [ATHENA[n][column] for n in cells]}


def peer_work_line(column: int, label: str = "") -> dict:
    """Athena++'s points of one column against its CPU seconds (work-precision)."""
    cells = sorted(ATHENA)
    return {"label": label or "Athena++ (CPU s)", "x": [ATHENA[n][4] for n in cells],
            "y": [ATHENA[n][column] for n in cells]}
