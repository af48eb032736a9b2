"""Print the README tables of the Taylor-bar case from a V&V results folder.

    scripts/python validation/taylor_bar/tables.py [RESULTS_DIR ...]

RESULTS_DIR: what `scripts/vv run taylor_bar [--tier full]` wrote (out/vv/<tier>/results;
default: both tiers). Reads taylor_bar.json (the case record) and prints, per material and
grid, v0 / experiment / the paper's INCH-M / ours / error, then the grid studies (GCI), the
groove sensitivities and the run times, as Markdown.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

ROWS = {
    "steel": [(0.120, 9.35, 9.37), (0.140, 9.1, 9.13), (0.170, 8.8, 8.83), (0.185, 8.7, 8.64),
              (0.235, 8.0, 7.94), (0.310, 7.0, 6.91)],
    "copper": [(0.110, 9.0, 9.0), (0.158, 8.2, 8.17), (0.205, 7.2, 7.21), (0.250, 6.2, 6.21)],
}


def tag(material, v0, cell, variant=""):
    return f"{material}_{round(1000 * v0):03d}_h{cell:g}" + (f"_{variant}" if variant else "")


def value(metrics, name):
    m = metrics.get(name)
    return None if m is None else m["value"]


def tables(results: Path) -> str:
    data = json.loads((results / "taylor_bar.json").read_text(encoding="utf-8"))
    metrics, runs = data["metrics"], data["runs"]
    cells = sorted({float(m.group(1)) for k in metrics
                    if (m := re.match(r"final_length_(?:steel|copper)_\d+_h([0-9.]+)$", k))}, reverse=True)
    out = [f"Results: `{results}`", ""]
    for material, rows in ROWS.items():
        for cell in cells:
            lines = []
            for v0, exp, paper in rows:
                t = tag(material, v0, cell)
                L = value(metrics, f"final_length_{t}")
                if L is None:
                    continue
                run = runs.get(f"taylor_{t}", {})
                lines.append(
                    f"| {v0:.3f} | {exp} | {paper} ({100 * (paper / exp - 1):+.2f} %) | {L:.3f} | "
                    f"{100 * (L / exp - 1):+.2f} % | {value(metrics, f'face_radius_{t}') or 0:.3f} | "
                    f"{value(metrics, f'arrest_time_{t}') or 0:.1f} | "
                    f"{value(metrics, f'peak_plastic_strain_{t}') or float('nan'):.2f} | "
                    f"{run.get('steps', '')} | {run.get('particles', '')} | {run.get('wall_seconds', 0):.0f} |")
            if not lines:
                continue
            out += [f"**{material}, cell {cell:g} cm**", "",
                    "| v0 km/s | experiment L cm | paper (INCH-M) cm | ours cm | ours vs experiment | "
                    "face radius cm | arrest us | peak plastic strain | steps | particles | wall s |",
                    "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|", *lines, ""]
    gci_rows = []
    for k in sorted(metrics):
        m = re.match(r"gci_order_(\w+)_(quick|full)$", k)
        if not m:
            continue
        base = m.group(1) + "_" + m.group(2)
        gci_rows.append(f"| {m.group(1)} ({m.group(2)}) | {metrics[k]['value']:.2f} | "
                        f"{value(metrics, 'gci_fine_pct_' + base):.3f} % | "
                        f"{value(metrics, 'gci_extrapolated_' + base):.4f} | "
                        f"{value(metrics, 'gci_asymptotic_ratio_' + base):.3f} |")
    if gci_rows:
        out += ["| row (tier) | observed order | GCI fine | Richardson L cm | asymptotic ratio |",
                "|---|---:|---:|---:|---:|", *gci_rows, ""]
    sens = []
    for k in sorted(metrics):
        m = re.match(r"sensitivity_cm_(\w+)_h([0-9.]+)_(plain|altgroove|friction[0-9.]+|stick)$", k)
        if m:
            base = value(metrics, f"final_length_{m.group(1)}_h{m.group(2)}")
            L = value(metrics, f"final_length_{m.group(1)}_h{m.group(2)}_{m.group(3)}")
            if base is None:  # a full-tier ladder grid records no length of its own
                base = L - metrics[k]["value"]
            sens.append(f"| {m.group(1)} | {m.group(2)} | {m.group(3)} | {L:.4f} | {base:.4f} | "
                        f"{metrics[k]['value']:+.4f} |")
    if sens:
        out += ["| row | cell cm | variant | L cm | L default scene cm | difference cm |",
                "|---|---:|---|---:|---:|---:|", *sens, ""]
    within = []
    for k in sorted(metrics):
        m = re.match(r"rows_within_1pct_(.+)_h([0-9.]+)$", k)
        if m:
            within.append(f"| {m.group(1)} | {m.group(2)} | {metrics[k]['value']:.0f} |")
    if within:
        out += ["| wall condition | cell cm | rows within 1 % of experiment |", "|---|---:|---:|", *within, ""]
    return "\n".join(out)


def main(argv):
    folders = [Path(a) for a in argv] or [REPO / "out" / "vv" / t / "results" for t in ("quick", "full")]
    for f in folders:
        if (f / "taylor_bar.json").is_file():
            print(tables(f))
        else:
            print(f"(no taylor_bar.json in {f})")


if __name__ == "__main__":
    main(sys.argv[1:])
