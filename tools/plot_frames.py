#!/usr/bin/env python3
"""Publication pictures of a run's frames: particles as discs coloured by a field.

Usage: tools/plot_frames.py RUN_DIR [options]

  --field NAME        point array to colour by (default pressure): a scalar (eta, gamma1, ...), a
                      vector's magnitude (velocity), a component (velocity_x, stress_xy, stress_zz)
  --frames SPEC       last (default), all, or frame numbers and last: 0,10,last
  --range MIN,MAX     colour range in the colour bar's unit (e.g. GPa for pressure)
  --percentile P      colour range from the P-th to the (100-P)-th percentile over the series
                      (or --percentile LO,HI), e.g. 1: a contact-corner spike no longer sets it
                      (default: the series' minimum to maximum, one range for every frame)
  --full-ring         tile a sector run into the full ring (setup.toml's sector_copies and axis):
                      positions rotated by k 360/N deg, vector and tensor fields rotated with
                      them, scalars as they are (the paper's Fig. 7 view)
  --window=X0,X1,Y0,Y1  show only this region (in the picture's length unit, x and y of the
                      model; write it with '=' when it starts with a minus sign)
  --fixed-axes        every frame on the axes of the whole series (default: each frame framed on
                      its own particles, as a plate cell moves by more than its thickness)
  --layout L          auto (default), as-is, or horizontal: horizontal lays the y axis along the
                      page (a plate-impact cell's thickness); auto does so when the cell is more
                      than 3 times taller than wide
  --tile-x N          draw N periodic images of a cell periodic across x (default auto: enough to
                      make a slender plate cell about 4:1; 1 = the cell alone). The period is the
                      case file's [[periodic]] x range, else --period
  --period P          the x period (m) when the case file is not readable
  --length-unit U     mm or um (default: mm, um when the picture is under 1 mm across)
  --style S           discs (default) or map (below)
  --cmap NAME         matplotlib colour map (default viridis; RdBu_r suits signed fields)
  --out DIR           where to write (default RUN_DIR/pictures)
  --dpi N             PNG resolution (default 300)
  --width-in W        figure width in inches (default 6.5, a full page width; 3.3 for a column)
  --pdf               also write a PDF beside each PNG

--style discs (default) draws each particle as a disc whose diameter is the diagonal of its square
cell of area m/rho (mass per unit thickness over density), so a square lattice is covered without
gaps, grown (at most 1.25 times) where the lattice is compacted one way so that it stays covered;
--style map draws each body as a continuous field, linear between neighbouring particles
(Delaunay triangles of the body, those longer than 2.5 spacings dropped, so gaps and free
surfaces stay open): for cells compacted in one direction, where round discs of the particle's
area cannot cover the anisotropic lattice (a plate-impact layer at eta 0.9). Bodies that do not carry the field (copper has no eta)
are drawn in a neutral grey and named in a legend. Writes OUT/<field>_<frame>.png.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gransph_run  # noqa: E402

GREYS = ("0.62", "0.78", "0.45", "0.88")  # bodies without the field, one grey per body


def parse_frames(spec, n):
    if spec == "all":
        return list(range(n))
    out = []
    for tok in spec.split(","):
        tok = tok.strip()
        k = n - 1 if tok == "last" else int(tok)
        if k < 0:
            k += n
        if not 0 <= k < n:
            sys.exit(f"plot_frames: frame {tok} is not in the series (0..{n - 1})")
        if k not in out:  # "20,last" of a 21-frame series draws frame 20 once
            out.append(k)
    return out


def display_scale(field, vmax):
    """(factor, unit label) to show a field: stresses in GPa/MPa/kPa by their size, lengths in um."""
    unit = gransph_run.FIELD_UNITS.get(field.rsplit("_", 1)[0] if field not in gransph_run.FIELD_UNITS else field, "")
    if unit == "Pa":
        for f, u in ((1e9, "GPa"), (1e6, "MPa"), (1e3, "kPa")):
            if vmax >= f:
                return f, u
        return 1.0, "Pa"
    if unit == "m":
        return 1e-6, "um"
    return 1.0, unit


def field_label(field):
    base = field if field in gransph_run.FIELD_NAMES else field.rsplit("_", 1)[0]
    name = gransph_run.FIELD_NAMES.get(base, field)
    if base != field:  # a component
        comp = field.rsplit("_", 1)[1]
        name = f"{'sigma' if base == 'stress' else base}_{comp}"
        if base == "stress" and comp in ("xx", "yy", "zz"):
            name += " (tension positive)"
    return name


def rotated_values(frame, field, angle):
    """The field for the image rotated by `angle` about the axis: scalars and magnitudes as they
    are; vector components and in-plane tensor components rotated."""
    c, s = math.cos(angle), math.sin(angle)
    base, _, comp = field.rpartition("_")
    if angle == 0.0 or field in frame.arrays or base not in frame.arrays:
        return frame.scalar(field)
    a = frame[base]
    if a.shape[1] == 3 and comp in "xyz":
        vx, vy = c * a[:, 0] - s * a[:, 1], s * a[:, 0] + c * a[:, 1]
        return {"x": vx, "y": vy, "z": a[:, 2]}[comp]
    if a.shape[1] == 6:
        xx, yy, zz, xy, yz, xz = (a[:, k] for k in range(6))
        # R S R^T in the plane, R the rotation by angle; zz unchanged, the out-of-plane shears
        # (zero in plane strain) rotated as a vector
        r = {"xx": c * c * xx - 2 * c * s * xy + s * s * yy,
             "yy": s * s * xx + 2 * c * s * xy + c * c * yy,
             "xy": c * s * (xx - yy) + (c * c - s * s) * xy,
             "zz": zz, "xz": c * xz - s * yz, "yz": s * xz + c * yz}
        return r[comp]
    return frame.scalar(field)


def body_triangulation(xy, longest):
    """Delaunay triangles over a body's particles without those having an edge longer than
    `longest` (across a gap, a free surface's concave part, the bore): None if nothing is left."""
    import matplotlib.tri as mtri
    try:
        tri = mtri.Triangulation(xy[:, 0], xy[:, 1])
    except (ValueError, RuntimeError):
        return None
    t = tri.triangles
    e = np.stack([np.hypot(*(xy[t[:, i]] - xy[t[:, (i + 1) % 3]]).T) for i in range(3)], axis=1).max(axis=1)
    mask = e > longest
    if mask.all():
        return None
    tri.set_mask(mask)
    return tri


def case_period(run):
    """The x period of a cell periodic across x, from the case file setup.toml names."""
    path = (run.setup or {}).get("case_file") or (run.summary or {}).get("case_file")
    if not path:
        return None
    for p in (path, os.path.join(os.getcwd(), path)):
        if os.path.exists(p):
            case = gransph_run.read_toml(p)
            for per in case.get("periodic", []):
                if per.get("axis") == "x":
                    return float(per["upper"]) - float(per["lower"])
    return None


class Picture:
    """The geometry of one frame as drawn: positions (m), disc diameters (m), values, bodies."""

    def __init__(self, run, frame, field, full_ring, tiles, period):
        ids = frame["body_id"].astype(int)
        # the particle's area m/rho (mass per unit thickness over density); a disc of diameter
        # sqrt(2 m/rho), the diagonal of the particle's square cell, leaves no gap on a lattice
        area = frame["mass"] / frame["density"]
        diam = np.sqrt(2.0 * area)
        xs, vals, ds, bs = [], [], [], []
        copies = run.sector_copies if full_ring else 1
        axis = run.axis
        for k in range(copies):
            ang = 2.0 * math.pi * k / copies
            c, s = math.cos(ang), math.sin(ang)
            p = frame.points_m[:, :2] - axis
            xs.append(np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]]) + axis)
            vals.append(rotated_values(frame, field, ang))
            ds.append(diam)
            bs.append(ids)
        if tiles > 1:
            base = list(zip(xs, vals, ds, bs))
            xs, vals, ds, bs = [], [], [], []
            for j in range(tiles):
                for x, v, d, b in base:
                    xs.append(x + np.array([j * period, 0.0]))
                    vals.append(v)
                    ds.append(d)
                    bs.append(b)
        self.xy = np.concatenate(xs)
        self.values = np.concatenate(vals).astype(float)
        self.diam = np.concatenate(ds)
        self.body = np.concatenate(bs)
        self.time_s = frame.time_s
        self.cover_gaps(run)

    def cover_gaps(self, run):
        """Grow the discs where the lattice is no longer square (compacted one way, stretched
        along a circle): a disc at least as wide as twice the circumradius of each Delaunay
        triangle it is a corner of covers that triangle, so the body shows no white gaps; the
        growth is capped at 1.25 times (a layer compacted from eta 0.378 to 0.92 needs 1.19), so an opening (a crack, a free surface) stays open."""
        dx = {b["id"]: float(b["dx"]) for b in run.bodies}
        for bid in np.unique(self.body):
            idx = np.flatnonzero(self.body == bid)
            if idx.size < 3:
                continue
            tri = body_triangulation(self.xy[idx], 2.5 * dx.get(int(bid), np.median(self.diam[idx])))
            if tri is None:
                continue
            t = tri.get_masked_triangles()
            p0, p1, p2 = (self.xy[idx][t[:, i]] for i in range(3))
            a = np.hypot(*(p1 - p2).T)
            b = np.hypot(*(p0 - p2).T)
            c = np.hypot(*(p0 - p1).T)
            area2 = np.abs((p1 - p0)[:, 0] * (p2 - p0)[:, 1] - (p1 - p0)[:, 1] * (p2 - p0)[:, 0])
            circ = np.where(area2 > 0, a * b * c / np.maximum(2.0 * area2, 1e-300), 0.0)  # R = abc/(4 A)
            need = np.zeros(idx.size)
            for i in range(3):
                np.maximum.at(need, t[:, i], 2.0 * circ)
            d = self.diam[idx]
            self.diam[idx] = np.clip(need, d, 1.25 * d)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Publication pictures of a gransph run's frames.",
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--field", default="pressure")
    ap.add_argument("--frames", default="last")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--range")
    g.add_argument("--percentile")
    ap.add_argument("--full-ring", action="store_true")
    ap.add_argument("--window")
    ap.add_argument("--fixed-axes", action="store_true")
    ap.add_argument("--layout", choices=("auto", "as-is", "horizontal"), default="auto")
    ap.add_argument("--tile-x", default="auto")
    ap.add_argument("--period", type=float)
    ap.add_argument("--length-unit", choices=("auto", "mm", "um"), default="auto")
    ap.add_argument("--style", choices=("discs", "map"), default="discs")
    ap.add_argument("--cmap", default="viridis")
    ap.add_argument("--out")
    ap.add_argument("--dpi", type=int, default=300)
    ap.add_argument("--width-in", type=float, default=6.5)
    ap.add_argument("--pdf", action="store_true")
    a = ap.parse_args(argv)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    run = gransph_run.Run(a.run)
    if not run.frames:
        sys.exit(f"plot_frames: {a.run} holds no frames")
    ks = parse_frames(a.frames, len(run.frames))
    frames = [run.frame(k) for k in ks]
    if a.field not in frames[0].arrays:
        try:
            frames[0].scalar(a.field)
        except KeyError as e:
            sys.exit(f"plot_frames: {e}")
    bodies = {b["id"]: b for b in run.bodies}
    full_ring = a.full_ring and run.sector_copies > 1
    if a.full_ring and run.sector_copies == 1:
        print("plot_frames: the run is not a sector (sector_copies = 1): --full-ring does nothing")

    # Layout of a slender cell: the first frame decides, so every frame of a series is framed alike.
    p0 = frames[0].points_m
    w0, h0 = np.ptp(p0[:, 0]), np.ptp(p0[:, 1])
    horizontal = a.layout == "horizontal" or (a.layout == "auto" and not full_ring and h0 > 3 * max(w0, 1e-30))
    period = a.period or case_period(run)
    if a.tile_x == "auto":
        # a slender periodic cell: enough images that the picture is about 4:1, not 17:1
        tiles = max(1, int(round(h0 / (4 * period)))) if (horizontal and period and h0 > 3 * w0) else 1
    else:
        tiles = int(a.tile_x)
    if tiles > 1 and not period:
        sys.exit("plot_frames: --tile-x needs the x period: the case file is not readable, give --period")

    pics = [Picture(run, f, a.field, full_ring, tiles, period) for f in frames]

    # One colour range over the series (or as asked), in SI; the display unit from its size.
    has = np.concatenate([np.isfinite(p.values) for p in pics])
    pool = np.concatenate([p.values for p in pics])[has]
    if pool.size == 0:
        sys.exit(f"plot_frames: no particle carries {a.field} in these frames")
    if a.percentile:
        lo_p, hi_p = ([float(x) for x in a.percentile.split(",")] if "," in a.percentile
                      else (float(a.percentile), 100.0 - float(a.percentile)))
        vmin, vmax = np.percentile(pool, [lo_p, hi_p])
        how = f"{lo_p:g}-{hi_p:g} percentile over the {len(pics)} frame(s)"
    else:
        vmin, vmax = float(pool.min()), float(pool.max())
        how = f"min-max over the {len(pics)} frame(s)"
    scale, unit = display_scale(a.field, max(abs(vmin), abs(vmax)))
    if a.range:
        lo, hi = (float(x) for x in a.range.split(","))
        vmin, vmax = lo * scale, hi * scale
        how = "as given"
    if vmax <= vmin:
        vmax = vmin + (abs(vmin) * 1e-6 or 1e-12)
    print(f"plot_frames: {a.field} range {vmin / scale:.4g} .. {vmax / scale:.4g} {unit} ({how}); "
          f"series min {pool.min() / scale:.4g}, max {pool.max() / scale:.4g}; "
          f"0.1/99.9 percentiles {np.percentile(pool, 0.1) / scale:.4g}, {np.percentile(pool, 99.9) / scale:.4g}")
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}[
        (bool(pool.min() < vmin), bool(pool.max() > vmax))]

    # Each frame framed on its own particles (a plate cell moves by more than its thickness), or
    # with --fixed-axes on the whole series' (for an animation); then the window.
    def extent(pics_):
        allxy = np.concatenate([p.xy for p in pics_])
        pad = np.max(pics_[0].diam)
        return [allxy[:, 0].min() - pad, allxy[:, 0].max() + pad, allxy[:, 1].min() - pad, allxy[:, 1].max() + pad]

    ext_all = extent(pics)
    ext = ext_all
    if a.length_unit == "auto":
        lu = "um" if max(ext[1] - ext[0], ext[3] - ext[2]) < 1e-3 else "mm"
    else:
        lu = a.length_unit
    lf = 1e3 if lu == "mm" else 1e6
    lu_label = "mm" if lu == "mm" else "μm"
    window = [float(v) / lf for v in a.window.split(",")] if a.window else None
    if window:
        ext = window
    hx, hy = (1, 0) if horizontal else (0, 1)  # which position coordinate runs along the page

    out = a.out or os.path.join(a.run, "pictures")
    os.makedirs(out, exist_ok=True)
    cmap = plt.get_cmap(a.cmap)
    case = (run.summary or {}).get("case") or (run.setup or {}).get("case") or os.path.basename(os.path.normpath(a.run))
    plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8})
    written = []
    dx_of = {b["id"]: float(b["dx"]) for b in run.bodies}
    for k, pic in zip(ks, pics):
        ext = window or (ext_all if a.fixed_axes else extent([pic]))
        ew = (ext[2 * hx + 1] - ext[2 * hx]) * lf
        eh = (ext[2 * hy + 1] - ext[2 * hy]) * lf
        tall = eh / ew > 0.5  # colour bar beside a tall picture, below a wide one
        # figure height from the picture's aspect, plus room for the colour bar, labels and title
        plot_w = a.width_in * (0.78 if tall else 0.88)
        plot_h = min(max(plot_w * eh / ew, 0.8), 9.0)
        fig, ax = plt.subplots(figsize=(a.width_in, plot_h + (0.9 if tall else 1.6)), layout="constrained")
        ok = np.isfinite(pic.values)
        pos = pic.xy[:, [hx, hy]] * lf
        d = pic.diam * lf
        greys = []
        absent = sorted(set(pic.body[~ok].tolist()))
        grey_of = {bid: GREYS[j % len(GREYS)] for j, bid in enumerate(absent)}
        mappable = None
        for bid in sorted(set(pic.body.tolist())):
            m = pic.body == bid
            field_here = ok & m
            grey = (~ok) & m
            if a.style == "map":
                for sel, col in ((field_here, None), (grey, grey_of.get(bid))):
                    if sel.sum() < 3:
                        continue
                    tri = body_triangulation(pos[sel], 2.5 * dx_of.get(bid, np.median(pic.diam)) * lf)
                    if tri is None:
                        continue
                    if col is None:
                        mappable = ax.tripcolor(tri, pic.values[sel] / scale, shading="gouraud", cmap=cmap,
                                                vmin=vmin / scale, vmax=vmax / scale, rasterized=True)
                    else:
                        ax.tripcolor(tri, np.zeros(sel.sum()), shading="flat", rasterized=True,
                                     cmap=ListedColormap([col]), vmin=-1, vmax=1)
            else:
                if grey.any():
                    ax.add_collection(EllipseCollection(d[grey], d[grey], np.zeros(grey.sum()), units="xy",
                                                        offsets=pos[grey], offset_transform=ax.transData,
                                                        facecolors=grey_of[bid], edgecolors="none", rasterized=True))
                if field_here.any():
                    ec = EllipseCollection(d[field_here], d[field_here], np.zeros(field_here.sum()), units="xy",
                                           offsets=pos[field_here], offset_transform=ax.transData, cmap=cmap,
                                           edgecolors="none", rasterized=True)
                    ec.set_array(pic.values[field_here] / scale)
                    ec.set_clim(vmin / scale, vmax / scale)
                    ax.add_collection(ec)
                    mappable = ec
        for bid in absent:
            b = bodies.get(bid, {"name": f"body {bid}", "material": "?"})
            greys.append(Patch(facecolor=grey_of[bid], label=f"{b['name']} ({b['material']}): no {a.field}"))
        if mappable is None:
            mappable = plt.cm.ScalarMappable(norm=plt.Normalize(vmin / scale, vmax / scale), cmap=cmap)
        ax.set_xlim(ext[2 * hx] * lf, ext[2 * hx + 1] * lf)
        ax.set_ylim(ext[2 * hy] * lf, ext[2 * hy + 1] * lf)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{'xy'[hx]} ({lu_label})")
        ax.set_ylabel(f"{'xy'[hy]} ({lu_label})")
        if tall:
            # beside the picture and exactly as tall (a layout colour bar spans the figure's height,
            # taller than an equal-aspect picture, and pushes into the title); sizes in inches
            cax = ax.inset_axes([1.0 + 0.12 / plot_w, 0.0, 0.14 / plot_w, 1.0])
            cb = fig.colorbar(mappable, cax=cax, extend=extend)
        else:
            cb = fig.colorbar(mappable, ax=ax, extend=extend, location="bottom", fraction=0.12, aspect=45, pad=0.02)
        cb.set_label(f"{field_label(a.field)}" + (f" ({unit})" if unit else ""))
        notes = []
        if full_ring:
            notes.append(f"full ring: {run.sector_copies} rotated copies of the sector")
        if tiles > 1:
            notes.append(f"{tiles} periodic images across x of the {period * lf:.3g} {lu_label} cell")
        title = f"{case}: t = {pic.time_s * 1e6:.3f} μs"
        ax.set_title(title + ("\n" + "; ".join(notes) if notes else ""),
                     pad=6 if (tall or not greys) else 18)
        if greys:  # outside the picture, never over a body
            if tall:  # below the x label
                ax.legend(handles=greys, loc="upper center", bbox_to_anchor=(0.5, -0.07), ncol=len(greys),
                          frameon=False)
            else:  # a wide strip: the legend above the picture
                ax.legend(handles=greys, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=len(greys),
                          frameon=False, borderaxespad=0.1)
        name = f"{a.field}_{k:06d}"
        # tight: the canvas grows to hold every label (an equal-aspect box leaves the layout little room)
        fig.savefig(os.path.join(out, name + ".png"), dpi=a.dpi, bbox_inches="tight", pad_inches=0.04)
        written.append(os.path.join(out, name + ".png"))
        if a.pdf:
            fig.savefig(os.path.join(out, name + ".pdf"), dpi=a.dpi, bbox_inches="tight", pad_inches=0.04)
            written.append(os.path.join(out, name + ".pdf"))
        plt.close(fig)
    print("\n".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
