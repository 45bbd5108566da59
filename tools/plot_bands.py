#!/usr/bin/env python3
"""Plots of a cylinder-collapse band analysis (gransph bands RUN_DIR must have run first).

Usage:
  tools/plot_bands.py RUN_DIR [--out DIR]
writes into DIR (default RUN_DIR/png/):
  band_angles.png   band angle to the radial direction against radius, final frame (Fig. 8):
                    the counter-clockwise and clockwise sets and the angle between them
  band_strain.png   gamma1 at the strongest band of each circle through the layer against time,
                    with the circle's median (the homogeneous part) dashed (Fig. 9)
  band_count.png    band count scaled to the full circle and mean spacing against time, per
                    circle, with the paper's Tables 6-7 (its LS-DYNA meshes and the experiments)
  radii.png         the bore and the layer's inner and outer radius against time (the collapse),
                    with the layer inner radius the Tables' global tangential strains e_t imply
The Tables are cases/cylinder_collapse/tables_6_7.csv, the rows of the layer's material. Fig. 8's
experimental angles are not in the paper's text, so band_angles.png has none. The gamma1 field
itself (the Fig. 7 view) comes from `tools/plot_frames.py RUN_DIR --field gamma1 --full-ring`.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import gransph_run  # noqa: E402

TABLES = os.path.join(HERE, "..", "cases", "cylinder_collapse", "tables_6_7.csv")


def plt_module():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"font.size": 9, "axes.labelsize": 9, "legend.fontsize": 7})
    return plt


def circle_colour(frac):
    """A circle's colour by its radial fraction (inner dark blue to outer yellow-orange), clear of
    the black and greys of the Tables' lines."""
    import matplotlib
    return matplotlib.colormaps["plasma"](0.05 + 0.8 * float(frac))


def load(run, name):
    path = os.path.join(run, name)
    if not os.path.exists(path):
        sys.exit(f"plot_bands: no {path}; run `gransph bands {run}` first")
    return gransph_run.read_csv(path, units={})


def table_rows(material):
    """The Tables 6-7 rows of the material: [(kind, what, row dict)], kind "lsdyna" (the paper's
    meshes, what = "coarse 100um") or "experiment" (what = the grain size)."""
    if not os.path.exists(TABLES):
        return []
    t = gransph_run.read_csv(TABLES, units={})
    out = []
    for k in range(t.rows):
        if str(t["material"][k]).lower() != material.lower():
            continue
        kind, _, what = str(t["source"][k]).partition("_")
        if kind == "lsdyna":  # "coarse_100um" -> "100 μm mesh"
            what = what.rpartition("_")[2].replace("um", " μm") + " mesh"
        else:  # "50um" -> "50 μm"
            what = what.replace("um", " μm")
        out.append((kind, what, {n: t[n][k] for n in t.raw_names}))
    return out


