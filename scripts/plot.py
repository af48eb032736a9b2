"""Draw a run's particles coloured by a field: one picture, or a movie over every snapshot.

    scripts/plot OUT [--field pressure] [--time T] [--png FILE] [--movie FILE.gif|FILE.mp4]
                 [--profile x|y|r] [--vmin V] [--vmax V] [--log] [--cmap NAME] [--mirror]
                 [--xlim A B] [--ylim A B] [--full-range] [--raw-units] [--list]

OUT is a run folder (`inchm run SCENE --out OUT`). --field: any dataset of the snapshots or a
derived field (velocity_magnitude, velocity_x, stress_deviator_xy, von_mises_stress, x, ...;
--list prints them with their units and the snapshot times). --time: the snapshot nearest T [us]
(default: the last). Each particle is drawn as its domain (2 L_x by 2 L_y), so voids show.
--profile x (or y, or r: the distance from the origin) draws the field against that coordinate
instead, one dot per particle and one colour per material: the view for a 1D problem.
Pressures and stresses are shown in GPa and velocities in km/s (--raw-units: the solver's cm-g-us
units). Colours span the 0.1 to 99.9 percentiles of the field over the frames drawn (arrows on
the colour bar: some particles lie beyond; --full-range: min to max). --mirror draws an axisymmetric run's section on both sides of the axis. A movie keeps one
colour range (the range over all snapshots unless --vmin/--vmax) and one frame; .gif goes through
Pillow, .mp4 needs ffmpeg. --xlim/--ylim [cm] zoom in (the colour range then still spans every
particle). Without --png or --movie: OUT/<field>.png.
"""

import argparse
import os
import shutil
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap, LogNorm, Normalize  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from inchm_results import Run, pretty_unit  # noqa: E402

#: Display units: stored unit -> (shown unit, factor).
DISPLAY_UNITS = {"100 GPa": ("GPa", 100.0), "cm/us": ("km/s", 10.0), "cm^2/us^2": ("MJ/kg", 100.0)}


def display(field, raw):
    """(values for one colour per particle, unit shown)."""
    values = np.asarray(field.values, dtype=float)
    if values.ndim == 2:
        sys.exit(f"plot: '{field.name}' has {values.shape[1]} components; pick one, e.g. "
                 f"{field.name}_{field.components[0] if field.components else 'x'} (or velocity_magnitude)")
    unit, factor = (field.unit, 1.0) if raw else DISPLAY_UNITS.get(field.unit, (field.unit, 1.0))
    return values * factor, unit


def colour_range(values, args, full):
    """(lo, hi): --vmin/--vmax where given; else the 0.1 to 99.9 percentiles over every frame (a
    few extreme particles, e.g. at a corner, would otherwise leave the rest one colour; the colour
    bar's arrows then say some lie beyond), or the whole range with --full-range or when full."""
    every = np.concatenate([np.ravel(v) for v in values])
    every = every[np.isfinite(every)]
    if every.size == 0:
        every = np.zeros(1)
    if full or args.full_range:
        lo, hi = float(every.min()), float(every.max())
    else:
        lo, hi = (float(q) for q in np.percentile(every, [0.1, 99.9]))
    lo = lo if args.vmin is None else args.vmin
    hi = hi if args.vmax is None else args.vmax
    return lo, hi


def rectangles(snap, mirror):
    pos = snap["position"]
    half = snap["domain_half_width"] if "domain_half_width" in snap.names else np.full_like(pos, 1e-3)
    x0, x1 = pos[:, 0] - half[:, 0], pos[:, 0] + half[:, 0]
    y0, y1 = pos[:, 1] - half[:, 1], pos[:, 1] + half[:, 1]
    boxes = np.stack([np.column_stack([x0, y0]), np.column_stack([x1, y0]),
                      np.column_stack([x1, y1]), np.column_stack([x0, y1])], axis=1)
    if mirror:
        flipped = boxes.copy()
        flipped[:, :, 1] *= -1
        boxes = np.concatenate([boxes, flipped])
    return boxes


def frame_values(args, snaps):
    """(the field shown, per snapshot; its unit), or exit naming the fields there are."""
    last = snaps[-1]
    if args.field not in last:
        sys.exit(f"plot: no field '{args.field}' in {last.path}; fields: {', '.join(last.fields)}")
    shown = [display(s.field(args.field), args.raw_units) for s in snaps]
    return [v for v, _ in shown], shown[-1][1]


def title(run, args, snap):
    name = os.path.basename(os.path.normpath(str(run.folder)))
    return f"{name}: {args.field} at t = {snap.time:.4g} µs (step {snap.step})"


