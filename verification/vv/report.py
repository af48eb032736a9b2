"""The V&V report: ``reports/index.html`` and its Markdown twin ``reports/index.md``.

Built from what ``scripts/vv run`` recorded (``out/vv/<tier>/results``): the session
(revision, machine, test outcomes, timing) and one record per case (metrics, gates,
series, profiles, run costs). Readable on its own: every gate says what it checks, the
measured value and the limit; every plot says what is on its axes.
"""

from __future__ import annotations

import html
import json
import shutil
from pathlib import Path
from typing import Any, Dict, List

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[2]

_INTRO = (
    "inchm is a 2D particle-in-cell hydrocode (the INCH-M method: Lagrangian particles "
    "carry all material state, a fixed grid gives the derivatives). This report is the "
    "output of its verification-and-validation harness: every case is run, compared with "
    "an independent answer (an exact solution, a manufactured source, a conservation law or "
    "an experiment) and checked against gates; regression baselines catch any drift of the "
    "solver's results. A failed gate or an expected failure (xfail) is shown as such.")


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(v)
    if isinstance(v, float):
        if v == 0:
            return "0"
        if abs(v) >= 1e4 or abs(v) < 1e-3:
            return f"{v:.3e}"
        return f"{v:.4g}"
    return str(v)


def _load(results: Path):
    session = json.loads((results / "session.json").read_text(encoding="utf-8"))
    cases = {}
    for path in sorted(results.glob("*.json")):
        if path.name == "session.json":
            continue
        data = json.loads(path.read_text(encoding="utf-8"))
        cases[data["case"]] = data
    return session, cases


def _case_tests(session, case: str) -> Dict[str, Dict[str, Any]]:
    out = {}
    for nodeid, info in session["tests"].items():
        parts = nodeid.split("/")
        if len(parts) >= 2 and parts[1] == case:
            out[nodeid] = info
    return out


def _test_groups(session) -> Dict[str, Dict[str, int]]:
    groups: Dict[str, Dict[str, int]] = {}
    for nodeid, info in session["tests"].items():
        parts = nodeid.split("/")
        group = parts[1] if len(parts) >= 3 else parts[0]
        g = groups.setdefault(group, {})
        g[info["outcome"]] = g.get(info["outcome"], 0) + 1
    return groups


