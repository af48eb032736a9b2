"""Bad input and numerical failure: exit codes, messages, failure dumps.

inchm exit codes: 0 ok, 2 bad input (scene or command line), 3 numerical
failure.  See README.md in this folder."""

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from verification.inchm_io import (read_snapshot, read_summary, run_inchm,
                                   snapshot_files, solver_binary)

pytestmark = pytest.mark.quick

HERE = Path(__file__).resolve().parent
VERIFICATION = HERE.parent
BAD_INPUT = 2
NUMERICAL_FAILURE = 3


def _error_location(stderr, path):
    """(line, column, message) of a 'FILE:LINE:COL: error: ...' line."""
    m = re.search(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): error: (?P<msg>.*)$",
                  stderr, re.M)
    assert m, f"no FILE:LINE:COL: error: line in stderr:\n{stderr}"
    assert Path(m["file"]).resolve() == Path(path).resolve()
    return int(m["line"]), int(m["col"]), m["msg"]


def test_unknown_key(out_dir):
    scene = HERE / "unknown_key.toml"
    proc = run_inchm(scene, out_dir, timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    line, col, msg = _error_location(proc.stderr, scene)
    assert (line, col) == (11, 1)  # where "bogus_key = 3" is
    assert "bogus_key" in msg and "unknown key" in msg
    assert not (out_dir / "summary.json").exists()


def test_wrong_unit(out_dir):
    scene = HERE / "wrong_unit.toml"
    proc = run_inchm(scene, out_dir, timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    line, col, msg = _error_location(proc.stderr, scene)
    assert (line, col) == (10, 8)  # the value of cell = "3 km/s"
    assert "grid.cell" in msg
    assert not (out_dir / "summary.json").exists()


def test_missing_file(out_dir, tmp_path):
    scene = tmp_path / "no_such_scene.toml"
    proc = run_inchm(scene, out_dir, timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert "error" in proc.stderr and "no_such_scene.toml" in proc.stderr


def test_unknown_key_on_command_line(out_dir):
    proc = run_inchm(VERIFICATION / "sod" / "sod_x.toml", out_dir,
                     sets=["grid.bogus_key=3"], timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert "error" in proc.stderr and "grid.bogus_key" in proc.stderr


def test_numerical_failure_dumps_state(out_dir):
    """Noh planar at cfl = 1 without viscosity and with the volume-change
    bound of the time step lifted (run.max_volume_change = 0.99; the default
    0.2 keeps this case alive since 9cc2743): the cold gas runs into the wall
    and the first particle layer is squeezed to a negative volume within a
    few steps (step 8 at rev. 2dc67e7); the run must stop with exit 3, status "failed" and a
    fields/failure_*.h5 dump of the last state (which may hold inf / nan: it
    is the state that went bad).
    """
    proc = run_inchm(VERIFICATION / "noh" / "noh_planar.toml", out_dir,
                     sets=["run.cfl=1.0", "viscosity.linear=0",
                           "viscosity.quadratic=0", "run.max_volume_change=0.99"], timeout=120)
    assert proc.returncode == NUMERICAL_FAILURE, proc.stderr
    assert "numerical failure" in proc.stderr
    summary = read_summary(out_dir)
    assert summary["status"] == "failed"
    assert "numerical failure" in summary["message"]
    dumps = snapshot_files(out_dir, prefix="failure_")
    assert len(dumps) == 1, list((out_dir / "fields").iterdir())
    snap = read_snapshot(dumps[0])
    n = summary["particles"]
    assert snap["position"].shape == (n, 2)
    for field in ("velocity", "density", "pressure", "mass", "volume", "id"):
        assert len(snap[field]) == n
    assert np.all(np.isfinite(snap["position"]))


def test_time_step_collapse_stops_the_run(out_dir):
    """A time step that falls below run.min_dt_fraction of the first one is a numerical
    failure (exit 3, a clear message, a last dump), never a run that crawls on. Made to
    happen at once by demanding dt stay within 0.1 % of the first step's."""
    proc = run_inchm(VERIFICATION / "noh" / "noh_planar.toml", out_dir,
                     sets=["run.min_dt_fraction=0.999"], timeout=60)
    assert proc.returncode == NUMERICAL_FAILURE, proc.stderr
    assert "time step collapsed" in proc.stderr
    summary = read_summary(out_dir)
    assert summary["status"] == "failed"
    assert len(snapshot_files(out_dir, prefix="failure_")) == 1


def test_absurd_speed_stops_on_the_step_budget(out_dir):
    """A body thrown at 1e30 km/s makes the first time step ~1e-32 us, so dt never falls
    below run.min_dt_fraction of the first step's and the run used to crawl on (ETA 1e25 h).
    The steps still needed, (end_time - t) / dt, against run.step_budget stop it: exit 3, the
    particle that set dt named, a last dump."""
    proc = run_inchm(VERIFICATION / "sod" / "sod_x.toml", out_dir,
                     sets=['bodies.0.velocity=["1e30 km/s", 0]'], timeout=60)
    assert proc.returncode == NUMERICAL_FAILURE, proc.stderr
    assert "time step collapsed" in proc.stderr and "run.step_budget" in proc.stderr
    assert re.search(r"fastest signal: particle \d+ \(material gas\) at \(", proc.stderr), proc.stderr
    assert read_summary(out_dir)["status"] == "failed"
    assert len(snapshot_files(out_dir, prefix="failure_")) == 1


def test_grid_too_large_for_the_machine(out_dir):
    """A grid whose node arrays need more memory than the machine has is refused before
    anything is allocated (it used to end in an uncaught std::bad_alloc, exit 1): exit 2, the
    key grid.cell and the sizes named, no output folder."""
    proc = run_inchm(VERIFICATION / "sod" / "sod_x.toml", out_dir,
                     sets=["grid.cell=0.0000030517578125", "grid.y_max=0.5", "bodies.0.shape.y_max=0.5",
                           "bodies.1.shape.y_max=0.5"], timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert "grid.cell" in proc.stderr and "GiB" in proc.stderr and "available" in proc.stderr, proc.stderr
    assert not (out_dir / "summary.json").exists()


def test_particles_too_many_for_the_machine(out_dir):
    """The grid fits but the particles the bodies would seed do not (cell 2^-14 cm: 8.4e6 cells,
    1.3 GB of grid; 8 x 8 particles per cell: 5.4e8 particles, ~1.5 TB): exit 2 before seeding,
    naming the particle count."""
    proc = run_inchm(VERIFICATION / "sod" / "sod_x.toml", out_dir,
                     sets=["grid.cell=0.00006103515625", "bodies.0.particles_per_cell=8",
                           "bodies.1.particles_per_cell=8"], timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert "grid.cell" in proc.stderr and "particles" in proc.stderr and "available" in proc.stderr, proc.stderr
    assert not (out_dir / "summary.json").exists()


def test_cells_past_any_machine(out_dir):
    """1e9 cells along one direction overflowed the cell count; now an input error."""
    proc = run_inchm(VERIFICATION / "sod" / "sod_x.toml", out_dir, sets=["grid.cell=5e-10"], timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert "grid.cell" in proc.stderr and "at most 1e8" in proc.stderr, proc.stderr


# --- warnings and the errors a new user meets first (bare numbers, bodies off the grid, --set)

REPO = VERIFICATION.parent
WARNING = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): warning: (?P<msg>.*)$", re.M)


def _check(scene, *sets):
    cmd = [str(solver_binary()), "check", str(scene)]
    for s in sets:
        cmd += ["--set", s]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=60)


def test_bare_number_warns_with_key_unit_and_line(tmp_path):
    """A bare number in a dimensional key runs, read in internal units, with a warning that
    names the file, line and column, the key and the unit it was read in."""
    text = (VERIFICATION / "sod" / "sod_x.toml").read_text(encoding="utf-8")
    assert 'density = "0.125 g/cm^3"' in text
    scene = tmp_path / "bare.toml"
    scene.write_text(text.replace('density = "0.125 g/cm^3"', "density = 12"), encoding="utf-8")
    proc = _check(scene)
    assert proc.returncode == 0, proc.stderr
    warnings = WARNING.findall(proc.stderr)
    assert len(warnings) == 1, proc.stderr
    file, line, col, msg = warnings[0]
    assert Path(file).resolve() == scene.resolve()
    assert (int(line), int(col)) == (41, 11)
    assert msg == ("key 'bodies.1.density' = 12 has no unit; read in internal units as 12 g/cm^3 "
                   "(density); write \"12 g/cm^3\" to silence this")
    assert "density = 12.0  # g/cm^3" in proc.stdout  # the effective scene: 12 internal units


def test_body_partly_outside_the_grid_warns_with_counts():
    scene = VERIFICATION / "sod" / "sod_x.toml"
    proc = _check(scene, "bodies.1.shape.x_max=0.75 cm")
    assert proc.returncode == 0, proc.stderr
    warnings = WARNING.findall(proc.stderr)
    assert len(warnings) == 1, proc.stderr
    file, line, col, msg = warnings[0]
    assert Path(file).resolve() == scene.resolve() and (int(line), int(col)) == (39, 1)  # its [[bodies]]
    assert msg == ("body 1 (material 'gas') is partly outside the grid: 512 of 1536 particles dropped "
                   "(grid x -0.5..0.5 cm, y 0..0.03125 cm; body x 0..0.75 cm, y 0..0.03125 cm)")
    assert "# particles: 2048" in proc.stdout  # 1024 of each body, as without the overhang


@pytest.mark.parametrize("x_min,x_max,why", [("-3 cm", "-2 cm", "it is wholly outside the grid"),
                                             ("-0.0015 cm", "0.0015 cm", "it is smaller than a particle")])
def test_body_with_no_particles_is_an_error_at_its_line(out_dir, x_min, x_max, why):
    scene = VERIFICATION / "sod" / "sod_x.toml"
    proc = run_inchm(scene, out_dir, sets=[f"bodies.0.shape.x_min={x_min}", f"bodies.0.shape.x_max={x_max}"],
                     timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    line, col, msg = _error_location(proc.stderr, scene)
    assert (line, col) == (28, 1)  # the first [[bodies]]
    assert msg.startswith("body 0 (material 'gas') has no particles: " + why), msg
    assert not (out_dir / "summary.json").exists()


@pytest.mark.parametrize("set_value,shown,message", [
    ("grid.cell=3 km/s", 'grid.cell="3 km/s"', "key 'grid.cell': expected a length"),
    ("grid.cell=0.03cm", "grid.cell=0.03cm", "key 'grid.cell': the extent"),
    ("grid.bogus=3", "grid.bogus=3", "unknown key 'grid.bogus'"),
    ("run.cfl=7", "run.cfl=7", "key 'run.cfl': must be"),
    ("grid.geometry=3", "grid.geometry=3", "key 'grid.geometry' expects one of"),
])
def test_set_error_is_blamed_on_the_command_line(set_value, shown, message):
    """An error in a --set value names the command line, never a line of the scene file."""
    proc = _check(VERIFICATION / "sod" / "sod_x.toml", set_value)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert proc.stderr.startswith(f"command line: --set {shown}: error: {message}"), proc.stderr
    assert "sod_x.toml:" not in proc.stderr


def test_set_warning_is_blamed_on_the_command_line():
    proc = _check(VERIFICATION / "sod" / "sod_x.toml", "bodies.0.density=2")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ("command line: --set bodies.0.density=2: warning: key 'bodies.0.density' = 2 has no "
                           "unit; read in internal units as 2 g/cm^3 (density); write \"2 g/cm^3\" to silence "
                           "this\n")


PROJECT_SCENES = sorted(p.relative_to(REPO).as_posix()
                        for folder in ("verification", "validation", "examples")
                        for p in (REPO / folder).rglob("*.toml")
                        if p.parent != HERE)


def test_project_scenes_are_found():
    assert len(PROJECT_SCENES) >= 45, PROJECT_SCENES


@pytest.mark.parametrize("scene", PROJECT_SCENES)
def test_project_scene_checks_without_warnings(scene):
    """The project's own scenes give every dimensional value its unit and keep their bodies
    on the grid: `inchm check` passes without a warning."""
    proc = _check(REPO / scene)
    assert proc.returncode == 0, proc.stderr
    assert "warning:" not in proc.stderr, proc.stderr


SPHERICAL = VERIFICATION / "spherical_grid" / "noh_spherical_grid.toml"


@pytest.mark.parametrize("set_value,message", [
    ("grid.theta_cells=0", "key 'grid.theta_cells': a spherical grid needs theta_cells >= 1"),
    ("grid.theta_max=0", "key 'grid.theta_max': must be greater than theta_min"),
    ("grid.r_min=2cm", "key 'grid.r_max': must be greater than r_min"),
    ("boundaries.y_min=symmetry", "key 'boundaries.y_min': a spherical grid's side at theta = 0 or 180 degrees must"),
    ("boundaries.x_min=axis", "key 'boundaries.x_min': \"axis\" is only for a spherical grid's side"),
    ("boundaries.x_min=outflow", "key 'boundaries.x_min': a spherical grid's outflow side is x_max"),
    ("numerics.shape=linear", "a spherical grid takes numerics.shape = \"gimp\""),
])
def test_spherical_grid_bad_input(set_value, message):
    """The spherical grid's own checks (solver/scene/scene.cpp, sim/simulation.cpp): exit 2."""
    cmd = [str(solver_binary()), "run", str(SPHERICAL), "--set", set_value, "--set", "run.max_steps=1",
           "--out", "/dev/null/never"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert message in proc.stderr, proc.stderr


def test_spherical_grid_refuses_a_process(tmp_path):
    """A process the spherical grid does not support (here mixed cells) is bad input, named."""
    scene = tmp_path / "mixed.toml"
    scene.write_text(SPHERICAL.read_text() + '\n[mixed_cells]\nmethod = "concentrations"\n')
    proc = run_inchm(scene, tmp_path / "out", timeout=60)
    assert proc.returncode == BAD_INPUT, proc.stderr
    assert "the process 'mixed_cells', which a spherical grid" in proc.stderr
