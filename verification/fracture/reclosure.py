"""Re-closure of a spall crack (issue 14, case 3): a crack the solver made is driven shut.

Stage 1 (pulled.toml at 1.5 V_TH): the bar pulled apart breaks at the middle; its halves fly at
about -v and +v. At T_OPEN the state (with the failed particles' damage and solid volume) is
written; stage 2 starts from it with every velocity reversed (--initial-state), so the halves
come back at about +v and -v and close the crack about T_OPEN later.

Acoustic theory for stage 2 (two identical free bars of length l = 1 cm, impedance Z, meeting
at -+u_a): while the crack is closed the stress across it is a compression Z u_a (each side
stops); the compression reaches the free ends, returns as release and the crack carries no
tension, so after 2 l / c0 the halves separate again at -+u_a reversed (a perfect rebound,
as the bar rebound of verification/contact but through the failed particles instead of a
contact algorithm). Nothing touches the walls: momentum 0 to round-off, energy constant.
"""

from __future__ import annotations

import shutil
from pathlib import Path


from verification.fracture import prepared
from verification.inchm_io import edited_dump, run_inchm, snapshot_files

SCENE = prepared.HERE / "pulled.toml"
SCENE_SEPARATED = prepared.HERE / "pulled_separated.toml"  # one body, [contact] fields = "fragments"
RHO0, C0, SIGMA_SP = 7.85, 0.55, 0.011
Z = RHO0 * C0
V = 1.5 * SIGMA_SP / Z
HALF, X_MID = 1.0, 2.0
T_OPEN = 1.0  # us: the crack has opened by about 2 v T_OPEN = 0.0076 cm
T_CONTACT = 2 * HALF / C0  # 3.64 us
T_END = 2 * T_OPEN + T_CONTACT + 2.0  # about 2 us after the second separation


def sets(cell, separated=False):
    y = f"{2 * cell!r}"
    out = [f"grid.cell={cell!r}", f"grid.y_max={y}", f"bodies.0.shape.y_max={y}", f"bodies.1.shape.y_max={y}"]
    return out if separated else out + [f"bodies.0.velocity=[{-V!r}, 0]", f"bodies.1.velocity=[{V!r}, 0]"]


def pulled_velocity(v):
    """Initial velocities of pulled_separated.toml's one bar: -v for x < 2, +v beyond; the
    spectator (material 1) at rest."""
    import numpy as np

    def velocity(position, material):
        u = np.where(material == 0, np.where(position[:, 0] < X_MID, -v, v), 0.0)
        return np.column_stack([u, np.zeros_like(u)])
    return velocity


def run(out: Path, cell: float, every: float = 0.05, separated: bool = False) -> Path:
    """Both stages; the folder of stage 2 (its times start at 0 at the reversal). separated:
    the one-body bar of pulled_separated.toml ([contact] fields = "fragments"), its halves set
    through a prepared state."""
    out = Path(out)
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    scene = SCENE_SEPARATED if separated else SCENE
    if separated:
        first = prepared.run(scene, out / "open", sets(cell, True) + [f"run.end_time={T_OPEN!r}"], pulled_velocity(V))
    else:
        one = run_inchm(scene, out / "open", sets=sets(cell) + [f"run.end_time={T_OPEN!r}"])
        if one.returncode != 0:
            raise RuntimeError(one.stderr)
        first = out / "open"
    state = out / "reversed.h5"
    shutil.copyfile(snapshot_files(first)[-1], state)
    with edited_dump(state) as f:
        f["velocity"][...] = -f["velocity"][()]
        f.attrs["time"] = 0.0
    two = run_inchm(scene, out / "close",
                    sets=sets(cell, separated) + [f"run.end_time={T_END!r}", f"output.interval={every!r}"],
                    extra_args=["--initial-state", str(state)])
    if two.returncode != 0:
        raise RuntimeError(two.stderr)
    return out / "close"