def reference_lines(ax, rows, column, transform=None):
    """The table rows' values of `column` as horizontal lines, LS-DYNA dashed, experiments
    dotted; rows of one kind with one value share a line. Rows without the value are skipped."""
    groups = {}
    for kind, what, r in rows:
        v = r.get(column)
        if v is None or not np.isfinite(v):
            continue
        groups.setdefault((kind, float(v)), []).append(what)
    styles = {"lsdyna": "--", "experiment": ":"}
    names = {"lsdyna": "paper LS-DYNA", "experiment": "experiment"}
    greys = ("0.0", "0.42", "0.68")  # black to grey: apart from the circles' colours
    seen = {}
    for (kind, v), whats in groups.items():
        j = seen[kind] = seen.get(kind, -1) + 1
        y = transform(v) if transform else v
        suffix = " grains" if kind == "experiment" else ""
        ax.axhline(y, ls=styles.get(kind, "-."), lw=1.4, color=greys[j % len(greys)],
                   label=f"{names.get(kind, kind)} {', '.join(whats)}{suffix}: {v:g}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    run = a.run
    plt = plt_module()
    out = a.out or os.path.join(run, "png")
    os.makedirs(out, exist_ok=True)
    rep = gransph_run.Run(run).bands
    if rep is None:
        sys.exit(f"plot_bands: no {run}/bands.json; run `gransph bands {run}` first")
    rep = rep["report"]
    title = f"{rep['layer_material']} ({rep['layer_body']}), spacing {rep['particle_spacing_m'] * 1e6:.0f} μm"
    rows = table_rows(rep["layer_material"])

    ang = load(run, "band_angles.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
    r = np.atleast_1d(ang["radius_m"]) * 1e3
    for col, lab, mk in (("ccw_angle_deg", "counter-clockwise set", "o"), ("cw_angle_deg", "clockwise set", "s"),
                         ("angle_between_sets_deg", "angle between the sets", "^")):
        y = np.atleast_1d(ang[col])
        ok = np.isfinite(y)
        if ok.any():
            ax.plot(r[ok], y[ok], mk + "-", label=lab)
    ax.set_xlabel("radius (mm)")
    ax.set_ylabel("angle to the radial direction (deg)")
    ax.set_title(f"band angles, final frame\n{title}")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(os.path.join(out, "band_angles.png"), dpi=200)
    plt.close(fig)

    h = load(run, "band_history.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
    for frac in np.unique(h["radial_fraction"]):
        m = h["radial_fraction"] == frac
        line, = ax.plot(h["time_s"][m] * 1e6, h["strongest_band_peak_gamma1"][m], label=f"{frac:.3g}",
                        color=circle_colour(frac))
        ax.plot(h["time_s"][m] * 1e6, h["gamma1_median"][m], "--", color=line.get_color(), lw=0.8)
    ax.set_xlabel("time (μs)")
    ax.set_ylabel("gamma1, distortion plastic shear strain (-)")
    ax.set_title(f"strongest band (solid) and median (dashed) per circle\n{title}")
    ax.grid(alpha=0.3)
    ax.legend(title="radial fraction", ncol=2)
    fig.savefig(os.path.join(out, "band_strain.png"), dpi=200)
    plt.close(fig)

    c = load(run, "bands_circles.csv")
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.5, 7.0), sharex=True, layout="constrained")
    for frac in np.unique(c["radial_fraction"]):
        m = c["radial_fraction"] == frac
        ax1.plot(c["time_s"][m] * 1e6, c["band_count_full_circle"][m], label=f"{frac:.3g}", color=circle_colour(frac))
        sp = np.where(c["mean_spacing_m"][m] > 0, c["mean_spacing_m"][m] * 1e3, np.nan)
        ax2.plot(c["time_s"][m] * 1e6, sp, label=f"{frac:.3g}", color=circle_colour(frac))
    h1, l1 = ax1.get_legend_handles_labels()
    reference_lines(ax1, rows, "average_number_of_bands")
    reference_lines(ax2, rows, "band_spacing_mm")
    ax1.set_ylabel("bands in the full circle (-)")
    ax2.set_ylabel("mean band spacing (mm)")
    ax2.set_xlabel("time (μs)")
    ax1.set_title(f"{title}; lines: Tables 6-7 of the paper")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    # the circles in one legend, the Tables' rows in the other
    leg = ax1.legend(h1, l1, title="radial fraction", ncol=2, loc="upper left")
    ax1.add_artist(leg)
    hr, lr = ax1.get_legend_handles_labels()
    ax1.legend(hr[len(h1):], lr[len(l1):], loc="center left", title="Tables 6-7: bands")
    hr, lr = ax2.get_legend_handles_labels()
    n_circ = len(np.unique(c["radial_fraction"]))
    ax2.legend(hr[n_circ:], lr[n_circ:], loc="upper left", title="Tables 6-7: spacing (mm)")
    fig.savefig(os.path.join(out, "band_count.png"), dpi=200)
    plt.close(fig)

    k = load(run, "collapse.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4.6), layout="constrained")
    ax.plot(k["time_s"] * 1e6, k["bore_radius_m"] * 1e3, color="C0", label="bore (closest particle to the axis)")
    ax.plot(k["time_s"] * 1e6, k["layer_inner_radius_m"] * 1e3, color="C1", label="layer inner radius")
    ax.plot(k["time_s"] * 1e6, k["layer_outer_radius_m"] * 1e3, color="C2", label="layer outer radius")
    r0 = rep["layer_inner_radius_initial_m"] * 1e3
    # e_t = r_in(t)/r_in(0) - 1 (cases/README.md "Band analysis"): the Tables' e_t as the radius it implies
    reference_lines(ax, rows, "global_tangential_strain", transform=lambda e: r0 * (1 + e))
    ax.set_xlabel("time (μs)")
    ax.set_ylabel("radius (mm)")
    ax.set_title(f"collapse: {title}; e_t = {rep['global_tangential_strain']:.3f}\n"
                 "lines: layer inner radius r_in(0)(1 + e_t) for the e_t of Tables 6-7")
    ax.grid(alpha=0.3)
    ax.legend(loc="center", bbox_to_anchor=(0.5, 0.72), ncol=2)
    fig.savefig(os.path.join(out, "radii.png"), dpi=200)
    plt.close(fig)
    print(f"{out}: band_angles.png band_strain.png band_count.png radii.png")


if __name__ == "__main__":
    sys.exit(main())
