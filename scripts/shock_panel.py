"""`scripts/shock_panel TAG [KEY=VALUE ...]`: one row of the shock-option panel of docs/scheme.md.

Runs seven gas cases with the given scene overrides (one thread each, two at a time) into
out/shock_panel/TAG/ and prints their errors on one line:
  Toro 2 (L1 rho and e), 3, 5 at 400 cells (volume-weighted L1 over [0, 1]);
  LeBlanc and Sod at 128 cells (mean over the particles of |rho - exact|);
  Sedov cylindrical (median core pressure over 0.1 R < r < 0.4 R against exact, mass-weighted
  L1(rho) within 1.2 R, the largest particle volume in cells, the largest speed 8 cells ahead);
  Noh cylindrical 120^2 (plateau and wall-heating depth).
The previous defaults: `scripts/shock_panel off numerics.state_smoothing=0 numerics.noise_smoothing=0
numerics.split_volume=0`; the defaults: `scripts/shock_panel defaults`.
"""
from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from verification.exact.noh import Noh  # noqa: E402
from verification.exact.riemann import RiemannProblem, leblanc  # noqa: E402
from verification.exact.sedov import Sedov  # noqa: E402
from verification.inchm_io import VERIFICATION_DIR, read_snapshot, snapshot_files, solver_binary  # noqa: E402
from verification.noh.measure import implosion  # noqa: E402
from verification.toro.cases import CASES as TORO, INTERVAL  # noqa: E402
from verification.toro.strip import l1_errors  # noqa: E402

SOD = RiemannProblem(rho_l=1.0, u_l=0.0, p_l=1.0, rho_r=0.125, u_r=0.0, p_r=0.1, gamma=1.4, x0=0.0)
CASES = [("toro2", "toro/toro2.toml", TORO[2].sets(400)), ("toro3", "toro/toro3.toml", TORO[3].sets(400)),
         ("toro5", "toro/toro5.toml", TORO[5].sets(400)), ("leblanc", "stiff/leblanc.toml", []),
         ("sod", "sod/sod_x.toml", []), ("sedov", "sedov/sedov_cylindrical.toml", []),
         ("noh", "noh/noh_cylindrical.toml", [])]


def run(root: Path, name: str, scene: str, sets, extra) -> Path:
    out = root / name
    cmd = [str(solver_binary()), "run", str(VERIFICATION_DIR / scene), "--quiet", "--threads", "1",
           "--out", str(out)]
    for s in list(sets) + list(extra):
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode:
        raise SystemExit(f"{name}: exit {proc.returncode}: {proc.stderr[-400:]}")
    return out


def measure(name: str, out: Path) -> str:
    s = read_snapshot(snapshot_files(out)[-1])
    x = np.asarray(s["position"])
    if name.startswith("toro"):
        e = l1_errors(s, TORO[int(name[-1])].exact, INTERVAL, fields=("density", "specific_internal_energy"))
        return f"rho {e['density']:.3g}" + (f" e {e['specific_internal_energy']:.3g}" if name == "toro2" else "")
    if name in ("leblanc", "sod"):
        exact = leblanc() if name == "leblanc" else SOD
        return f"rho {np.mean(np.abs(s['density'] - exact.evaluate(x[:, 0], s['time'])['density'])):.3g}"
    if name == "sedov":
        ex = Sedov(geometry="cylindrical", gamma=1.4, rho0=1, energy=1)
        r = np.hypot(x[:, 0], x[:, 1])
        R = float(ex.shock_radius(s["time"]))
        e = ex.evaluate(r, s["time"])
        core = (r > 0.1 * R) & (r < 0.4 * R)
        near = r < 1.2 * R
        m = np.asarray(s["mass"])[near]
        l1 = np.sum(m * np.abs(s["density"][near] - e["density"][near])) / np.sum(m)
        h = 0.01
        ahead = r > R + 8 * h
        core_p = np.median(s["pressure"][core]) / np.median(e["pressure"][core]) - 1
        return (f"core p {core_p:+.3f} L1 {l1:.3f} max V {np.max(s['volume']) / h**2:.2g} cells "
                f"ahead |v| {np.max(np.linalg.norm(s['velocity'][ahead], axis=1)):.2g}")
    m = implosion(s, Noh(geometry="cylindrical"), "cylindrical", 0.01)
    return f"plateau {m['plateau_rel']:+.3f} wall {m['wall_depth']:.3f}"


def main(argv) -> int:
    if not argv:
        print(__doc__)
        return 2
    tag, extra = argv[0], argv[1:]
    root = ROOT / "out" / "shock_panel" / tag
    root.mkdir(parents=True, exist_ok=True)
    with ThreadPoolExecutor(2) as pool:
        outs = list(pool.map(lambda c: (c[0], run(root, *c, extra)), CASES))
    print(tag + " | " + " | ".join(f"{name}: {measure(name, out)}" for name, out in outs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
