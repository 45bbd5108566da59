#!/usr/bin/env python3
"""Compare a rings run's kinetic energy with PySPH 1.0b1's own run of the same case.

Usage: tools/compare_rings.py RUN_DIR [REFERENCE_CSV]

RUN_DIR holds histories.csv of `gransph run cases/verification/rings.toml`; the reference is
cases/verification/pysph_rings_energy.csv (t, kinetic, strain, thermal, total every 1e-6 s to
5e-5 s), PySPH 1.0b1's own run of the same rings (its examples/solid_mech/rings.py at full
resolution, 2 threads).
PySPH does not integrate viscous heating, so only its kinetic column is comparable. Prints the
largest |KE_gransph - KE_pysph| over the reference times as a share of the initial kinetic energy
and writes RUN_DIR/rings_energy.png.
"""
import os
import sys

import numpy as np


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    run = sys.argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    ref_path = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "cases", "verification",
                                                                   "pysph_rings_energy.csv")
    ours = np.genfromtxt(os.path.join(run, "histories.csv"), delimiter=",", names=True)
    if not os.path.exists(ref_path):
        print(f"compare_rings: no reference at {ref_path}")
        return 1
    ref = np.genfromtxt(ref_path, delimiter=",", names=True)
    t_end = ours["time"][-1]
    sel = ref["t"] <= t_end * (1 + 1e-9)
    t = ref["t"][sel]
    ke_ref = ref["kinetic"][sel]
    ke = np.interp(t, ours["time"], ours["kinetic"])
    ke0 = ke_ref[0]
    diff = np.abs(ke - ke_ref) / ke0
    k = int(np.argmax(diff))
    print(f"rings vs PySPH 1.0b1: {len(t)} reference times to {t[-1]:.3e} s; largest |dKE| = "
          f"{100 * diff[k]:.2f}% of KE0 at t = {t[k]:.2e} s (KE0 = {ke0:.3f} J/m)")
    e = ours["total"]
    print(f"gransph energy: kinetic + strain + internal changed by {100 * (e[-1] - e[0]) / e[0]:+.3f}% "
          f"(largest {100 * np.max(np.abs(e - e[0])) / e[0]:.3f}%)")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return 0
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(ours["time"] * 1e6, ours["kinetic"], label="gransph kinetic")
    ax.plot(ours["time"] * 1e6, ours["strain"], label="gransph strain")
    ax.plot(ours["time"] * 1e6, ours["internal"], label="gransph internal (heat)")
    ax.plot(ours["time"] * 1e6, ours["total"], "k-", lw=1, label="gransph total")
    ax.plot(t * 1e6, ke_ref, "o", ms=4, mfc="none", label="PySPH 1.0b1 kinetic")
    ax.plot(t * 1e6, ref["strain"][sel], "s", ms=3, mfc="none", label="PySPH strain")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("energy per unit thickness (J/m)")
    ax.set_title("Colliding rings (Gray, Monaghan & Swift 2001)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    png = os.path.join(run, "rings_energy.png")
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
