"""Variants of the real dumps in a snapshot corpus folder (make_corpus.sh): byte-level damage
(truncation, flipped bytes) and well-formed HDF5 files with wrong content that byte mutations
rarely reach (a NaN, a missing dataset, a dataset of another type or rank, inconsistent lengths,
huge dimensions without data, out-of-range materials, particles off the grid)."""
import shutil
import sys
from pathlib import Path

import h5py
import numpy as np

folder = Path(sys.argv[1])
for base in ("gas_step5", "solid_step5"):
    src = folder / f"{base}.h5"
    data = src.read_bytes()
    for frac in (0.1, 0.5, 0.9):
        (folder / f"{base}_truncated_{int(frac * 100)}.h5").write_bytes(data[: int(len(data) * frac)])
    rng = np.random.default_rng(7)
    flipped = bytearray(data)
    for at in rng.integers(0, len(data), 16):
        flipped[at] ^= 0xFF
    (folder / f"{base}_flipped.h5").write_bytes(bytes(flipped))

    def variant(name, edit):
        out = folder / f"{base}_{name}.h5"
        shutil.copy(src, out)
        with h5py.File(out, "r+") as f:
            edit(f)

    def replace(f, name, values):
        unit = f[name].attrs.get("unit", "")
        del f[name]
        f[name] = values
        f[name].attrs["unit"] = unit

    def nan_position(f):
        p = f["position"][...]
        p[0, 0] = np.nan
        replace(f, "position", p)

    def off_grid(f):
        p = f["position"][...]
        p[0, 1] = 1e6
        replace(f, "position", p)

    def inf_energy(f):
        e = f["specific_internal_energy"][...]
        e[-1] = np.inf
        replace(f, "specific_internal_energy", e)

    variant("nan_position", nan_position)
    variant("off_grid", off_grid)
    variant("inf_energy", inf_energy)
    variant("no_mass", lambda f: f.__delitem__("mass"))
    variant("material_99", lambda f: replace(f, "material", np.full(f["material"].shape, 99, dtype=np.int64)))
    variant("density_as_int", lambda f: replace(f, "density", np.ones(f["density"].shape, dtype=np.int32)))
    variant("short_velocity", lambda f: replace(f, "velocity", f["velocity"][:-1]))
    variant("velocity_rank3", lambda f: replace(f, "velocity", f["velocity"][...].reshape(-1, 1, 2)))
    variant("step_text", lambda f: f.attrs.__setitem__("step", "five"))
    variant("time_nan", lambda f: f.attrs.__setitem__("time", np.nan))
    variant("huge_dims", lambda f: f.create_dataset("zz_huge", shape=(2**40, 2), dtype="f8"))
