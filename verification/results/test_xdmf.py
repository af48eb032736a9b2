"""fields.xdmf read by real readers: meshio (always; python3-meshio) and ParaView's pvpython
(its default XDMF reader, Xdmf3ReaderS; skipped where pvpython is not installed).

The run: the elastic plate impact (solids/), a solid scene, so the index holds scalars, 2-vectors
(velocity, domain_half_width), the 3-component stress deviator and int fields, over 4 snapshots.
"""

import os
import shutil
import subprocess
import textwrap
import xml.etree.ElementTree as ET

import meshio  # python3-meshio (scripts/setup): a missing reader is an error, not a skip
import numpy as np
import pytest

from verification.inchm_io import VERIFICATION_DIR, inchm_results, run_inchm

pytestmark = pytest.mark.quick

SCENE = VERIFICATION_DIR / "solids" / "plate_impact.toml"
SETS = ["grid.cell=0.02", "grid.y_max=0.04", "bodies.0.shape.y_max=0.04", "bodies.1.shape.y_max=0.04",
        "run.end_time=0.9", "output.interval=0.3"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("xdmf") / "out"
    proc = run_inchm(SCENE, out, sets=SETS, timeout=120)
    assert proc.returncode == 0, proc.stderr
    run = inchm_results.Run(out)
    assert len(run.snapshots) >= 3, run.times
    return run


def test_meshio_reads_points_cells_and_every_step(run):
    first = run[0]
    n = first.particles
    with meshio.xdmf.TimeSeriesReader(str(run.xdmf)) as reader:
        points, cells = reader.read_points_cells()
        assert reader.num_steps == len(run.snapshots)
        assert points.shape == (n, 2)
        np.testing.assert_array_equal(points, first["position"])
        assert [c.type for c in cells] == ["vertex"]
        np.testing.assert_array_equal(np.ravel(cells[0].data), np.arange(n))
        for k, snap in enumerate(run.snapshots):
            t, point_data, _ = reader.read_data(k)
            assert t == snap.time
            assert set(point_data) == set(snap.names) - {"position"}
            for name in ("velocity", "pressure", "density", "stress_deviator", "stress_deviator_tt",
                         "plastic_strain", "material", "id"):
                np.testing.assert_array_equal(point_data[name], snap[name], err_msg=f"{name} at step {k}")
            assert point_data["velocity"].shape == (n, 2)
            assert point_data["stress_deviator"].shape == (n, 3)
    # The particles moved: a reader taking the first step's points for all would be wrong.
    assert np.any(run.last()["velocity"][:, 0] != 0)


def test_meshio_reads_each_steps_own_geometry(run):
    """meshio's time-series reader takes the points of the first grid; pointing it at step k's
    grid (its attribute mesh_grid) reads that step's geometry and topology."""
    for k, snap in enumerate(run.snapshots):
        with meshio.xdmf.TimeSeriesReader(str(run.xdmf)) as reader:
            reader.mesh_grid = reader.collection[k]
            points, cells = reader.read_points_cells()
        np.testing.assert_array_equal(points, snap["position"])
        assert len(cells[0].data) == snap.particles


def test_index_declares_types_units_and_components(run):
    root = ET.parse(run.xdmf).getroot()
    info = {i.get("Name"): i.get("Value") for i in root.find("Domain").findall("Information")}
    assert "cm-g-us" in info["unit_system"]
    last = run.last()
    grids = root.find("Domain").find("Grid").findall("Grid")
    assert len(grids) == len(run.snapshots)
    for grid, snap in zip(grids, run.snapshots):
        topology = grid.find("Topology")
        assert topology.get("TopologyType") == "Polyvertex"
        assert topology.get("NumberOfElements") == str(snap.particles)
        assert topology.find("DataItem").text.endswith(f"polyvertex_{snap.particles}.h5:/polyvertex")
    attributes = {a.get("Name"): a for a in grids[-1].findall("Attribute")}
    assert set(attributes) == set(last.names) - {"position"}
    for name, attr in attributes.items():
        assert len(list(attr)) == 1 and attr[0].get("ItemType") is None, name  # no hyperslabs
        assert info[f"unit:{name}"] == last.unit(name), name
        shape = last[name].shape
        expected = {1: "Scalar", 2: "Vector", 3: "Matrix"}[shape[1] if len(shape) == 2 else 1]
        assert attr.get("AttributeType") == expected, name
        assert attr[0].get("Dimensions") == " ".join(map(str, shape)), name
    assert info["unit:pressure"] == "100 GPa"
    assert info["components:velocity"] == "x y"
    assert info["components:stress_deviator"] == "xx yy xy"
    assert "components:pressure" not in info


PVPYTHON = shutil.which("pvpython") or shutil.which("pvbatch")


@pytest.mark.skipif(PVPYTHON is None, reason="ParaView (pvpython / pvbatch) not installed")
def test_paraview_default_reader_renders_the_particles(run, tmp_path):
    png = tmp_path / "pressure.png"
    script = tmp_path / "render.py"
    script.write_text(textwrap.dedent(f"""
        from paraview.simple import *
        reader = Xdmf3ReaderS(FileName=[{str(run.xdmf)!r}])  # the reader the issue found failing
        print("reader", reader.GetXMLName())
        reader.UpdatePipeline({run.last().time!r})
        info = reader.GetDataInformation()
        print("points", info.GetNumberOfPoints(), "cells", info.GetNumberOfCells())
        arrays = reader.PointData
        for name in arrays.keys():
            print("array", name, arrays[name].GetNumberOfComponents())
        view = CreateView("RenderView")
        view.ViewSize = [400, 200]
        view.Background = [1, 1, 1]
        display = Show(reader, view)
        ColorBy(display, ("POINTS", "pressure"))
        display.RescaleTransferFunctionToDataRange(True)
        ResetCamera(view)
        Render(view)
        SaveScreenshot({str(png)!r}, view, ImageResolution=[400, 200])
    """))
    command = [PVPYTHON, str(script)]
    if not os.environ.get("DISPLAY"):
        # Debian's ParaView renders through X (no OSMesa / EGL build): without a display it
        # needs a virtual one, with a 24-bit screen (xvfb-run's default 8-bit one has no GLX
        # visual: "bad X server connection", measured with ParaView 5.11).
        xvfb = shutil.which("xvfb-run")
        if xvfb is None:
            pytest.skip("no DISPLAY and no xvfb-run (package xvfb) for ParaView's X rendering")
        command = [xvfb, "-a", "-s", "-screen 0 1024x768x24"] + command
    proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if proc.returncode != 0 and "bad X server connection" in proc.stderr:
        # The virtual X server was not up in time (seen once on a loaded machine: the same test
        # passed alone at once): the rendering was never tried, so try once more.
        proc = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    out = proc.stdout
    n = run.last().particles
    assert "reader Xdmf3ReaderS" in out, out
    assert f"points {n} cells {n}" in out, out
    for name, comps in (("velocity", 2), ("domain_half_width", 2), ("stress_deviator", 3), ("pressure", 1)):
        assert f"array {name} {comps}" in out, out
    import matplotlib.image

    image = matplotlib.image.imread(str(png))
    assert image.shape[0] == 200 and np.std(image[..., :3]) > 0.01  # not a blank picture