# -- figures -------------------------------------------------------------------------------
def _plot_series(series: List[Dict[str, Any]], title: str, path: Path, logy=True) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    for s in series:
        x, y = np.asarray(s["x"], float), np.asarray(s["y"], float)
        label = s.get("label") or s["name"]
        if s.get("slope") is not None:
            label += f" (slope {s['slope']:.2f})"
        line, = ax.plot(x, y, "o-", ms=4, label=label)
        peer = s.get("peer")
        if peer:  # the peer code's line in the colour of the curve it compares with
            ax.plot(peer["x"], peer["y"], "--", color=line.get_color(), lw=1.2,
                    label=peer["label"])
    kind = series[0]["kind"]
    if kind in ("convergence", "work_precision", "cost"):
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(series[0]["xlabel"])
    ax.set_ylabel(series[0]["ylabel"] if len({s["ylabel"] for s in series}) == 1 else "error")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8.5)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_profile(npz: Path, prof: Dict[str, Any], title: str, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = np.load(npz)
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    ax.plot(data["x"], data["numerical"], ".", ms=2, label="inchm")
    if "exact" in data:
        order = np.argsort(data["x"])
        ax.plot(data["x"][order], data["exact"][order], "k-", lw=1, label="exact")
    ax.set_xlabel(prof["xlabel"])
    ax.set_ylabel(prof["ylabel"])
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _figures(case: str, data: Dict[str, Any], results: Path, figdir: Path) -> List[Dict[str, str]]:
    """Draw a case's figures; [{file, caption}] relative to the report folder."""
    figs = []
    by_kind: Dict[str, List[Dict[str, Any]]] = {}
    for s in data["series"].values():
        by_kind.setdefault(s["kind"], []).append(s)
    captions = {
        "convergence": "error against resolution (log-log, fitted slope = observed order)",
        "work_precision": "error against solver wall time (work-precision)",
        "drift": "conservation: relative energy imbalance against time",
        "cost": "cost",
    }
    for kind in ("work_precision", "convergence", "cost", "drift"):
        group = by_kind.get(kind)
        if not group:
            continue
        # One figure per y-quantity family keeps the axes readable.
        chunks = [group[i:i + 8] for i in range(0, len(group), 8)]
        for k, chunk in enumerate(chunks):
            name = f"{case}_{kind}{'' if k == 0 else k}.png"
            _plot_series(chunk, f"{case}: {captions[kind]}", figdir / name)
            figs.append({"file": f"figures/{name}", "caption": f"{case}: {captions[kind]}",
                         "kind": kind})
    for pname, prof in data["profiles"].items():
        npz = results / prof["file"]
        if not npz.is_file():
            continue
        name = f"{case}_profile_{pname}.png"
        _plot_profile(npz, prof, f"{case}: {pname}", figdir / name)
        figs.append({"file": f"figures/{name}", "caption": f"{case}: profile {pname}",
                     "kind": "profile"})
    return figs


# -- documents -----------------------------------------------------------------------------
class _Doc:
    """Writes the same content as HTML and Markdown."""

    def __init__(self):
        self.html: List[str] = []
        self.md: List[str] = []

    def h(self, level: int, text: str, anchor: str = ""):
        a = f' id="{anchor}"' if anchor else ""
        self.html.append(f"<h{level}{a}>{html.escape(text)}</h{level}>")
        self.md.append((f'\n<a id="{anchor}"></a>\n' if anchor else "") + f"\n{'#' * level} {text}\n")

    def fold(self, summary: str):
        """Open a folded block (HTML details; GitHub renders the same in Markdown)."""
        self.html.append(f"<details><summary>{html.escape(summary)}</summary>")
        self.md.append(f"<details><summary>{html.escape(summary)}</summary>\n")

    def unfold(self):
        self.html.append("</details>")
        self.md.append("</details>\n")

    def contents(self, entries: List[List[str]]):
        """A list of links to anchors in the page: [[text, anchor], ...]."""
        self.html.append("<ul>" + "".join(f'<li><a href="#{html.escape(a)}">{html.escape(t)}</a></li>'
                                         for t, a in entries) + "</ul>")
        self.md.append("\n".join(f"- [{t}](#{a})" for t, a in entries) + "\n")

    def p(self, text: str):
        self.html.append(f"<p>{html.escape(text)}</p>")
        self.md.append(text + "\n")

    def link(self, text: str, href: str):
        self.html.append(f'<p><a href="{html.escape(href)}">{html.escape(text)}</a></p>')
        self.md.append(f"[{text}]({href})\n")

    def table(self, header: List[str], rows: List[List[Any]], status_col: int = -1,
              link_col: int = -1):
        """A table; cells of ``link_col`` are (text, anchor) pairs linking into the page."""
        out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"]
        for row in rows:
            cells = []
            for k, v in enumerate(row):
                if k == link_col:
                    cells.append(f'<td><a href="#{html.escape(v[1])}">{html.escape(v[0])}</a></td>')
                    continue
                text = html.escape(_fmt(v))
                cls = ""
                if k == status_col:
                    cls = {"pass": "ok", "passed": "ok", "fail": "bad", "failed": "bad",
                           "xfailed": "warn", "xpassed": "warn", "skipped": "warn"}.get(
                        str(v), "")
                cells.append(f'<td class="{cls}">{text}</td>' if cls else f"<td>{text}</td>")
            out.append("<tr>" + "".join(cells) + "</tr>")
        out.append("</table>")
        self.html.append("\n".join(out))
        md = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for row in rows:
            md.append("| " + " | ".join(f"[{v[0]}](#{v[1]})" if k == link_col else
                                        _fmt(v).replace("|", "\\|") for k, v in enumerate(row)) + " |")
        self.md.append("\n".join(md) + "\n")

    def image(self, file: str, caption: str, anchor: str = ""):
        """A figure that opens at full size when clicked."""
        a = f' id="{anchor}"' if anchor else ""
        f = html.escape(file)
        self.html.append(f'<figure{a}><a href="{f}"><img src="{f}" alt="{html.escape(caption)}"></a>'
                         f"<figcaption>{html.escape(caption)} (click: full size)</figcaption></figure>")
        self.md.append((f'<a id="{anchor}"></a>\n' if anchor else "") + f"[![{caption}]({file})]({file})\n")


_CSS = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:0.6em 0;font-size:0.85em}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}
th{background:#eee} td.ok{background:#d9f2d9} td.bad{background:#f6c6c6;font-weight:bold}
td.warn{background:#fbeec1} figure{display:inline-block;margin:0.4em;max-width:48%;vertical-align:top}
details{margin:0.4em 0} summary{cursor:pointer;color:#245}
figure img{max-width:100%} figcaption{font-size:0.8em;color:#555}
h2{border-bottom:2px solid #ccc;margin-top:2em}"""


def _case_readme(case: str):
    """(kind, README path relative to the repository) of a case, or (kind, None)."""
    for root in ("validation", "verification"):
        if (REPO_ROOT / root / case / "README.md").is_file():
            return root, Path(root) / case / "README.md"
    return "verification", None


def _what_it_checks(readme) -> str:
    """The case README's title, the one line that says what the case is."""
    if readme is None:
        return ""
    for line in (REPO_ROOT / readme).read_text(encoding="utf-8").splitlines():
        if line.startswith("# "):
            return line[2:].strip()
    return ""


def _headline(data: Dict[str, Any]) -> str:
    """The case's headline: its gates and metrics marked headline, else its first gate."""
    marked = [g for g in data["gates"].values() if g.get("headline")]
    marked_metrics = [m for m in data["metrics"].values() if m.get("headline")]
    if not marked and not marked_metrics and data["gates"]:
        marked = [next(iter(data["gates"].values()))]
    def margin(g):  # how close a gate is to its limit (1: at the limit)
        v, lim = abs(g["value"]), abs(g["limit"])
        if g["op"] in ("<=", "<"):
            return v / lim if lim > 0 else float("inf") if v > 0 else 0.0
        return lim / v if v > 0 else float("inf")
    note = ""
    if len(marked) > 2:  # many rows of one claim (e.g. every Taylor row): the closest to its limit
        note = f"closest to its limit of {len(marked)}: "
        marked = [max(marked, key=margin)]
    parts = [f"{g['name']}: {_fmt(g['value'])} {g['op']} {_fmt(g['limit'])}" for g in marked]
    parts += [f"{m['name']} = {_fmt(m['value'])} {m['unit']}".rstrip() for m in marked_metrics]
    return note + "; ".join(parts)


def _case_verdict(session, case: str, data: Dict[str, Any]) -> str:
    outcomes = [v["outcome"] for v in _case_tests(session, case).values()]
    failed_gates = sum(1 for g in data["gates"].values() if not g["passed"])
    if "failed" in outcomes or "error" in outcomes or failed_gates:
        return "fail"
    if "xfailed" in outcomes or "xpassed" in outcomes:
        return "pass (with expected failures)"
    return "pass"


def _summary_rows(session, cases) -> List[List[Any]]:
    rows = []
    for case, data in cases.items():
        kind, readme = _case_readme(case)
        outcomes: Dict[str, int] = {}
        for v in _case_tests(session, case).values():
            outcomes[v["outcome"]] = outcomes.get(v["outcome"], 0) + 1
        held = sum(1 for g in data["gates"].values() if g["passed"])
        rows.append([(case, f"case-{case}"), kind, _what_it_checks(readme), _case_verdict(session, case, data),
                     ", ".join(f"{n} {k}" for k, n in sorted(outcomes.items())),
                     f"{held} of {len(data['gates'])}", _headline(data)])
    # Validation first (the claims against experiment), then verification, each alphabetical.
    rows.sort(key=lambda r: (r[1] != "validation", r[0][0]))
    return rows


def _case_section(doc: "_Doc", session, case: str, data: Dict[str, Any], results: Path, figdir: Path,
                  rel_repo: Path) -> None:
    """One case: what it is, its results (tables, pictures, figures), then its gates and
    numbers folded, and the tests that did not simply pass."""
    kind, readme = _case_readme(case)
    doc.h(2, f"Case: {case}", f"case-{case}")
    title = _what_it_checks(readme)
    if title:
        doc.p(f"{kind.capitalize()}: {title}. Verdict: {_case_verdict(session, case, data)}.")
    if readme:
        doc.link(f"{case}: what it checks and why (README)", str(rel_repo / readme))
    # Results first: the case's own tables and pictures, then its figures.
    for t in data.get("tables", {}).values():
        if t.get("caption"):
            doc.p(f"{t['caption']} ({t['tier']} tier)")
        doc.table(t["header"], t["rows"])
    for pic in data.get("pictures", {}).values():
        src = results / pic["file"]
        if src.is_file():
            dst = figdir / Path(pic["file"]).name
            shutil.copyfile(src, dst)
            doc.image(f"figures/{dst.name}", f"{case}: {pic['caption']} ({pic['tier']} tier)")
    for fig in _figures(case, data, results, figdir):
        anchor = f"fig-{case}-{fig['kind']}" if fig["kind"] == "work_precision" else ""
        doc.image(fig["file"], fig["caption"], anchor)
    bad = [[k, v["outcome"], v["reason"]] for k, v in _case_tests(session, case).items()
           if v["outcome"] != "passed"]
    if bad:
        doc.p("Tests that did not simply pass (expected failures carry their reason):")
        doc.table(["test", "outcome", "reason"], bad, status_col=1)
    if data["gates"]:
        held = sum(1 for g in data["gates"].values() if g["passed"])
        doc.fold(f"Gates: {held} of {len(data['gates'])} hold")
        doc.table(["gate", "measured", "", "limit", "status", "tier", "what it checks"],
                  [[g["name"], g["value"], g["op"], g["limit"], "pass" if g["passed"] else "fail", g["tier"],
                    g["doc"]] for g in data["gates"].values()], status_col=4)
        doc.unfold()
    if data["metrics"]:
        doc.fold(f"Metrics: {len(data['metrics'])} (those with a tolerance are regression baselines)")
        doc.table(["metric", "value", "unit", "baseline tolerance", "tier", "meaning"],
                  [[mm["name"], mm["value"], mm["unit"],
                    ", ".join(x for x in (f"rtol {mm['rtol']}" if mm["rtol"] is not None else "",
                                          f"atol {mm['atol']}" if mm["atol"] is not None else "") if x),
                    mm["tier"], mm["doc"]] for mm in data["metrics"].values()])
        doc.unfold()
    slopes = [[s["name"], s["kind"], s.get("label") or "", s["slope"]]
              for s in data["series"].values() if s.get("slope") is not None]
    if slopes:
        doc.fold(f"Fitted slopes: {len(slopes)} series")
        doc.table(["series", "kind", "label", "fitted log-log slope"], slopes)
        doc.unfold()
    if data["runs"]:
        doc.fold(f"Solver runs: {len(data['runs'])} (cost)")
        doc.table(["run", "status", "steps", "particles", "wall s", "particle-steps/s", "ns per particle-step",
                   "peak memory MB"],
                  [[name, r.get("status", r["returncode"]), r.get("steps"), r.get("particles"),
                    r.get("wall_seconds"), r.get("particle_steps_per_second"),
                    1e9 / r["particle_steps_per_second"] if r.get("particle_steps_per_second") else None,
                    (r.get("peak_memory_bytes") or 0) / 1e6 or None] for name, r in data["runs"].items()])
        doc.unfold()


def write_report(results: Path, out: Path, tier: str) -> Path:
    session, cases = _load(results)
    out.mkdir(parents=True, exist_ok=True)
    figdir = out / "figures"
    if figdir.exists():
        shutil.rmtree(figdir)
    figdir.mkdir()
    rel_repo = Path("..") if out.resolve() == (REPO_ROOT / "reports").resolve() else \
        Path("../..")

    doc = _Doc()
    doc.h(1, f"inchm V&V report ({tier} tier)")
    doc.p(_INTRO)
    tests = session["tests"]
    counts: Dict[str, int] = {}
    for info in tests.values():
        counts[info["outcome"]] = counts.get(info["outcome"], 0) + 1
    gates = [(c, g) for c, d in cases.items() for g in d["gates"].values()]
    failed_gates = [g for _, g in gates if not g["passed"]]
    verdict = "PASS" if session["exit_status"] == 0 else "FAIL"
    doc.p(f"Verdict: {verdict} (pytest exit status {session['exit_status']}). "
          f"Tests: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) +
          f". Gates: {len(gates) - len(failed_gates)} of {len(gates)} hold.")
    m = session["machine"]
    doc.table(["revision", "started (UTC)", "wall time of the session", "machine", "tier"],
              [[session["revision"], session["started"], f"{session['wall_seconds']} s",
                f"{m['cpu']}, {m['cores']} cores, {m['system']}, Python {m['python']}",
                ", ".join(session["tiers"])]])
    doc.p("Regenerate: scripts/vv run --tier " + tier + " && scripts/vv report --tier " + tier +
          ". Bless a changed baseline after review: scripts/vv bless CASE --tier " + tier + ".")

    summary = _summary_rows(session, cases)  # also the order of the case sections
    doc.h(2, "Summary", "summary")
    doc.p("One row per case (validation against experiment and published results first): what it "
          "checks, its verdict, its tests and gates, and its headline number. The case name links "
          "to its section; every section opens with its results and folds its gates.")
    doc.table(["case", "kind", "what it checks", "verdict", "tests", "gates held", "headline"],
              summary, status_col=3, link_col=0)
    if failed_gates:
        doc.p("Failed gates:")
        doc.table(["case", "gate", "measured", "", "limit", "what it checks"],
                  [[c, g["name"], g["value"], g["op"], g["limit"], g["doc"]] for c, g in gates if not g["passed"]])

    wp = [(c, [s for s in d["series"].values() if s["kind"] == "work_precision"]) for c, d in cases.items()]
    wp = [(c, g) for c, g in wp if g]
    if wp:
        doc.h(2, "Error against run time", "work-precision")
        doc.p("Every verification case reports its error against solver wall time over its resolution "
              "ladder (work-precision); each case's figure is in its section (peer codes' lines dashed "
              "where we have them). Fitted log-log slopes (error per wall second):")
        doc.table(["case", "series (slope)"],
                  [[(c, f"fig-{c}-work_precision"),
                    ", ".join(f"{s.get('label') or s['name']} ({_fmt(s['slope'])})" for s in g)] for c, g in wp],
                  link_col=0)

    doc.h(2, "Contents", "contents")
    order = [r[0] for r in summary]
    doc.contents([[f"Case: {name}", anchor] for name, anchor in order] +
                 [["Appendix: every gate", "all-gates"], ["Appendix: tests by group", "tests"]])

    for name, _ in order:
        _case_section(doc, session, name, cases[name], results, figdir, rel_repo)

    doc.h(2, "Appendix: every gate", "all-gates")
    doc.fold(f"{len(gates)} gates, {len(failed_gates)} failed")
    doc.table(["case", "gate", "measured", "", "limit", "status", "what it checks"],
              [[c, g["name"], g["value"], g["op"], g["limit"], "pass" if g["passed"] else "fail",
                g["doc"]] for c, g in gates], status_col=5)
    doc.unfold()

    doc.h(2, "Appendix: tests by group", "tests")
    rows = []
    for group, g in sorted(_test_groups(session).items()):
        rows.append([group, g.get("passed", 0), g.get("failed", 0), g.get("xfailed", 0),
                     g.get("xpassed", 0), g.get("skipped", 0)])
    doc.table(["case / group", "passed", "failed", "xfailed", "xpassed", "skipped"], rows)
    notable = [[k, v["outcome"], v["reason"]] for k, v in tests.items()
               if v["outcome"] not in ("passed",)]
    if notable:
        doc.p("Tests that did not simply pass (expected failures carry their reason):")
        doc.table(["test", "outcome", "reason"], notable, status_col=1)

    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>inchm V&amp;V report"
            f"</title><style>{_CSS}</style></head><body>\n" + "\n".join(doc.html) +
            "\n</body></html>\n")
    (out / "index.html").write_text(page, encoding="utf-8")
    (out / "index.md").write_text("\n".join(doc.md), encoding="utf-8")
    (out / "session.json").write_text(json.dumps(
        {k: v for k, v in session.items() if k != "tests"}, indent=1) + "\n", encoding="utf-8")
    return out / "index.html"
