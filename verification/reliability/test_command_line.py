"""Odd command lines end in exit 2 with a message, never a crash (issue 16). Found by trying:
--threads 99999 segfaulted (OpenMP), 1000 hung; an unmakeable --out ended in an uncaught
filesystem error (exit 1); --out '' wrote into the working directory."""

import os
import subprocess
from pathlib import Path

import pytest

from verification.inchm_io import solver_binary

pytestmark = pytest.mark.quick

SCENE = str(Path(__file__).resolve().parent.parent / "sod" / "sod_x.toml")


@pytest.mark.parametrize("args, words", [
    (["run"], "missing SCENE.toml"),
    (["run", SCENE, "--threads", "0"], "positive integer"),
    (["run", SCENE, "--threads", "abc"], "positive integer"),
    (["run", SCENE, "--threads", "99999"], "more than this machine can use"),
    (["run", SCENE, "--out", "/proc/no_such_folder"], "cannot make the output folder"),
    (["run", SCENE, "--out", "/dev/null"], "cannot make the output folder"),
    (["run", SCENE, "--out", ""], "--out expects a folder"),
    (["run", SCENE, "--restart", "/tmp"], "directory"),
    (["run", SCENE, "--restart", "/dev/zero"], "not an HDF5 file"),
    (["run", SCENE, "--initial-state", SCENE], "not an HDF5 file"),
    (["run", SCENE, "--restart", "a.h5", "--initial-state", "b.h5"], "not both"),
    (["run", SCENE, "--set"], "expects a value"),
    (["run", SCENE, "--set", "="], "expected --set key.path=value"),
    (["run", SCENE, "--bogus"], "unknown option"),
    (["run", SCENE, SCENE], "unexpected argument"),
    (["frobnicate"], "unknown command"),
    ([], "missing command"),
    (["run", "/dev/null"], "missing block [run]"),
], ids=lambda v: " ".join(v) if isinstance(v, list) else None)
def test_odd_command_lines_are_bad_input(tmp_path, args, words):
    cmd = [str(solver_binary())] + args
    if args[:1] == ["run"] and "--out" not in args:
        cmd += ["--out", str(tmp_path / "out")]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert words in proc.stderr, proc.stderr
    assert not (tmp_path / "fields").exists()  # nothing written into the working directory


def test_too_many_threads_from_the_environment(tmp_path):
    env = dict(os.environ, OMP_NUM_THREADS="5000")
    proc = subprocess.run([str(solver_binary()), "run", SCENE, "--out", str(tmp_path / "out"), "--quiet"],
                          capture_output=True, text=True, timeout=60, env=env)
    assert proc.returncode == 2, proc.stderr
    assert "OMP_NUM_THREADS = 5000" in proc.stderr
