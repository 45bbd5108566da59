#!/usr/bin/env python3
"""Plots of pressure-shear plate-impact runs (cases/plate_impact/).

Usage:
  tools/plot_plate.py RUN_DIR [--probe FACE] [--out DIR]
      stresses at the measuring (rear) face (OUT/stresses.png) and, if RUN_DIR/eta_profile.csv
      exists (gransph profile RUN_DIR), eta through the thickness against time (OUT/eta.png)
  tools/plot_plate.py --overlay OUT.png COLUMN TITLE LABEL=RUN_DIR ... [--probe FACE]
      one probe column of several runs on one plot
  tools/plot_plate.py --plateau COLUMN T0 T1 LABEL=RUN_DIR ... [--probe FACE]
      the mean of a probe column over [T0, T1] s, one line a run (tools/plate_study's tables)
  tools/plot_plate.py --reach COLUMN LEVEL LABEL=RUN_DIR ... [--probe FACE]
      the first time a probe column exceeds LEVEL (Pa), one line a run

OUT defaults to RUN_DIR. A probe file is probes/<face>.csv, named by the case's impedance face
(cases/README.md "Case-file reference"), with time, normal_stress, shear_stress (compression and the drag
on the anvil positive, Pa), normal_velocity, shear_velocity (m/s). The measuring face is --probe,
else the run's only probe, else the one face of the case file with no incoming wave (no `flyer`
and no incoming velocities: the face the transmitted wave reaches, as the experiment's rear-anvil
interferometer does), whatever the faces are called.

The shear-stress plots carry the measured limiting shear strength: Sairam and Clifton's shot
SS-9304, about 510 MPa at a normal stress of about 2.5 GPa (Gailly & Espinosa 2001, Section
3.1.2; the text gives this one value, no range, and no figure of the record is in the text).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gransph_run  # noqa: E402

# Gailly & Espinosa (2001), Section 3.1.2: "The shear strength measured by Sairam and Clifton [8],
# using a transverse displacement interferometer, in shot SS-9304, is about 510 MPa. Considering
# that the pressure is about 2.5 GPa ..."
MEASURED_SHEAR_STRENGTH_PA = 510e6
MEASURED_LABEL = "measured limiting shear strength, SS-9304: about 510 MPa at about 2.5 GPa (Sec. 3.1.2)"
INCOMING_KEYS = ("flyer", "incoming_normal_velocity", "incoming_shear_velocity")


def measuring_face(run, probes):
    """The face whose probe the plots read (see the module's text)."""
    if len(probes) == 1:
        return next(iter(probes))
    case_file = (run.setup or {}).get("case_file") or (run.summary or {}).get("case_file")
    if case_file and os.path.exists(case_file):
        faces = gransph_run.read_toml(case_file).get("impedance_faces", [])
        quiet = [f["name"] for f in faces if not any(k in f for k in INCOMING_KEYS) and f.get("name") in probes]
        if len(quiet) == 1:
            return quiet[0]
    sys.exit(f"plot_plate.py: {run.path} has probes {', '.join(probes) or 'none'} and which one measures is not "
             "clear from the case file: give --probe FACE")


def load_probe(path, face=None):
    run = gransph_run.Run(path)
    probes = run.probes
    if face is None:
        face = measuring_face(run, probes)
    if face not in probes:
        sys.exit(f"plot_plate.py: {path} has no probe {face} (it has {', '.join(probes) or 'none'})")
    return face, probes[face]


def plt_module():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"font.size": 9, "axes.labelsize": 9, "legend.fontsize": 8})
    return plt


def measured_line(ax, unit_scale=1e9):
    y = MEASURED_SHEAR_STRENGTH_PA / unit_scale
    ax.axhline(y, color="0.35", ls="-.", lw=1.0, label=MEASURED_LABEL)
    lo, hi = ax.get_ylim()
    if hi < 1.12 * y:  # room above the line, so it is not on the frame
        ax.set_ylim(lo, 1.12 * y)


def eta_map(ax, prof, fig):
    """eta against time and position without gaps: each frame a column from halfway to the
    previous frame to halfway to the next, each particle row a cell from halfway to the row
    below to halfway to the row above (rows at equal y averaged: the cell's x lattice)."""
    t = prof["time_s"]
    times = np.unique(t)
    tedge = np.concatenate([[times[0] - 0.5 * (times[1] - times[0])], 0.5 * (times[1:] + times[:-1]),
                            [times[-1] + 0.5 * (times[-1] - times[-2])]]) if times.size > 1 else \
        np.array([times[0] - 1e-9, times[0] + 1e-9])
    vmin, vmax = np.nanmin(prof["value"]), np.nanmax(prof["value"])
    mesh = None
    for k, tk in enumerate(times):
        m = t == tk
        y, v = prof["position_m"][m], prof["value"][m]
        ok = np.isfinite(v)
        y, v = y[ok], v[ok]
        if y.size == 0:
            continue
        ys, inv = np.unique(np.round(y, 12), return_inverse=True)
        vs = np.bincount(inv, weights=v) / np.bincount(inv)
        if ys.size > 1:
            yedge = np.concatenate([[ys[0] - 0.5 * (ys[1] - ys[0])], 0.5 * (ys[1:] + ys[:-1]),
                                    [ys[-1] + 0.5 * (ys[-1] - ys[-2])]])
        else:
            yedge = np.array([ys[0] - 1e-7, ys[0] + 1e-7])
        X, Y = np.meshgrid(tedge[k:k + 2] * 1e6, yedge * 1e6)
        mesh = ax.pcolormesh(X, Y, vs[:, None], vmin=vmin, vmax=vmax, cmap="viridis", shading="flat",
                             rasterized=True)
    if mesh is not None:
        fig.colorbar(mesh, ax=ax, label="relative density eta (-)")


