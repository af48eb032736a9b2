"""The scenes of examples/ (the newcomer's starting points) stay valid and runnable: each passes
`inchm check`, runs 20 steps, and scripts/plot draws its first snapshot; each folder has its README
and a small picture."""

import subprocess

import pytest

from verification.inchm_io import REPO_ROOT, inchm_results, run_inchm, solver_binary

pytestmark = pytest.mark.quick

EXAMPLES = REPO_ROOT / "examples"
SCENES = sorted(EXAMPLES.glob("*/*.toml"))


def test_there_are_examples():
    assert len(SCENES) >= 4, SCENES
    index = (EXAMPLES / "README.md").read_text(encoding="utf-8")
    for scene in SCENES:
        assert f"({scene.parent.name}/README.md)" in index, f"examples/README.md does not list {scene.parent.name}"


@pytest.mark.parametrize("scene", SCENES, ids=[s.parent.name for s in SCENES])
def test_example_checks_runs_and_plots(scene, tmp_path):
    check = subprocess.run([str(solver_binary()), "check", str(scene)], capture_output=True, text=True,
                           timeout=60)
    assert check.returncode == 0, check.stderr
    out = tmp_path / "out"
    proc = run_inchm(scene, out, sets=["run.max_steps=20"], timeout=120)
    assert proc.returncode == 0, proc.stderr
    run = inchm_results.Run(out)
    assert run.summary()["status"] == "ok" and run.summary()["steps"] == 20
    assert len(run.snapshots) >= 2
    png = tmp_path / "p.png"
    plot = subprocess.run([str(REPO_ROOT / "scripts" / "plot"), str(out), "--field", "pressure", "--png", str(png)],
                          capture_output=True, text=True, timeout=120)
    assert plot.returncode == 0, plot.stderr
    assert png.stat().st_size > 2_000


@pytest.mark.parametrize("folder", sorted({s.parent for s in SCENES}), ids=lambda f: f.name)
def test_example_has_readme_and_small_picture(folder):
    readme = (folder / "README.md").read_text(encoding="utf-8")
    scene = next(folder.glob("*.toml"))
    assert f"examples/{folder.name}/{scene.name}" in readme, "the README gives the run command"
    assert "scripts/plot" in readme
    pictures = list(folder.glob("*.png"))
    assert pictures, f"no picture in {folder}"
    for png in pictures:
        assert f"]({png.name})" in readme, f"{png.name} is not shown in the README"
        assert png.stat().st_size < 150_000, f"{png} is {png.stat().st_size} bytes (keep pictures < 150 kB)"


def test_walkthrough_shows_the_first_scene_as_it_is():
    """docs/first_scene.md quotes examples/first_scene/first_scene.toml whole: they must not drift."""
    doc = (REPO_ROOT / "docs" / "first_scene.md").read_text(encoding="utf-8")
    quoted = doc.split("```toml\n", 1)[1].split("```", 1)[0]
    assert quoted == (EXAMPLES / "first_scene" / "first_scene.toml").read_text(encoding="utf-8")