class Picture:
    """One figure, redrawn per snapshot (the movie reuses it)."""

    def __init__(self, run, args, snaps):
        self.run, self.args = run, args
        self.categorical = args.field == "material"
        self.materials = snaps[-1].materials
        values, self.unit = frame_values(args, snaps)
        lo, hi = colour_range(values, args, full=self.categorical)
        self.extend = "neither"
        if not self.categorical:
            every = np.concatenate(values)
            below, above = bool(np.nanmin(every) < lo), bool(np.nanmax(every) > hi)
            self.extend = {(True, True): "both", (True, False): "min", (False, True): "max"}.get((below, above), "neither")
        if self.categorical:
            n = max(len(self.materials), int(hi) + 1)
            self.cmap = ListedColormap(plt.get_cmap("tab10").colors[:n])
            self.norm = BoundaryNorm(np.arange(n + 1) - 0.5, n)
        elif args.log:
            if lo <= 0:  # a log scale starts at the smallest positive value
                positive = [v[v > 0] for v in values if np.any(v > 0)]
                lo = min(float(p.min()) for p in positive) if positive else 1e-12
            self.norm, self.cmap = LogNorm(lo, max(hi, lo * 10)), plt.get_cmap(args.cmap)
        else:
            self.norm, self.cmap = Normalize(lo, hi if hi > lo else lo + 1e-12), plt.get_cmap(args.cmap)
        boxes = [rectangles(s, args.mirror) for s in snaps]
        xs = np.concatenate([b[:, :, 0].ravel() for b in boxes])
        ys = np.concatenate([b[:, :, 1].ravel() for b in boxes])
        self.limits = (*(args.xlim or (xs.min(), xs.max())), *(args.ylim or (ys.min(), ys.max())))
        width, height = self.limits[1] - self.limits[0], self.limits[3] - self.limits[2]
        ratio = width / max(height, 1e-30)
        self.equal = 1.0 / 6.0 < ratio < 6.0  # a long thin strip (a 1D problem) fills the frame instead
        fig_w = 7.5
        fig_h = min(max((fig_w - 1.8) * (height / width if self.equal else 0.4) + 1.2, 2.6), 9.0)
        self.fig, self.ax = plt.subplots(figsize=(fig_w, fig_h), dpi=args.dpi)
        self.collection = None

    def draw(self, snap):
        args = self.args
        values, _ = display(snap.field(args.field), args.raw_units)
        if args.mirror:
            values = np.concatenate([values, values])
        boxes = rectangles(snap, args.mirror)
        if self.collection is not None:
            self.collection.remove()
        self.collection = PolyCollection(boxes, array=values, cmap=self.cmap, norm=self.norm,
                                         edgecolors="none", antialiased=False)
        self.ax.add_collection(self.collection)
        if not hasattr(self, "bar"):
            self.bar = self.fig.colorbar(self.collection, ax=self.ax, shrink=0.9, extend=self.extend)
            if self.categorical:
                n = self.cmap.N
                self.bar.set_ticks(np.arange(n))
                self.bar.set_ticklabels([self.materials[k] if k < len(self.materials) else str(k) for k in range(n)])
                self.bar.set_label("material")
            else:
                unit = pretty_unit(self.unit)
                self.bar.set_label(f"{args.field} [{unit}]" if unit else args.field)
            axisym = snap.attrs.get("geometry", "") == "axisymmetric"
            self.ax.set_xlabel("x (axis) [cm]" if axisym else "x [cm]")
            self.ax.set_ylabel("r [cm]" if axisym else "y [cm]")
            x0, x1, y0, y1 = self.limits
            self.ax.set_xlim(x0, x1)
            self.ax.set_ylim(y0, y1)
            if self.equal:
                self.ax.set_aspect("equal")
        self.ax.set_title(title(self.run, args, snap))
        return [self.collection]


