"""scripts/plot on a real tiny run: a picture per field, a movie over the snapshots, and clear
errors for a field that is not there or has several components."""

import subprocess

import numpy as np
import pytest

from verification.inchm_io import REPO_ROOT, VERIFICATION_DIR, run_inchm

pytestmark = pytest.mark.quick

PLOT = REPO_ROOT / "scripts" / "plot"


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    out = tmp_path_factory.mktemp("plot") / "sod"
    proc = run_inchm(VERIFICATION_DIR / "sod" / "sod_x.toml", out,
                     sets=["run.end_time=0.1", "output.times=[0.05, 0.1]"])
    assert proc.returncode == 0, proc.stderr
    return out


def plot(*args):
    return subprocess.run([str(PLOT), *map(str, args)], capture_output=True, text=True, timeout=120)


def test_picture_shows_the_field(out, tmp_path):
    import matplotlib.image

    png = tmp_path / "density.png"
    proc = plot(out, "--field", "density", "--png", png)
    assert proc.returncode == 0, proc.stderr
    assert "t = 0.1 us" in proc.stdout
    image = matplotlib.image.imread(str(png))[..., :3]
    h, w, _ = image.shape
    row = image[h // 2]
    # the high-density left state and the low-density right state get different colours
    left, right = row[int(0.2 * w)], row[int(0.7 * w)]
    assert np.abs(left - right).max() > 0.2, (left, right)


@pytest.mark.parametrize("field", ["pressure", "material", "velocity_magnitude", "velocity_x"])
def test_every_kind_of_field_draws(out, tmp_path, field):
    png = tmp_path / f"{field}.png"
    proc = plot(out, "--field", field, "--png", png, "--time", "0.05")
    assert proc.returncode == 0, proc.stderr
    assert "t = 0.05 us" in proc.stdout and 2_000 < png.stat().st_size < 150_000


def test_movie_has_a_frame_per_snapshot(out, tmp_path):
    from PIL import Image

    gif = tmp_path / "p.gif"
    proc = plot(out, "--field", "pressure", "--movie", gif)
    assert proc.returncode == 0, proc.stderr
    with Image.open(gif) as movie:
        assert movie.n_frames == 3  # t = 0, 0.05, 0.1


def test_bad_requests_say_why(out, tmp_path):
    proc = plot(out, "--field", "damage", "--png", tmp_path / "x.png")
    assert proc.returncode != 0 and "no field 'damage'" in proc.stderr and "pressure" in proc.stderr
    proc = plot(out, "--field", "velocity", "--png", tmp_path / "x.png")
    assert proc.returncode != 0 and "velocity_x" in proc.stderr
    proc = plot(tmp_path / "nothing")
    assert proc.returncode != 0 and "no run folder" in proc.stderr
    proc = plot(out, "--list")
    assert proc.returncode == 0 and "3 snapshots" in proc.stdout and "pressure" in proc.stdout


def test_profile_and_zoom(out, tmp_path):
    import matplotlib.image

    png = tmp_path / "profile.png"
    proc = plot(out, "--field", "density", "--profile", "x", "--png", png)
    assert proc.returncode == 0, proc.stderr
    assert matplotlib.image.imread(str(png)).shape[1] == 750  # 7.5 in at 100 dpi
    proc = plot(out, "--field", "pressure", "--xlim", "-0.1", "0.1", "--png", tmp_path / "zoom.png")
    assert proc.returncode == 0, proc.stderr
    proc = plot(out, "--field", "density", "--profile", "x", "--movie", tmp_path / "p.gif")
    assert proc.returncode == 0 and "3 frames" in proc.stdout, proc.stderr