def single(run_dir, face, out):
    plt = plt_module()
    face, d = load_probe(run_dir, face)
    out = out or run_dir
    os.makedirs(out, exist_ok=True)
    name = os.path.basename(os.path.normpath(run_dir))
    fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
    ax.plot(d["time_s"] * 1e6, d["normal_stress_Pa"] / 1e9, color="C0", label="normal stress (compression positive)")
    ax.plot(d["time_s"] * 1e6, d["shear_stress_Pa"] / 1e9, color="C1", label="shear stress")
    measured_line(ax)
    ax.set_xlabel("time (μs)")
    ax.set_ylabel(f"stress at the {face.replace('_', ' ')} face (GPa)")
    ax.set_title(f"{name}: probe {face}")
    ax.grid(alpha=0.3)
    ax.legend(loc="center right")
    fig.savefig(os.path.join(out, "stresses.png"), dpi=200)
    plt.close(fig)
    print(os.path.join(out, "stresses.png"))
    prof = os.path.join(run_dir, "eta_profile.csv")
    if os.path.exists(prof):
        p = gransph_run.read_csv(prof)
        fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
        eta_map(ax, p, fig)
        ax.set_xlabel("time (μs)")
        ax.set_ylabel("y (μm): position through the layer")
        ax.set_title(f"{name}: relative density through the thickness")
        fig.savefig(os.path.join(out, "eta.png"), dpi=200)
        plt.close(fig)
        print(os.path.join(out, "eta.png"))


def overlay(out, column, title, runs, face):
    plt = plt_module()
    fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
    faces = set()
    for spec in runs:
        label, run = spec.split("=", 1)
        f, d = load_probe(run, face)
        faces.add(f)
        ax.plot(d["time_s"] * 1e6, d[column] / 1e9, label=label.replace("_", " "))
    if column == "shear_stress":
        measured_line(ax)
    ax.set_xlabel("time (μs)")
    where = faces.pop().replace("_", " ") + " face" if len(faces) == 1 else "measuring face"
    ax.set_ylabel(f"{column.replace('_', ' ')} at the {where} (GPa)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(out, dpi=200)
    plt.close(fig)
    print(out)


def plateau(column, t0, t1, runs, face):
    for spec in runs:
        label, run = spec.split("=", 1)
        _, d = load_probe(run, face)
        t = d["time_s"]
        sel = (t >= t0) & (t <= t1)
        if not sel.any():
            sys.exit(f"plot_plate.py: {run} has no probe rows in [{t0:g}, {t1:g}] s")
        mean = d[column][sel].mean()
        print(f"{label:<28} {column} mean over [{t0:.2g}, {t1:.2g}] s: {mean / 1e9:.4g} GPa ({int(sel.sum())} rows)")


def reach(column, level, runs, face):
    for spec in runs:
        label, run = spec.split("=", 1)
        _, d = load_probe(run, face)
        above = np.nonzero(d[column] > level)[0]
        when = f"at {d['time_s'][above[0]]:.3g} s" if len(above) else "never"
        print(f"{label:<28} {column} exceeds {level / 1e9:.4g} GPa {when}")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--probe", help="the face whose probe to plot (default: see above)")
    if argv and argv[0] == "--overlay":
        ap.add_argument("--overlay", nargs="+", metavar="ARG", required=True)
        a = ap.parse_args(argv)
        if len(a.overlay) < 4:
            ap.error("--overlay OUT.png COLUMN TITLE LABEL=RUN_DIR ...")
        overlay(a.overlay[0], a.overlay[1], a.overlay[2], a.overlay[3:], a.probe)
        return 0
    for mode, nfixed, usage in (("--plateau", 3, "COLUMN T0 T1"), ("--reach", 2, "COLUMN LEVEL")):
        if argv and argv[0] == mode:
            ap.add_argument(mode, nargs="+", metavar="ARG", required=True)
            a = ap.parse_args(argv)
            args = getattr(a, mode[2:])
            if len(args) < nfixed + 1:
                ap.error(f"{mode} {usage} LABEL=RUN_DIR ...")
            numbers = [float(x) for x in args[1:nfixed]]
            runs = args[nfixed:]
            if mode == "--plateau":
                plateau(args[0], numbers[0], numbers[1], runs, a.probe)
            else:
                reach(args[0], numbers[0], runs, a.probe)
            return 0
    ap.add_argument("run")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    single(a.run, a.probe, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