class Profile:
    """The field against one coordinate, a dot per particle, coloured by material."""

    def __init__(self, run, args, snaps):
        self.run, self.args = run, args
        values, self.unit = frame_values(args, snaps)
        coords = [self.coordinate(s) for s in snaps]
        lo, hi = colour_range(values, args, full=True)
        pad = 0.05 * (hi - lo) if hi > lo else 1.0
        self.ylim = (lo - pad, hi + pad)
        self.xlim = args.xlim or (min(c.min() for c in coords), max(c.max() for c in coords))
        self.fig, self.ax = plt.subplots(figsize=(7.5, 4.0), dpi=args.dpi)

    def coordinate(self, snap):
        axis = self.args.profile
        return snap["x"] if axis == "x" else snap["y"] if axis == "y" else np.hypot(snap["x"], snap["y"])

    def draw(self, snap):
        args, ax = self.args, self.ax
        ax.clear()
        values, _ = display(snap.field(args.field), args.raw_units)
        coord, material = self.coordinate(snap), snap["material"]
        names = snap.materials
        for m in np.unique(material):
            sel = material == m
            ax.plot(coord[sel], values[sel], ".", ms=2.5, label=names[m] if m < len(names) else str(m))
        if len(np.unique(material)) > 1:
            ax.legend(markerscale=4, loc="best")
        unit = pretty_unit(self.unit)
        ax.set_ylabel(f"{args.field} [{unit}]" if unit else args.field)
        ax.set_xlabel(f"{args.profile} [cm]")
        ax.set_xlim(*self.xlim)
        ax.set_ylim(*self.ylim)
        if args.log:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        ax.set_title(title(self.run, args, snap))
        return ax.lines


def list_run(run):
    print(f"{run.folder}: {len(run)} snapshots")
    for s in run:
        print(f"  {s.path.name}  t = {s.time:.6g} us  step {s.step}  {s.particles} particles")
    if len(run):
        last = run.last()
        print("fields (stored, then derived):")
        for name in last.fields:
            f = last.field(name)
            comps = f" ({' '.join(f.components)})" if f.components else ""
            print(f"  {name:28s} {f.unit or '?'}{comps}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("out", help="run folder")
    ap.add_argument("--field", default="pressure")
    ap.add_argument("--time", type=float, help="the snapshot nearest this time [us] (default: the last)")
    ap.add_argument("--png", help="picture file (default OUT/<field>.png)")
    ap.add_argument("--movie", help="animation over every snapshot: .gif (Pillow) or .mp4 (ffmpeg)")
    ap.add_argument("--profile", choices=["x", "y", "r"], help="the field against a coordinate (1D problems)")
    ap.add_argument("--vmin", type=float)
    ap.add_argument("--vmax", type=float)
    ap.add_argument("--xlim", type=float, nargs=2, metavar=("A", "B"), help="x range shown [cm]")
    ap.add_argument("--ylim", type=float, nargs=2, metavar=("A", "B"), help="y range shown [cm]")
    ap.add_argument("--full-range", action="store_true", help="colours over the whole range, not 0.1-99.9 %%")
    ap.add_argument("--log", action="store_true", help="logarithmic colour scale")
    ap.add_argument("--cmap", default="viridis")
    ap.add_argument("--mirror", action="store_true", help="draw y < 0 too (axisymmetric sections)")
    ap.add_argument("--raw-units", action="store_true", help="cm-g-us units (pressure in 100 GPa, velocity in cm/us)")
    ap.add_argument("--dpi", type=int, default=100)
    ap.add_argument("--fps", type=float, default=5.0)
    ap.add_argument("--list", action="store_true", help="print the snapshots and fields, draw nothing")
    args = ap.parse_args()

    try:
        run = Run(args.out)
    except FileNotFoundError as e:
        sys.exit(f"plot: {e}")
    if args.list:
        list_run(run)
        return
    if not run.snapshots:
        sys.exit(f"plot: no fields/snapshot_*.h5 in {args.out}")

    if args.movie:
        from matplotlib import animation

        snaps = run.snapshots
        pic = (Profile if args.profile else Picture)(run, args, snaps)
        anim = animation.FuncAnimation(pic.fig, pic.draw, frames=snaps, blit=False)
        if args.movie.endswith(".gif"):
            writer = animation.PillowWriter(fps=args.fps)
        elif args.movie.endswith(".mp4"):
            if shutil.which("ffmpeg") is None:
                sys.exit("plot: an .mp4 needs ffmpeg (apt-get install ffmpeg); a .gif needs only Pillow")
            writer = animation.FFMpegWriter(fps=args.fps)
        else:
            sys.exit("plot: --movie takes a .gif or an .mp4 file")
        anim.save(args.movie, writer=writer)
        print(f"plot: {args.movie} ({len(snaps)} frames, t = {snaps[0].time:.4g} to {snaps[-1].time:.4g} us)")
    if args.png or not args.movie:
        snap = run.at(args.time) if args.time is not None else run.last()
        pic = (Profile if args.profile else Picture)(run, args, [snap])
        pic.draw(snap)
        png = args.png or os.path.join(args.out, f"{args.field}.png")
        pic.fig.tight_layout()
        pic.fig.savefig(png)
        print(f"plot: {png} ({args.field} at t = {snap.time:.4g} us)")


if __name__ == "__main__":
    main()
