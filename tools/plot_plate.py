#!/usr/bin/env python3
"""Plots of pressure-shear plate-impact runs (cases/plate_impact/).

Usage:
  tools/plot_plate.py RUN_DIR                      stresses at the powder-rear anvil interface
                                                   (RUN_DIR/stresses.png) and, if
                                                   RUN_DIR/eta_profile.csv exists (gransph profile
                                                   RUN_DIR), eta through the thickness against
                                                   time (RUN_DIR/eta.png)
  tools/plot_plate.py --overlay OUT.png COLUMN TITLE LABEL=RUN_DIR ...
                                                   one probe column of several runs on one plot
The probe CSV (probes/rear_anvil.csv, else the run's only probe file) holds time, normal_stress, shear_stress (compression and
the drag on the anvil positive, Pa), normal_velocity, shear_velocity (m/s).
"""
import os
import sys

import numpy as np


def load_probe(run):
    """The run's rear-anvil probe: probes/rear_anvil.csv, else the run's only probe file."""
    folder = os.path.join(run, "probes")
    names = sorted(f for f in os.listdir(folder) if f.endswith(".csv")) if os.path.isdir(folder) else []
    if "rear_anvil.csv" in names:
        name = "rear_anvil.csv"
    elif len(names) == 1:
        name = names[0]
    else:
        sys.exit(f"plot_plate.py: {run} has {len(names)} probe files ({', '.join(names) or 'none'}) and none "
                 "named rear_anvil.csv: which face to plot is not clear")
    return np.genfromtxt(os.path.join(folder, name), delimiter=",", names=True)


def plt_module():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def single(run):
    plt = plt_module()
    d = load_probe(run)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(d["time"] * 1e6, d["normal_stress"] / 1e9, label="normal stress")
    ax.plot(d["time"] * 1e6, d["shear_stress"] / 1e9, label="shear stress")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("stress at the powder-rear anvil interface (GPa)")
    ax.set_title(os.path.basename(os.path.normpath(run)))
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(run, "stresses.png"), dpi=120)
    print(os.path.join(run, "stresses.png"))
    prof = os.path.join(run, "eta_profile.csv")
    if os.path.exists(prof):
        p = np.genfromtxt(prof, delimiter=",", names=True)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        sc = ax.scatter(p["time"] * 1e6, p["position"] * 1e6, c=p["value"], s=6, cmap="viridis", marker="s")
        fig.colorbar(sc, ax=ax, label="relative density eta")
        ax.set_xlabel("time (us)")
        ax.set_ylabel("y (um): position through the layer")
        ax.set_title("eta through the thickness")
        fig.tight_layout()
        fig.savefig(os.path.join(run, "eta.png"), dpi=120)
        print(os.path.join(run, "eta.png"))


def overlay(out, column, title, runs):
    plt = plt_module()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for spec in runs:
        label, run = spec.split("=", 1)
        label = label.replace("_", " ")
        d = load_probe(run)
        ax.plot(d["time"] * 1e6, d[column] / 1e9, label=label)
    ax.set_xlabel("time (us)")
    ax.set_ylabel(column.replace("_", " ") + " at the rear interface (GPa)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "--overlay" and len(sys.argv) >= 6:
        overlay(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
        return 0
    if len(sys.argv) == 2:
        single(sys.argv[1])
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main())
