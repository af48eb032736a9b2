"""EFP perforation of an armour-steel plate (the paper's second validation case): an ARMCO
cylinder 0.76 x 4.74 cm at 2.1 km/s into a plate 4.0 cm (perforated in the paper) or 4.2 cm
thick (not perforated), instant fracture; see README.md. Scenes efp_4.0.toml / efp_4.2.toml:
the paper's constants, nothing tuned; only the grid (and, for the sweep, the plate thickness)
changes from run to run. The efp monitor (docs/monitors.md) gives the outcome.

Tiers
- quick: both plates at 0.2 cm (2 cells across the penetrator's radius: far too coarse for the
  outcome, which is recorded as a regression baseline, not gated against the paper), gated on
  conservation and on the monitor's consistency; pictures of the penetration.
- full: both plates at the paper's 0.025 cm gated against the paper (outcome, spall-plate
  velocities within 15 %, hole diameter within 0.1 cm), the grid study 0.1 / 0.05 / 0.025, and
  a thickness sweep 3.6-4.6 cm at 0.1 cm that locates our perforation limit.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from verification import runs
from verification.inchm_io import read_history, read_snapshot, read_summary, snapshot_files
from verification.vv import record

CASE = record.case("efp")
HERE = Path(__file__).resolve().parent
SCENES = {4.0: HERE / "efp_4.0.toml", 4.2: HERE / "efp_4.2.toml"}
# The paper (../shared/spec/INCHM.md, EFP case): outcome, spall-plate velocities (km/s), hole
# diameter (cm; for 4.2 the crater at 120 us), arrest time (us).
PAPER = {4.0: {"perforated": True, "plates": (0.35, 0.065), "hole": 1.3, "arrest": None},
         4.2: {"perforated": False, "plates": (), "hole": 1.5, "arrest": 80.0}}
QUICK_CELL, FULL_CELL = 0.2, 0.025
GRID_STUDY = (0.1, 0.05, 0.025)
SWEEP_CELL, SWEEP = 0.1, (3.6, 3.8, 4.0, 4.2, 4.4, 4.6)
# Targets of the issue at the paper's grid.
PLATE_VELOCITY_RTOL, HOLE_ATOL = 0.15, 0.1
# Open problem (outflow sides): |E(t) - E(0) - ledger| / E0 at every step.
LEDGER_BOUND = 1e-10


def name(thickness, cell):
    return f"efp_{thickness:.1f}_h{cell:g}"


def sets(thickness, cell):
    out = [] if cell == FULL_CELL else [f"grid.cell={cell!r}"]
    if thickness not in SCENES:
        out.append(f"bodies.1.shape.x_max={thickness!r}")
    return out


def scene(thickness):
    return SCENES.get(thickness, SCENES[4.0])


_declared = {}
for _t in SCENES:
    _declared[name(_t, QUICK_CELL)] = (_t, QUICK_CELL, "quick")
for _c in GRID_STUDY:
    for _t in SCENES:
        _declared.setdefault(name(_t, _c), (_t, _c, "full"))
for _t in SWEEP:
    _declared.setdefault(name(_t, SWEEP_CELL), (_t, SWEEP_CELL, "full"))
for _n, (_t, _c, _tier) in _declared.items():
    # 0.025 cm: ~4e5 particles, ~1.4e4 steps: about 1.5 h on this 2-core machine with both
    # threads (README); the coarser runs take one thread each, two at a time.
    runs.register(_n, scene(_t), sets=sets(_t, _c), tier=_tier, threads=2 if _c == FULL_CELL else 1,
                  timeout=1800.0 if _tier == "quick" else 6 * 3600.0)


_cache = {}


def measure(thickness, cell):
    key = (thickness, cell)
    if key in _cache:
        return _cache[key]
    run = runs.get(name(thickness, cell)).check_ok()
    CASE.run_info(run)
    s, h = read_summary(run.out), read_history(run.out)
    m = s["metrics"]["efp"]
    e0 = abs(h["total_energy"][0])
    target_rear = [f for f in m["rear_fragments"] if f["material"] == "target" and not f["dust"]]
    plates = sorted(sorted(target_rear, key=lambda f: -f["mass_g"])[:2], key=lambda f: -f["velocity_km_s"])
    res = {"run": run, "summary": s, "m": m, "cell": cell, "thickness": thickness,
           "imbalance": float(np.max(np.abs(h["energy_imbalance"]))) / e0,
           "plates": [(f["mass_g"], f["velocity_km_s"]) for f in plates],
           "rear_count": len(m["rear_fragments"]), "target_rear_count": len(target_rear)}
    _cache[key] = res
    return res


def outcome_row(r):
    m = r["m"]
    plates = ", ".join(f"{v:.3f} km/s ({mass:.2f} g)" for mass, v in r["plates"]) or "-"
    through = m["penetration_depth_cm"] > r["thickness"]
    return [f"{r['thickness']:.1f}", f"{r['cell']:g}", "yes" if m["perforated"] else "no",
            "yes" if through else "no (spall only)" if m["perforated"] else "no", r["rear_count"],
            r["target_rear_count"], plates, m["hole_diameter_cm"], m["entrance_diameter_cm"],
            m["penetration_depth_cm"], m["arrest_time_us"], m["residual_velocity_km_s"],
            m["penetrator_main_mass_g"]]


OUTCOME_HEADER = ["plate cm", "cell cm", "perforated", "penetrator through the plate", "rear fragments",
                  "of the target (not dust)",
                  "two heaviest target rear pieces", "hole (min channel) cm", "entrance cm",
                  "penetration depth cm", "arrest us", "residual velocity km/s", "penetrator left g"]
PAPER_ROWS = [["4.0", "0.025 (paper)", "yes", "-", 2, 2, "0.35 / 0.065 km/s", "1.3", "-", "-", "-", "-", "-"],
              ["4.2", "0.025 (paper)", "no", "no", 0, 0, "-", "-", "1.5 (at 120 us)", "-", "about 80", "-", "-"]]


def draw_penetration(r, png: Path):
    """Material and failed particles at the snapshot times (the paper's figures 5-6)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = [f for f in snapshot_files(r["run"].out)][1:]
    fig, axes = plt.subplots(1, len(files), figsize=(3.2 * len(files), 4.2), sharey=True)
    size = max(0.2, 6.0 * (r["cell"] / 0.2) ** 2)  # a marker about a particle's spacing wide
    for ax, f in zip(np.atleast_1d(axes), files):
        snap = read_snapshot(f)
        x, mat, dmg = snap["position"], snap["material"], snap["damage"]
        colour = np.where(dmg >= 1, np.where(mat == 0, "#7b3294", "#d7301f"), np.where(mat == 0, "#fdae61", "#4575b4"))
        ax.scatter(x[:, 0], x[:, 1], c=colour, s=size, linewidths=0, rasterized=True)
        ax.scatter(x[:, 0], -x[:, 1], c=colour, s=size, linewidths=0, rasterized=True)
        ax.set_xlim(-1.5, 8.5)
        ax.set_ylim(-4, 4)
        ax.set_aspect("equal")
        ax.set_title(f"t = {snap['time']:.0f} us")
        ax.set_xlabel("x (axis) [cm]")
    np.atleast_1d(axes)[0].set_ylabel("radius [cm] (mirrored)")
    fig.suptitle(f"EFP into {r['thickness']:.1f} cm, cell {r['cell']:g} cm: penetrator (orange; failed purple), "
                 "plate (blue; failed red)", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


def common_gates(r):
    tag = f"{r['thickness']:.1f} cm, h = {r['cell']:g}"
    s, m = r["summary"], r["m"]
    return [CASE.gate(f"efp {tag}: worst |energy imbalance| / E0", r["imbalance"], "<=", LEDGER_BOUND,
                      "kinetic + internal + ledger (contact heat, outflow) conserved"),
            CASE.gate(f"efp {tag}: penetration depth > 0", m["penetration_depth_cm"], ">", 0.0,
                      "the monitor saw the penetrator enter the plate"),
            CASE.gate(f"efp {tag}: particles failed", s["ledger"]["fracture_failures"], ">", 0,
                      "the fracture model acted"),
            CASE.gate(f"efp {tag}: pieces that had to share a field / searches",
                      s["ledger"]["separation_shared"] / max(s["ledger"]["separation_searches"], 1.0), "<=", 1.0,
                      "fewer than one piece a search sticks to its heaviest neighbour for want of a field "
                      "(measured with 16 fields: 0.002-0.06 at 0.2-0.1 cm, 3.8 at 0.05 cm)")]


@pytest.mark.quick
@pytest.mark.parametrize("thickness", sorted(SCENES))
def test_efp_quick(thickness, tmp_path):
    """Coarse grid: conservation and the monitor, the outcome as a regression baseline, pictures."""
    r = measure(thickness, QUICK_CELL)
    m = r["m"]
    tag = f"{thickness:.1f}_h{QUICK_CELL:g}"
    CASE.metric(f"perforated_{tag}", float(m["perforated"]), atol=0.0, doc="1 perforated, 0 not (coarse grid)",
                headline=True)
    CASE.metric(f"hole_diameter_{tag}", m["hole_diameter_cm"], "cm", rtol=1e-6)
    CASE.metric(f"entrance_diameter_{tag}", m["entrance_diameter_cm"], "cm", rtol=1e-6)
    CASE.metric(f"penetration_depth_{tag}", m["penetration_depth_cm"], "cm", rtol=1e-6)
    CASE.metric(f"rear_fragments_{tag}", float(r["rear_count"]), atol=0.0)
    CASE.metric(f"failures_{tag}", r["summary"]["ledger"]["fracture_failures"], rtol=0.0)
    png = tmp_path / f"penetration_{tag}.png"
    draw_penetration(r, png)
    CASE.picture(f"penetration_{tag}", png, f"penetration of the {thickness:.1f} cm plate at {QUICK_CELL:g} cm "
                                            "(quick grid: not the validation claim)")
    rows = [outcome_row(measure(t, QUICK_CELL)) for t in sorted(SCENES) if (t, QUICK_CELL) in _cache]
    CASE.table("outcome_quick", OUTCOME_HEADER, PAPER_ROWS + rows,
               "EFP outcome, the paper's INCH-M results beside ours at the quick grid")
    print(f"efp {thickness} h {QUICK_CELL}: perforated {m['perforated']}, rear {r['rear_count']}, plates "
          f"{r['plates']}, hole {m['hole_diameter_cm']:.3f}, entrance {m['entrance_diameter_cm']:.3f}, depth "
          f"{m['penetration_depth_cm']:.3f}, arrest {m['arrest_time_us']}, imbalance {r['imbalance']:.1e}")
    assert all(common_gates(r))


def paper_gates(r):
    p, m, tag = PAPER[r["thickness"]], r["m"], f"{r['thickness']:.1f} cm"
    ok = [CASE.gate(f"efp {tag}: perforated as in the paper ({'yes' if p['perforated'] else 'no'})",
                    float(m["perforated"] == p["perforated"]), ">=", 1.0, "1 when our outcome is the paper's",
                    headline=True)]
    if p["perforated"]:
        ok.append(CASE.gate(f"efp {tag}: two spall plates leave the rear", float(len(r["plates"])), ">=", 2.0))
        for k, v in enumerate(p["plates"]):
            ours = r["plates"][k][1] if k < len(r["plates"]) else math.nan
            ok.append(CASE.gate(f"efp {tag}: spall plate {k + 1} velocity / {v} km/s - 1", abs(ours / v - 1), "<=",
                                PLATE_VELOCITY_RTOL))
        ok.append(CASE.gate(f"efp {tag}: |hole diameter - 1.3| cm", abs(m["hole_diameter_cm"] - p["hole"]), "<=",
                            HOLE_ATOL, "the channel's narrowest diameter"))
    else:
        ok.append(CASE.gate(f"efp {tag}: |crater diameter - 1.5| cm", abs(m["entrance_diameter_cm"] - p["hole"]),
                            "<=", HOLE_ATOL, "entrance diameter at 120 us"))
    return ok


@pytest.mark.full
@pytest.mark.parametrize("thickness", sorted(SCENES))
def test_efp_paper_grid(thickness, tmp_path):
    """The paper's grid 0.025 cm against the paper's outcome."""
    r = measure(thickness, FULL_CELL)
    png = tmp_path / f"penetration_{thickness:.1f}.png"
    draw_penetration(r, png)
    CASE.picture(f"penetration_{thickness:.1f}_h{FULL_CELL:g}", png,
                 f"penetration of the {thickness:.1f} cm plate at the paper's grid")
    ok = common_gates(r) + paper_gates(r)
    assert all(ok)


@pytest.mark.full
def test_efp_grid_study():
    rows = [outcome_row(measure(t, c)) for c in GRID_STUDY for t in sorted(SCENES)]
    CASE.table("grid_study", OUTCOME_HEADER, PAPER_ROWS + rows, "EFP grid study (0.1 / 0.05 / 0.025 cm)")
    for t in SCENES:
        CASE.series(f"hole_{t:.1f}", list(GRID_STUDY), [measure(t, c)["m"]["entrance_diameter_cm"]
                                                       for c in GRID_STUDY],
                    "cell [cm]", "entrance diameter [cm]", "convergence", fit=False, label=f"{t:.1f} cm")


@pytest.mark.full
def test_efp_thickness_sweep(tmp_path):
    rows = [outcome_row(measure(t, SWEEP_CELL)) for t in SWEEP]
    CASE.table("thickness_sweep", OUTCOME_HEADER, rows, f"EFP thickness sweep at {SWEEP_CELL:g} cm")
    perforated = [measure(t, SWEEP_CELL)["m"]["perforated"] for t in SWEEP]
    limit = next((t for t, p in zip(SWEEP, perforated) if not p), None)
    CASE.metric("perforation_limit_sweep_cm", limit if limit is not None else math.inf, "cm",
                doc=f"thinnest plate of the sweep not perforated at {SWEEP_CELL:g} cm (inf: all perforated)")
    held = next((t for t in SWEEP if measure(t, SWEEP_CELL)["m"]["penetration_depth_cm"] <= t), None)
    CASE.metric("penetrator_limit_sweep_cm", held if held is not None else math.inf, "cm",
                doc=f"thinnest plate of the sweep the penetrator does not pass (depth <= thickness) at "
                    f"{SWEEP_CELL:g} cm; thinner plates may still count as perforated by a rear spall scab")
    tate_depth = semi_infinite_depth()
    CASE.metric("tate_semi_infinite_depth_cm", tate_depth, "cm",
                doc="Alekseevskii-Tate penetration into semi-infinite target steel (validation/efp/tate.py)")
    png = tmp_path / "sweep.png"
    draw_sweep([measure(t, SWEEP_CELL) for t in SWEEP], tate_depth, png)
    CASE.picture("thickness_sweep", png, f"thickness sweep at {SWEEP_CELL:g} cm: perforated or not, residual "
                                         "velocity, beside the paper's limit and the Alekseevskii-Tate depth")


def semi_infinite_depth():
    """The Alekseevskii-Tate depth for the scene's rod and materials (tate.py)."""
    from validation.efp.tate import penetration_depth, tate_resistance
    rho, c0, nu = 7.85, 0.55, 0.27
    k = rho * c0 * c0
    g = 3 * k * (1 - 2 * nu) / (2 * (1 + nu))
    young = 2 * g * (1 + nu)
    return penetration_depth(0.21, 4.74, rho, rho, 0.007, tate_resistance(0.011, young))


def draw_sweep(rows, tate_depth, png: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = [r["thickness"] for r in rows]
    fig, (ax, ad) = plt.subplots(1, 2, figsize=(11, 3.8))
    ad.plot(t, [r["m"]["penetration_depth_cm"] for r in rows], "o-", label="penetrator's deepest point at 120 us")
    ad.plot(t, t, "k:", label="plate thickness (above: the penetrator passed the rear face)")
    ad.axhline(tate_depth, color="C3", ls="--", label=f"Alekseevskii-Tate semi-infinite depth {tate_depth:.2f} cm")
    ad.axvspan(4.0, 4.2, color="0.85", label="the paper's limit")
    ad.set_xlabel("plate thickness [cm]")
    ad.set_ylabel("depth [cm]")
    ad.legend(fontsize=7)
    ax.plot(t, [r["m"]["residual_velocity_km_s"] for r in rows], "o-", label="residual velocity of the penetrator")
    for r in rows:
        ax.annotate("perforated" if r["m"]["perforated"] else "held", (r["thickness"], 0.0), rotation=90,
                    fontsize=7, ha="center", va="bottom")
    ax.axvspan(4.0, 4.2, color="0.85", label="the paper's limit (4.0 perforated, 4.2 not)")
    ax.axvline(tate_depth, color="C3", ls="--", label=f"Alekseevskii-Tate semi-infinite depth {tate_depth:.2f} cm")
    ax.set_xlabel("plate thickness [cm]")
    ax.set_ylabel("km/s")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


def test_baseline():
    """The regression gate: this session's recorded metrics against the blessed baseline."""
    record.check_baseline("efp")
