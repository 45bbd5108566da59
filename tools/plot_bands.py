#!/usr/bin/env python3
"""Plots of a cylinder-collapse band analysis (gransph bands RUN_DIR must have run first).

Usage:
  tools/plot_bands.py RUN_DIR
writes into RUN_DIR/png/:
  band_angles.png   band angle to the radial direction against radius, final frame (Fig. 8):
                    the counter-clockwise and clockwise sets and the angle between them
  band_strain.png   gamma1 at the strongest band of each circle through the layer against time,
                    with the circle's median (the homogeneous part) dashed (Fig. 9)
  band_count.png    band count scaled to the full circle and mean spacing against time, per circle
  radii.png         the bore and the layer's inner and outer radius against time (the collapse)
The gamma1 field itself (the Fig. 7 view) comes from `gransph render RUN_DIR --field gamma1`.
"""
import json
import os
import sys

import numpy as np


def plt_module():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def load(run, name):
    path = os.path.join(run, name)
    if not os.path.exists(path):
        sys.exit(f"plot_bands: no {path}; run `gransph bands {run}` first")
    return np.genfromtxt(path, delimiter=",", names=True)


def main(run):
    plt = plt_module()
    out = os.path.join(run, "png")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(run, "bands.json")) as f:
        rep = json.load(f)
    title = f"{rep['layer_material']} ({rep['layer_body']})"

    a = load(run, "band_angles.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    r = np.atleast_1d(a["radius_m"]) * 1e3
    for col, lab, mk in (("ccw_angle_deg", "counter-clockwise set", "o"), ("cw_angle_deg", "clockwise set", "s"),
                         ("angle_between_sets_deg", "angle between the sets", "^")):
        y = np.atleast_1d(a[col])
        ok = np.isfinite(y)
        if ok.any():
            ax.plot(r[ok], y[ok], mk + "-", label=lab)
    ax.set_xlabel("radius (mm)")
    ax.set_ylabel("angle to the radial direction (deg)")
    ax.set_title(f"band angles, final frame: {title}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "band_angles.png"), dpi=120)

    h = load(run, "band_history.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for frac in np.unique(h["radial_fraction"]):
        m = h["radial_fraction"] == frac
        line, = ax.plot(h["time_s"][m] * 1e6, h["strongest_band_peak_gamma1"][m], label=f"{frac:.2f}")
        ax.plot(h["time_s"][m] * 1e6, h["gamma1_median"][m], "--", color=line.get_color(), lw=0.8)
    ax.set_xlabel("time (us)")
    ax.set_ylabel("gamma1 (distortion plastic shear strain)")
    ax.set_title(f"strongest band (solid) and median (dashed) per circle: {title}")
    ax.legend(title="radial fraction", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "band_strain.png"), dpi=120)

    c = load(run, "bands_circles.csv")
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
    for frac in np.unique(c["radial_fraction"]):
        m = c["radial_fraction"] == frac
        ax1.plot(c["time_s"][m] * 1e6, c["band_count_full_circle"][m], label=f"{frac:.2f}")
        sp = np.where(c["mean_spacing_m"][m] > 0, c["mean_spacing_m"][m] * 1e3, np.nan)
        ax2.plot(c["time_s"][m] * 1e6, sp)
    ax1.set_ylabel("bands (full circle)")
    ax1.legend(title="radial fraction", fontsize=7, ncol=2)
    ax2.set_ylabel("mean spacing (mm)")
    ax2.set_xlabel("time (us)")
    ax1.set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "band_count.png"), dpi=120)

    k = load(run, "collapse.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.plot(k["time_s"] * 1e6, k["bore_radius_m"] * 1e3, label="bore (closest particle to the axis)")
    ax.plot(k["time_s"] * 1e6, k["layer_inner_radius_m"] * 1e3, label="layer inner radius")
    ax.plot(k["time_s"] * 1e6, k["layer_outer_radius_m"] * 1e3, label="layer outer radius")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("radius (mm)")
    ax.set_title(f"collapse: {title}; e_t = {rep['global_tangential_strain']:.3f}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "radii.png"), dpi=120)
    print(f"{out}: band_angles.png band_strain.png band_count.png radii.png")


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1].startswith("-"):
        sys.exit(__doc__)
    main(sys.argv[1])
