"""`scripts/vv`: run the V&V cases, write the report, bless baselines.

    scripts/vv run    [--tier quick|full] [CASE...]   run the cases' tests (all cases if none)
    scripts/vv report [--tier quick|full]             write the report from the last run
    scripts/vv bless  CASE... [--tier quick|full]     rerun CASE and rewrite its baseline(s)
    scripts/vv list                                   the cases and their folders

`run` keeps every solver output folder and the recorded results under out/vv/<tier>/
(runs/ and results/); `report` turns results/ into reports/ (quick tier: reports/index.html
and reports/index.md; full tier: reports/full/). The quick tier is what CI runs.
Exit status of run/bless: pytest's (0 when every gate, order, conservation check and
baseline held).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import List

REPO_ROOT = Path(__file__).resolve().parents[2]
VERIFICATION = REPO_ROOT / "verification"
VALIDATION = REPO_ROOT / "validation"


def case_folders() -> dict:
    """Case name -> folder: every folder of verification/ and validation/ holding tests."""
    cases = {}
    for root in (VERIFICATION, VALIDATION):
        if not root.is_dir():
            continue
        for folder in sorted(p for p in root.iterdir() if p.is_dir()):
            if folder.name.startswith(("_", ".")) or folder.name == "vv":
                continue
            if any(folder.glob("test_*.py")):
                cases[folder.name] = folder
    return cases


def tier_dir(tier: str) -> Path:
    return REPO_ROOT / "out" / "vv" / tier


def _pytest(paths: List[Path], tier: str, env_extra: dict, extra: List[str]) -> int:
    env = dict(os.environ)
    env.update(env_extra)
    env["INCHM_VV_TIER"] = tier
    cmd = [sys.executable, "-m", "pytest", *map(str, paths), "-m", tier, "-q", "-rfEX",
           "-p", "no:cacheprovider", *extra]
    print("+", " ".join(cmd), flush=True)
    return subprocess.call(cmd, cwd=REPO_ROOT, env=env)


def _select(names: List[str]) -> List[Path]:
    cases = case_folders()
    if not names:
        # Everything, including the exact-solution unit tests and the docs checks.
        paths = [VERIFICATION]
        if VALIDATION.is_dir() and any(VALIDATION.rglob("test_*.py")):
            paths.append(VALIDATION)
        return paths
    unknown = [n for n in names if n not in cases]
    if unknown:
        print(f"vv: unknown case(s) {unknown}; known: {', '.join(cases)}", file=sys.stderr)
        sys.exit(2)
    return [cases[n] for n in names]


def cmd_run(args) -> int:
    base = tier_dir(args.tier)
    results = base / "results"
    if results.exists():
        shutil.rmtree(results)
    env = {"INCHM_VV_RESULTS": str(results), "INCHM_VV_OUT": str(base / "runs")}
    code = _pytest(_select(args.cases), args.tier, env, args.pytest_args)
    print(f"vv run: results in {results.relative_to(REPO_ROOT)}; "
          f"`scripts/vv report --tier {args.tier}` writes the report")
    return code


def cmd_report(args) -> int:
    from verification.vv.report import write_report
    results = tier_dir(args.tier) / "results"
    if not (results / "session.json").is_file():
        print(f"vv report: no results in {results}; run `scripts/vv run --tier {args.tier}` "
              "first", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else (
        REPO_ROOT / "reports" if args.tier == "quick" else REPO_ROOT / "reports" / "full")
    index = write_report(results, out, args.tier)
    print(f"vv report: {index.relative_to(REPO_ROOT) if index.is_relative_to(REPO_ROOT) else index}")
    return 0


def cmd_bless(args) -> int:
    env = {"INCHM_VV_BLESS": "1", "INCHM_VV_OUT": str(tier_dir(args.tier) / "runs")}
    if args.note:
        env["INCHM_VV_BLESS_NOTE"] = args.note
    code = _pytest(_select(args.cases), args.tier, env, ["-s", *args.pytest_args])
    print("vv bless: review the changes with `git diff reference_data/baselines` before "
          "committing" + ("" if code == 0 else f" (pytest exit {code}: see the failures above)"))
    return code


def cmd_list(args) -> int:
    for name, folder in case_folders().items():
        print(f"{name:24s} {folder.relative_to(REPO_ROOT)}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="scripts/vv", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("run", "bless"):
        p = sub.add_parser(name)
        p.add_argument("cases", nargs="*" if name == "run" else "+", metavar="CASE")
        p.add_argument("--tier", choices=("quick", "full"), default="quick")
        p.add_argument("--pytest-args", nargs=argparse.REMAINDER, default=[],
                       help="passed on to pytest (last option)")
        if name == "bless":
            p.add_argument("--note", default="", help="why the baseline changes (stored)")
    p = sub.add_parser("report")
    p.add_argument("--tier", choices=("quick", "full"), default="quick")
    p.add_argument("--out", default=None, help="report folder (default reports/ or reports/full/)")
    sub.add_parser("list")
    args = parser.parse_args(argv)
    return {"run": cmd_run, "report": cmd_report, "bless": cmd_bless,
            "list": cmd_list}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
