#!/usr/bin/env python3
"""The sheared strip's band and load-slip curve (cases/internal_length/shear_strip.toml).

Usage: tools/plot_strip.py [--out DIR] [--label NAME=RUN_DIR ...] RUN_DIR...

For each run: the gamma1 profile across the layer (the last frame, particles binned in rows of
one spacing), the band's FWHM (the width at half height of gamma1 - its minimum over the
sheared section y in [0.3, 1.7] mm, crossings interpolated linearly), the peak gamma1, and the
load-slip curve: the front face's shear stress against the slip, the time integral of the
front face's shear velocity minus the rear face's, and its peak once the slip passes 20 um (the
shear wave's arrival spikes the face stress before the layer slips). Prints a Markdown table; writes
strip_profiles.png and strip_load_slip.png to --out (default: the first run's parent).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gransph_run  # noqa: E402

SECTION = (0.3e-3, 1.7e-3)  # m: the sheared section between the grips


def spacing_of(run):
    return float(run.bodies[1]["dx"])


def override(run, key, default=0.0):
    """The value a --set gave `key` (summary.json's overrides), else default."""
    for o in run.summary.get("overrides", []):
        k, _, v = o.partition("=")
        if k == key:
            return float(v)
    return default


def profile(run):
    """(y rows, mean gamma1 per row) of the last frame's granular particles."""
    f = run.frame(-1)
    y, g = f.points_m[:, 1], f["gamma1"]
    ok = np.isfinite(g)
    y, g = y[ok], g[ok]
    dx = spacing_of(run)
    k = np.floor(y / dx).astype(int)
    rows = np.unique(k)
    return (rows + 0.5) * dx, np.array([g[k == r].mean() for r in rows])


def fwhm(y, g):
    """FWHM of g - min(g over SECTION) about its peak in SECTION, m; and the peak."""
    sec = (y >= SECTION[0]) & (y <= SECTION[1])
    ys, gs = y[sec], g[sec]
    base = gs.min()
    k = int(np.argmax(gs))
    half = base + 0.5 * (gs[k] - base)
    lo = k
    while lo > 0 and gs[lo - 1] >= half:
        lo -= 1
    hi = k
    while hi < len(gs) - 1 and gs[hi + 1] >= half:
        hi += 1
    def cross(a, b):  # linear crossing of `half` between rows a (below) and b (above)
        return ys[a] + (half - gs[a]) / (gs[b] - gs[a]) * (ys[b] - ys[a])
    left = cross(lo - 1, lo) if lo > 0 else ys[0]
    right = cross(hi + 1, hi) if hi < len(gs) - 1 else ys[-1]
    return right - left, gs[k], ys[k], base


def load_slip(run):
    fr, re = run.probes["front"], run.probes["rear"]
    t = fr["time_s"]
    dv = fr["shear_velocity"] - np.interp(t, re["time_s"], re["shear_velocity"])
    slip = np.concatenate([[0.0], np.cumsum(0.5 * (dv[1:] + dv[:-1]) * np.diff(t))])
    return slip, -fr["shear_stress"]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    out = a.out or os.path.dirname(os.path.abspath(a.runs[0]))
    rows = []
    print("| run | spacing (um) | length | g (GPa) | band FWHM (um) | peak gamma1 | band centre (mm) | peak shear stress once sliding (MPa) | shear stress at the end (MPa) | slip at the end (um) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for d in a.runs:
        run = gransph_run.Run(d)
        y, g = profile(run)
        w, peak, yc, base = fwhm(y, g)
        slip, tau = load_slip(run)
        sliding = slip > 20e-6
        peak_tau = tau[sliding].max() if sliding.any() else float("nan")
        R, gm = override(run, "materials.sic.nonlocal_length"), override(run, "materials.sic.gradient_modulus")
        lg = override(run, "materials.sic.gradient_length")
        length = f"l = {lg * 1e6:g} um" if lg > 0 else f"R = {R * 1e6:g} um" if R > 0 else "local"
        rows.append(dict(run=d, dx=spacing_of(run), length=length, g=gm, y=y, prof=g, fwhm=w, peak=peak, slip=slip, tau=tau,
                         peak_tau=peak_tau))
        print(f"| {os.path.basename(os.path.normpath(d))} | {spacing_of(run) * 1e6:.1f} | {length} | {gm / 1e9:.2f} | "
              f"{w * 1e6:.0f} | {peak:.3f} | {yc * 1e3:.3f} | {peak_tau / 1e6:.1f} | {tau[-1] / 1e6:.1f} | {slip[-1] * 1e6:.0f} |")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return 0
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for r in rows:
        ax.plot(r["prof"], r["y"] * 1e3, label=f"dx = {r['dx'] * 1e6:g} um, {r['length']}")
    ax.set_xlabel("gamma1 (last frame, row mean)")
    ax.set_ylabel("y (mm)")
    ax.axhspan(0, SECTION[0] * 1e3, color="0.9")
    ax.axhspan(SECTION[1] * 1e3, 2.0, color="0.9")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "strip_profiles.png"), dpi=120)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for r in rows:
        ax.plot(r["slip"] * 1e6, r["tau"] / 1e6, label=f"dx = {r['dx'] * 1e6:g} um, {r['length']}")
    ax.set_xlabel("slip between the faces (um)")
    ax.set_ylabel("shear stress at the front face (MPa)")
    top = np.nanmax([r["peak_tau"] for r in rows])
    ax.set_ylim(0, 1.3 * top / 1e6 if np.isfinite(top) else None)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "strip_load_slip.png"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
