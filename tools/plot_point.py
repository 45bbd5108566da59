#!/usr/bin/env python3
"""Plot a material-point CSV written by `gransph point CASE`.

Usage: tools/plot_point.py POINT.csv [OUT_PREFIX]

Writes OUT_PREFIX_stress.png (stress components against time), OUT_PREFIX_path.png (the
p-bar / tau-bar path) and, when the law has internal variables, OUT_PREFIX_state.png.
OUT_PREFIX defaults to the CSV's path without its extension.
"""
import os
import sys

import numpy as np


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    path = sys.argv[1]
    prefix = sys.argv[2] if len(sys.argv) > 2 else os.path.splitext(path)[0]
    d = np.genfromtxt(path, delimiter=",", names=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = d["time"] * 1e6
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for c in ("sxx", "syy", "szz", "sxy"):
        ax.plot(t, d[c] / 1e6, label=c)
    ax.set_xlabel("time (us)")
    ax.set_ylabel("stress (MPa, tension positive)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(prefix + "_stress.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    ax.plot(d["pressure"] / 1e6, d["tau_bar"] / 1e6, "-")
    ax.set_xlabel("p-bar = -tr(sigma)/3 (MPa)")
    ax.set_ylabel("tau-bar = sqrt(S:S/2) (MPa)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(prefix + "_path.png", dpi=120)
    plt.close(fig)

    fixed = {"time", "sxx", "syy", "szz", "sxy", "pressure", "tau_bar", "density", "energy"}
    state = [n for n in d.dtype.names if n not in fixed and np.isfinite(d[n]).any()]
    written = [prefix + "_stress.png", prefix + "_path.png"]
    if state:
        fig, axes = plt.subplots(len(state), 1, figsize=(7, 2.2 * len(state)), sharex=True, squeeze=False)
        for a, n in zip(axes[:, 0], state):
            a.plot(t, d[n])
            a.set_ylabel(n)
            a.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time (us)")
        fig.tight_layout()
        fig.savefig(prefix + "_state.png", dpi=120)
        plt.close(fig)
        written.append(prefix + "_state.png")
    print("wrote " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
